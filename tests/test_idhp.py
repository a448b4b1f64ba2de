"""The ``idhp`` law: its RLS incremental model against numpy's least squares, the law against
the PINN (learning off: identical; nominal: as good), its settings, and on JSBSim an
elevator failure identified as the physics says."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from flying import fly_law

from controller.laws.idhp import prior_jacobians
from controller.online.idhp import IDHPConfig, IncrementalPrediction
from controller.online.incremental_model import INCREMENT_SCALE, IncrementalModel
from fdm_bridge.campaigns.campaign_file import load_campaign
from fdm_bridge.flight.scenario import ScenarioError, load_scenario

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
FROZEN = {f"{n}_step_{k}": 0.0 for n in ("action", "critic") for k in ("min", "init", "max")}
# a deliberately wide box and cap: the least-squares oracle has neither


def _linear_system(rng):
    """A stable discrete system ``x(k+1) = A x + B u + c`` in the controller's units."""
    A = np.eye(4) + 0.05 * rng.normal(size=(4, 4)) * np.outer(INCREMENT_SCALE[:4], 1 / INCREMENT_SCALE[:4])
    A *= 0.98 / max(abs(np.linalg.eigvals(A)))
    B = 0.1 * rng.normal(size=(4, 2)) * np.outer(INCREMENT_SCALE[:4], 1 / INCREMENT_SCALE[4:])
    return A, B, rng.normal(size=4) * INCREMENT_SCALE[:4]


def _increments(A, B, c, rng, n):
    x, u = np.zeros((n + 1, 4)), rng.normal(size=(n + 1, 2)) * INCREMENT_SCALE[4:] * 20
    for k in range(n):
        x[k + 1] = A @ x[k] + B @ u[k] + c
    dx, du = np.diff(x, axis=0), np.diff(u, axis=0)
    return dx[:-1], du[:-1], dx[1:]  # regressors dx(k), du(k) and the observed dx(k+1)


def test_the_estimate_is_the_weighted_least_squares_solution_with_a_held_prior(rng=np.random.default_rng(3)):
    """Each row: argmin sum_i lam^(k-i) w_i e_i^2 + sum_j (t_j - t0_j)^2 / s0_j^2, by numpy's lstsq
    with the weights the model used (its noise level moves them step by step)."""
    A, B, c = _linear_system(rng)
    F0, G0 = A + 0.02 * rng.normal(size=A.shape), 0.7 * B  # a wrong prior
    cfg = IDHPConfig(forgetting=0.97, prior_std=0.3, model_bound=1e9)  # a box too wide to act
    model = IncrementalModel(F0, G0, cfg, 0.05)
    dx, du, dx_next = _increments(A, B, c, rng, 60)
    dx_next = dx_next + rng.normal(size=dx_next.shape) * INCREMENT_SCALE[:4] * 0.01  # noise: weights vary
    weights = []
    for row in zip(dx, du, dx_next):
        model.update(*row)
        weights.append(1.0 / (model._still_air_noise ** 2 * model.noise.floored(0.0)))  # the weights this step used
    assert np.ptp(np.array(weights), axis=0).max() > 0  # the noise level did move them
    n, lam = len(dx), cfg.forgetting
    phi = np.hstack([dx, du]) / INCREMENT_SCALE
    y = dx_next / INCREMENT_SCALE[:4]
    theta0 = np.hstack([F0, G0]).T * INCREMENT_SCALE[:, None] / INCREMENT_SCALE[None, :4]
    s0 = cfg.prior_std * np.abs(theta0 - np.vstack([np.eye(4), np.zeros((2, 4))]))
    for r in range(4):
        w = np.sqrt(lam ** (n - 1 - np.arange(n)) * np.array(weights)[:, r])[:, None]
        lhs = np.vstack([w * phi, np.diag(1.0 / s0[:, r])])
        rhs = np.concatenate([w[:, 0] * y[:, r], theta0[:, r] / s0[:, r]])
        np.testing.assert_allclose(model.theta_n[:, r], np.linalg.lstsq(lhs, rhs, rcond=None)[0], rtol=1e-7,
                                   atol=1e-9 * np.abs(theta0[:, r]).max())


def test_the_estimate_recovers_a_known_linear_incremental_system(rng=np.random.default_rng(4)):
    A, B, c = _linear_system(rng)
    F0 = np.eye(4) + 0.5 * (A - np.eye(4))  # a prior entry of F - I or G of 0 would stay 0 (the box)
    model = IncrementalModel(F0, 0.5 * B, IDHPConfig(forgetting=0.99, prior_std=1e3, model_bound=1e9), 0.05)
    for row in zip(*_increments(A, B, c, rng, 1000)):  # the noise level, high at first, decays over 3 s
        model.update(*row)
    np.testing.assert_allclose(model.F, A, atol=1e-5 * np.abs(A).max())
    np.testing.assert_allclose(model.G, B, rtol=1e-5, atol=1e-8 * np.abs(B).max())
    assert model.residual < 1e-5


def test_without_excitation_the_estimate_stays_at_the_prior_and_always_in_its_box(rng=np.random.default_rng(5)):
    A, B, _ = _linear_system(rng)
    model = IncrementalModel(A, B, IDHPConfig(forgetting=0.95, model_bound=0.5), 0.05)
    for _ in range(500):  # no excitation: plain forgetting would grow the covariance by 1/0.95 a step
        model.update(np.zeros(4), np.zeros(2), np.zeros(4))
    np.testing.assert_allclose(model.theta_n, model.theta0_n, rtol=1e-14, atol=1e-15)
    prior = np.diag(1.0 / model._prior_information[0])
    assert np.all(np.diag(model.covariance(0)) <= np.diag(prior) * (1 + 1e-12))
    for _ in range(200):  # a disturbance no failure explains: 100 times the increments
        model.update(*(rng.normal(size=n) * s for n, s in ((4, INCREMENT_SCALE[:4]), (2, INCREMENT_SCALE[4:]),
                                                             (4, 100 * INCREMENT_SCALE[:4]))))
    change, reach = np.hstack([model.F - A, model.G - B]), np.hstack([A - np.eye(4), B])
    assert np.all(np.abs(change) <= 0.5 * np.abs(reach) * (1 + 1e-9) + 1e-15)


def test_gusts_leave_the_rows_they_disturb_at_the_prior_while_the_speed_row_learns(rng=np.random.default_rng(6)):
    """A throttle at 0.6 of its prior effectiveness on the speed, and a pitch-rate row scattered by
    a disturbance the model has no term for (on the observed increments only): with the gust level
    measured, the speed row learns the loss and the pitch-rate row stays nearer its prior than
    without. (Scatter on the regressors too biases every row's pitch-rate column, which the box
    bounds: not tested here.)"""
    A, B, c = _linear_system(rng)
    B_true = B.copy()
    B_true[0, 0] *= 0.6
    dx, du, dx_next = _increments(A, B_true, c, rng, 400)
    gust = 30.0 * INCREMENT_SCALE[2] * rng.normal(size=len(dx))
    dx_next[:, 2] += gust
    q_row = {}
    for level in (0.0, 1e5):
        model = IncrementalModel(A, B, IDHPConfig(forgetting=0.995), 0.05)
        for row in zip(dx, du, dx_next):
            model.update(*row, gust_level=level)
        q_row[level] = np.abs(model.theta_n[:, 2] - model.theta0_n[:, 2]).max() / np.abs(model.theta0_n[:, 2]).max()
        if level:
            assert model.G[0, 0] / B[0, 0] == pytest.approx(0.6, abs=0.05)
    assert q_row[1e5] < 0.5 * q_row[0.0], q_row


def test_prediction_jacobians_are_the_derivatives_of_the_prediction(design):
    F0, G0 = prior_jacobians(design, 211.74, 5000.0, 0.05)
    pred = IncrementalPrediction(IncrementalModel(F0, G0, IDHPConfig(), 0.05), 0.05)
    pred.anchor(np.array([211.0, 0.01, 0.0, 0.05]), np.array([0.5, -0.01]))
    x, xi, u, yc = np.array([211.3, 0.012, 0.002, 0.051]), np.array([1.0, 0.1]), np.array([0.52, -0.012]), \
        np.array([212.0, 0.02])
    _, _, Phi, Gam = pred.step_with_jacobians(x, xi, u, yc, 5000.0)
    numeric = np.empty((6, 8))
    for j in range(8):
        e = np.zeros(8)
        e[j] = 1e-6
        plus = np.concatenate(pred.step(x + e[:4], xi + e[4:6], u + e[6:], yc, 5000.0))
        minus = np.concatenate(pred.step(x - e[:4], xi - e[4:6], u - e[6:], yc, 5000.0))
        numeric[:, j] = (plus - minus) / 2e-6
    # Phi's state block is F (Zhou et al.: dx(k+1)/dx(k) ~ F, x(k-1) held), not I + F as held-anchor
    # differentiation gives; the integral rows and Gam are the exact derivatives
    np.testing.assert_allclose(numeric[:4, :4] - np.eye(4), Phi[:4, :4], atol=1e-8)
    np.testing.assert_allclose(numeric[:, 6:], Gam, rtol=1e-6, atol=1e-10)
    np.testing.assert_allclose(numeric[4:, 4:6], Phi[4:, 4:], atol=1e-8)


def _scenario(tmp_path, text, design):
    path = tmp_path / "s.toml"
    path.write_text(text)
    return load_scenario(path, design.params)


CASE1_IDHP = (SCENARIOS / "thesis" / "case1_elevator.toml").read_text().replace("duration_s = 10.0",
                                                                                 "duration_s = 4.0")


def test_with_learning_rates_0_idhp_is_the_pinn_exactly(design, tmp_path):
    settings = "\n".join(f"{k} = 0.0" for k in FROZEN)
    s = _scenario(tmp_path, CASE1_IDHP + f'\n[law]\nkind = "idhp"\n\n[law.idhp]\n{settings}\n', design)
    idhp, law = fly_law(s, "idhp", design)[:2]
    pinn = fly_law(s, "pinn", design)[0]
    columns = ["V_fps", "gamma_deg", "q_dps", "throttle_norm", "elevator_deg", "cost"]
    assert idhp.completed and idhp.log[columns].equals(pinn.log[columns])
    assert law.model.updates > 0  # it identified all the same


def test_nominal_idhp_costs_within_3_percent_of_the_pinn_and_stays_bounded(design):
    for name in ("design_point", "interpolation_point"):
        s = load_scenario(SCENARIOS / "thesis" / f"{name}.toml", design.params)
        flight, law = fly_law(s, "idhp", design)[:2]
        pinn = fly_law(s, "pinn", design)[0].log["cost"].iloc[-1]
        log = flight.log
        assert flight.completed and log["cost"].iloc[-1] <= 1.03 * pinn, (name, log["cost"].iloc[-1], pinn)
        assert log["action_updated"].sum() > 0  # it did learn
        assert log[["action_weight_change_frac", "critic_weight_change_frac"]].max().max() <= 1.0 + 1e-9
        assert np.isfinite(log["idhp_cov_trace"]).all()
        F0, G0 = prior_jacobians(design, s.initial.V_fps, s.initial.h_ft, 0.05)
        # a nominal model plant: the identified elevator effectiveness on q stays near the model's
        assert law.model.G[2, 1] / G0[2, 1] == pytest.approx(1.0, abs=0.1)


def test_idhp_settings_reach_the_law(design, tmp_path):
    s = _scenario(tmp_path, CASE1_IDHP + '\n[law]\nkind = "idhp"\n\n[law.idhp]\nforgetting = 0.99\nbound = 0.2\n',
                  design)
    cfg = s.law.idhp.config()
    assert cfg.forgetting == 0.99 and cfg.bound == 0.2 and cfg.prior_std == IDHPConfig().prior_std
    law = fly_law(s.model_copy(update={"duration_s": 0.2}), "idhp", design)[1]
    assert law.config == cfg and law.adapter.config.bound == 0.2


@pytest.mark.parametrize(
    "settings, key",
    [("forgeting = 0.99", "law.idhp.forgeting"), ("forgetting = 1.5", "law.idhp.forgetting"),
     ("prior_std = 0.0", "law.idhp.prior_std"), ("prior_std = 1e-300", "law.idhp"),
     ("action_step_min = 0.1", "law.idhp"),
     ("model_bound = 0.0", "law.idhp.model_bound"), ("newton_iterations = 1.5", "law.idhp.newton_iterations")],
)
def test_bad_idhp_settings_are_one_line_errors(design, tmp_path, settings, key):
    path = tmp_path / "bad.toml"
    path.write_text(CASE1_IDHP + f'\n[law]\nkind = "idhp"\n\n[law.idhp]\n{settings}\n')
    with pytest.raises(ScenarioError) as err:
        load_scenario(path, design.params)
    message = str(err.value)
    assert str(path) in message and f"'{key}" in message and "\n" not in message


def test_bad_idhp_setting_exits_2_on_the_command_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(CASE1_IDHP + '\n[law]\nkind = "idhp"\n\n[law.idhp]\nprior_std = -1.0\n')
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "fdm_bridge.cli", "run", str(path), "--plant", "model", "--out",
                          str(out)], capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "law.idhp.prior_std" in run.stderr
    assert "Traceback" not in run.stderr and not out.exists()


ELEVATOR_HALF = """
name = "idhp-elevator-half"
duration_s = 6.0
[initial]
V_fps = 181.23
h_ft = 3000.0
[[command]]
channel = "gamma_deg"
shape = "doublet"
t_s = 0.5
delta = 2.0
duration_s = 3.0
{fault}
"""


@pytest.mark.jsbsim
def test_on_jsbsim_an_elevator_at_half_effectiveness_is_identified_as_half(design, tmp_path):
    """The identified elevator column (its dominant entry, on q) with the failure, relative to the
    same flight without it (so the assumed model's own mismatch with JSBSim cancels)."""
    fault = '[[fault]]\nt_s = 0.0\nkind = "elevator_effectiveness"\nscale = 0.5'
    G = {}
    for label, text in (("nominal", ""), ("failed", fault)):
        flight, law = fly_law(_scenario(tmp_path, ELEVATOR_HALF.format(fault=text), design), "idhp", design,
                              "jsbsim")[:2]
        assert flight.completed and not flight.stalled, (label, flight.reason)
        G[label] = law.model.G[2, 1]
    assert 0.35 < G["failed"] / G["nominal"] < 0.7, G


@pytest.mark.jsbsim
def test_on_jsbsim_light_turbulence_does_not_move_the_identified_elevator_effectiveness(design, tmp_path):
    """A nominal Bonanza in light turbulence: the gusts' pitching is noise to the pitch-rate row,
    whose elevator entry stays within 5 % of its prior over the flight (before stop 25's
    weighting it swung across its whole box, 0.5-1.5, within the first seconds)."""
    text = (SCENARIOS / "thesis" / "design_point.toml").read_text().replace(
        "[initial]", '[plant]\nturbulence = "light"\nseed = 2\n\n[initial]', 1)
    s = _scenario(tmp_path, text, design).model_copy(update={"duration_s": 20.0})
    flight = fly_law(s, "idhp", design, "jsbsim")[0]
    assert flight.completed, flight.reason
    G0 = prior_jacobians(design, s.initial.V_fps, s.initial.h_ft, 0.05)[1]
    ratio = flight.log["idhp_G_q_radps_elevator_rad"].to_numpy()[40:] / G0[2, 1]
    assert 0.95 < ratio.min() and ratio.max() < 1.05, (ratio.min(), ratio.max())


def test_the_idhp_campaign_is_valid_and_flies_idhp():
    campaign = load_campaign(SCENARIOS / "campaigns" / "learning" / "idhp_random.toml")
    assert "idhp" in campaign.laws and "pinn" in campaign.laws and len(campaign.runs) == campaign.spec.runs

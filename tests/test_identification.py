"""The adaptive critic with a model learned online (issue 8), against the oracle."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from flying import fly_law

from controller.assumed.model import derivatives
from controller.laws.adaptive import OFFSET_UNITS
from controller.assumed.trim import trim
from controller.online.identification import ID_PARAMETERS, IdentificationConfig, ParameterEstimator
from controller.online.prediction import AssumedModelPrediction
from controller.online.identification_kernel import ID_OFFSETS
from controller.online.residual_noise import ResidualNoise
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import load_scenario, parse_scenario

FAILURES = Path(__file__).resolve().parent.parent / "scenarios" / "failures"
THESIS = Path(__file__).resolve().parent.parent / "scenarios" / "thesis"


def _nominal(duration_s):
    steps = [("V_fps", 4.0), ("gamma_deg", 1.5), ("V_fps", -4.0), ("gamma_deg", -1.5)] * 3
    return parse_scenario(
        {"name": "nominal-id", "duration_s": duration_s, "initial": {"V_fps": 211.74, "h_ft": 5000.0},
         "command": [{"channel": c, "shape": "step", "t_s": 5.0 * i, "delta": d} for i, (c, d) in enumerate(steps)]},
        "<test>",
    )


THRUST_LOSSES = ("thrust_06", "thrust_06_midflight")


@pytest.mark.jsbsim
@pytest.mark.parametrize("case", ["elevator_05", "elevator_03", "thrust_06", "cm_alpha_05", "thrust_06_midflight"])
def test_closes_the_gap_to_the_oracle_on_jsbsim(design, case):
    # Fixed by the physics of each failure, not by the flown costs: every failure is flown
    # at least as well as by the PINN; a thrust loss moves the trim (more throttle, a lower
    # speed for the same power), which the oracle's model knows and the PINN's does not, so
    # there identification must close at least half of the PINN's gap to the oracle.
    s = load_scenario(FAILURES / f"{case}.toml", design.params)
    J = {law: run_scenario(s, law, "jsbsim", design).log["cost"].iloc[-1] for law in ("pinn", "adaptive-id", "oracle")}
    assert J["adaptive-id"] <= J["pinn"], J
    if case in THRUST_LOSSES:
        assert (J["pinn"] - J["adaptive-id"]) / (J["pinn"] - J["oracle"]) >= 0.5, J


@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)])
def test_nominal_flight_costs_no_more_than_the_pinn(design, plant):
    s = load_scenario(THESIS / "design_point.toml", design.params)
    J = {law: run_scenario(s, law, plant, design).log["cost"].iloc[-1] for law in ("pinn", "adaptive-id")}
    assert J["adaptive-id"] <= 1.02 * J["pinn"], J


def test_nominal_estimates_stay_nominal_on_the_assumed_model(design):
    flight, law, _ = fly_law(_nominal(60.0), "adaptive-id", design)
    assert flight.completed
    assert np.all(np.abs(law.estimator.theta - 1.0) < 0.05), dict(zip(ID_PARAMETERS, law.estimator.theta))
    # the covariance stays bounded by the prior
    assert np.max(np.linalg.eigvalsh(law.estimator.P)) <= law.estimator.config.prior_std**2 * (1 + 1e-9)


PLANTS = ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)]
LOSS_T_S, LOSS_SCALE = 5.0, 0.6  # thrust_06_midflight.toml


@pytest.fixture(scope="module")
def flown():
    return {}


def _thrust_estimate(flown, design, plant):
    """``(time_s, id_thrust_scale)`` of adaptive-id flying the thrust loss to 0.6 at 5 s (flown
    once per plant, in the first test that asks, so under that test's marker)."""
    if plant not in flown:
        s = load_scenario(FAILURES / "thrust_06_midflight.toml", design.params)
        flown[plant] = run_scenario(s, "adaptive-id", plant, design).log
    log = flown[plant]
    assert np.all(np.isfinite(log.filter(like="id_").to_numpy()))
    return log["time_s"].to_numpy(), log["id_thrust_scale"].to_numpy()


@pytest.mark.parametrize("plant", PLANTS)
def test_a_midflight_thrust_loss_is_seen_within_1_s(flown, design, plant):
    # Fixed in advance: from 1 s after the loss to the end, the thrust estimate is below its
    # value just before the loss by at least half the loss (0.2), and within a factor 2 of the
    # true 0.6 (above 0.3). A frozen or drifting estimator fails the first, a runaway one the second.
    t, thrust = _thrust_estimate(flown, design, plant)
    before = thrust[t < LOSS_T_S][-1]
    after = thrust[t >= LOSS_T_S + 1.0]
    assert np.all(after <= before - 0.5 * (1.0 - LOSS_SCALE)), (before, after.min(), after.max())
    assert np.all(after >= 0.5 * LOSS_SCALE), (before, after.min(), after.max())


@pytest.mark.parametrize("plant", PLANTS)
def test_a_midflight_thrust_loss_is_identified_within_10_percent_in_1_s(flown, design, plant):
    # the criterion: within 10 % of 0.6 within 1 s of the loss, and there to the end
    # (a strict xfail until stop 24: the loss was split between the thrust scale and the speed
    # offset while the multipliers' prior was as loose as the offsets')
    t, thrust = _thrust_estimate(flown, design, plant)
    after = thrust[t >= LOSS_T_S + 1.0]
    assert np.all(np.abs(after - LOSS_SCALE) <= 0.1 * LOSS_SCALE), (after.min(), after.max())


def _learned_params(nominal, row):
    """The learned model of one log row: its ``id_`` multipliers and offsets on ``nominal``."""
    multipliers = {name: float(row[f"id_{name}"]) for name in ID_PARAMETERS}
    offsets = tuple(float(row[f"id_{name}{unit}"]) for name, unit in zip(ID_OFFSETS, OFFSET_UNITS))
    return replace(nominal.with_faults(**multipliers), rate_offsets=offsets)


@pytest.mark.parametrize("plant", PLANTS)
def test_the_effect_of_a_midflight_thrust_loss_on_the_speed_rate_is_learnt_within_10_percent_in_1_s(flown, design, plant):
    # What the data identify where the thrust number is not (the finding above): the force.
    # From 1 s after the loss to the end, the learned model (the log's estimates) predicts the
    # speed rate the aircraft flies with at each logged state and applied control, measured
    # by central differences of the logged speed, to within 10 % of what the loss changed
    # (the measured rate less the nominal model's, its median over the same steps).
    _thrust_estimate(flown, design, plant)
    log = flown[plant]
    nominal = design.params
    measured = np.gradient(log["V_fps"].to_numpy(), log["time_s"].to_numpy())
    rows = [(row, measured[i]) for i, row in log.iterrows() if LOSS_T_S + 1.0 <= row["time_s"] < log["time_s"].iloc[-1]]
    error, change = [], []
    for row, rate in rows:
        x = np.radians([0.0, row["gamma_deg"], row["q_dps"], row["theta_deg"]]) + [row["V_fps"], 0.0, 0.0, 0.0]
        u = np.array([row["throttle_norm"], np.radians(row["elevator_actual_deg"])])
        learned = derivatives(x, u, _learned_params(nominal, row), row["h_ft"])[0]
        error.append(learned - rate)
        change.append(rate - derivatives(x, u, nominal, row["h_ft"])[0])
    loss_effect = abs(np.median(change))
    assert loss_effect > 1.0  # ft/s^2: a loss of 40 % of the thrust on the stop
    assert np.max(np.abs(error)) <= 0.1 * loss_effect, (np.max(np.abs(error)), loss_effect)


def test_the_residual_noise_level_is_the_mean_square_then_the_clipped_spread_about_the_recent_mean():
    # controller.online.residual_noise's docstring restated in numpy: the plain mean of the
    # squares over the first mean_time_s, then an exponential average over time_s of the
    # squared deviations from the recent mean, each clipped to 9 times the level, at least 1;
    # the flight-path and pitch rows floored at the gust level
    dt, mean_time, level_time = 0.05, 0.5, 3.0
    noise = ResidualNoise(3, dt, mean_time, level_time)
    rng = np.random.default_rng(5)
    level, mean = np.ones(3), np.zeros(3)
    for n in range(1, 200):
        e = rng.normal(0.0, 3.0, 3) + (40.0 if n == 120 else 0.0)  # one outlier, clipped
        noise.update(e)
        mean += min(1.0, dt / mean_time) * (e - mean)
        if n * dt > mean_time:
            a, sample = dt / level_time, np.minimum((e - mean) ** 2, 9.0 * level)
        else:
            a, sample = 1.0 / n, e**2
        level = np.maximum(1.0, (1.0 - a) * level + a * sample)
        np.testing.assert_array_equal(noise.level, level)
    assert noise.known and 4.0 < level.mean() < 16.0  # ~ the variance 9, the outlier clipped
    np.testing.assert_array_equal(noise.floored(100.0), [level[0], 100.0, 100.0])
    np.testing.assert_array_equal(noise.floored(0.0), level)


def test_the_multipliers_prior_is_tighter_until_a_change_of_the_plant_releases_it(design):
    # controller.online.identification: the failure multipliers start at multiplier_prior_std,
    # the offsets and engine fractions at prior_std; a change of the plant (here the speed
    # falling 1 ft/s a step faster than the model predicts, 20 steps) is detected and gives the
    # multipliers prior_std's information back, so their variance rises above the tight prior's
    config = IdentificationConfig()
    estimator = ParameterEstimator(design.params, 0.05, config)
    n = len(ID_PARAMETERS)
    variance = np.diag(estimator.P)
    np.testing.assert_allclose(variance[:n], config.multiplier_prior_std**2)
    np.testing.assert_allclose(variance[n:], config.prior_std**2)
    op = trim(211.74, 5000.0, design.params)
    x, u = op.x0.copy(), op.u0.copy()
    for _ in range(40):
        x_next = AssumedModelPrediction(design.params, 0.05).step(x, np.zeros(2), u, x[[0, 1]], 5000.0)[0]
        estimator.update(x, u, u, 5000.0, x_next)
        x = x_next
    assert estimator.changes == 0
    assert np.all(np.diag(estimator.P)[:n] <= config.multiplier_prior_std**2 * (1 + 1e-9))
    for _ in range(20):
        x_next = AssumedModelPrediction(design.params, 0.05).step(x, np.zeros(2), u, x[[0, 1]], 5000.0)[0]
        x_next[0] -= 1.0
        estimator.update(x, u, u, 5000.0, x_next)
        x = x_next
    assert estimator.changes >= 1
    assert np.max(np.diag(estimator.P)[:n]) > 2.0 * config.multiplier_prior_std**2
    assert np.max(np.diag(estimator.P)) <= config.prior_std**2 * (1 + 1e-9)


@pytest.mark.parametrize("stds", [(0.3, 0.0), (0.3, 0.31), (0.3, -0.1)])
def test_a_multiplier_prior_looser_than_the_offsets_or_not_positive_is_refused(stds):
    with pytest.raises(ValueError, match="multiplier_prior_std"):
        IdentificationConfig(prior_std=stds[0], multiplier_prior_std=stds[1])

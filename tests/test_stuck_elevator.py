"""A stuck elevator flown on the throttle alone (controller.assumed.trim.solve_fixed_elevator_trim,
controller.design.throttle_only, controller.laws.stuck_elevator): the held-elevator equilibrium
is the free trim where the elevator is the free trim's, the throttle-only gains are the LQR
python-control computes, and adaptive-id and idhp, once the elevator is stuck, fly the flight path
with the throttle and cost less than holding the elevator alone; on a plant whose pitching moment
balances elsewhere than the model's, the loop is set where the plant flies (the deflection that
balances the model at the plant's settled angle of attack, that angle trusted against the gusts'
scatter)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import control
import numpy as np
import pytest

from controller.assumed.envelope import max_level_speed_fps
from controller.assumed.linearize import jacobians
from controller.assumed.trim import RESIDUAL_TOL, balanced_equilibrium, solve_fixed_elevator_trim, trim
from controller.assumed.vectors import IELEVATOR, IGAMMA, ITHETA, ITHROTTLE, IV, N_STATE
from controller.design.phase import discretize, model_following_weights
from controller.design.throttle_only import throttle_only_gains
from controller.laws import stuck_elevator
from fdm_bridge.flight import setup
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.flight.setup import set_up_flight


@pytest.mark.parametrize("V_fps, h_ft, gamma_deg", [(200.0, 5000.0, 0.0), (160.0, 1000.0, 3.0), (250.0, 10000.0, -2.0)])
def test_the_held_elevator_equilibrium_at_the_free_trims_elevator_is_the_free_trim(params, V_fps, h_ft, gamma_deg):
    free = trim(V_fps, h_ft, params, math.radians(gamma_deg))
    guess = (0.9 * V_fps, 0.0, 0.5)
    x0, u0 = solve_fixed_elevator_trim(free.gamma_rad, h_ft, params, free.u0[IELEVATOR], guess)
    np.testing.assert_allclose(x0, free.x0, rtol=0, atol=1e-7)
    np.testing.assert_allclose(u0, free.u0, rtol=0, atol=1e-9)


def test_a_more_nose_down_elevator_holds_a_higher_speed_and_no_equilibrium_is_past_the_stall(params):
    from controller.assumed.model import derivatives

    free = trim(200.0, 5000.0, params)
    speeds = []
    for offset_deg in (-1.0, 0.0, 0.5, 1.0):
        x0, u0 = solve_fixed_elevator_trim(0.0, 5000.0, params, free.u0[IELEVATOR] + math.radians(offset_deg),
                                           (200.0, 0.03, 0.5))
        assert np.max(np.abs(derivatives(x0, u0, params, 5000.0))) <= RESIDUAL_TOL
        speeds.append(x0[IV])
    assert all(b > a for a, b in itertools.pairwise(speeds))  # trailing edge down: less lift wanted, more speed
    # trailing edge far up: the moment balances only past the stall's rounding
    assert solve_fixed_elevator_trim(0.0, 5000.0, params, params.elevator_min_rad, (120.0, 0.2, 0.5)) is None


def test_the_throttle_only_gains_are_python_controls_lqr_and_stabilise_the_held_elevator_aircraft(design):
    free = trim(200.0, 5000.0, design.params)
    x0, u0 = solve_fixed_elevator_trim(0.0, 5000.0, design.params, free.u0[IELEVATOR] + math.radians(0.5),
                                       (200.0, 0.03, 0.5))
    F, G = jacobians(x0, u0, design.params, 5000.0)
    K = throttle_only_gains(F, G, design.Fm, design.config)
    w = design.config.weights
    Gt = G[:, [ITHROTTLE]]
    Q, M, R = model_following_weights(F, Gt, design.Fm, np.diag(w.Qm_diag), np.diag(w.R0_diag[:1]))
    Aa = np.block([[F, np.zeros((N_STATE, 1))], [np.eye(1, N_STATE, IGAMMA), np.zeros((1, 1))]])
    Ba = np.vstack([Gt, [[0.0]]])
    Qa = np.block([[Q, np.zeros((N_STATE, 1))], [np.zeros((1, N_STATE)), np.full((1, 1), w.Qxi_diag[1])]])
    Phi, Gam, Qd, Md, Rd = discretize(Aa, Ba, Qa, np.vstack([M, [[0.0]]]), R, design.config.lqr.dt_s)
    expected, _, _ = control.dlqr(Phi, Gam, Qd, Rd, Md)
    np.testing.assert_allclose(K, np.ravel(expected), rtol=1e-8)
    assert np.max(np.abs(np.linalg.eigvals(Phi - Gam @ K[None, :]))) < 1.0


def _stuck_then_climb():
    # stuck at 1 s near the trim deflection, then a 2 deg flight-path step: the elevator
    # cannot pitch the aircraft up, the throttle can
    return parse_scenario(
        {"name": "stuck-climb", "duration_s": 30.0, "initial": {"V_fps": 200.0, "h_ft": 5000.0},
         "command": [{"channel": "gamma_deg", "shape": "step", "t_s": 2.0, "delta": 2.0}],
         "fault": [{"kind": "elevator_stuck", "t_s": 1.0}]}, "<test>")


@pytest.mark.parametrize("law, prefix", [("adaptive-id", "id"), ("idhp", "idhp")])
@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)])
def test_a_learning_law_flies_a_stuck_elevators_flight_path_on_the_throttle(design, plant, monkeypatch, law, prefix):
    scenario = _stuck_then_climb()
    log = fly(set_up_flight(scenario, law, plant, design)).log
    engaged = log[f"{prefix}_throttle_only"] == 1.0
    assert engaged.any() and not engaged[log["time_s"] < 1.5].any()
    assert (engaged == (log[f"{prefix}_elevator_stuck"] == 1.0)).all()
    after = log[engaged]
    assert (after["elevator_deg"] - after["elevator_actual_deg"]).abs().max() < 1e-6
    last = log[log["time_s"] > 20.0]
    assert (last["gamma_deg"] - last["gamma_cmd_deg"]).abs().mean() < 0.5  # the climb is flown
    assert last["throttle_norm"].mean() > log["throttle_norm"].iloc[0] + 0.1  # by the throttle

    monkeypatch.setattr(stuck_elevator.ThrottleOnlyLoop, "engage", classmethod(lambda cls, *args: None))
    held = fly(set_up_flight(scenario, law, plant, design)).log
    assert not held[f"{prefix}_throttle_only"].any()
    assert log["cost"].iloc[-1] < 0.8 * held["cost"].iloc[-1]


def _moment_biased(params, alpha_shift_deg):
    # a plant whose pitching moment balances alpha_shift_deg above the model's at every
    # elevator (a Cm0 the model has not: a thrust line, a slipstream on the tail)
    return dataclasses.replace(params, Cm0=params.Cm0 - params.Cm_alpha * math.radians(alpha_shift_deg))


@pytest.mark.parametrize("law, prefix", [("adaptive-id", "id"), ("idhp", "idhp")])
def test_the_throttle_only_loop_is_set_where_a_plant_whose_moment_balance_is_not_the_models_flies(
        design, monkeypatch, law, prefix):
    # the model plant with a pitching-moment bias: with the elevator held, it settles at an
    # angle of attack and a speed the law's model does not trim at there; the loop's
    # equilibrium is the plant's own, so the throttle is not pulled against a speed error it
    # cannot remove, and the flight path is flown
    plant_params = _moment_biased(design.params, -1.0)
    monkeypatch.setattr(setup, "plant_model", lambda scenario, design: plant_params)
    flight = set_up_flight(_stuck_then_climb(), law, "model", design)
    log = fly(flight).log
    loop = flight.law._stuck.loop
    assert loop is not None
    held = float(np.radians(log["elevator_actual_deg"].iloc[-1]))
    h_ft = log["h_ft"].iloc[-1]
    x_plant, _ = solve_fixed_elevator_trim(math.radians(2.0), h_ft, plant_params, held, (200.0, 0.0, 0.5))
    x_model, _ = solve_fixed_elevator_trim(math.radians(2.0), h_ft, design.params, held, (200.0, 0.0, 0.5))
    model_error = abs(x_model[IV] - x_plant[IV])
    assert model_error > 10.0  # the model's own equilibrium is far from the plant's
    assert abs(loop.equilibrium[0][IV] - x_plant[IV]) < 0.25 * model_error
    last = log[log["time_s"] > 20.0]
    assert (last["gamma_deg"] - last["gamma_cmd_deg"]).abs().mean() < 0.5
    assert abs(last["V_fps"].mean() - x_plant[IV]) < 3.0


def test_the_balancing_elevator_at_the_models_own_angle_of_attack_is_the_held_one(params):
    free = trim(200.0, 5000.0, params)
    held = free.u0[IELEVATOR] + math.radians(0.5)
    x0, _ = solve_fixed_elevator_trim(0.0, 5000.0, params, held, (200.0, 0.03, 0.5))
    alpha = x0[ITHETA] - x0[IGAMMA]
    _, u_bal = balanced_equilibrium(0.0, 5000.0, params, alpha, (190.0, 0.5, 0.0))
    assert u_bal[IELEVATOR] == pytest.approx(held, abs=1e-9)
    # a plant that settles lower needs the model's elevator further trailing edge down
    assert balanced_equilibrium(0.0, 5000.0, params, alpha - math.radians(1.0), (190.0, 0.5, 0.0))[1][IELEVATOR] \
        > held + 1e-3


def test_the_settled_angle_of_attack_trusts_a_departure_as_far_as_it_stands_above_the_scatter():
    meter = stuck_elevator.AlphaMeter(0.02, 3.0)
    for _ in range(500):
        meter.update(0.01)
    assert meter.settled(0.0) == pytest.approx(0.01)  # still air: the measured mean
    gusty = stuck_elevator.AlphaMeter(0.02, 3.0)
    for k in range(2000):
        gusty.update(0.01 + (0.01 if k % 2 else -0.01))
    assert gusty.mean_rad == pytest.approx(0.01, abs=1e-4)
    assert gusty.settled(0.0) == pytest.approx(0.005, abs=2e-4)  # d = s: trusted by half


def test_the_overspeed_guard_idles_the_throttle_between_the_maximum_level_speed_and_its_idle_speed(design):
    free = trim(200.0, 5000.0, design.params)
    loop = stuck_elevator.ThrottleOnlyLoop.engage(
        design.params, design.config, design.Fm, free.u0[IELEVATOR] + math.radians(0.5), free.x0, 5000.0, 0.0,
        float(free.u0[ITHROTTLE]), (0.0, 1.0), 0.05, unfailed=design.params, overspeed_idle=1.1)
    onset, idle = loop.overspeed_fps
    assert onset == pytest.approx(max_level_speed_fps(5000.0, design.params))
    assert idle == pytest.approx(1.1 * onset)
    assert loop.throttle_ceiling(onset - 1.0) == 1.0
    assert loop.throttle_ceiling(0.5 * (onset + idle)) == pytest.approx(0.5)
    assert loop.throttle_ceiling(idle + 1.0) == 0.0
    loop.overspeed_fps = (float("nan"), float("nan"))  # above the ceiling: no maximum level speed, no guard
    assert loop.throttle_ceiling(1e4) == 1.0


def test_a_dive_on_a_stuck_nose_down_elevator_is_not_powered_past_the_maximum_level_speed(design, monkeypatch):
    # stuck 3.5 deg trailing edge down at 1 s at 270 ft/s: the held elevator trims beyond the
    # envelope, the aircraft dives and the throttle-only loop pulls full power for the path; the
    # guard idles it as the speed passes the maximum level speed, so the envelope's limit comes later
    scenario = parse_scenario(
        {"name": "stuck-dive", "duration_s": 30.0, "initial": {"V_fps": 270.0, "h_ft": 5000.0},
         "command": [{"channel": "gamma_deg", "shape": "step", "t_s": 0.5, "delta": 0.0}],
         "fault": [{"kind": "elevator_stuck", "t_s": 1.0, "deg": 3.5}]}, "<test>")
    flight = set_up_flight(scenario, "adaptive-id", "model", design)
    guarded = fly(flight)
    onset = flight.law._stuck.loop.overspeed_fps[0]  # at the engagement's altitude band
    assert onset == pytest.approx(max_level_speed_fps(5000.0, design.params), rel=1e-3)
    engaged = guarded.log[guarded.log["id_throttle_only"] == 1.0]
    fast = engaged[engaged["V_fps"] > 1.1 * onset]
    assert len(fast) > 20 and (fast["throttle_norm"] == 0.0).all()
    monkeypatch.setattr(stuck_elevator.ThrottleOnlyLoop, "throttle_ceiling", lambda self, V_fps: self._high)
    unguarded = fly(set_up_flight(scenario, "adaptive-id", "model", design))
    assert unguarded.log[unguarded.log["V_fps"] > 1.1 * onset]["throttle_norm"].max() == 1.0
    assert guarded.end_time_s > unguarded.end_time_s + 2.0

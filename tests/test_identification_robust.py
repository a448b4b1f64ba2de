"""The identification that cannot lock, its model family with rate offsets, and its
supervisor (issue 15 items 1-3), on cases the shipped scenarios do not contain."""

from dataclasses import replace

import numpy as np
import pytest
from flying import step_scenario

from controller.assumed.integrate import rk4_step
from controller.assumed.model import derivatives, flight_factors, rates_and_jacobian
from controller.assumed.vectors import IGAMMA, IQ, ITHROTTLE, IV
from controller.laws.setpoint import model_equilibrium
from controller.online.identification import ID_PARAMETERS, ParameterEstimator, applied_control
from controller.online.model_supervisor import ModelSupervisor
from controller.online.prediction import AssumedModelPrediction
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.flight.setup import set_up_flight


def _scenario(V_fps, h_ft, command, faults=(), duration_s=15.0, turbulence="none", seed=3):
    return step_scenario("id-robust", V_fps, h_ft, command, faults, duration_s, turbulence, seed)


def test_zero_rate_offsets_leave_the_model_exactly_as_designed_and_others_add(design):
    p = design.params
    assert p.rate_offsets == (0.0, 0.0, 0.0)
    x, u = np.array([190.0, 0.02, 0.01, 0.07]), np.array([0.5, -0.02])
    f = flight_factors(4000.0, p)
    rates, jac = rates_and_jacobian(x, u, p, f)
    shifted = replace(p, rate_offsets=(0.3, -0.002, 0.05))
    rates_s, jac_s = rates_and_jacobian(x, u, shifted, f)
    np.testing.assert_array_equal(jac_s, jac)  # constants: the Jacobian is the designed one
    assert rates_s[IV] - rates[IV] == pytest.approx(0.3, abs=1e-12)
    assert rates_s[IGAMMA] - rates[IGAMMA] == pytest.approx(-0.002, abs=1e-15)
    assert rates_s[IQ] - rates[IQ] == pytest.approx(0.05, abs=1e-12)


def test_the_set_point_and_dhp_prediction_use_the_offsets(design):
    # a plant that decelerates 0.5 ft/s^2 more than the model needs more throttle to trim
    p = design.params
    slower = replace(p, rate_offsets=(-0.5, 0.0, 0.0))
    (_, u0), _ = model_equilibrium(p, 190.0, 0.0, 4000.0)
    (_, u1), _ = model_equilibrium(slower, 190.0, 0.0, 4000.0)
    assert u1[ITHROTTLE] > u0[ITHROTTLE] + 0.02
    x, xi, u, yc = np.array([190.0, 0.0, 0.0, 0.05]), np.zeros(2), np.array([0.5, -0.02]), np.array([190.0, 0.0])
    v0 = AssumedModelPrediction(p, 0.05).step(x, xi, u, yc, 4000.0)[0][IV]
    v1 = AssumedModelPrediction(slower, 0.05).step(x, xi, u, yc, 4000.0)[0][IV]
    assert v1 - v0 == pytest.approx(-0.5 * 0.05, rel=1e-3)


def test_a_saturated_throttle_no_longer_freezes_the_estimate(design):
    # thrust halved from t = 0 and a speed step: the throttle runs to its stop; the steps on
    # the stop are used (regressed on the throttle applied), and the learned model ends
    # predicting the flown aircraft better than the nominal one
    s = _scenario(195.0, 4000.0, [("V_fps", 1.0, 6.0)], [("thrust", 0.0, 0.5)], duration_s=12.0)
    setup = set_up_flight(s, "adaptive-id", "model", design)
    log = fly(setup).log
    on_stop = log["throttle_norm"] >= 1.0 - 1e-12
    assert on_stop.sum() >= 10, "the case must saturate the throttle to test anything"
    used = log["id_update_used"].to_numpy()
    assert used[on_stop.to_numpy() & (log["time_s"].to_numpy() > 1.0)].mean() > 0.9
    late = log["time_s"] > 6.0
    assert log.loc[late, "id_error_learned"].mean() < 0.5 * log.loc[late, "id_error_nominal"].mean()
    assert log["id_thrust_scale"].iloc[-1] < 0.85  # the loss is seen, not traded away
    assert log["id_thrust_scale"].iloc[-1] > 0.1 + 1e-6  # not parked on the bound


def test_supervisor_weighs_by_recent_prediction_errors():
    s = ModelSupervisor(0.05)
    assert s.weight == 0.0  # no evidence yet: the nominal model
    for _ in range(10):
        s.step(0.2, 1.0)
    assert s.weight == 0.0 and s.decision == 0  # under one window: no judgement yet
    for _ in range(30):
        s.step(0.2, 1.0)
    assert s.weight == 1.0 and s.decision == 1 and s.restarts == 0
    restarted = [s.step(3.0, 1.0) for _ in range(40)]
    assert s.weight == 0.0 and any(restarted) and s.decision == -1
    for _ in range(60):
        s.step(0.2, 1.0)
    assert s.weight == 1.0 and s.decision == 1
    for _ in range(200):
        s.step(0.93, 1.0)  # between the two thresholds: hold
    assert s.weight == 1.0 and s.decision == 0
    for _ in range(60):
        s.step(1.0, 1.0)  # no better than the nominal: back to it
    assert s.weight == 0.0


def test_supervisor_falls_back_when_the_learned_model_is_made_wrong(design):
    # the estimator is sabotaged after every update (thrust estimate 0.4 on an unfailed
    # aircraft): the supervisor must find the learned model predicting worse and go back to
    # the nominal model, and so cost far less than the same sabotage unsupervised
    s = _scenario(200.0, 5000.0, [("gamma_deg", 1.0, 2.0), ("V_fps", 6.0, 4.0)], duration_s=12.0)

    def sabotaged(supervised):
        setup = set_up_flight(s, "adaptive-id", "model", design)
        estimator = setup.law.estimator

        def wrong(*args):
            type(estimator).update(estimator, *args)
            estimator.z[1] = -0.6

        estimator.update = wrong
        setup.law.supervisor.weight = 1.0  # in use from the start
        if not supervised:
            setup.law.supervisor.step = lambda *errors: False  # the weight stays 1
        return fly(setup).log

    log, unsupervised = sabotaged(True), sabotaged(False)
    late = log["time_s"] > 3.0
    assert log.loc[late, "id_weight"].max() < 0.05, log["id_weight"].describe()
    assert unsupervised["id_weight"].min() == 1.0
    assert log["cost"].iloc[-1] < 0.5 * unsupervised["cost"].iloc[-1]


@pytest.mark.parametrize("seed", [3, 11])
def test_a_gust_is_read_from_the_measured_angle_of_attack_not_learnt_as_a_failure(design, seed):
    # moderate turbulence, no failure: the vertical gusts move the aerodynamic angle of
    # attack away from theta - gamma. With the measured angle of attack (the loop's air data)
    # the learned elevator effectiveness and Cm_alpha stay at most half as far from nominal
    # as when the law is told theta - gamma instead (the gust then reads as a change of the
    # pitching moment), and the three pitching-moment parameters together near nominal
    # (Cm_q alone is not helped: the gust's rate acts through the alpha-dot term, unmeasured)
    s = _scenario(200.0, 3000.0, [("gamma_deg", 2.0, 1.0)], duration_s=20.0, turbulence="moderate", seed=seed)
    names = ["id_elevator_effectiveness", "id_cm_alpha_scale", "id_cm_q_scale"]

    def deviation(air_data):
        setup = set_up_flight(s, "adaptive-id", "model", design)
        law, plant = setup.law, setup.plant
        if not air_data:
            told = law.observe_sensors
            law.observe_sensors = lambda elevator_rad, alpha_rad, inertial_speed_fps, air_path_angle_rad: told(
                elevator_rad, plant.theta_rad - plant.gamma_rad, inertial_speed_fps, air_path_angle_rad)
        return np.sqrt(((fly(setup).log[names] - 1.0) ** 2).mean())

    measured, told = deviation(True), deviation(False)
    assert np.all(measured[names[:2]] <= 0.5 * told[names[:2]]), (measured, told)
    assert np.sqrt((measured**2).mean()) < 0.5 * np.sqrt((told**2).mean()), (measured, told)
    assert np.sqrt((measured**2).mean()) < 0.1, measured


@pytest.mark.jsbsim
def test_a_nominal_jsbsim_flight_learns_a_model_that_predicts_at_least_as_well(design):
    # JSBSim's Bonanza is not the assumed model (propeller, trim throttle ~0.07 off): on a
    # plain flight at a condition of its own the learned model (multipliers and offsets)
    # predicts the flown states at least as well as the nominal one, and stays off its bounds
    s = _scenario(205.0, 8000.0, [("gamma_deg", 1.0, 2.0), ("V_fps", 8.0, -4.0)], duration_s=15.0)
    log = fly(set_up_flight(s, "adaptive-id", "jsbsim", design)).log
    late = log["time_s"] > 3.0
    assert log.loc[late, "id_error_learned"].mean() <= log.loc[late, "id_error_nominal"].mean()
    theta = log.filter(like="_scale").filter(like="id_").iloc[-1]
    assert np.all((theta > 0.1 + 1e-6) & (theta < 2.0 - 1e-6)), theta


def test_supervisor_turns_back_while_the_law_works_the_controls_far_harder_than_the_reference():
    # the learned model predicts better all along, but the law's throttle chatters (+-0.1 a
    # step) while the reference law's moves 0.001 a step: the weight goes to 0 (a restart),
    # is held there for activity_hold_s after the chatter stops, then rises again
    s = ModelSupervisor(0.05)
    quiet, reference = (0.001, 0.0), (0.001, 0.0)
    for _ in range(40):
        s.step(0.2, 1.0, quiet, reference)
    assert s.weight == 1.0 and not s.too_active
    restarted = [s.step(0.2, 1.0, ((-1) ** k * 0.1, 0.0), reference) for k in range(40)]
    assert s.too_active and s.weight == 0.0 and any(restarted)
    active, weight = [], []
    for _ in range(300):
        s.step(0.2, 1.0, quiet, reference)
        active.append(s.too_active)
        weight.append(s.weight)
    quiet_from = len(active) - active[::-1].index(True)  # the chatter's average has decayed
    assert quiet_from < 200 and max(weight[:quiet_from + round(s.config.activity_hold_s / 0.05) - 1]) == 0.0
    assert s.weight == 1.0
    # as active as the reference (say both in gusts): no objection
    for k in range(100):
        s.step(0.2, 1.0, ((-1) ** k * 0.1, 0.01), ((-1) ** k * 0.08, 0.01))
    assert s.weight == 1.0 and not s.too_active


@pytest.mark.parametrize(("held", "wrong"), [((1, 0, 3.0, 0.01), True), ((-1, 0, -3.0, -0.01), True),
                                             ((1, 0, -3.0, 0.01), False), ((-1, 0, 3.0, -0.01), False),
                                             ((1, 0, 3.0, -0.05), False), ((1, 1, 3.0, 0.01), False),
                                             ((0, 0, 3.0, 0.01), False)])
def test_a_throttle_held_on_a_stop_the_wrong_way_turns_the_supervisor_back(held, wrong):
    # the learned model predicts better all along and the controls are steady; the throttle
    # is on a stop (+1 upper, -1 lower) with the speed error V - V_cmd (ft/s) and the energy
    # rate error gamma - gamma_cmd + dV/dt / g (rad): on the stop that drives both further
    # from the command, with the reference law off it, the model is turned from (weight 0, a
    # restart) within a window; on the stop that drives the speed back (a thrust loss: full
    # throttle while slower), or with the energy rate short of the command's (a climb asked
    # while a little fast), or with the reference on the same stop (the aircraft can do no
    # better), or off the stops, it is kept
    s = ModelSupervisor(0.05)
    quiet = (0.001, 0.0)
    for _ in range(40):
        s.step(0.2, 1.0, quiet, quiet)
    assert s.weight == 1.0
    restarted = [s.step(0.2, 1.0, quiet, quiet, throttle_held=held) for _ in range(40)]
    assert s.wrong_way == wrong and not s.too_active
    assert (s.weight, any(restarted)) == ((0.0, True) if wrong else (1.0, False))


@pytest.mark.parametrize(("dV_fps", "dgamma_deg", "stop"), [(-15.0, 4.0, 1.0), (15.0, -3.0, 0.0)])
def test_the_wrong_way_test_is_off_while_the_throttle_flies_a_stuck_elevators_flight_path(design, dV_fps, dgamma_deg,
                                                                                         stop):
    # stuck at 1 s, then a slower climb (or a faster descent): the held elevator sets the speed
    # and the throttle-only loop flies the flight path, on its upper stop while faster than
    # the command (its lower while slower); the throttle answers the path there, not the speed,
    # so the supervisor must not read it as a wrong-way throttle
    s = parse_scenario(
        {"name": "stuck-then-turn", "duration_s": 20.0, "initial": {"V_fps": 200.0, "h_ft": 5000.0},
         "command": [{"channel": "gamma_deg", "shape": "step", "t_s": 2.0, "delta": dgamma_deg},
                     {"channel": "V_fps", "shape": "step", "t_s": 2.0, "delta": dV_fps}],
         "fault": [{"kind": "elevator_stuck", "t_s": 1.0}]}, "<test>")
    log = fly(set_up_flight(s, "adaptive-id", "model", design)).log
    engaged = log["id_throttle_only"] == 1.0
    on_stop = (log["throttle_norm"] - stop).abs() < 1e-9
    away = np.sign(log["V_fps"] - log["V_cmd_fps"]) == (1.0 if stop == 1.0 else -1.0)
    assert (engaged & on_stop & away).sum() >= 20  # the case the test must not judge
    assert not log.loc[engaged, "id_wrong_way"].any()
    assert np.all(np.diff(log.loc[engaged, "id_weight"].to_numpy()) >= 0.0)  # never turned from the learned model


def test_a_model_the_law_keeps_working_hard_with_is_held_off_longer_each_time():
    # learning, fallback, relearning: each new chatter burst doubles the time the weight is
    # held at 0 after it, so the cycle cannot repeat every few seconds
    s = ModelSupervisor(0.05)
    quiet, reference = (0.001, 0.0), (0.001, 0.0)
    for _ in range(40):
        s.step(0.2, 1.0, quiet, reference)
    held = []
    for burst in range(3):
        for k in range(40):
            s.step(0.2, 1.0, ((-1) ** k * 0.1, 0.0), reference)
        assert s.trips == burst + 1 and s.weight == 0.0
        steps_at_zero = 0
        for _ in range(2000):
            s.step(0.2, 1.0, quiet, reference)
            steps_at_zero += s.weight == 0.0
        assert s.weight == 1.0
        held.append(steps_at_zero)
    g, hold_steps = s.config.activity_hold_growth, s.config.activity_hold_s / 0.05
    assert held[1] - held[0] == pytest.approx(hold_steps * (g - 1), abs=2)  # 2 s -> 4 s
    assert held[2] - held[1] == pytest.approx(hold_steps * g * (g - 1), abs=2)  # 4 s -> 8 s


def test_a_model_with_wrong_control_effectiveness_that_predicts_well_is_not_used(design):
    # the sabotage the prediction test cannot see: the estimator reports a perfect one-step
    # prediction, while its model's control effectiveness is wrong (elevator 0.1 and thrust
    # 0.1 on an unfailed aircraft: the bounds, whose own test is off here, see below); the
    # speed offset compensates the thrust, so the law holds the throttle on its upper stop
    # while the aircraft flies faster than the command (the wrong-way test), then drives the
    # controls back and forth far harder than the shadow PINN (the activity test): the
    # supervisor must go back to the nominal model (the sabotage returns with every update),
    # and the flight cost under half the same sabotage's with both tests switched off
    s = _scenario(200.0, 5000.0, [("gamma_deg", 1.0, 2.0), ("V_fps", 6.0, 4.0)], duration_s=12.0)

    def sabotaged(guarded):
        setup = set_up_flight(s, "adaptive-id", "model", design)
        law = setup.law
        estimator = law.estimator
        law.supervisor.config = replace(law.supervisor.config, reject_locked=False)  # the activity test alone
        law.supervisor.weight = 1.0  # in use from the start
        if not guarded:
            law.supervisor.config = replace(law.supervisor.config, activity_ratio=1e12, wrong_way_fraction=2.0)

        def wrong(*args):
            type(estimator).update(estimator, *args)
            estimator.z[0] = estimator.z[1] = -0.9
            estimator.innovation = 0.0

        estimator.update = wrong
        return fly(setup).log

    log, unguarded = sabotaged(True), sabotaged(False)
    assert log["id_wrong_way"].any() and log["id_too_active"].any()
    assert not unguarded["id_wrong_way"].any() and not unguarded["id_too_active"].any()
    assert log["id_restarts"].iloc[-1] >= 1 and unguarded["id_weight"].min() == 1.0
    assert log["cost"].iloc[-1] < 0.5 * unguarded["cost"].iloc[-1]


@pytest.mark.parametrize(("on_bounds", "used"), [((1,), True), ((0, 1), False)])
def test_a_model_locked_on_its_bounds_is_not_used(design, on_bounds, used):
    # two multipliers on their bounds together are where the bounds stopped a lock, not where
    # the data put them: the supervisor turns back to the nominal model however well that
    # model predicts; one alone (a failure beyond its bound) is used
    s = _scenario(200.0, 5000.0, [("gamma_deg", 1.0, 2.0)], duration_s=8.0)
    setup = set_up_flight(s, "adaptive-id", "model", design)
    estimator = setup.law.estimator
    setup.law.supervisor.config = replace(setup.law.supervisor.config, activity_ratio=1e12,
                                          activity_floor=1e12)  # the bound test alone

    def on_bound(*args):
        type(estimator).update(estimator, *args)
        for i in on_bounds:
            estimator.z[i] = estimator.config.upper - 1.0  # x2, the upper bound
        estimator.innovation = 0.0

    estimator.update = on_bound
    log = fly(setup).log
    assert not log["id_too_active"].any()
    if used:
        assert log["id_weight"].iloc[-1] == 1.0 and log["id_restarts"].iloc[-1] == 0
    else:
        assert log["id_weight"].iloc[-1] == 0.0 and log["id_restarts"].iloc[-1] >= 1


def _fly_throttle_ramp(p, engine_lag_s):
    """The estimator on the assumed model whose thrust follows the throttle through two
    first-order lags of ``engine_lag_s`` (0: at once), trimmed at 170 ft/s, 5,000 ft, the
    throttle ramped +0.3 over 1.5 s and held, the elevator at trim; the thrust estimates and the
    engine fractions (up, down) learnt."""
    dt, h = 0.05, 5000.0
    (x, u0), _ = model_equilibrium(p, 170.0, 0.0, h)
    est = ParameterEstimator(p, dt)
    engine = np.full(2, u0[ITHROTTLE])
    gain = 1.0 if engine_lag_s == 0.0 else 1.0 - np.exp(-dt / engine_lag_s)
    thrust = []
    for k in range(160):
        u = u0.copy()
        u[ITHROTTLE] += 0.3 * min(max((k - 20) * dt / 1.5, 0.0), 1.0)
        engine[0] += gain * (u[ITHROTTLE] - engine[0])
        engine[1] += gain * (engine[0] - engine[1])
        felt = np.array([engine[1], u[1]])
        x_next = rk4_step(lambda y, c, felt=felt: derivatives(y, felt, p, h), x, dt)
        est.update(x, applied_control(u, u[1]), applied_control(u, u[1]), h, x_next)
        thrust.append(est.theta[ID_PARAMETERS.index("thrust_scale")])
        x = x_next
    return np.array(thrust), est.engine_fractions


@pytest.mark.parametrize(("engine_lag_s", "fraction"), [(0.0, 0.0), (0.5, 1.0)])
def test_a_throttle_faster_than_the_engine_is_not_read_as_a_thrust_loss(design, engine_lag_s, fraction):
    # JSBSim's engines follow a throttle step like two 0.5-s lags (tools/engine_response.py),
    # the Bonanza's governor on a step up nearly at once, the model plant's engine at once.
    # On either engine a throttle ramp with no failure is not read as a thrust loss: the
    # estimate never drops by what test_identification counts as a thrust loss seen (half of
    # a 0.4 loss), and ends back within 5 % of nominal (regressed on the throttle alone, the
    # lagged engine read as a loss: down to 0.41 during this ramp); and the engine's response
    # to a throttle moving up is learnt (the fraction of the way to the modelled lag: 1 for
    # the lagged engine, which is that lag, 0 for the engine that follows at once)
    thrust, fractions = _fly_throttle_ramp(design.params, engine_lag_s)
    assert abs(fractions[0] - fraction) < 0.3, fractions
    assert thrust.min() > 1.0 - 0.5 * 0.4, (thrust.min(), thrust.max())
    assert abs(thrust[-1] - 1.0) < 0.05, thrust[-1]

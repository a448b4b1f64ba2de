"""The gust read from air data less inertial data (``controller.online.air_data``) and the
turbulence floor of the identification's pitch rows (``controller.online.residual_noise``):
the model's own one-step speed prediction matches the still-air airspeed, a thrust or drag
failure is learnt in gusts, and light turbulence on JSBSim is not learnt as a failure."""

import math

import numpy as np
import pytest
from flying import step_scenario

from controller.assumed.integrate import rk4_step
from controller.assumed.model import derivatives
from controller.assumed.vectors import IGAMMA, ITHETA, ITHROTTLE, IV
from controller.laws.setpoint import model_equilibrium
from controller.online.air_data import GustMeter, air_path_angle_rad, airspeed_in_still_air
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.setup import set_up_flight
from fdm_bridge.plants.model_plant import ModelPlant


def test_still_air_leaves_the_airspeed_as_measured_and_measures_no_turbulence():
    assert airspeed_in_still_air(201.5, 0.0, 0.0, 0.01, 0.02, 0.05, 32.174) == 201.5
    meter = GustMeter(0.01, 0.05, 3.0)
    assert all(meter.update(0.0) == 0.0 for _ in range(100))
    for _ in range(2000):  # a gust changing 0.5 ft/s every step: level (0.5 / 0.01)^2
        meter.update(0.5)
    assert meter.level == pytest.approx(2500.0, rel=1e-6)


@pytest.mark.parametrize("seed", [2, 9])
def test_the_speed_rows_residual_in_moderate_turbulence_is_the_models_not_the_gusts(design, seed):
    # the plant is the assumed model itself, flown with fixed trim controls through moderate
    # Dryden gusts: every one-step speed error of the model, started at the measured state
    # (the vertical gust's angle added to the attitude, as the identification does), is the
    # air's motion. Against the measured airspeed it is the gust's change (~1 ft/s a step);
    # against the still-air airspeed it nearly vanishes, and the lift turned by the vertical
    # gust (the term with gust_alpha) is a part of it: without that term it is larger.
    p, dt, h = design.params, 0.05, 4000.0
    plant = ModelPlant(p, dt)
    plant.set_turbulence("moderate", seed)
    trim = plant.trim(200.0, h, 0.0)
    u = np.array([trim.throttle_norm, trim.elevator_rad])
    raw, still, untilted = [], [], []

    def measure():
        x = plant.state().to_array()
        return x, plant.alpha_rad - (x[ITHETA] - x[IGAMMA]), x[IV] - plant.inertial_speed_fps

    x, gust, wind = measure()
    for _ in range(400):
        plant.step(u[0], u[1])
        x_now, gust_now, wind_now = measure()
        x_model = x.copy()
        g = 0.5 * (gust + gust_now)
        x_model[ITHETA] += g
        V_pred = rk4_step(lambda y, c: derivatives(y, u, p, h), x_model, dt)[IV]
        raw.append(x_now[IV] - V_pred)
        still.append(airspeed_in_still_air(x_now[IV], wind_now - wind, g, x[IGAMMA], x_now[IGAMMA], dt, p.g_fps2) - V_pred)
        untilted.append(airspeed_in_still_air(x_now[IV], wind_now - wind, 0.0, x[IGAMMA], x_now[IGAMMA], dt, p.g_fps2) - V_pred)
        x, gust, wind = x_now, gust_now, wind_now
    rms = {name: math.sqrt(np.mean(np.square(e))) for name, e in (("raw", raw), ("still", still), ("untilted", untilted))}
    assert rms["raw"] > 0.1, rms
    assert rms["still"] < 0.005 * rms["raw"], rms
    assert rms["still"] < 0.1 * rms["untilted"], rms


def _scenario(commands, faults=(), turbulence="moderate", seed=4, V_fps=200.0, h_ft=5000.0, duration_s=25.0):
    return step_scenario("air-data", V_fps, h_ft, commands, faults, duration_s, turbulence, seed)


@pytest.mark.parametrize("kind, scale, parameter", [("thrust", 0.6, "thrust_scale"), ("cdk", 2.0, "cdk_scale")])
def test_in_moderate_turbulence_a_thrust_or_drag_failure_is_learnt_from_the_still_air_speed(design, kind, scale, parameter):
    # model plant, moderate gusts, a failure at 3 s: told the inertial speed, adaptive-id's
    # learned model needs the failed aircraft's throttle at the final command (to 10 % of the
    # failure's change); told only the airspeed (the gust left in the speed row) it learns
    # nothing in the 25 s and keeps the nominal model's
    s = _scenario([("V_fps", 1.0, -5.0), ("gamma_deg", 8.0, 1.0)], [(kind, 3.0, scale)])
    p = design.params
    command = (195.0, math.radians(1.0), 5000.0)
    (_, u_true), _ = model_equilibrium(p.with_faults(**{parameter: scale}), *command)
    (_, u_nominal), _ = model_equilibrium(p, *command)

    def learned_throttle(inertial_data):
        setup = set_up_flight(s, "adaptive-id", "model", design)
        law = setup.law
        if not inertial_data:
            told = law.observe_sensors
            law.observe_sensors = lambda elevator_rad, alpha_rad, inertial_speed_fps, air_path_angle_rad: told(
                elevator_rad, alpha_rad, None, air_path_angle_rad)
        fly(setup)
        (_, u), _ = model_equilibrium(law.estimator.params(1.0), *command)
        return u[ITHROTTLE]

    change = abs(u_nominal[ITHROTTLE] - u_true[ITHROTTLE])
    assert change > 0.15
    assert abs(learned_throttle(True) - u_true[ITHROTTLE]) < 0.1 * change
    assert abs(learned_throttle(False) - u_true[ITHROTTLE]) > 0.5 * change


@pytest.mark.jsbsim
@pytest.mark.parametrize("seed", [5, 12])
def test_on_jsbsim_light_turbulence_is_measured_and_not_learnt_as_a_pitching_moment_change(design, seed):
    # the JSBSim Bonanza, nominal, light turbulence: the air data measure the gusts (a level
    # of thousands; 0 in still air) and the flight-path and pitch rows, floored at it, leave
    # Cm_alpha, Cm_q and the elevator's effectiveness within 0.05 rms of nominal; with the
    # floor taken away the gust's pitching (its pitch rate q_g, which the model lacks) is
    # learnt as a change of them, far from the unfailed aircraft
    s = _scenario([("gamma_deg", 1.0, 1.5), ("V_fps", 6.0, -6.0)], turbulence="light", seed=seed, V_fps=220.0,
                  h_ft=6000.0, duration_s=20.0)
    names = ["id_elevator_effectiveness", "id_cm_alpha_scale", "id_cm_q_scale"]

    def flown(floor):
        setup = set_up_flight(s, "adaptive-id", "jsbsim", design)
        if not floor:
            setup.law._gusts.update = lambda wind_change_fps: 0.0
        return fly(setup).log

    def deviation(lg):
        return np.sqrt(((lg[names] - 1.0) ** 2).mean())

    log, unfloored = flown(True), flown(False)
    assert log["id_gust_level"].median() > 1000.0
    assert np.all(deviation(log) < 0.05), deviation(log)
    assert deviation(unfloored)["id_cm_alpha_scale"] > 0.2, deviation(unfloored)


def test_the_air_path_angle_is_theta_less_alpha_wings_level_and_level_in_a_level_banked_turn():
    assert air_path_angle_rad(0.05, 0.0, 0.0, 0.08) == pytest.approx(0.03, abs=1e-15)
    # level flight banked 30 deg: the attitude that keeps the air-relative velocity horizontal
    # (tan theta = tan alpha cos phi) has theta - alpha = -0.0067 rad, and no air-path angle
    alpha, phi = 0.05, math.radians(30.0)
    theta = math.atan(math.tan(alpha) * math.cos(phi))
    assert theta - alpha < -0.006
    assert air_path_angle_rad(alpha, 0.0, phi, theta) == pytest.approx(0.0, abs=1e-15)

"""The gust read from air data less inertial data (``controller.online.air_data``): on the
assumed-model plant in turbulence, the model's own one-step speed prediction matches the
airspeed the still-air target gives, not the gust-moved one."""

import math

import numpy as np
import pytest

from controller.assumed.integrate import rk4_step
from controller.assumed.model import derivatives
from controller.assumed.vectors import IGAMMA, ITHETA, IV
from controller.online.air_data import airspeed_in_still_air
from fdm_bridge.plants.model_plant import ModelPlant


def test_still_air_leaves_the_airspeed_as_measured():
    assert airspeed_in_still_air(201.5, 0.0, 0.0, 0.01, 0.02, 0.05, 32.174) == 201.5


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

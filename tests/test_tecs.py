"""TECS closed-loop tests in the style of PX4's TECS tests: fly the law on a plant and check
that steady cruise holds speed and path, and that speed and flight-path steps settle.

Bounds and why:

* Cruise (no command, 15 s): speed within 0.5 ft/s and flight path within 0.2 deg of the
  trim throughout. 0.5 ft/s is the settling band's floor (interfaces.md); the path bound is
  twice that band's 0.1 deg because on JSBSim the law's trim feed-forward comes from the
  assumed model (about 0.02 more throttle than JSBSim needs at 181 ft/s) and the
  integrators take a few seconds to remove the difference.
* Speed steps (+5 ft/s at 181 ft/s, 3,000 ft; -10 ft/s at 211.74 ft/s, 5,000 ft): settled
  (5 % band, at least 0.5 ft/s) within 10 s of the step, overshoot below 10 % (the command
  reaches the law through the 2 ft/s^2 rate limit, which takes 2.5-5 s of the settling
  time), the flight path disturbed by less than 1.5 deg (the energy balance trades height
  rate for speed while the throttle catches up, by design), and a steady-state error below
  0.1 ft/s at the end of a 25 s run (the integrators make the law type 1).
* Flight-path steps (+2 deg, -2 deg at the same points): settled within 10 s, overshoot
  below 60 % (measured 23-47 %: the pitch integrator that removes the trim mismatch also
  overshoots; the thesis's PI-LQR designs overshoot 17-36 % on the same steps), speed
  disturbed by less than 1 ft/s, steady-state error below 0.05 deg at the end of a 25 s run
  (the adaptive law's bound in the README). Not tighter because JSBSim is flown with the
  lateral axis free: a slow bank builds up over tens of seconds, part of the body pitch rate
  then turns the flight path instead of pitching it, and the trim drifts (every law sees it:
  0.02 deg at 25 s, 0.1-0.2 deg at 60 s, for the PINN as for TECS).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.assumed.vectors import ITHROTTLE
from controller.errors import ParameterError
from controller.laws.registry import LAW_NAMES, build_law
from controller.laws.tecs import TECSConfig, energy_weights, underspeed_ratio
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import parse_scenario

PLANTS = [pytest.param("jsbsim", marks=pytest.mark.jsbsim), "model"]
CRUISE = (181.23, 3000.0)
DESIGN_POINT = (211.74, 5000.0)
STEP_AT_S = 1.0


def _fly(design, plant, V_h, command=None, duration_s=25.0):
    data = {"name": "tecs-test", "duration_s": duration_s, "initial": {"V_fps": V_h[0], "h_ft": V_h[1]}}
    if command is not None:
        data["command"] = [{"channel": command[0], "shape": "step", "t_s": STEP_AT_S, "delta": command[1]}]
    scenario = parse_scenario(data, "test_tecs", design.params)
    flight = run_scenario(scenario, "tecs", plant, design)
    assert flight.completed, flight.reason
    return flight.log, summarize(flight, scenario.reference(), scenario.name, "tecs", plant)


def test_tecs_is_a_law():
    assert "tecs" in LAW_NAMES


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("V_h", [CRUISE, DESIGN_POINT], ids=["181fps-3000ft", "212fps-5000ft"])
def test_steady_cruise_holds_speed_and_path(design, plant, V_h):
    log, _ = _fly(design, plant, V_h, duration_s=15.0)
    assert np.abs(log["V_fps"] - V_h[0]).max() < 0.5
    assert np.abs(log["gamma_deg"]).max() < 0.2


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("V_h, delta_fps", [(CRUISE, 5.0), (DESIGN_POINT, -10.0)], ids=["+5fps", "-10fps"])
def test_speed_step_settles(design, plant, V_h, delta_fps):
    log, s = _fly(design, plant, V_h, ("V_fps", delta_fps))
    assert s["V_settling_s"] is not None and s["V_settling_s"] < 10.0
    assert (s["V_overshoot_pct"] or 0.0) < 10.0
    assert np.abs(log["gamma_deg"]).max() < 1.5
    assert abs(s["V_sse_fps"]) < 0.1


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("V_h, delta_deg", [(CRUISE, 2.0), (DESIGN_POINT, -2.0)], ids=["+2deg", "-2deg"])
def test_flight_path_step_settles(design, plant, V_h, delta_deg):
    log, s = _fly(design, plant, V_h, ("gamma_deg", delta_deg))
    assert s["gamma_settling_s"] is not None and s["gamma_settling_s"] < 10.0
    assert (s["gamma_overshoot_pct"] or 0.0) < 60.0
    assert np.abs(log["V_fps"] - V_h[0]).max() < 1.0
    assert abs(s["gamma_sse_deg"]) < 0.05


def test_speed_weight_splits_the_energy_balance():
    assert energy_weights(0.0) == (1.0, 0.0)
    assert energy_weights(1.0) == (1.0, 1.0)
    assert energy_weights(2.0) == (0.0, 1.0)


def test_underspeed_ratio_ramps_from_the_minimum_speed():
    assert underspeed_ratio(140.0, 130.0, 0.9) == 0.0
    assert underspeed_ratio(123.5, 130.0, 0.9) == pytest.approx(0.5)
    assert underspeed_ratio(100.0, 130.0, 0.9) == 1.0


def test_underspeed_protection_gives_full_throttle_and_pitches_for_speed(design):
    """Well below the minimum airspeed, level and slow: full throttle and a nose-down demand."""
    law = build_law("tecs", design, *CRUISE, 0.05)
    law.reset()
    x_slow = np.array([115.0, 0.0, 0.0, math.radians(10.0)])
    u = law.step(0.0, x_slow, CRUISE[1], np.array([181.23, 0.0]))
    assert law.diagnostics()["tecs_underspeed_ratio"] == 1.0
    assert u[ITHROTTLE] == 1.0
    # speed-only balance with a 19 ft/s deficit below the minimum airspeed: nose down to the limit
    assert law.diagnostics()["tecs_pitch_sp_deg"] == pytest.approx(math.degrees(TECSConfig().pitch_min_rad))


def test_integrators_do_not_wind_up_while_saturated(design):
    """Asked to climb far beyond the power available, the throttle integrator stays at its limit."""
    law = build_law("tecs", design, *CRUISE, 0.05)
    law.reset()
    x = np.array([181.23, 0.0, 0.0, math.radians(2.88)])
    for k in range(400):
        u = law.step(k * 0.05, x, CRUISE[1], np.array([181.23, math.radians(15.0)]))
    assert u[ITHROTTLE] == 1.0
    assert law.diagnostics()["tecs_throttle_integ_norm"] <= TECSConfig().throttle_integ_limit_norm + 1e-12
    assert abs(law.diagnostics()["tecs_pitch_integ_deg"]) <= math.degrees(TECSConfig().pitch_integ_limit_rad) + 1e-9


@pytest.mark.parametrize("bad", [{"speed_weight": 2.5}, {"pitch_time_const_s": 0.0},
                                 {"underspeed_full_factor": 1.0}, {"throttle_damping": float("nan")}])
def test_config_rejects_bad_values(bad):
    with pytest.raises(ParameterError):
        TECSConfig(**bad)

"""A stuck elevator seen from its measured deflection (``controller.online.stuck_surface``) and
held by ``adaptive-id``; a healthy, rate-limited or saturated surface never reads as stuck."""

import math

import numpy as np
import pytest

from controller.online.stuck_surface import StuckSurface
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.flight.setup import set_up_flight

DT = 0.05
LIMITS = (math.radians(-28.0), math.radians(23.0))


def _flags(wanted, measured):
    monitor = StuckSurface(DT, LIMITS)
    return [monitor.update(w, m0, m1) for w, m0, m1 in zip(wanted[:-1], measured[:-1], measured[1:])]


def test_a_surface_held_still_away_from_its_command_is_stuck_after_half_a_second_and_free_when_it_moves():
    wanted = np.radians(np.linspace(2.0, 6.0, 40))
    measured = np.full(40, math.radians(2.0))
    measured[30:] = math.radians(2.0) + np.radians(0.3) * np.arange(1, 11)  # moves again
    flags = _flags(list(wanted), list(measured))
    first = flags.index(True)
    assert 9 <= first <= 12  # confirmed over 0.5 s once the command is 0.2 deg away
    assert all(flags[first:29]) and not any(flags[29:])


@pytest.mark.parametrize("case", ["rate-limited step", "on its stop", "tracking"])
def test_a_healthy_surface_is_never_stuck(case):
    n = 60
    if case == "rate-limited step":  # 10 deg asked at once, 1 deg a step
        wanted = [math.radians(10.0)] * n
        measured = [math.radians(min(k, 10.0)) for k in range(n)]
    elif case == "on its stop":  # asked past the stop, held there
        wanted = [LIMITS[1] + 0.1] * n
        measured = [LIMITS[1]] * n
    else:  # follows a slow command exactly
        wanted = list(np.radians(np.sin(np.arange(n) * 0.1)))
        measured = wanted[:]
    assert not any(_flags(wanted, measured))


@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)])
def test_adaptive_id_holds_a_stuck_elevators_command_at_the_surface(design, plant):
    # stuck at 1 s, then a flight-path step the surface cannot follow: the law's elevator
    # command stops at the surface's deflection instead of winding away; the PINN's winds
    scenario = parse_scenario(
        {"name": "stuck", "duration_s": 12.0, "initial": {"V_fps": 200.0, "h_ft": 5000.0},
         "command": [{"channel": "gamma_deg", "shape": "step", "t_s": 2.0, "delta": 2.0}],
         "fault": [{"kind": "elevator_stuck", "t_s": 1.0}]}, "<test>")
    log = fly(set_up_flight(scenario, "adaptive-id", plant, design)).log
    pinn = fly(set_up_flight(scenario, "pinn", plant, design)).log
    flagged = log["id_elevator_stuck"] == 1.0
    assert flagged.any() and not flagged[log["time_s"] < 1.0].any()
    after = log["time_s"] > log.loc[flagged, "time_s"].iloc[0] + 0.1
    gap = (log.loc[after, "elevator_deg"] - log.loc[after, "elevator_actual_deg"]).abs()
    assert gap.max() < 1e-6
    pinn_gap = (pinn["elevator_deg"] - pinn["elevator_actual_deg"]).abs()
    assert pinn_gap.iloc[-1] > 1.0
    assert log["cost"].iloc[-1] < pinn["cost"].iloc[-1]


@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)])
def test_no_healthy_flight_reads_as_a_stuck_elevator(design, plant):
    # moderate turbulence, a flight-path doublet and a speed step: the elevator works hard
    # and is rate-limited at times, and is never taken for stuck
    scenario = parse_scenario(
        {"name": "healthy", "duration_s": 15.0, "initial": {"V_fps": 200.0, "h_ft": 3000.0},
         "plant": {"turbulence": "moderate", "seed": 5},
         "command": [{"channel": "gamma_deg", "shape": "doublet", "t_s": 1.0, "delta": 3.0, "duration_s": 3.0},
                     {"channel": "V_fps", "shape": "step", "t_s": 8.0, "delta": 10.0}]}, "<test>")
    log = fly(set_up_flight(scenario, "adaptive-id", plant, design)).log
    assert not log["id_elevator_stuck"].any()

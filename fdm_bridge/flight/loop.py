"""The closed loop at 20 Hz: command -> law -> plant, faults at their time, one log row a step.

Step ``k`` starts at ``t_k = k dt``. In order: the faults due by ``t_k`` are applied (so a
fault at 5 s acts from 5 s; a time between control steps acts from the next step), the state
is measured, the command generator gives ``yc(t_k)``, a law that asks for it is told the
elevator deflection the plant applied and the angle of attack it measures
(``observe_sensors``), the law gives ``u``, the incremental cost is accumulated, the row
``t_k`` is logged, the stop rules of ``fdm_bridge.flight.limits`` are checked, and the plant is
advanced over ``[t_k, t_k + dt]`` holding ``u``. The last row is at the scenario's end time
(its control is what the law would apply next). The plant is trimmed
on the unfailed aircraft (``fdm_bridge.flight.setup``); faults at ``t_s = 0`` act from the
first step, as the thesis's failures at t = 0 do (ch. 6.1).

The whole flight runs under ``np.errstate(all="raise")``: a floating-point error anywhere in
the law, the cost or the plant stops the run with its reason instead of spreading NaNs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, IY_GAMMA, IY_V
from controller.design.phase import Design
from controller.laws.registry import ControlLaw
from fdm_bridge.errors import PlantError
from fdm_bridge.flight.flight_log import LogRow
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.flight.setup import FlightSetup, set_up_flight
from fdm_bridge.flight.stop_rules import Measured
from fdm_bridge.plants.plant import Plant


@dataclass
class Flight:
    """The result of one closed-loop run.

    Attributes
    ----------
    log : pandas.DataFrame
        One row per control step (``fdm_bridge.flight.flight_log``).
    completed : bool
        Whether the run reached the scenario's end time.
    reason : str or None
        Why it stopped early (None when completed).
    end_time_s : float
        Time of the last logged row.
    stalled : bool
        Whether the angle of attack went past the stall angle in force at any time.
    """

    log: pd.DataFrame
    completed: bool
    reason: str | None
    end_time_s: float
    stalled: bool


def _step(s: FlightSetup, k: int, t: float, observe) -> str | None:
    """Step ``k`` at time ``t`` (module docstring); the reason the flight stops there, or None.
    ``observe``: the law's ``observe_sensors``, None for a law without."""
    s.faults.apply_due(s.plant, t)
    m = Measured.read(s.plant)
    if not m.finite:
        return f"non-finite state at t = {t:.2f} s"
    yc = s.reference(t)
    if observe is not None:  # a law that learns from the deflection applied, the air and inertial data (adaptive-id)
        observe(s.plant.elevator_rad, m.alpha_rad, s.plant.inertial_speed_fps, s.plant.air_path_angle_rad)
    u = np.asarray(s.law.step(t, m.x, m.h_ft, yc), dtype=float)
    controls = u.tolist()  # the values as floats: read below several times each
    if not all(map(math.isfinite, controls)):
        return f"law '{s.law.name}' gave a non-finite control at t = {t:.2f} s"
    cost = s.meter.step(t, m.x, m.h_ft, yc, u)
    x, command, xi = m.x.tolist(), yc.tolist(), cost.xi.tolist()
    s.log.record(LogRow(
        time_s=t, V_fps=x[IV], gamma_deg=math.degrees(x[IGAMMA]), q_dps=math.degrees(x[IQ]),
        theta_deg=math.degrees(x[ITHETA]), alpha_deg=math.degrees(m.alpha_rad), h_ft=m.h_ft,
        throttle_norm=controls[ITHROTTLE], elevator_deg=math.degrees(controls[IELEVATOR]), V_cmd_fps=command[IY_V],
        gamma_cmd_deg=math.degrees(command[IY_GAMMA]), cost=cost.J,
        elevator_actual_deg=math.degrees(s.plant.elevator_rad), xi_V_ft=xi[IY_V],
        xi_gamma_deg_s=math.degrees(xi[IY_GAMMA]), alpha_stall_deg=math.degrees(s.faults.alpha_stall_rad),
    ), s.faults.values_in_force, s.law.diagnostics())
    reason = s.stops.check(t, m, s.faults)
    if reason is None and k < s.n_steps:
        s.plant.step(controls[ITHROTTLE], controls[IELEVATOR])
    return reason


def fly(setup: FlightSetup) -> Flight:
    """Fly a set-up from its first step to the scenario's end or a stop rule (module docstring)."""
    reason = None
    observe = getattr(setup.law, "observe_sensors", None)
    with np.errstate(all="raise"):
        for k in range(setup.n_steps + 1):
            t = k * setup.dt_s
            try:
                reason = _step(setup, k, t, observe)
            except FloatingPointError as exc:
                reason = f"floating-point error at t = {t:.2f} s: {exc}"
            except PlantError as exc:
                reason = f"plant failed at t = {t:.2f} s: {exc}"
            if reason is not None:
                break
    log = setup.log.frame()
    end = float(log["time_s"].iloc[-1]) if len(log) else 0.0
    return Flight(log, reason is None, reason, end, setup.stops.stalled)


def run_scenario(scenario: Scenario, law_name: str, plant_kind: str, design: Design,
                 yardstick: Design | None = None) -> Flight:
    """Fly ``scenario`` with the law ``law_name`` of ``design`` on a fresh ``plant_kind``
    (``fdm_bridge.flight.setup.set_up_flight``; ``yardstick``: the design whose weights score it)."""
    return fly_scenario(scenario, law_name, plant_kind, design, yardstick)[0]


def fly_scenario(scenario: Scenario, law_name: str, plant_kind: str, design: Design,
                 yardstick: Design | None = None) -> tuple[Flight, ControlLaw, Plant]:
    """:func:`run_scenario`, also returning the law and the plant as they are at the end."""
    setup = set_up_flight(scenario, law_name, plant_kind, design, yardstick)
    return fly(setup), setup.law, setup.plant

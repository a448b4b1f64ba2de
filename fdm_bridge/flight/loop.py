"""The closed loop at 20 Hz: command -> law -> plant, faults at their time, one log row a step.

Step ``k`` starts at ``t_k = k dt``. In order: the faults due by ``t_k`` are applied (so a
fault at 5 s acts from 5 s; a time between control steps acts from the next step), the state
is measured, the command generator gives ``yc(t_k)``, the law gives ``u``, the incremental
cost is accumulated, the row ``t_k`` is logged, the stop rules of ``fdm_bridge.flight.limits`` are
checked, and the plant is advanced over ``[t_k, t_k + dt]`` holding ``u``. The last row is at
the scenario's end time (its control is what the law would apply next). The plant is trimmed
on the unfailed aircraft; faults at ``t_s = 0`` act from the first step, as the thesis's
failures at t = 0 do (ch. 6.1).

The whole flight runs under ``np.errstate(all="raise")``: a floating-point error anywhere in
the law, the cost or the plant stops the run with its reason instead of spreading NaNs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pandas as pd

from controller.assumed.envelope import max_level_speed_fps, stall_speed_fps
from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, OUTPUT_STATE_INDEX
from controller.design.phase import Design, design_at
from controller.laws.registry import ControlLaw, KnownFailure, build_law
from controller.laws.trim_map import TrimMapSetPoint
from controller.online.cost import CostMeter
from fdm_bridge.errors import PlantError
from fdm_bridge.flight import limits
from fdm_bridge.flight.commands import TIME_TOLERANCE_S
from fdm_bridge.flight.scenario import PLANT_KINDS, Fault, Scenario
from fdm_bridge.plants.faults import FAULTS, fault_kind
from fdm_bridge.plants.plant import CONTROL_DT_S, Plant
from fdm_bridge.plants.reference import PlantTrimMap

#: Required flight-log columns, in order (interfaces.md, "Flight log").
LOG_COLUMNS = (
    "time_s", "V_fps", "gamma_deg", "q_dps", "theta_deg", "alpha_deg", "h_ft", "throttle_norm",
    "elevator_deg", "V_cmd_fps", "gamma_cmd_deg", "cost",
)
#: Columns that follow them: the actual (actuator) elevator, the command-error integrals of
#: the cost (``xi``, eq 108) and the stall angle in force. Fault columns
#: (``fault_<kind>_<scale|deg>``, the value in force) follow for the scenario's fault kinds.
EXTRA_COLUMNS = ("elevator_actual_deg", "xi_V_ft", "xi_gamma_deg_s", "alpha_stall_deg")


class LoggedPlant(Plant, Protocol):
    """A plant that also reports its actual elevator deflection (both plants do)."""

    @property
    def elevator_rad(self) -> float: ...


@dataclass
class Flight:
    """The result of one closed-loop run.

    Attributes
    ----------
    log : pandas.DataFrame
        One row per control step, ``LOG_COLUMNS`` then the extra columns.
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


@dataclass
class _StallWatch:
    """Consecutive time spent past a limit (``limits.STALL_PERSIST_S``)."""

    since_s: float | None = None
    ever: bool = False

    def update(self, past: bool, t_s: float) -> float:
        """Record this step; return how long the limit has been exceeded without a break."""
        if not past:
            self.since_s = None
            return 0.0
        self.ever = True
        if self.since_s is None:
            self.since_s = t_s
        return t_s - self.since_s


def _fault_column(f: Fault) -> str:
    return f"fault_{f.kind}_{FAULTS[f.kind].parameter}"


class _FaultSchedule:
    """The scenario's faults in time order; applies those due and tracks the values in force."""

    def __init__(self, faults, params: ModelParams):
        self.pending = sorted(faults, key=lambda f: f.t_s)
        self.alpha_stall_rad = params.alpha_stall_rad
        self.params = params
        self.in_force = {}  # column -> value in force: 1 (scale), the clean stall angle, NaN (not stuck)
        for f in faults:
            if f.kind == "alpha_stall":
                self.in_force[_fault_column(f)] = math.degrees(params.alpha_stall_rad)
            else:
                self.in_force[_fault_column(f)] = 1.0 if FAULTS[f.kind].parameter == "scale" else math.nan

    def apply_due(self, plant: LoggedPlant, t_s: float) -> None:
        while self.pending and self.pending[0].t_s <= t_s + TIME_TOLERANCE_S:
            f = self.pending.pop(0)
            if f.kind == "elevator_stuck" and f.value is None:
                self.in_force[_fault_column(f)] = math.degrees(plant.elevator_rad)
            else:
                self.in_force[_fault_column(f)] = f.value
            plant.apply_fault(f.kind, f.value)
            if f.kind == "alpha_stall":
                self.alpha_stall_rad = math.radians(f.value)
                self.params = self.params.with_faults(alpha_stall_rad=self.alpha_stall_rad)


def _stop_reason(x, h_ft: float, alpha_rad: float, t_s: float, faults: _FaultSchedule,
                 alpha_watch: _StallWatch, speed_watch: _StallWatch, V_over_fps: float) -> str | None:
    """The first stop rule of ``fdm_bridge.flight.limits`` that this step breaks, or None."""
    alpha_s = faults.alpha_stall_rad
    past_alpha = alpha_watch.update(alpha_rad > alpha_s, t_s)
    V_stall = float(stall_speed_fps(max(h_ft, 0.0), faults.params))
    past_speed = speed_watch.update(x[IV] < V_stall, t_s)
    if h_ft < 0.0:
        return f"hit the ground at t = {t_s:.2f} s"
    if past_alpha > limits.STALL_PERSIST_S - TIME_TOLERANCE_S:
        return (f"stalled past recovery: alpha above the stall angle {math.degrees(alpha_s):.1f} deg for "
                f"{limits.STALL_PERSIST_S:g} s (t = {t_s:.2f} s)")
    if past_speed > limits.STALL_PERSIST_S - TIME_TOLERANCE_S:
        return (f"stalled past recovery: airspeed below the stall speed {V_stall:.1f} ft/s for "
                f"{limits.STALL_PERSIST_S:g} s (t = {t_s:.2f} s)")
    if abs(math.degrees(x[IGAMMA])) > limits.GAMMA_LIMIT_DEG:
        return f"left the envelope: |gamma| > {limits.GAMMA_LIMIT_DEG:g} deg at t = {t_s:.2f} s"
    if abs(math.degrees(x[ITHETA])) > limits.THETA_LIMIT_DEG:
        return f"left the envelope: |theta| > {limits.THETA_LIMIT_DEG:g} deg at t = {t_s:.2f} s"
    if x[IV] > V_over_fps:
        return f"left the envelope: airspeed above {V_over_fps:.1f} ft/s at t = {t_s:.2f} s"
    return None


def fly(scenario: Scenario, law: ControlLaw, plant: LoggedPlant, meter: CostMeter, params: ModelParams,
        dt_s: float = CONTROL_DT_S) -> Flight:
    """Fly a scenario with a trimmed plant and a law (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        Commands, faults and duration.
    law : ControlLaw
        Reset here before the flight.
    plant : LoggedPlant
        Already trimmed at the scenario's initial condition.
    meter : CostMeter
        Incremental cost J (thesis Figs 25, 29, 33, 37, 42).
    params : ModelParams
        Assumed model: the stall angle and stall speed in force, the overspeed limit.
    dt_s : float
        Control step (s).
    """
    reference = scenario.reference()
    faults = _FaultSchedule(scenario.fault, params)
    fault_columns = list(faults.in_force)
    alpha_watch, speed_watch = _StallWatch(), _StallWatch()
    V_over = limits.OVERSPEED_FACTOR * max_level_speed_fps(scenario.initial.h_ft, params)
    law.reset()
    rows, reason = [], None
    diag_columns: list[str] = []
    n = scenario.n_steps(dt_s)
    with np.errstate(all="raise"):
        for k in range(n + 1):
            t = k * dt_s
            try:
                faults.apply_due(plant, t)
                x = plant.state().to_array()
                h, alpha = plant.h_ft, plant.alpha_rad
                if not (np.all(np.isfinite(x)) and math.isfinite(h) and math.isfinite(alpha)):
                    reason = f"non-finite state at t = {t:.2f} s"
                    break
                yc = reference(t)
                u = np.asarray(law.step(x, h, yc), dtype=float)
                if not np.all(np.isfinite(u)):
                    reason = f"law '{law.name}' gave a non-finite control at t = {t:.2f} s"
                    break
                J = meter.step(x, h, yc, u)
                xi = meter.xi
                diag = law.diagnostics()
                if k == 0:
                    diag_columns = list(diag)
                rows.append([
                    t, x[IV], math.degrees(x[IGAMMA]), math.degrees(x[IQ]), math.degrees(x[ITHETA]),
                    math.degrees(alpha), h, u[ITHROTTLE], math.degrees(u[IELEVATOR]), yc[0],
                    math.degrees(yc[1]), J, math.degrees(plant.elevator_rad),
                    xi[OUTPUT_STATE_INDEX.index(IV)], math.degrees(xi[OUTPUT_STATE_INDEX.index(IGAMMA)]),
                    math.degrees(faults.alpha_stall_rad), *(faults.in_force[c] for c in fault_columns),
                    *(diag.get(c, math.nan) for c in diag_columns),
                ])
                reason = _stop_reason(x, h, alpha, t, faults, alpha_watch, speed_watch, V_over)
                if reason is not None:
                    break
                if k < n:
                    plant.step(float(u[ITHROTTLE]), float(u[IELEVATOR]))
            except FloatingPointError as exc:
                reason = f"floating-point error at t = {t:.2f} s: {exc}"
                break
            except PlantError as exc:
                reason = f"plant failed at t = {t:.2f} s: {exc}"
                break
    log = pd.DataFrame(rows, columns=[*LOG_COLUMNS, *EXTRA_COLUMNS, *fault_columns, *diag_columns])
    end = float(log["time_s"].iloc[-1]) if len(log) else 0.0
    return Flight(log, reason is None, reason, end, alpha_watch.ever)


def make_plant(kind: str) -> LoggedPlant:
    """A fresh plant of ``PLANT_KINDS`` (JSBSim imported only when asked for)."""
    if kind == "jsbsim":
        from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

        return JSBSimPlant()
    if kind == "model":
        from fdm_bridge.plants.model_plant import ModelPlant

        return ModelPlant()
    raise ValueError(f"unknown plant '{kind}'; allowed: {', '.join(PLANT_KINDS)}")


def known_failures(scenario: Scenario) -> list[KnownFailure]:
    """The scenario's failures as model-parameter changes (what the oracle is told).

    A stuck elevator has no model parameter: the oracle is not told of it.
    """
    out = []
    for f in scenario.fault:
        fk = fault_kind(f.kind)
        if fk.model_parameter is not None:
            value = math.radians(f.value) if fk.parameter == "deg" else float(f.value)
            out.append(KnownFailure(f.t_s, {fk.model_parameter: value}))
    return out


def run_scenario(scenario: Scenario, law_name: str, plant_kind: str, design: Design,
                 yardstick: Design | None = None) -> Flight:
    """Trim a plant at the scenario's initial condition, build the law, fly.

    The cost is scored with the weights of a PI-LQR designed at the initial condition
    (``controller.online.cost``), the same for every law: that of ``yardstick`` (default ``design``;
    another design's, to compare laws designed with other weights on one scale). The plant
    flies in the scenario's turbulence (``[plant] turbulence`` and ``seed``) from the end of
    its still-air trim.
    """
    return fly_scenario(scenario, law_name, plant_kind, design, yardstick)[0]


def fly_scenario(scenario: Scenario, law_name: str, plant_kind: str, design: Design,
                 yardstick: Design | None = None) -> tuple[Flight, ControlLaw, LoggedPlant]:
    """:func:`run_scenario`, also returning the law and the plant as they are at the end."""
    init = scenario.initial
    plant = make_plant(plant_kind)
    plant.set_turbulence(scenario.plant.turbulence, scenario.plant.seed)
    plant.trim(init.V_fps, init.h_ft, math.radians(init.gamma_deg))
    dhp = scenario.law.dhp.config() if scenario.law is not None and scenario.law.dhp is not None else None
    law = build_law(law_name, design, init.V_fps, init.h_ft, plant.dt_s, dhp, known_failures(scenario))
    meter = CostMeter(design_at(yardstick or design, init.V_fps, init.h_ft),
                      true_set_points(scenario, design.params, plant_kind), plant.dt_s)
    return fly(scenario, law, plant, meter, design.params, plant.dt_s), law, plant


def true_set_points(scenario: Scenario, params: ModelParams, plant_kind: str) -> list:
    """``(t_s, set point)`` of the aircraft as it is from each failure's onset: the cost's
    yardstick (``controller.online.cost``, ``fdm_bridge.plants.reference``).

    The assumed model with the failures so far applied; on JSBSim, JSBSim's own trim with
    those failures set, the assumed model's equilibrium standing in where JSBSim has none.
    """
    faults = sorted(scenario.fault, key=lambda f: f.t_s)
    phases = []
    for t_s in [0.0] + sorted({f.t_s for f in faults if f.t_s > 0.0}):
        in_force = [f for f in faults if f.t_s <= t_s]
        for failure in known_failures(scenario):
            if failure.t_s <= t_s and (not phases or failure.t_s > phases[-1][0]):
                params = params.with_faults(**failure.changes)
        model = TrimMapSetPoint(params, fallback=phases[-1][1] if phases else None)
        if plant_kind == "jsbsim":
            reference = make_plant(plant_kind)
            for f in in_force:
                reference.apply_fault(f.kind, f.value)
            phases.append((t_s, PlantTrimMap(reference, model, (plant_kind, tuple((f.kind, f.value) for f in in_force)))))
        else:
            phases.append((t_s, model))
    return phases

"""The scenario rules across fields (``fdm_bridge.flight.scenario``'s docstring): event times,
command shapes, fault values, the envelope of the commanded speed and flight-path angle, and
the initial condition's trim, with the trimmable flight-path angles an error suggests.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from controller.assumed.envelope import max_level_speed_fps, stall_speed_fps
from controller.assumed.failures import FAILURES, trim_offset_error
from controller.assumed.params import ModelParams
from controller.assumed.trim import trim
from controller.assumed.vectors import IELEVATOR
from controller.errors import ParameterError, TrimError
from fdm_bridge.flight.commands import SHAPE_PARAMETER
from fdm_bridge.flight.limits import GAMMA_LIMIT_DEG
from fdm_bridge.flight.scenario_schema import Scenario
from fdm_bridge.plants.plant import CONTROL_DT_S

MIN_SINE_STEPS = 4  # control steps per sine period


def first_semantic_error(s: Scenario, params: ModelParams) -> tuple[str, str] | None:
    """The first broken cross-field rule of ``fdm_bridge.flight.scenario``'s docstring, as
    ``(key, message)``, in the rules' order (a later rule may assume an earlier one holds); None.

    Numbers that overflow (commands summing past the largest float, an aircraft model whose
    weight or stall angle admits no envelope) give NaN or inf here, which every rule reads as
    outside what is allowed: an error, with no floating-point warnings printed beside it. A
    model so far from an aircraft that the envelope's root finders fail on it (no sign change,
    NaN) is the error of ``plant.aircraft``.
    """
    with np.errstate(all="ignore"):
        try:
            return next(_rules(s, params), None)
        except ParameterError:
            raise
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            return "plant.aircraft", (f"the {s.plant.aircraft}'s assumed model has no flight envelope to check the "
                                      f"scenario against ({type(exc).__name__}: {exc})")


def design_trim_error(s: Scenario, design_params: ModelParams) -> tuple[str, str] | None:
    """The error of a design aircraft (``[law] design_aircraft``, other than the plant's) whose
    assumed model has no trim at the initial condition, as ``(key, message)``; None. The laws
    are designed on that model at the initial condition (the PI-LQR, the oracle and the
    incremental model trim it there), so a condition outside its envelope designs no law."""
    init = s.initial
    with np.errstate(all="ignore"):
        try:
            trim(init.V_fps, init.h_ft, design_params, math.radians(init.gamma_deg))
        except TrimError as exc:
            reason = str(exc)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            reason = f"{type(exc).__name__}: {exc}"
        else:
            return None
    return "law.design_aircraft", (f"the laws are designed on the {s.design_aircraft}'s assumed model at the initial "
                                   f"condition, which it does not trim ({reason}); allowed: a design aircraft that "
                                   f"trims at the initial condition, or an initial condition inside both envelopes")


def _rules(s: Scenario, params: ModelParams):
    for section, items in (("command", s.command), ("fault", s.fault)):
        for i, item in enumerate(items):
            if item.t_s >= s.duration_s:
                yield f"{section}[{i}].t_s", f"{item.t_s} s must be before duration_s = {s.duration_s} s"
    for i, c in enumerate(s.command):
        needs = SHAPE_PARAMETER.get(c.shape)
        for key in ("duration_s", "period_s"):
            given = getattr(c, key) is not None
            if key == needs and not given:
                yield f"command[{i}].{key}", f"required for shape '{c.shape}' (a number > 0)"
            elif key != needs and given:
                yield f"command[{i}].{key}", f"not used by shape '{c.shape}'; " + (
                    f"allowed: {needs}" if needs else "a step takes t_s and delta only")
        shortest = MIN_SINE_STEPS * CONTROL_DT_S if c.shape == "sine" else CONTROL_DT_S
        if needs is not None and getattr(c, needs) is not None and getattr(c, needs) < shortest:
            yield f"command[{i}].{needs}", (f"{getattr(c, needs)} s is shorter than the {shortest:g} s the "
                                            f"{1 / CONTROL_DT_S:g} Hz loop can resolve; allowed >= {shortest:g} s")
    seen = {}
    for i, f in enumerate(s.fault):
        first = seen.setdefault((f.kind, f.t_s), i)
        if first != i:
            yield f"fault[{i}]", (f"fault '{f.kind}' twice at t_s = {f.t_s} s (also fault[{first}]); "
                                  f"give each kind at most one fault per time")
    for i, f in enumerate(s.fault):
        fk = FAILURES[f.kind]
        other = "deg" if fk.unit == "scale" else "scale"
        if getattr(f, other) is not None:
            yield f"fault[{i}].{other}", f"fault '{f.kind}' takes '{fk.unit}', not '{other}'"
        if f.trim_offset_deg is not None:
            yield from _trim_offset_errors(i, f, params)
            continue
        message = fk.value_error(f.value, params)
        if message is not None:
            yield f"fault[{i}].{fk.unit}", message
    yield from _envelope_errors(s, params)


def _trim_offset_errors(i: int, f, params: ModelParams):
    key = f"fault[{i}].trim_offset_deg"
    if not FAILURES[f.kind].trim_offset:
        yield key, f"fault '{f.kind}' takes '{FAILURES[f.kind].unit}' only; allowed for: " + ", ".join(
            k for k, fk in FAILURES.items() if fk.trim_offset)
    elif f.deg is not None:
        yield key, "give 'deg' (the deflection) or 'trim_offset_deg' (from the initial trim's), not both"
    elif (message := trim_offset_error(f.trim_offset_deg, params)) is not None:
        yield key, message


def _trim_offset_travel_errors(s: Scenario, elevator_rad: float, params: ModelParams):
    """A trim offset that puts the assumed model's trim elevator at the initial condition,
    ``elevator_rad``, outside the travel. The plant's own trim is checked again once it is
    trimmed (``fdm_bridge.flight.failure_schedule.resolve_trim_offsets``): JSBSim's differs."""
    for i, f in enumerate(s.fault):
        if f.trim_offset_deg is not None:
            message = FAILURES[f.kind].trim_offset_value_error(math.degrees(elevator_rad), f.trim_offset_deg, params)
            if message is not None:
                yield (f"fault[{i}].trim_offset_deg",
                       f"the assumed model's trim elevator at the initial condition, {message}")


@functools.lru_cache(maxsize=256)
def _speed_range_fps(h_ft: float, params: ModelParams) -> tuple[float, float]:
    """Clean stall speed and maximum level speed at ``h_ft`` (cached: a campaign validates
    thousands of runs, mostly at a few altitudes)."""
    return float(stall_speed_fps(h_ft, params)), max_level_speed_fps(h_ft, params)


def _envelope_errors(s: Scenario, params: ModelParams):
    h0, aircraft = s.initial.h_ft, s.plant.aircraft
    v_stall, v_max = _speed_range_fps(h0, params)
    if not math.isfinite(v_max):
        yield "initial.h_ft", (f"{h0} ft is above the absolute ceiling of the {aircraft}'s assumed model "
                               f"(no level flight)")
        return
    allowed = (f"allowed {v_stall:.1f}..{v_max:.1f} ft/s (the {aircraft}'s clean stall to maximum level speed "
               f"at {h0:g} ft)")
    if not v_stall <= s.initial.V_fps <= v_max:
        yield "initial.V_fps", f"{s.initial.V_fps} ft/s is outside the envelope; {allowed}"
    times = s.step_times_s()
    ref = s.reference()
    V_cmd = ref.channel("V_fps", times)
    outside = np.flatnonzero((V_cmd < v_stall) | (V_cmd > v_max))
    if outside.size:  # named by the speed command in force when the commanded speed first leaves the envelope
        k = outside[0]
        started = [i for i, c in enumerate(s.command) if c.channel == "V_fps" and c.t_s <= times[k]]
        key = started[-1] if started else next(i for i, c in enumerate(s.command) if c.channel == "V_fps")
        yield f"command[{key}].delta", (f"commanded speed reaches {V_cmd[k]:.6g} ft/s at t = {times[k]:g} s; "
                                        f"{allowed}")
    gamma_cmd = ref.channel("gamma_deg", times)
    if np.max(np.abs(gamma_cmd)) > GAMMA_LIMIT_DEG:
        key = "initial.gamma_deg" if abs(s.initial.gamma_deg) > GAMMA_LIMIT_DEG else next(
            f"command[{i}].delta" for i, c in enumerate(s.command) if c.channel == "gamma_deg")
        yield key, f"commanded flight-path angle reaches {np.max(np.abs(gamma_cmd)):.1f} deg; allowed |gamma| <= {GAMMA_LIMIT_DEG:g} deg"
        return
    yield from _trim_errors(s, params, aircraft)


def _trims(V_fps: float, h_ft: float, gamma_deg: float, params: ModelParams) -> bool:
    try:
        trim(V_fps, h_ft, params, math.radians(gamma_deg))
    except TrimError:
        return False
    return True


def trimmable_gamma_deg(V_fps: float, h_ft: float, params: ModelParams) -> tuple[float, float] | None:
    """The flight-path angles (deg, to 0.1 deg) at which the assumed model trims within its
    controls' limits at this speed and altitude, or None when not even level flight trims.
    The trimmable angles form one interval (throttle rises monotonically with gamma)."""
    if not _trims(V_fps, h_ft, 0.0, params):
        return None
    bounds = []
    for outside in (-GAMMA_LIMIT_DEG, GAMMA_LIMIT_DEG):
        inside = 0.0
        if _trims(V_fps, h_ft, outside, params):
            bounds.append(outside)
            continue
        while abs(outside - inside) > 0.05:  # bisection: inside trims, outside does not
            mid = 0.5 * (inside + outside)
            inside, outside = (mid, outside) if _trims(V_fps, h_ft, mid, params) else (inside, mid)
        bounds.append(inside)
    return bounds[0], bounds[1]


def _slowest_level_trim_fps(V_fps: float, h_ft: float, params: ModelParams) -> float | None:
    """The lowest speed above ``V_fps`` (to 0.1 ft/s) at which level flight trims, if the
    maximum level speed does."""
    inside = max_level_speed_fps(h_ft, params)
    if not (math.isfinite(inside) and _trims(inside, h_ft, 0.0, params)):
        return None
    outside = V_fps
    while inside - outside > 0.05:
        mid = 0.5 * (inside + outside)
        inside, outside = (mid, outside) if _trims(mid, h_ft, 0.0, params) else (inside, mid)
    return inside


def _trim_errors(s: Scenario, params: ModelParams, aircraft: str):
    """The initial condition's trim, then the trim offsets' travel from it."""
    init = s.initial
    try:
        op = trim(init.V_fps, init.h_ft, params, math.radians(init.gamma_deg))
    except TrimError as exc:
        span = trimmable_gamma_deg(init.V_fps, init.h_ft, params)
        if span is not None:
            allowed = f"allowed initial.gamma_deg {span[0]:.1f}..{span[1]:.1f} deg at this speed"
        else:
            slowest = _slowest_level_trim_fps(init.V_fps, init.h_ft, params)
            allowed = "no flight-path angle trims at this speed and altitude; allowed initial.V_fps " + (
                f">= {slowest:.1f} ft/s here" if slowest is not None else "nearer the middle of the envelope")
        key = "initial.gamma_deg" if span is not None else "initial.V_fps"
        yield key, f"the {aircraft} has no trim here ({exc}); {allowed}"
        return
    yield from _trim_offset_travel_errors(s, float(op.u0[IELEVATOR]), params)

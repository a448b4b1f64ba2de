"""Scenario files (interfaces.md, "Scenario file"): TOML, validated, unknown keys rejected.

A scenario is an initial trimmed condition, any number of commands (``fdm_bridge.flight.commands``)
and any number of failures (``controller.assumed.failures``), each at its own time. Every error is a
:class:`ScenarioError` whose message is one line naming the file, the key (``fault[1].scale``)
and what is allowed.

Rules beyond the types (decisions written down here):

* times (``t_s``) are >= 0 and **before** ``duration_s``: an event at or after the end could
  never act, so it is taken for a mistake;
* the commanded speed, trim speed plus the sum of the speed commands at every control step,
  stays between the clean stall speed (eq 72) and the maximum level speed of the assumed
  model at the initial altitude (``controller.assumed.envelope``), and so does the initial speed;
* the commanded flight-path angle stays within the loop's envelope limit
  (``fdm_bridge.flight.limits.GAMMA_LIMIT_DEG``);
* fault values obey the catalogue (``FailureKind.value_error``: ``scale >= 0``, ``cl_alpha``
  needs ``0 < scale <= 2``, ``alpha_stall`` needs ``deg > 0``, ``elevator_stuck`` takes ``deg``
  within the elevator travel or nothing); each fault carries only its kind's key;
* bounds that keep a file's cost finite: ``duration_s`` at most ``MAX_DURATION_S``, at most
  ``MAX_ITEMS`` commands and as many faults, a ``name`` of at most ``MAX_NAME_LENGTH``
  characters (it names a folder);
* a sine's ``period_s`` is at least ``MIN_SINE_STEPS`` control steps (a shorter one is
  aliased by the 20 Hz loop: a period of two steps samples zero), and a ramp's or doublet's
  ``duration_s`` at least one control step;
* the initial condition is a trim of the assumed model within the controls' limits (throttle
  0..1, elevator travel, alpha below the stall); if not, the error gives the flight-path
  angles this aircraft can trim at that speed and altitude;
* no number is subnormal (nonzero and closer to 0 than 2.2e-308: it would underflow);
* a fault kind acts at most once at a given time (two would leave the order undefined);
* ``[plant] turbulence`` is ``none``, ``light``, ``moderate`` or ``severe``
  (MIL-F-8785C, ``fdm_bridge.plants.turbulence``) and ``[plant] seed`` (an integer >= 0, default
  0) seeds it: the same seed flies the same gusts.
"""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from controller.assumed.atmosphere import TROPOPAUSE_FT
from controller.assumed.envelope import max_level_speed_fps, stall_speed_fps
from controller.assumed.failures import FAILURES
from controller.assumed.params import ModelParams, load_params
from controller.assumed.trim import trim
from controller.errors import ParameterError, TrimError
from controller.laws.registry import LAW_NAMES
from controller.online.dhp import DHPConfig
from fdm_bridge.flight.commands import CHANNELS, SHAPES, ReferenceGenerator
from fdm_bridge.flight.limits import GAMMA_LIMIT_DEG
from fdm_bridge.flight.tomlio import pydantic_message, read_toml
from fdm_bridge.plants.factory import PLANT_KINDS
from fdm_bridge.plants.plant import CONTROL_DT_S
from fdm_bridge.plants.turbulence import TURBULENCE_NAMES

_NAME_PATTERN = r"^[a-z0-9-]+$"
MAX_NAME_LENGTH = 64
MAX_DURATION_S = 3600.0  # an hour of flight: 72,000 control steps
MAX_ITEMS = 100  # commands, and faults, per scenario
MIN_SINE_STEPS = 4  # control steps per sine period


class ScenarioError(ParameterError):
    """A scenario file that cannot be read or is invalid (a ``ValueError``)."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

    @field_validator("*")
    @classmethod
    def _not_subnormal(cls, v):
        """A number closer to 0 than the smallest normal double (a subnormal) underflows in
        the first product the loop forms with it: it is refused."""
        if isinstance(v, float) and v != 0.0 and abs(v) < sys.float_info.min:
            raise ValueError(f"{v!r} is closer to 0 than {sys.float_info.min:.4g}; allowed: 0 or a number of "
                             f"larger magnitude")
        return v


Time = Annotated[float, Field(ge=0.0)]
Positive = Annotated[float, Field(gt=0.0)]


class Initial(_Strict):
    """Trimmed, wings-level initial condition."""

    V_fps: Positive
    h_ft: Annotated[float, Field(ge=0.0, le=TROPOPAUSE_FT)]  # the atmosphere model's range
    gamma_deg: float = 0.0


class PlantSection(_Strict):
    """Which plant flies the scenario (``--plant`` overrides)."""

    kind: Literal[PLANT_KINDS] = "jsbsim"
    turbulence: Literal[TURBULENCE_NAMES] = "none"
    seed: Annotated[int, Field(ge=0, lt=2**31)] = 0


def _one_of(value: str, allowed, what: str) -> str:
    """``value`` if it is one of ``allowed``; else the schema's one-line error."""
    if value not in allowed:
        raise ValueError(f"unknown {what} '{value}'; allowed: {', '.join(allowed)}")
    return value


class DHPSettings(_Strict):
    """Optional settings of the adaptive law's online phase (``controller.online.dhp.DHPConfig``);
    any key left out keeps its documented default."""

    action_step_init: float | None = Field(default=None, gt=0)
    action_step_min: float | None = Field(default=None, gt=0)
    action_step_max: float | None = Field(default=None, gt=0)
    critic_step_init: float | None = Field(default=None, gt=0)
    critic_step_min: float | None = Field(default=None, gt=0)
    critic_step_max: float | None = Field(default=None, gt=0)
    bound: float | None = Field(default=None, gt=0)
    newton_iterations: int | None = Field(default=None, ge=0, le=50)
    target_tolerance: float | None = Field(default=None, ge=0)

    @model_validator(mode="after")
    def _consistent(self):
        self.config()  # raises ValueError (min <= init <= max) for an inconsistent set
        return self

    def config(self) -> DHPConfig:
        """The DHPConfig with these settings over the defaults."""
        return DHPConfig(**{k: v for k, v in self.model_dump().items() if v is not None})


class LawSection(_Strict):
    """Which law flies the scenario (``--law`` overrides), and the adaptive law's settings."""

    kind: str
    dhp: DHPSettings | None = None

    @field_validator("kind")
    @classmethod
    def _known_law(cls, v: str) -> str:
        return _one_of(v, LAW_NAMES, "law")


class Command(_Strict):
    """One pilot command; adds its profile to the trim value of its channel."""

    channel: Literal[CHANNELS]
    shape: Literal[SHAPES]
    t_s: Time = 0.0
    delta: float
    duration_s: Positive | None = None
    period_s: Positive | None = None


class Fault(_Strict):
    """One failure of the catalogue, acting from ``t_s`` to the end of the run."""

    t_s: Time = 0.0
    kind: str
    scale: float | None = None
    deg: float | None = None

    @field_validator("kind")
    @classmethod
    def _known_fault(cls, v: str) -> str:
        return _one_of(v, FAILURES, "fault kind")

    @property
    def value(self) -> float | None:
        """The fault's value in the catalogue's unit (scale, or deg)."""
        return self.scale if FAILURES[self.kind].unit == "scale" else self.deg


class Scenario(_Strict):
    """A validated scenario file."""

    name: Annotated[str, Field(pattern=_NAME_PATTERN, max_length=MAX_NAME_LENGTH)]
    description: str = ""
    duration_s: Annotated[float, Field(gt=0.0, le=MAX_DURATION_S)]
    initial: Initial
    plant: PlantSection = PlantSection()
    law: LawSection | None = None
    command: Annotated[list[Command], Field(max_length=MAX_ITEMS)] = []
    fault: Annotated[list[Fault], Field(max_length=MAX_ITEMS)] = []

    def reference(self) -> ReferenceGenerator:
        """The command generator ``t -> yc = [V_fps, gamma_rad]``."""
        return ReferenceGenerator(self.initial.V_fps, self.initial.gamma_deg, self.command)

    def step_times_s(self, dt_s: float = CONTROL_DT_S) -> np.ndarray:
        """Times of the logged control steps, ``0, dt, ..., duration_s``."""
        return np.arange(self.n_steps(dt_s) + 1) * dt_s

    def n_steps(self, dt_s: float = CONTROL_DT_S) -> int:
        """Number of control steps of the run (the duration rounded to whole steps)."""
        return max(1, round(self.duration_s / dt_s))


_SECTIONS: dict[tuple, type[BaseModel]] = {
    (): Scenario,
    ("initial",): Initial,
    ("plant",): PlantSection,
    ("law",): LawSection,
    ("law", "dhp"): DHPSettings,
    ("command", "#"): Command,
    ("fault", "#"): Fault,
}


def _allowed_keys(parent_loc) -> str:
    model = _SECTIONS.get(tuple("#" if isinstance(p, int) else p for p in parent_loc))
    return ", ".join(model.model_fields) if model is not None else "none"


def _semantic_errors(s: Scenario, params: ModelParams):
    """Cross-field rules of the module docstring, as ``(key, message)`` pairs."""
    for section, items in (("command", s.command), ("fault", s.fault)):
        for i, item in enumerate(items):
            if item.t_s >= s.duration_s:
                yield f"{section}[{i}].t_s", f"{item.t_s} s must be before duration_s = {s.duration_s} s"
    for i, c in enumerate(s.command):
        needs = {"ramp": "duration_s", "doublet": "duration_s", "sine": "period_s"}.get(c.shape)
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
        message = fk.value_error(f.value, params)
        if message is not None:
            yield f"fault[{i}].{fk.unit}", message
    yield from _envelope_errors(s, params)


@functools.lru_cache(maxsize=256)
def _speed_range_fps(h_ft: float, params: ModelParams) -> tuple[float, float]:
    """Clean stall speed and maximum level speed at ``h_ft`` (cached: a campaign validates
    thousands of runs, mostly at a few altitudes)."""
    return float(stall_speed_fps(h_ft, params)), max_level_speed_fps(h_ft, params)


def _envelope_errors(s: Scenario, params: ModelParams):
    h0 = s.initial.h_ft
    v_stall, v_max = _speed_range_fps(h0, params)
    if not math.isfinite(v_max):
        yield "initial.h_ft", f"{h0} ft is above the assumed model's absolute ceiling (no level flight)"
        return
    allowed = f"allowed {v_stall:.1f}..{v_max:.1f} ft/s (clean stall to maximum level speed at {h0:g} ft)"
    if not v_stall <= s.initial.V_fps <= v_max:
        yield "initial.V_fps", f"{s.initial.V_fps} ft/s is outside the envelope; {allowed}"
    times = s.step_times_s()
    ref = s.reference()
    V_cmd = ref.channel("V_fps", times)
    for i, c in enumerate(s.command):
        if c.channel == "V_fps" and (V_cmd.min() < v_stall or V_cmd.max() > v_max):
            yield f"command[{i}].delta", (f"commanded speed reaches {V_cmd.min() if V_cmd.min() < v_stall else V_cmd.max():.1f}"
                                          f" ft/s; {allowed}")
            break
    gamma_cmd = ref.channel("gamma_deg", times)
    if np.max(np.abs(gamma_cmd)) > GAMMA_LIMIT_DEG:
        key = "initial.gamma_deg" if abs(s.initial.gamma_deg) > GAMMA_LIMIT_DEG else next(
            f"command[{i}].delta" for i, c in enumerate(s.command) if c.channel == "gamma_deg")
        yield key, f"commanded flight-path angle reaches {np.max(np.abs(gamma_cmd)):.1f} deg; allowed |gamma| <= {GAMMA_LIMIT_DEG:g} deg"
        return
    yield from _trim_errors(s.initial, params)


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


def _trim_errors(init: Initial, params: ModelParams):
    try:
        trim(init.V_fps, init.h_ft, params, math.radians(init.gamma_deg))
    except TrimError as exc:
        span = trimmable_gamma_deg(init.V_fps, init.h_ft, params)
        if span is not None:
            allowed = f"allowed initial.gamma_deg {span[0]:.1f}..{span[1]:.1f} deg at this speed"
        else:
            slowest = _slowest_level_trim_fps(init.V_fps, init.h_ft, params)
            allowed = "no flight-path angle trims at this speed and altitude; allowed initial.V_fps " + (
                f">= {slowest:.1f} ft/s here" if slowest is not None else "nearer the middle of the envelope")
        key = "initial.gamma_deg" if span is not None else "initial.V_fps"
        yield key, f"the aircraft has no trim here ({exc}); {allowed}"


def parse_scenario(data: dict, source: str, params: ModelParams | None = None) -> Scenario:
    """Validate a scenario given as a dict (the parsed TOML); ``source`` names it in errors.

    Raises
    ------
    ScenarioError
        One line: ``<source>: '<key>': <what is wrong and what is allowed>``.
    """
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        key, msg = pydantic_message(exc.errors()[0], _allowed_keys)
        raise ScenarioError(f"{source}: '{key}': {msg}") from None
    for key, msg in _semantic_errors(scenario, params if params is not None else load_params()):
        raise ScenarioError(f"{source}: '{key}': {msg}")
    return scenario


def load_scenario(path: str | Path, params: ModelParams | None = None) -> Scenario:
    """Read and validate a scenario file.

    Parameters
    ----------
    path : path-like
        The TOML file.
    params : ModelParams, optional
        Assumed model for the envelope checks; default the shipped Bonanza.

    Raises
    ------
    ScenarioError
        When the file is missing, not TOML, or invalid (one line naming file and key).
    """
    path = Path(path)
    data = read_toml(path, ScenarioError, "scenario")
    return parse_scenario(data, str(path), params)

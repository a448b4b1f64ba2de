"""The scenario file's schema: the pydantic models of its sections, typed and bounded.

Each model refuses unknown keys, non-finite and subnormal numbers, and values outside the
bounds of the rules in ``fdm_bridge.flight.scenario`` that a single field can check (a
``name`` of at most ``MAX_NAME_LENGTH`` characters, ``duration_s`` from one control step to ``MAX_DURATION_S``,
at most ``MAX_ITEMS`` commands and as many faults, known law, fault, plant and turbulence
names). The rules across fields are ``fdm_bridge.flight.scenario_checks``.
"""

from __future__ import annotations

import sys
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from controller.assumed.atmosphere import TROPOPAUSE_FT
from controller.assumed.failures import FAILURES
from controller.assumed.params import (
    DEFAULT_AIRCRAFT,
    missing_model_note,
    shipped_aircraft,
)
from controller.design.config import LONGEST_FLIGHT_S
from controller.laws.registry import LAW_NAMES
from controller.online.dhp import DHPConfig
from controller.online.idhp import IDHPConfig
from fdm_bridge.flight.commands import CHANNELS, SHAPES, ReferenceGenerator
from fdm_bridge.flight.limits import GROUND_FT
from fdm_bridge.plants.factory import PLANT_KINDS
from fdm_bridge.plants.plant import CONTROL_DT_S
from fdm_bridge.plants.turbulence import TURBULENCE_NAMES

_NAME_PATTERN = r"^[a-z0-9-]+$"
MAX_NAME_LENGTH = 64
MAX_DURATION_S = LONGEST_FLIGHT_S  # an hour of flight: 72,000 control steps
MAX_ITEMS = 100  # commands, and faults, per scenario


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
    h_ft: Annotated[float, Field(le=TROPOPAUSE_FT)]  # the atmosphere model's range
    gamma_deg: float = 0.0

    @field_validator("h_ft")
    @classmethod
    def _above_the_ground(cls, v: float) -> float:
        if v <= GROUND_FT:  # the stop rules' ground: the first step's sink would end the flight
            raise ValueError(f"the flight would start on the ground (at {GROUND_FT:g} ft) or below it; allowed: above "
                             f"{GROUND_FT:g} ft, got {v}")
        return v


def _one_of(value: str, allowed, what: str, note: str = "") -> str:
    """``value`` if it is one of ``allowed``; else the schema's one-line error (``note`` after the value)."""
    if value not in allowed:
        raise ValueError(f"unknown {what} '{value}'{note}; allowed: {', '.join(allowed)}")
    return value


class PlantSection(_Strict):
    """Which plant flies the scenario (``--plant`` overrides the kind, ``--aircraft`` the
    aircraft: a folder of ``aircraft/``, the JSBSim aircraft flown and, on the ``model`` plant,
    the assumed model integrated)."""

    kind: Literal[PLANT_KINDS] = "jsbsim"
    aircraft: str = DEFAULT_AIRCRAFT
    turbulence: Literal[TURBULENCE_NAMES] = "none"
    seed: Annotated[int, Field(ge=0, lt=2**31)] = 0

    @field_validator("aircraft")
    @classmethod
    def _known_aircraft(cls, v: str) -> str:
        return _one_of(v, shipped_aircraft(), "aircraft", missing_model_note(v))


class DHPSettings(_Strict):
    """Optional settings of the adaptive law's online phase (``controller.online.dhp.DHPConfig``);
    any key left out keeps its documented default."""

    # the Rprop steps and the bound are fractions of each weight's initial magnitude: at most 1
    action_step_init: float | None = Field(default=None, gt=0, le=1)
    action_step_min: float | None = Field(default=None, gt=0, le=1)
    action_step_max: float | None = Field(default=None, gt=0, le=1)
    critic_step_init: float | None = Field(default=None, gt=0, le=1)
    critic_step_min: float | None = Field(default=None, gt=0, le=1)
    critic_step_max: float | None = Field(default=None, gt=0, le=1)
    bound: float | None = Field(default=None, gt=0, le=1)
    newton_iterations: int | None = Field(default=None, ge=0, le=50)
    target_tolerance: float | None = Field(default=None, ge=0)

    @model_validator(mode="after")
    def _consistent(self):
        self.config()  # raises ValueError (min <= init <= max) for an inconsistent set
        return self

    def config(self) -> DHPConfig:
        """The DHPConfig with these settings over the defaults."""
        return DHPConfig(**{k: v for k, v in self.model_dump().items() if v is not None})


class IDHPSettings(_Strict):
    """Optional settings of the ``idhp`` law (``controller.online.idhp.IDHPConfig``); any key
    left out keeps its documented default; learning rates may be 0 (that network not updated)."""

    forgetting: float | None = Field(default=None, gt=0, le=1)
    prior_std: float | None = Field(default=None, gt=0)
    model_bound: float | None = Field(default=None, gt=0)
    action_step_init: float | None = Field(default=None, ge=0, le=1)  # fractions of each weight, as in DHPSettings
    action_step_min: float | None = Field(default=None, ge=0, le=1)
    action_step_max: float | None = Field(default=None, ge=0, le=1)
    critic_step_init: float | None = Field(default=None, ge=0, le=1)
    critic_step_min: float | None = Field(default=None, ge=0, le=1)
    critic_step_max: float | None = Field(default=None, ge=0, le=1)
    bound: float | None = Field(default=None, gt=0, le=1)
    newton_iterations: int | None = Field(default=None, ge=0, le=50)
    target_tolerance: float | None = Field(default=None, ge=0)

    @model_validator(mode="after")
    def _consistent(self):
        self.config()  # raises ValueError for an inconsistent set
        return self

    def config(self) -> IDHPConfig:
        """The IDHPConfig with these settings over the defaults."""
        return IDHPConfig(**{k: v for k, v in self.model_dump().items() if v is not None})


class LawSection(_Strict):
    """Which law flies the scenario (``--law`` overrides), the aircraft whose assumed model
    the laws are designed on (``--design-aircraft`` overrides; default the plant's aircraft:
    another one is the model-mismatch experiment), and the learning laws' settings."""

    kind: str | None = None
    design_aircraft: str | None = None
    dhp: DHPSettings | None = None
    idhp: IDHPSettings | None = None

    @field_validator("kind")
    @classmethod
    def _known_law(cls, v: str | None) -> str | None:
        return v if v is None else _one_of(v, LAW_NAMES, "law")

    @field_validator("design_aircraft")
    @classmethod
    def _known_aircraft(cls, v: str | None) -> str | None:
        return v if v is None else _one_of(v, shipped_aircraft(), "aircraft", missing_model_note(v))


#: What the cost scores the flight against (``[cost] command``): the pilot's command, or the
#: command every PI law is given, the pilot's shaped by the design's rate limits
#: (``controller.laws.shaping``).
COST_COMMANDS = ("pilot", "shaped")


class CostSection(_Strict):
    """The yardstick's command (``controller.online.cost``): ``"pilot"`` (default) charges the
    lag of the shaped command behind a faster pilot's command, and its integral at every later
    step, to every law alike; ``"shaped"`` scores each law against the command it is given."""

    command: Literal[COST_COMMANDS] = "pilot"


class Command(_Strict):
    """One pilot command; adds its profile to the trim value of its channel."""

    channel: Literal[CHANNELS]
    shape: Literal[SHAPES]
    t_s: Time = 0.0
    delta: float
    duration_s: Positive | None = None
    period_s: Positive | None = None


class Fault(_Strict):
    """One failure of the catalogue, acting from ``t_s`` to the end of the run; a kind that
    takes one (``FailureKind.trim_offset``) may give ``trim_offset_deg`` instead of ``deg``,
    made a ``deg`` once the plant is trimmed (``fdm_bridge.flight.failure_schedule``)."""

    t_s: Time = 0.0
    kind: str
    scale: float | None = None
    deg: float | None = None
    trim_offset_deg: float | None = None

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
    duration_s: Annotated[float, Field(ge=CONTROL_DT_S, le=MAX_DURATION_S)]  # at least one control step
    initial: Initial
    plant: PlantSection = PlantSection()
    law: LawSection | None = None
    cost: CostSection = CostSection()
    command: Annotated[list[Command], Field(max_length=MAX_ITEMS)] = []
    fault: Annotated[list[Fault], Field(max_length=MAX_ITEMS)] = []

    @property
    def design_aircraft(self) -> str:
        """The aircraft the laws are designed on: ``[law] design_aircraft``, else the plant's."""
        chosen = self.law.design_aircraft if self.law is not None else None
        return chosen or self.plant.aircraft

    def with_aircraft(self, aircraft: str | None = None, design_aircraft: str | None = None) -> Scenario:
        """This scenario with the plant's aircraft and the design aircraft replaced (``None``:
        kept), validated like the file's keys (``--aircraft``, ``--design-aircraft``)."""
        data = self.model_dump()
        if aircraft is not None:
            data["plant"]["aircraft"] = aircraft
        if design_aircraft is not None:
            data["law"] = {**(data["law"] or {}), "design_aircraft": design_aircraft}
        return Scenario.model_validate(data)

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
    ("law", "idhp"): IDHPSettings,
    ("cost",): CostSection,
    ("command", "#"): Command,
    ("fault", "#"): Fault,
}


def allowed_keys(parent_loc) -> str:
    """The keys of the section at pydantic location ``parent_loc`` (for an unknown key's message)."""
    model = _SECTIONS.get(tuple("#" if isinstance(p, int) else p for p in parent_loc))
    return ", ".join(model.model_fields) if model is not None else "none"

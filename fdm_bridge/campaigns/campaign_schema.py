"""The campaign file's schema (``fdm_bridge.campaigns.campaign_file`` describes the file): the
pydantic models of its top level (``CampaignFile``) and of a varied quantity (``Vary``, which
also draws its values), the keys that can vary and the bounds ``MAX_RUNS`` and ``MAX_VARY``.
"""

from __future__ import annotations

import math
import re
import sys
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from controller.assumed.failures import FAILURES
from controller.assumed.params import shipped_aircraft
from controller.laws.registry import LAW_NAMES
from fdm_bridge.flight.commands import CHANNELS, SHAPES
from fdm_bridge.flight.scenario_schema import MAX_NAME_LENGTH
from fdm_bridge.plants.factory import PLANT_KINDS
from fdm_bridge.plants.turbulence import TURBULENCE_NAMES

DISTRIBUTIONS = ("uniform", "normal", "choice", "grid")
_MAX_REDRAWS = 1000
MAX_RUNS = 10_000
MAX_VARY = 20

SECTION_KEY = re.compile(r"^(initial|plant)\.(\w+)$", re.ASCII)
ITEM_KEY = re.compile(r"^(command|fault)\[(0|[1-9]\d*)\]\.(\w+)$", re.ASCII)  # one spelling per index
_PADDED_INDEX = re.compile(r"^(command|fault)\[0\d", re.ASCII)
#: A fault's value keys: each kind takes its unit's, a stuck elevator also ``trim_offset_deg``.
FAULT_VALUES = ("scale", "deg", "trim_offset_deg")
_NUMERIC_LEAVES = {"initial": ("V_fps", "h_ft", "gamma_deg"), "command": ("delta", "t_s", "duration_s", "period_s"),
                   "fault": (*FAULT_VALUES, "t_s")}
#: A varied fault kind ``none`` removes that fault from the run (singles and pairs in one campaign).
NO_FAULT = "none"
#: Keys that take names (or integers): a choice or a grid only, and what each allows.
_TEXT_LEAVES = {"plant.turbulence": lambda: TURBULENCE_NAMES, "plant.aircraft": shipped_aircraft,
                "plant.seed": None, "command.shape": lambda: SHAPES, "command.channel": lambda: CHANNELS,
                "fault.kind": lambda: (*FAILURES, NO_FAULT)}
ALLOWED_KEYS = ("initial.V_fps", "initial.h_ft", "initial.gamma_deg", "command[i].delta", "command[i].t_s",
                "command[i].duration_s", "command[i].period_s", "command[i].shape", "command[i].channel",
                "fault[i].scale", "fault[i].deg", "fault[i].trim_offset_deg", "fault[i].t_s", "fault[i].kind",
                "plant.turbulence", "plant.seed", "plant.aircraft")


def _leaf(key: str) -> str:
    """``command[2].shape`` -> ``command.shape``; section keys unchanged."""
    item = ITEM_KEY.match(key)
    return f"{item[1]}.{item[3]}" if item is not None else key


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class Vary(_Strict):
    """One quantity that changes from run to run, and how."""

    key: str
    distribution: Literal[DISTRIBUTIONS]
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: Annotated[float, Field(gt=0)] | None = None
    n: Annotated[int, Field(ge=1, le=MAX_RUNS)] | None = None
    values: Annotated[list[float | int | str], Field(min_length=1, max_length=MAX_RUNS)] | None = None

    @field_validator("key")
    @classmethod
    def _known_key(cls, v: str) -> str:
        section = SECTION_KEY.match(v)
        item = ITEM_KEY.match(v)
        ok = section is not None and section[2] in _NUMERIC_LEAVES.get(section[1], ())
        ok = ok or (item is not None and item[3] in _NUMERIC_LEAVES[item[1]]) or _leaf(v) in _TEXT_LEAVES
        if _PADDED_INDEX.match(v):  # fault[00] would vary fault[0] under a second name
            raise ValueError(f"'{v}': an index with a leading zero; allowed: the index written as 0, 1, 2, ...")
        if not ok:
            raise ValueError(f"'{v}' cannot vary; allowed: {', '.join(ALLOWED_KEYS)}")
        return v

    @model_validator(mode="after")
    def _parameters_of_the_distribution(self):
        d = self.distribution
        needs = {"uniform": ("low", "high"), "normal": ("mean", "std"), "choice": ("values",)}.get(d)
        if d == "grid":
            needs = ("values",) if self.values is not None else ("low", "high", "n")
        optional = ("low", "high") if d == "normal" else ()
        for name in ("low", "high", "mean", "std", "n", "values"):
            given = getattr(self, name) is not None
            if name in needs and not given:
                raise ValueError(f"distribution '{d}' needs '{name}'")
            if given and name not in needs and name not in optional:
                raise ValueError(f"distribution '{d}' takes {', '.join(needs + optional)}, not '{name}'")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"needs low < high, got low = {self.low}, high = {self.high}")
        if self.low is not None and self.high is not None and not math.isfinite(self.high - self.low):
            raise ValueError(f"needs a range high - low that is a finite number, got low = {self.low}, "
                             f"high = {self.high}")
        if self.is_text and (d in ("uniform", "normal") or self.values is None):
            raise ValueError(f"'{self.key}' takes a choice or a grid of values, not '{d}'")
        if self.values is not None:
            names = _TEXT_LEAVES.get(_leaf(self.key))
            names = names() if names is not None else None
            want = str if names is not None else (int if self.key == "plant.seed" else (int, float))
            bad = [v for v in self.values if not isinstance(v, want) or isinstance(v, bool)]
            if names is not None:
                bad += [v for v in self.values if isinstance(v, str) and v not in names]
            elif want != int:  # a TOML integer has no size limit; a float does
                bad += [v for v in self.values if isinstance(v, int) and abs(v) > sys.float_info.max]
            if bad:
                allowed = ", ".join(names) if names is not None else (
                    "integers" if self.key == "plant.seed" else f"numbers within +-{sys.float_info.max:.4g}")
                shown = repr(bad[0]) if len(repr(bad[0])) <= 60 else repr(bad[0])[:57] + "..."
                raise ValueError(f"value {shown} is not allowed for '{self.key}'; allowed: {allowed}")
        return self

    @property
    def is_text(self) -> bool:
        """Whether the quantity takes names or integers rather than real numbers."""
        return _leaf(self.key) in _TEXT_LEAVES

    def _typed(self, value):
        return value if self.is_text else float(value)

    def grid_values(self) -> list:
        """The grid's values, in order."""
        if self.values is not None:
            return [self._typed(v) for v in self.values]
        return [float(v) for v in np.linspace(self.low, self.high, self.n)]

    def draw(self, rng: np.random.Generator, runs: int) -> list:
        """``runs`` random values (not for grids)."""
        if self.distribution == "uniform":
            return [float(v) for v in rng.uniform(self.low, self.high, runs)]
        if self.distribution == "choice":
            return [self._typed(self.values[i]) for i in rng.integers(0, len(self.values), runs)]
        values = rng.normal(self.mean, self.std, runs)
        lo = -np.inf if self.low is None else self.low
        hi = np.inf if self.high is None else self.high
        for _ in range(_MAX_REDRAWS):
            outside = (values < lo) | (values > hi)
            if not outside.any():
                return [float(v) for v in values]
            values[outside] = rng.normal(self.mean, self.std, int(outside.sum()))
        raise ValueError(f"'{self.key}': a normal({self.mean}, {self.std}) almost never falls in [{lo}, {hi}]")


class CampaignFile(_Strict):
    """The validated top level of a campaign file."""

    name: Annotated[str, Field(pattern=r"^[a-z0-9-]+$", max_length=MAX_NAME_LENGTH)]
    description: str = ""
    scenario: Annotated[str, Field(min_length=1)]
    laws: Annotated[list[str], Field(min_length=1)]
    plant: Literal[PLANT_KINDS] | None = None
    runs: Annotated[int, Field(ge=1, le=MAX_RUNS)]
    seed: Annotated[int, Field(ge=0, lt=2**63)]
    duration_s: Annotated[float, Field(gt=0)] | None = None
    vary: Annotated[list[Vary], Field(max_length=MAX_VARY)] = []

    @field_validator("scenario")
    @classmethod
    def _a_path(cls, v: str) -> str:
        if "\x00" in v:
            raise ValueError("the base scenario's file name holds a NUL character; allowed: a path relative to "
                             "the campaign file")
        return v

    @field_validator("laws")
    @classmethod
    def _known_laws(cls, v: list[str]) -> list[str]:
        for law in v:
            if law not in LAW_NAMES:
                raise ValueError(f"unknown law '{law}'; allowed: {', '.join(LAW_NAMES)}")
        if len(set(v)) != len(v):
            raise ValueError(f"a law is listed twice: {v}")
        return v

    @field_validator("vary")
    @classmethod
    def _each_key_once(cls, v: list[Vary]) -> list[Vary]:
        keys = [item.key for item in v]
        for key in keys:
            if keys.count(key) > 1:
                raise ValueError(f"'{key}' varies twice; give each key one [[vary]]")
        cells = 1
        for item in v:
            cells *= len(item.grid_values()) if item.distribution == "grid" else 1
            if cells > MAX_RUNS:
                raise ValueError(f"the grids make more than {MAX_RUNS} combinations; allowed at most {MAX_RUNS}")
        return v



def allowed_keys(parent_loc) -> str:
    """The keys of the section at pydantic location ``parent_loc`` (for an unknown key's message)."""
    return ", ".join((CampaignFile if not parent_loc else Vary).model_fields)

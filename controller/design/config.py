"""Design-phase settings (``aircraft/<name>/design.toml``), validated with pydantic."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator

from controller.assumed.atmosphere import TROPOPAUSE_FT
from controller.assumed.params import DEFAULT_AIRCRAFT, aircraft_dir
from controller.errors import ParameterError
from controller.toml_input import allowed_keys, read_toml


class _Strict(BaseModel):
    """Strict types: a number written as a string, or a boolean, is refused, not converted."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


def _as_tuple(value):
    """A TOML array (a list) as the fixed-length tuple the strict field takes."""
    return tuple(value) if isinstance(value, list) else value


Pair = Annotated[tuple[float, float], BeforeValidator(_as_tuple)]
Quad = Annotated[tuple[float, float, float, float], BeforeValidator(_as_tuple)]


#: The most design points along each axis (the thesis's grid is 6 x 6): each point is a trim,
#: a linearisation and an LQR design, so the bound keeps a design phase to minutes.
MAX_GRID = 50


class GridConfig(_Strict):
    altitudes_ft: list[float] = Field(min_length=2, max_length=MAX_GRID)
    speeds_per_altitude: int = Field(ge=2, le=MAX_GRID)
    upper_margin_fps: float = Field(ge=0.0)
    extra_points: list[Pair] = Field(default=[], max_length=MAX_GRID)
    #: The lower edge at least this multiple of the stall speed (envelope.design_grid); none: the thesis's
    stall_margin: float | None = Field(default=None, gt=1.0, le=2.0)

    @field_validator("altitudes_ft")
    @classmethod
    def _increasing(cls, v):
        if any(b <= a for a, b in zip(v, v[1:])) or v[0] < 0 or v[-1] > TROPOPAUSE_FT:
            raise ValueError(f"must be >= 0, strictly increasing and at most {TROPOPAUSE_FT:.0f} ft (the "
                             f"tropopause: the atmosphere model's top)")
        return v

    @field_validator("extra_points")
    @classmethod
    def _inside(cls, v):
        if any(not (speed > 0 and 0 <= h <= TROPOPAUSE_FT) for speed, h in v):
            raise ValueError(f"each point [V_fps, h_ft] must have V_fps > 0 and 0 <= h_ft <= {TROPOPAUSE_FT:.0f}")
        return v


class IdealModelConfig(_Strict):
    zeta_phugoid: float = Field(gt=0.0)
    zeta_short_period: float = Field(gt=0.0)


class WeightsConfig(_Strict):
    Qm_diag: Quad
    R0_diag: Pair
    Qxi_diag: Pair

    @field_validator("Qm_diag", "R0_diag", "Qxi_diag")
    @classmethod
    def _positive(cls, v):
        if any(x <= 0 for x in v):
            raise ValueError("every entry must be > 0")
        return v


#: Longest sample time of a discrete design (s): the slowest short period of this class, ~1 rad/s,
#: needs several samples a period (the flown loop's is 0.05 s; 1e6 s overflowed the discretisation).
MAX_LQR_DT_S = 1.0


class LqrConfig(_Strict):
    time: Literal["discrete", "continuous"]
    dt_s: float = Field(gt=0.0, le=MAX_LQR_DT_S)


#: Bounds of the command shaper's rates: 10 g along the path, a loop in 4 s (no aircraft of
#: this class flies either; a larger rate is no shaping at all).
MAX_V_RATE_FPS2 = 322.0
MAX_GAMMA_RATE_DPS = 90.0
#: The longest flight a scenario holds (``fdm_bridge.flight.scenario_schema.MAX_DURATION_S``).
LONGEST_FLIGHT_S = 3600.0
#: The slowest rates: the shaper ramps a step of the command at its rate, so below these a
#: command of 1 ft/s or 1 deg (the thesis's cases give 2-40) is still on its way when the
#: longest flight ends, and the law is never given the pilot's command (at 1e-300 the shaped
#: command never moves at all: its step per control step is lost in the command's rounding).
MIN_V_RATE_FPS2 = 1.0 / LONGEST_FLIGHT_S
MIN_GAMMA_RATE_DPS = 1.0 / LONGEST_FLIGHT_S


class CommandConfig(_Strict):
    """Rate limits of the command shaper (``controller.laws.shaping``)."""

    V_rate_fps2: float = Field(gt=0.0, le=MAX_V_RATE_FPS2)
    gamma_rate_dps: float = Field(gt=0.0, le=MAX_GAMMA_RATE_DPS)

    @field_validator("V_rate_fps2", "gamma_rate_dps")
    @classmethod
    def _arrives(cls, v, info):
        """A rate at which a 1 ft/s (1 deg) command arrives within the longest flight."""
        speed = info.field_name == "V_rate_fps2"
        unit, low = ("ft/s", MIN_V_RATE_FPS2) if speed else ("deg", MIN_GAMMA_RATE_DPS)
        if v < low:
            raise ValueError(f"{v!r} is too slow: a 1 {unit} command would not arrive within the longest flight "
                             f"({LONGEST_FLIGHT_S:g} s); allowed: at least {low:.3g} {'ft/s^2' if speed else 'deg/s'}")
        return v


class DesignConfig(_Strict):
    """All designer's choices of the linear design phase and of the laws built on it."""

    grid: GridConfig
    ideal_model: IdealModelConfig
    weights: WeightsConfig
    lqr: LqrConfig
    command: CommandConfig


def load_design_config(path: str | Path | None = None, aircraft: str = DEFAULT_AIRCRAFT) -> DesignConfig:
    """Load ``design.toml``; raises ParameterError with one line naming file and key."""
    path = Path(path) if path is not None else aircraft_dir(aircraft) / "design.toml"
    data = read_toml(path, ParameterError, "design")
    try:
        return DesignConfig.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(k) for k in err["loc"])
        raise ParameterError(f"{path}: '{key}': {_message(err)}") from None


def _message(err: dict) -> str:
    """A pydantic error's message; an unknown key's names the keys allowed in its table."""
    allowed = allowed_keys(DesignConfig, err["loc"][:-1]) if err["type"] == "extra_forbidden" else None
    return err["msg"] if allowed is None else f"unknown key; {allowed}"

"""The plant adapter of an aircraft: ``aircraft/NAME/plant.toml``, read and validated.

It tells the bridge how to drive that aircraft's JSBSim definition, without any assumed
model: where the definition lives (``acfc``: ``aircraft/NAME/NAME.xml`` with its
``Engines/``; ``jsbsim``: the jsbsim package's own aircraft, found at run time through
``jsbsim.get_default_root_dir()``), the throttle and what it means, the mixture, the
propeller (governor set speed, advance lever or fixed pitch), the elevator's command
scaling and travel on each side, the angle-of-attack limits of the trim and the stall angle,
and how the failures of ``controller.assumed.failures`` act (``aircraft_xml``: the
definition multiplies the ``fault/*`` properties itself; ``wrapper``: the bridge generates a
wrapper aircraft adding them, ``fdm_bridge.plants.stock_wrapper``, from the stock
coefficient functions named here).

Throttle meaning (``[throttle] meaning``): ``power_fraction``, the assumed model's (README
"Units"): the fraction of the full-throttle shaft power at the current altitude, mapped to
JSBSim's lever (the manifold pressure) by a table measured on the aircraft's own engine and
propeller, by its FCS (the Bonanza, ``tools/throttle_table.py``) or by the wrapper of a stock
aircraft (``map_*`` keys, ``tools/stock_throttle_table.py``). So the controller's throttle means
the same on every aircraft and on the model plant, and a model derived from the plant needs no
lever-to-power curve (which is far from linear: zero shaft power at 20-45 % lever). ``lever``
passes the command to the engine unchanged, for an aircraft without a measured map.

Errors are one line naming the file, the key and what is allowed (:class:`PlantConfigError`,
exit 2 at the command line).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, ValidationError, model_validator

from controller.assumed.atmosphere import TROPOPAUSE_FT
from controller.assumed.failures import MULTIPLIERS
from controller.assumed.params import aircraft_dir
from controller.errors import ParameterError
from controller.toml_input import allowed_keys, read_toml
from fdm_bridge.errors import PlantConfigError, UnknownAircraftError
from fdm_bridge.plants.lateral_sas import LateralConfig
from fdm_bridge.plants.plant_sections import (
    FlightGearProperty,
    MixtureConfig,
    PropellerConfig,
    Property,
    Section,
)

PLANT_FILE = "plant.toml"
#: The failure multipliers a wrapper builds from the stock coefficient functions (the thrust
#: acts through the thrusters, the stall angle and the stuck elevator have their own rules).
TERM_MULTIPLIERS = tuple(m for m in MULTIPLIERS if m != "thrust_scale")


#: An angle of the elevator or of attack, deg.
Angle = Annotated[float, Field(ge=-90.0, le=90.0)]


class DefinitionConfig(Section):
    """``[jsbsim]``: where the JSBSim definition lives."""

    source: Literal["acfc", "jsbsim"]
    # JSBSim model name (its NAME.xml; a name, never a path: ./c182 would be read from elsewhere); default: the folder's
    model: str | None = Field(default=None, min_length=1, pattern=r"^[A-Za-z0-9][A-Za-z0-9_-]*$")
    reference: str = ""
    flightgear_properties: list[FlightGearProperty] = Field(default_factory=list)  # read by a stock system, never JSBSim's: declared at 0


class ThrottleConfig(Section):
    """``[throttle]``: the property the controller's throttle 0..1 is written to, and its meaning.

    ``power_fraction`` with ``map_*`` keys (a stock aircraft): the wrapper maps the command to
    the lever through the table ``map_levers`` (a row per ``map_commands``, a column per
    ``map_altitudes_ft``, measured by ``tools/stock_throttle_table.py``); without them (an
    ``acfc`` aircraft) the definition's FCS maps it itself. ``override_stock_lever``: where the stock
    definition writes the lever itself (``definition_files.lever_writers``), the wrapper writes it after
    the stock channels (the map's lever, or the command); off, such a definition is refused.
    """

    property: Property = "fcs/throttle-cmd-norm"
    meaning: Literal["power_fraction", "lever"]
    map_altitudes_ft: list[Annotated[float, Field(ge=0.0, le=TROPOPAUSE_FT)]] | None = None
    map_commands: list[float] | None = None
    map_levers: list[list[Annotated[float, Field(ge=0.0, le=1.0)]]] | None = None  # the lever's travel
    override_stock_lever: bool = False
    source: str

    @model_validator(mode="after")
    def _map_shape(self):
        keys = (self.map_altitudes_ft, self.map_commands, self.map_levers)
        if any(k is not None for k in keys):
            if self.meaning != "power_fraction" or any(k is None for k in keys):
                raise ValueError("map_altitudes_ft, map_commands and map_levers go together, with meaning 'power_fraction'")
            if len(self.map_levers) != len(self.map_commands) or any(
                    len(row) != len(self.map_altitudes_ft) for row in self.map_levers):
                raise ValueError("map_levers needs a row per map_commands entry and a column per map_altitudes_ft entry")
            for name, values in (("map_commands", self.map_commands), ("map_altitudes_ft", self.map_altitudes_ft)):
                if len(values) < 2 or any(b <= a for a, b in itertools.pairwise(values)):
                    raise ValueError(f"{name} must be at least two strictly increasing numbers (a JSBSim table's "
                                     f"lookup), got {values}")
            if not (0.0 <= self.map_commands[0] and self.map_commands[-1] <= 1.0):
                raise ValueError(f"map_commands are throttle commands within 0..1, got {self.map_commands}")
            for h_ft, levers in zip(self.map_altitudes_ft, zip(*self.map_levers)):  # more power, more lever
                if any(b < a for a, b in itertools.pairwise(levers)) or levers[-1] <= levers[0]:
                    raise ValueError(f"map_levers at {h_ft:g} ft must rise with the command (never fall, the last "
                                     f"above the first), got {list(levers)}")
        return self

    def has_map(self) -> bool:
        """Whether ``plant.toml`` gives the map (the wrapper writes it)."""
        return self.map_levers is not None


class ElevatorConfig(Section):
    """``[elevator]``: deflection (deg) of a command of -1 (``teu_per_command_deg``, trailing edge up) and +1
    (``ted_per_command_deg``), each side normalised by its own; ``min_deg`` / ``max_deg``: the travel."""

    command_property: Property = "fcs/elevator-cmd-norm"
    teu_per_command_deg: float = Field(gt=0.0, le=90.0)
    ted_per_command_deg: float = Field(gt=0.0, le=90.0)
    min_deg: Angle = Field(lt=0.0)
    max_deg: Angle = Field(gt=0.0)
    source: str

    @model_validator(mode="after")
    def _travel_reachable(self):  # a deflection past a full command's is clipped by JSBSim: another elevator
        for side, limit, reach, per in (("min_deg", -self.min_deg, self.teu_per_command_deg, "teu"),
                                        ("max_deg", self.max_deg, self.ted_per_command_deg, "ted")):
            if limit > reach * (1.0 + 1e-9):
                raise ValueError(f"{side} {getattr(self, side)} is beyond the {reach} deg a full command gives "
                                 f"({per}_per_command_deg); allowed: a travel within the full command's deflections")
        return self


class AlphaConfig(Section):
    """``[alpha]``: the trim's angle-of-attack limits (both written: JSBSim's alpha-min is 0 without
    ``<alphalimits>``) and the stall angle (the trim's upper limit, moved by an ``alpha_stall`` failure)."""

    min_deg: Angle = Field(lt=0.0)
    max_deg: Angle = Field(gt=0.0)
    stall_deg: Angle = Field(gt=0.0)
    source: str

    @model_validator(mode="after")
    def _ordered(self):
        if not self.stall_deg <= self.max_deg:
            raise ValueError(f"stall_deg {self.stall_deg} must be <= max_deg {self.max_deg}")
        return self


#: The stock coefficient functions a multiplier scales: properties, each once (``_complete``).
Terms = Annotated[list[Property], Field(min_length=1)]
MAX_COEFFICIENT = 20.0  # bound of a lift coefficient and a lift slope per radian (an aircraft's: a few units)


class FailureTermsConfig(Section):
    """``[failures]``: ``aircraft_xml`` (the definition defines and uses every ``fault/*``) or
    ``wrapper``: each multiplier scales the stock coefficient functions listed (their sum ``F``
    gains ``(scale - 1) F``); ``cl_alpha`` scales its terms about their value at zero alpha
    (``cl_alpha_zero_CL``, kept); a lowered stall angle takes ``(1 + post_stall_slope_ratio)
    stall_lift_slope_per_rad`` off the lift slope from it to the stock stall."""

    mechanism: Literal["aircraft_xml", "wrapper"]
    elevator_effectiveness: Terms | None = None
    cm_alpha_scale: Terms | None = None
    cm_q_scale: Terms | None = None
    cdk_scale: Terms | None = None
    cl_alpha_scale: Terms | None = None
    cl_alpha_zero_CL: float | None = Field(default=None, ge=-MAX_COEFFICIENT, le=MAX_COEFFICIENT)
    stall_lift_slope_per_rad: float | None = Field(default=None, gt=0.0, le=MAX_COEFFICIENT)
    post_stall_slope_ratio: float | None = Field(default=None, ge=0.0)
    source: str

    @model_validator(mode="after")
    def _complete(self):
        wrapper_keys = (*TERM_MULTIPLIERS, "cl_alpha_zero_CL", "stall_lift_slope_per_rad", "post_stall_slope_ratio")
        given = [k for k in wrapper_keys if getattr(self, k) is not None]
        if self.mechanism == "aircraft_xml" and given:
            raise ValueError(f"mechanism 'aircraft_xml' takes none of {given} (the definition applies the faults)")
        missing = [k for k in wrapper_keys if getattr(self, k) is None]
        if self.mechanism == "wrapper" and missing:
            raise ValueError(f"mechanism 'wrapper' needs {missing}")
        for k in TERM_MULTIPLIERS:
            terms = getattr(self, k) or []
            if len(set(terms)) != len(terms):
                raise ValueError(f"{k}: each coefficient function once (a term listed twice is scaled twice), "
                                 f"got {terms}")
        return self

    def terms(self, multiplier: str) -> list[str]:
        """The stock coefficient functions ``multiplier`` scales (``wrapper`` only)."""
        return list(getattr(self, multiplier))


class PlantConfig(Section):
    """One aircraft's ``plant.toml``; ``name`` and ``path`` are set by :func:`load_plant_config`."""

    name: str
    path: Path
    jsbsim: DefinitionConfig
    throttle: ThrottleConfig
    mixture: MixtureConfig
    propeller: PropellerConfig
    elevator: ElevatorConfig
    alpha: AlphaConfig
    failures: FailureTermsConfig
    lateral: LateralConfig | None = None  # a stock aircraft's lateral SAS (the wrapper adds it)

    @property
    def model(self) -> str:
        """The JSBSim model name (its ``NAME.xml``)."""
        return self.jsbsim.model or self.name


def load_plant_config(name: str) -> PlantConfig:
    """Read and validate ``aircraft/<name>/plant.toml``.

    Raises
    ------
    UnknownAircraftError
        For an unknown aircraft (a ``PlantConfigError``).
    PlantConfigError
        For a missing file, bad TOML or a key missing, unknown or out of
        range: one line naming the file, the key and what is allowed.
    """
    try:
        folder = aircraft_dir(name)
    except ParameterError as exc:
        raise UnknownAircraftError(str(exc)) from None
    path = folder / PLANT_FILE
    if not path.exists():  # a folder or device of that name is read, and refused, as a file (one line naming it)
        raise PlantConfigError(f"aircraft '{name}': no {PLANT_FILE} in {folder} (the plant adapter the JSBSim "
                               "bridge needs: docs/architecture.md, 'a new aircraft')")
    raw = read_toml(path, PlantConfigError, "plant")
    try:
        cfg = PlantConfig(name=name, path=path, **raw)
    except ValidationError as exc:
        raise PlantConfigError(f"{path}: {_first_error(exc)}") from None
    except TypeError as exc:  # a top-level key repeating name/path
        raise PlantConfigError(f"{path}: {exc}") from None
    mechanism = "wrapper" if cfg.jsbsim.source == "jsbsim" else "aircraft_xml"
    if cfg.failures.mechanism != mechanism:  # a stock definition has no fault/*; an acfc one is never wrapped
        raise PlantConfigError(f"{path}: [failures] mechanism '{cfg.failures.mechanism}' with [jsbsim] source "
                               f"'{cfg.jsbsim.source}': {_MECHANISMS[mechanism]}; allowed: mechanism = '{mechanism}'")
    if cfg.lateral is not None and cfg.jsbsim.source != "jsbsim":
        raise PlantConfigError(f"{path}: [lateral]: for a stock aircraft ([jsbsim] source 'jsbsim'); an acfc "
                               f"definition has its own SAS in its FCS; allowed: no [lateral] here")
    return cfg


#: Why each definition source has its failure mechanism (``load_plant_config``).
_MECHANISMS = {"wrapper": "a stock definition never reads the fault/* properties, so the bridge's wrapper adds them "
                          "(with the terms each multiplier scales)",
               "aircraft_xml": "an acfc definition is flown as written, so it applies the fault/* properties itself"}


def _first_error(exc: ValidationError) -> str:
    """The first pydantic error as ``[section] key: message``."""
    err = exc.errors()[0]
    loc = [str(p) for p in err["loc"]]
    where = f"[{loc[0]}] {'.'.join(loc[1:])}".strip() if loc else "(top level)"
    if err["type"] == "missing":
        return f"{where}: missing (the bridge needs it)"
    if err["type"] == "extra_forbidden":
        allowed = allowed_keys(PlantConfig, err["loc"][:-1], _SET_BY_LOADER)
        return f"{where}: unknown key" + (f"; {allowed}" if allowed else "")
    if err["type"] in ("model_type", "model_attributes_type", "dict_type"):
        return f"{where}: must be a table (a [section] of keys), got {repr(err.get('input'))[:60]}"
    if err["type"] == "literal_error":
        return f"{where}: {err['msg']}, got {err.get('input')!r}"
    return f"{where}: {err['msg']}"


#: ``PlantConfig``'s fields that :func:`load_plant_config` sets, never the file.
_SET_BY_LOADER = ("name", "path")

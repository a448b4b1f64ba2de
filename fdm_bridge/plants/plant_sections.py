"""The basic pieces of ``plant.toml`` (``fdm_bridge.plants.plant_config``): the strict section,
the property names, and the sections of the engine, ``[mixture]`` and ``[propeller]``."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

MAX_RPM = 10_000.0  # the highest governor set speed accepted (a piston engine's is 2,000-3,000 rpm)


class Section(BaseModel):
    """A section of ``plant.toml``: no unknown key, no number written as a string or a boolean."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)  # "1.0", true: refused


#: A JSBSim property's name: a path without spaces (``fcs/throttle-cmd-norm``; whether the definition has it
#: is checked when it is loaded), of at most ``PROPERTY_MAX_CHARS`` (JSBSim's stock paths are under 80).
PROPERTY_MAX_CHARS = 200
Property = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_./\[\]-]*$", max_length=PROPERTY_MAX_CHARS)]
FlightGearProperty = Annotated[str, Field(pattern=r"^/[A-Za-z0-9_./\[\]-]+$", max_length=PROPERTY_MAX_CHARS)]


class MixtureConfig(Section):
    """``[mixture]``: ``fcs`` (the aircraft's FCS schedules it: the Bonanza's automatic mixture),
    ``auto`` (the wrapper adds that schedule, ``fcs/mixture-pos-norm = min(1, p / p0)``: an
    equivalence ratio held at the sea-level full-rich value; full rich at altitude is too rich
    for JSBSim's piston engine to run) or ``held`` (``value`` written to ``property`` after
    the engine start, which resets it)."""

    mode: Literal["fcs", "auto", "held"]
    property: Property | None = None
    value: float | None = Field(default=None, ge=0.0, le=1.0)
    source: str

    @model_validator(mode="after")
    def _held_has_a_value(self):
        if (self.mode == "held") != (self.property is not None and self.value is not None):
            raise ValueError("mode 'held' needs 'property' and 'value'; 'fcs' and 'auto' take neither")
        return self


class PropellerConfig(Section):
    """``[propeller]``: ``governor_rpm`` (``property`` holds the governor's set speed in rpm,
    ``value`` optional: the FCS's own), ``advance`` (``property`` the advance lever 0..1,
    governing to minrpm + (maxrpm - minrpm) x lever of the propeller file), or ``fixed_pitch``."""

    mode: Literal["governor_rpm", "advance", "fixed_pitch"]
    property: Property | None = None
    value: float | None = None
    source: str

    @model_validator(mode="after")
    def _property_for_governed(self):
        if self.mode != "fixed_pitch" and self.property is None:
            raise ValueError(f"mode '{self.mode}' needs 'property'")
        if self.mode == "advance" and (self.value is None or not 0.0 <= self.value <= 1.0):
            raise ValueError("mode 'advance' needs 'value' within 0..1 (the advance lever held)")
        if self.mode == "governor_rpm" and self.value is not None and not 0.0 < self.value <= MAX_RPM:
            raise ValueError(f"mode 'governor_rpm' takes a 'value' > 0 and <= {MAX_RPM:g} rpm (the governor's "
                             f"set speed), got {self.value}")
        if self.mode == "fixed_pitch" and (self.property is not None or self.value is not None):
            raise ValueError("mode 'fixed_pitch' takes neither 'property' nor 'value'")
        return self

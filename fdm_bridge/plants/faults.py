"""Fault catalogue (interfaces.md): each kind's JSBSim property, assumed-model parameter and meaning.

The same kind means the same thing on both plants: on JSBSim it sets a property that
``bonanza.xml`` multiplies inside its own aerodynamic functions (or thrust reaction); on the
assumed model it sets the field of ``ModelParams`` of the same meaning. Faults can be applied
at any time and act from the next step on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fdm_bridge.errors import FaultError
from fdm_bridge.plants import properties as jp


@dataclass(frozen=True)
class FaultKind:
    """One failure kind.

    Attributes
    ----------
    kind : str
        Name used in scenario files (``[[fault]] kind``).
    parameter : str
        The scenario key of its value: ``scale`` (a multiplier, >= 0) or ``deg``.
    jsbsim_property : JSBSimProperty
        Property of ``bonanza.xml`` that carries the value (scales as is, angles in its unit).
    model_parameter : str or None
        Field of ``controller.assumed.params.ModelParams`` (None: the plant itself holds the state).
    meaning : str
        What the failure does.
    """

    kind: str
    parameter: str
    jsbsim_property: jp.JSBSimProperty
    model_parameter: str | None
    meaning: str


FAULTS: dict[str, FaultKind] = {
    f.kind: f
    for f in (
        FaultKind("elevator_effectiveness", "scale", jp.FAULT_ELEVATOR_EFFECTIVENESS, "elevator_effectiveness",
                  "CL_de and Cm_de multiplied by scale (thesis case 1: 0.9)"),
        FaultKind("thrust", "scale", jp.FAULT_THRUST_SCALE, "thrust_scale",
                  "available thrust multiplied by scale (thesis case 2: 0.9)"),
        FaultKind("cm_alpha", "scale", jp.FAULT_CM_ALPHA_SCALE, "cm_alpha_scale",
                  "Cm_alpha multiplied by scale (thesis case 3)"),
        FaultKind("cm_q", "scale", jp.FAULT_CM_Q_SCALE, "cm_q_scale", "Cm_q multiplied by scale (thesis case 3)"),
        FaultKind("cdk", "scale", jp.FAULT_CDK_SCALE, "cdk_scale",
                  "induced-drag factor CDk multiplied by scale (thesis: 0.9)"),
        FaultKind("alpha_stall", "deg", jp.FAULT_ALPHA_STALL, "alpha_stall_rad",
                  "the lift curve peaks (stalls) at this angle of attack (thesis case 4: 9 deg)"),
        FaultKind("elevator_stuck", "deg", jp.FAULT_ELEVATOR_STUCK_RAD, None,
                  "elevator frozen at the given deflection, or at its current one when no value is given"),
    )
}


def fault_kind(kind: str) -> FaultKind:
    """Look up a fault kind; raises FaultError naming the allowed kinds."""
    try:
        return FAULTS[kind]
    except KeyError:
        raise FaultError(f"unknown fault kind '{kind}'; allowed: {sorted(FAULTS)}") from None


def validate(kind: str, value: float | None) -> FaultKind:
    """Check a fault value against its kind and return the kind.

    Scales must be finite and >= 0; ``alpha_stall`` needs a finite angle > 0 deg;
    ``elevator_stuck`` takes a finite angle in deg or None (stuck where it is).
    """
    fk = fault_kind(kind)
    if value is None:
        if fk.kind != "elevator_stuck":
            raise FaultError(f"fault '{kind}' needs a value ({fk.parameter})")
        return fk
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FaultError(f"fault '{kind}': {fk.parameter} must be a finite number, got {value!r}")
    if fk.parameter == "scale" and value < 0:
        raise FaultError(f"fault '{kind}': scale must be >= 0, got {value}")
    if fk.kind == "alpha_stall" and value <= 0:
        raise FaultError(f"fault '{kind}': deg must be > 0, got {value}")
    return fk

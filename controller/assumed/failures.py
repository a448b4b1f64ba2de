"""Failure catalogue, controller side: the one source of every failure kind (interfaces.md).

Each kind is one :class:`FailureKind` of :data:`FAILURES`, owning its scenario name, the
unit of its value (``scale``: a multiplier; ``deg``: an angle), its validation, what it does
to the assumed model's parameters (:meth:`FailureKind.model_changes`), whether the oracle is
told of it and whether the online identification may learn it. How a plant applies it (the
JSBSim properties) is the plant side, ``fdm_bridge.plants.faults``.

The failure multipliers of the assumed model are one sub-structure,
:class:`FailureMultipliers`; its field list is what ``ModelParams.with_faults`` accepts (with
``alpha_stall_rad``) and what the identification chooses from. Adding a multiplier failure:
a field here, an entry of :data:`FAILURES`, its term in ``controller.assumed.model.failed_terms``
and its property in ``aircraft/bonanza/bonanza.xml`` (README, "Adding a failure kind").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from controller.assumed.params import ModelParams

#: The upper bound of a lift-curve-slope multiplier (a check of the value, not physics: a
#: slope doubled is no failure anyone models; the identification's bound is the same).
CL_ALPHA_SCALE_MAX = 2.0
#: The largest multiplier of the other terms: ten times the unfailed value (the benchmark's
#: largest is 2.5, a CDk rise; 1e307 flew into a floating-point error at the first step).
MULTIPLIER_MAX = 10.0


@dataclass(frozen=True)
class FailureMultipliers:
    """The assumed model's failure multipliers, 1 for the unfailed aircraft.

    Attributes
    ----------
    elevator_effectiveness : float
        Multiplies ``CL_de`` and ``Cm_de`` (thesis case 1).
    thrust_scale : float
        Multiplies the thrust (thesis case 2).
    cm_alpha_scale, cm_q_scale : float
        Multiply ``Cm_alpha`` and ``Cm_q`` (thesis case 3).
    cdk_scale : float
        Multiplies the induced-drag factor ``CDk``.
    cl_alpha_scale : float
        Multiplies the lift-curve slope ``CL_alpha``, post-stall branch included.
    """

    elevator_effectiveness: float = 1.0
    thrust_scale: float = 1.0
    cm_alpha_scale: float = 1.0
    cm_q_scale: float = 1.0
    cdk_scale: float = 1.0
    cl_alpha_scale: float = 1.0


#: Field names of :class:`FailureMultipliers`, in order.
MULTIPLIERS = tuple(f.name for f in fields(FailureMultipliers))


def _multiplier(value: float, params: ModelParams) -> str | None:
    if not 0 <= value <= MULTIPLIER_MAX:
        return f"must be >= 0 and <= {MULTIPLIER_MAX:g} (a multiplier of the unfailed value), got {value}"
    return None


def _lift_slope_multiplier(value: float, params: ModelParams) -> str | None:
    if not 0 < value <= CL_ALPHA_SCALE_MAX:
        return (f"must be > 0 and <= {CL_ALPHA_SCALE_MAX:g} (a multiplier of the unfailed lift-curve slope; "
                f"0 leaves no lift to trim with), got {value}")
    return None


def _stall_angle(value: float, params: ModelParams) -> str | None:
    if not 0 < value < 90:
        return f"must be > 0 and < 90 deg (an angle of attack), got {value}"
    return None


def _elevator_travel(value: float, params: ModelParams) -> str | None:
    lo, hi = math.degrees(params.elevator_min_rad), math.degrees(params.elevator_max_rad)
    if not lo <= value <= hi:
        return f"must be within the elevator travel {lo:g}..{hi:g} deg, got {value}"
    return None


def trim_offset_error(value: float, params: ModelParams) -> str | None:
    """Why ``value`` is no offset (deg) from a trim deflection inside the elevator travel of
    ``params`` (a message without the key), or None: at most the travel's span either way (the
    scenario schema has made it a finite number). Whether a trim plus it is inside the travel:
    :meth:`FailureKind.trim_offset_value_error`."""
    span = math.degrees(params.elevator_max_rad - params.elevator_min_rad)
    if not abs(value) <= span:
        return f"must be within +-{span:g} deg (the elevator travel's span), got {value}"
    return None


@dataclass(frozen=True)
class FailureKind:
    """One failure kind of the catalogue.

    Attributes
    ----------
    kind : str
        Name used in scenario files (``[[fault]] kind``).
    unit : str
        The scenario key of its value: ``scale`` (a multiplier) or ``deg`` (an angle).
    model_parameter : str or None
        What it sets in ``ModelParams.with_faults``: a field of :class:`FailureMultipliers`,
        ``alpha_stall_rad``, or None (no model parameter: the plant holds the state).
    meaning : str
        What the failure does.
    check : callable
        ``check(value, params) -> message or None``: the range of a given value.
    told_to_oracle : bool
        Whether the ``oracle`` law is told of it (redesigned on the failed model).
    identifiable : bool
        Whether ``adaptive-id`` estimates its multiplier online.
    value_optional : bool
        Whether the value may be left out (a stuck elevator sticks where it is).
    trim_offset : bool
        Whether the value may be given instead as ``trim_offset_deg``, from the plant's own
        trim value at the initial condition (a stuck elevator: the trim deflection plus it, one
        deflection for every law, where "where it is" differs law by law).
    """

    kind: str
    unit: str
    model_parameter: str | None
    meaning: str
    check: Callable[[float, ModelParams], str | None]
    told_to_oracle: bool
    identifiable: bool
    value_optional: bool = False
    trim_offset: bool = False

    def value_error(self, value: float | None, params: ModelParams) -> str | None:
        """Why ``value`` is not allowed for this kind (a message without the key), or None."""
        if value is None:
            return None if self.value_optional else f"required for fault '{self.kind}'"
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return f"must be a finite number, got {value!r}"
        return self.check(float(value), params)

    def trim_offset_value_error(self, trim_deg: float, offset_deg: float, params) -> str | None:
        """Why the trim deflection ``trim_deg`` plus ``offset_deg`` is not allowed
        (:meth:`value_error` against ``params``' travel), as ``"<trim> deg, plus <offset> deg
        <why>"`` for a message that names whose trim it is; or None."""
        message = self.value_error(trim_deg + offset_deg, params)
        return None if message is None else f"{trim_deg:.4g} deg, plus {offset_deg} deg {message}"

    def model_changes(self, value: float | None) -> dict[str, float]:
        """Keywords of ``ModelParams.with_faults`` that this failure at ``value`` sets.

        Angles are converted from deg to the model's rad here, the one place; empty for a
        kind without a model parameter.
        """
        if self.model_parameter is None:
            return {}
        return {self.model_parameter: math.radians(value) if self.unit == "deg" else float(value)}

    def clean_value(self, params: ModelParams) -> float:
        """The value of the unfailed ``params`` in this kind's unit (NaN: no such value)."""
        if self.model_parameter is None:
            return math.nan
        if self.unit == "deg":
            return math.degrees(getattr(params, self.model_parameter))
        return getattr(params.failures, self.model_parameter)


FAILURES: dict[str, FailureKind] = {
    f.kind: f
    for f in (
        FailureKind("elevator_effectiveness", "scale", "elevator_effectiveness",
                    "CL_de and Cm_de multiplied by scale (thesis case 1: 0.9)", _multiplier, True, True),
        FailureKind("thrust", "scale", "thrust_scale",
                    "available thrust multiplied by scale (thesis case 2: 0.9)", _multiplier, True, True),
        FailureKind("cm_alpha", "scale", "cm_alpha_scale",
                    "Cm_alpha multiplied by scale (thesis case 3), but for the lift's own moment about the CG "
                    "(lift_arm_mac CL_alpha, 0 on the Bonanza)", _multiplier, True, True),
        FailureKind("cm_q", "scale", "cm_q_scale", "Cm_q multiplied by scale (thesis case 3)", _multiplier, True, True),
        FailureKind("cdk", "scale", "cdk_scale", "induced-drag factor CDk multiplied by scale (thesis: 0.9)",
                    _multiplier, True, True),
        FailureKind("alpha_stall", "deg", "alpha_stall_rad",
                    "the lift curve peaks (stalls) at this angle of attack (thesis case 4: 9 deg)",
                    _stall_angle, True, False),
        FailureKind("elevator_stuck", "deg", None,
                    "elevator frozen at the given deflection, at the initial trim's plus trim_offset_deg, or at "
                    "its current one when no value is given",
                    _elevator_travel, False, False, value_optional=True, trim_offset=True),
        FailureKind("cl_alpha", "scale", "cl_alpha_scale",
                    "lift-curve slope CL_alpha multiplied by scale, the whole lift curve about CL0, and with it the "
                    "lift's moment about the CG (icing-like; the stall angle stays, so CLmax falls)",
                    _lift_slope_multiplier, True, False),
    )
}


def apply_failures(params: ModelParams, in_force: dict[str, float | None]) -> ModelParams:
    """``params`` with the model changes of the failures ``{kind: value}`` in force."""
    changes: dict[str, float] = {}
    for kind, value in in_force.items():
        changes.update(FAILURES[kind].model_changes(value))
    return params.with_faults(**changes) if changes else params

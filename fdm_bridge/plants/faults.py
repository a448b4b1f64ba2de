"""Fault catalogue, plant side: how a plant applies each kind of ``controller.assumed.failures``.

The same kind means the same thing on both plants. A plant applies a failure through two
primitives: it sets the assumed model's parameters (:meth:`FailureKind.model_changes`; the
assumed-model plant) or it sets JSBSim properties (:func:`jsbsim_writes`), which
``bonanza.xml`` multiplies inside its own aerodynamic functions (or thrust reaction). A
multiplier's property is named after its field (``cl_alpha_scale`` -> ``fault/cl-alpha-scale``,
``fdm_bridge.plants.properties.FAULT_MULTIPLIERS``); the stall angle and the stuck elevator
have their own. Faults can be applied at any time and act from the next step on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from controller.assumed.failures import FAILURES, FailureKind
from controller.assumed.params import ModelParams
from fdm_bridge.errors import FaultError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.plant_config import PlantConfig


@dataclass(frozen=True)
class ElevatorTravel:
    """The elevator travel of a plant (rad), what a failure value is checked against
    (``FailureKind.value_error`` reads ``elevator_min_rad`` / ``elevator_max_rad``)."""

    elevator_min_rad: float
    elevator_max_rad: float

    @classmethod
    def of(cls, cfg: PlantConfig) -> ElevatorTravel:
        """The travel of ``cfg``'s ``[elevator]``."""
        return cls(math.radians(cfg.elevator.min_deg), math.radians(cfg.elevator.max_deg))


def fault_kind(kind: str) -> FailureKind:
    """Look up a fault kind; raises FaultError naming the allowed kinds."""
    try:
        return FAILURES[kind]
    except KeyError:
        raise FaultError(f"unknown fault kind '{kind}'; allowed: {sorted(FAILURES)}") from None


def validate(kind: str, value: float | None, params: ModelParams | ElevatorTravel) -> FailureKind:
    """Check a fault value against its kind (``FailureKind.value_error``) and return the kind.

    ``params``: what the checks read, the elevator travel (``elevator_min_rad``,
    ``elevator_max_rad``): the assumed model's, or a JSBSim plant's own (``plant.toml``).

    Raises
    ------
    FaultError
        Naming the kind, its unit and what is allowed.
    """
    fk = fault_kind(kind)
    message = fk.value_error(value, params)
    if message is not None:
        raise FaultError(f"fault '{kind}' {fk.unit}: {message}")
    return fk


def stuck_elevator_rad(value_deg: float | None, elevator_rad: float) -> float:
    """The deflection an ``elevator_stuck`` fault holds: ``value_deg``, or the current one."""
    return elevator_rad if value_deg is None else math.radians(value_deg)


def jsbsim_writes(fk: FailureKind, value: float | None, elevator_rad: float) -> dict[jp.JSBSimProperty, float]:
    """The JSBSim properties (and values) that apply a failure of kind ``fk`` at ``value``.

    ``elevator_rad`` is the plant's current elevator deflection, where a stuck elevator
    without a value stays.
    """
    if fk.model_parameter in jp.FAULT_MULTIPLIERS:
        return {jp.FAULT_MULTIPLIERS[fk.model_parameter]: float(value)}
    if fk.kind == "alpha_stall":
        return {jp.FAULT_ALPHA_STALL: float(value)}
    if fk.kind == "elevator_stuck":
        return {jp.FAULT_ELEVATOR_STUCK_RAD: stuck_elevator_rad(value, elevator_rad), jp.FAULT_ELEVATOR_STUCK: 1.0}
    raise FaultError(f"fault '{fk.kind}' has no JSBSim property")


def value_in_force(fk: FailureKind, value: float | None, elevator_rad: float) -> float:
    """The value a plant reports in force for a failure just applied (a stuck elevator: deg)."""
    if fk.kind == "elevator_stuck" and value is None:
        return math.degrees(elevator_rad)
    return value

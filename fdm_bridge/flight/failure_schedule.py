"""The scenario's failures in time order: applied to the plant when due, values in force logged.

The schedule keeps no copy of what is in force: it asks the plant
(``Plant.failures_in_force``) and derives the assumed model in force from the catalogue
(``controller.assumed.failures.apply_failures``), which is where the stall angle in force lives.
"""

from __future__ import annotations

import math

from controller.assumed.failures import FAILURES, apply_failures
from controller.assumed.params import ModelParams
from fdm_bridge.errors import TrimOffsetError
from fdm_bridge.flight.commands import TIME_TOLERANCE_S
from fdm_bridge.flight.scenario_schema import Fault


def resolve_trim_offsets(faults, trim_elevator_rad: float, travel) -> list[Fault]:
    """``faults`` with each ``trim_offset_deg`` made the ``deg`` it stands for: the plant's
    trim elevator at the initial condition, ``trim_elevator_rad``, plus it (``Fault``).

    Raises
    ------
    TrimOffsetError
        Naming ``fault[i].trim_offset_deg``, where that deflection is outside ``travel`` (the
        plant's elevator travel, ``Plant.limits``).
    """
    resolved = []
    for i, f in enumerate(faults):
        if f.trim_offset_deg is not None:
            trim_deg = math.degrees(trim_elevator_rad)
            message = FAILURES[f.kind].trim_offset_value_error(trim_deg, f.trim_offset_deg, travel)
            if message is not None:
                raise TrimOffsetError(f"'fault[{i}].trim_offset_deg': the plant's trim elevator at the initial "
                                      f"condition, {message}")
            f = f.model_copy(update={"deg": trim_deg + f.trim_offset_deg, "trim_offset_deg": None})
        resolved.append(f)
    return resolved


def fault_column(f: Fault) -> str:
    """The log column of a fault's value in force: ``fault_<kind>_<scale|deg>``."""
    return f"fault_{f.kind}_{FAILURES[f.kind].unit}"


class FaultSchedule:
    """The scenario's faults in time order; applies those due.

    Attributes
    ----------
    params : ModelParams
        The assumed model with the failures in force on the plant (the stall angle and stall
        speed in force).
    columns : dict
        Log column -> failure kind, for the scenario's kinds.
    values_in_force : list of float
        The value in force of each of :attr:`columns` (the clean value before its onset), as
        the plant reports it; refreshed only when a fault is applied.
    """

    def __init__(self, faults, params: ModelParams):
        self.pending = sorted(faults, key=lambda f: f.t_s)
        self.clean = params
        self.params = params
        self.columns = {fault_column(f): FAILURES[f.kind] for f in faults}
        self.values_in_force = self._values({})

    @property
    def alpha_stall_rad(self) -> float:
        """The stall angle in force (rad)."""
        return self.params.alpha_stall_rad

    def apply_due(self, plant, t_s: float) -> None:
        """Apply the faults due by ``t_s`` to ``plant``."""
        applied = False
        while self.pending and self.pending[0].t_s <= t_s + TIME_TOLERANCE_S:
            f = self.pending.pop(0)
            plant.apply_fault(f.kind, f.value)
            applied = True
        if applied:
            in_force = plant.failures_in_force()
            self.params = apply_failures(self.clean, in_force)
            self.values_in_force = self._values(in_force)

    def _values(self, in_force: dict[str, float]) -> list[float]:
        return [in_force.get(fk.kind, fk.clean_value(self.clean)) for fk in self.columns.values()]

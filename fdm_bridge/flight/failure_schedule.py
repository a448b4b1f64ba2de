"""The scenario's failures in time order: applied to the plant when due, values in force logged."""

from __future__ import annotations

import math

from controller.assumed.params import ModelParams
from fdm_bridge.flight.commands import TIME_TOLERANCE_S
from fdm_bridge.flight.scenario import Fault
from fdm_bridge.plants.faults import FAULTS


def fault_column(f: Fault) -> str:
    """The log column of a fault's value in force: ``fault_<kind>_<scale|deg>``."""
    return f"fault_{f.kind}_{FAULTS[f.kind].parameter}"


class FaultSchedule:
    """The scenario's faults in time order; applies those due and tracks the values in force."""

    def __init__(self, faults, params: ModelParams):
        self.pending = sorted(faults, key=lambda f: f.t_s)
        self.alpha_stall_rad = params.alpha_stall_rad
        self.params = params
        self.in_force = {}  # column -> value in force: 1 (scale), the clean stall angle, NaN (not stuck)
        for f in faults:
            if f.kind == "alpha_stall":
                self.in_force[fault_column(f)] = math.degrees(params.alpha_stall_rad)
            else:
                self.in_force[fault_column(f)] = 1.0 if FAULTS[f.kind].parameter == "scale" else math.nan

    def apply_due(self, plant, t_s: float) -> None:
        """Apply the faults due by ``t_s`` to ``plant`` (a ``LoggedPlant``)."""
        while self.pending and self.pending[0].t_s <= t_s + TIME_TOLERANCE_S:
            f = self.pending.pop(0)
            if f.kind == "elevator_stuck" and f.value is None:
                self.in_force[fault_column(f)] = math.degrees(plant.elevator_rad)
            else:
                self.in_force[fault_column(f)] = f.value
            plant.apply_fault(f.kind, f.value)
            if f.kind == "alpha_stall":
                self.alpha_stall_rad = math.radians(f.value)
                self.params = self.params.with_faults(alpha_stall_rad=self.alpha_stall_rad)

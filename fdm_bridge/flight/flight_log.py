"""The flight log's named columns, kept in preallocated arrays and turned into a table once.

``LOG_COLUMNS`` then ``EXTRA_COLUMNS`` (interfaces.md, "Flight log"), then one column per
fault kind of the scenario (the value in force, ``fdm_bridge.flight.failure_schedule``), then
the law's learning diagnostics (the names of its first step's ``diagnostics()``; NaN where a
later step lacks one).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

#: Required flight-log columns, in order (interfaces.md, "Flight log").
LOG_COLUMNS = (
    "time_s", "V_fps", "gamma_deg", "q_dps", "theta_deg", "alpha_deg", "h_ft", "throttle_norm",
    "elevator_deg", "V_cmd_fps", "gamma_cmd_deg", "cost",
)
#: Columns that follow them: the actual (actuator) elevator, the command-error integrals of
#: the cost (``xi``, eq 108) and the stall angle in force.
EXTRA_COLUMNS = ("elevator_actual_deg", "xi_V_ft", "xi_gamma_deg_s", "alpha_stall_deg")


class FlightLog:
    """One row per control step, recorded by column name.

    Parameters
    ----------
    n_rows : int
        Most rows the flight can log (its number of steps plus one).
    fault_columns : sequence of str
        The scenario's fault columns, in order.
    """

    def __init__(self, n_rows: int, fault_columns: Sequence[str]):
        self._recorded = (*LOG_COLUMNS, *EXTRA_COLUMNS, *fault_columns)
        self._columns = {name: np.empty(n_rows) for name in self._recorded}
        self._diagnostics: tuple[str, ...] | None = None
        self.rows = 0

    def record(self, values: Mapping[str, float], diagnostics: Mapping[str, float]) -> None:
        """Append a row: ``values`` names every recorded column; ``diagnostics`` the law's.

        Raises
        ------
        KeyError
            When ``values`` lacks a column or names one the log does not have.
        """
        if set(values) != set(self._recorded):
            raise KeyError(f"a log row needs exactly the columns {self._recorded}, got {tuple(values)}")
        if self._diagnostics is None:
            self._diagnostics = tuple(diagnostics)
            n = len(self._columns[LOG_COLUMNS[0]])
            self._columns.update({name: np.empty(n) for name in self._diagnostics})
        k = self.rows
        for name, value in values.items():
            self._columns[name][k] = value
        for name in self._diagnostics:
            self._columns[name][k] = diagnostics.get(name, math.nan)
        self.rows += 1

    def frame(self) -> pd.DataFrame:
        """The rows recorded so far, as a table with the columns in log order."""
        return pd.DataFrame({name: column[: self.rows] for name, column in self._columns.items()})

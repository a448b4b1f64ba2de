"""The flight log's named columns, kept in preallocated arrays and turned into a table once.

``LOG_COLUMNS`` then ``EXTRA_COLUMNS`` (interfaces.md, "Flight log"; one :class:`LogRow` a
step, built by name), then one column per fault kind of the scenario (the value in force,
``fdm_bridge.flight.failure_schedule``), then the law's learning diagnostics (the names of its
first step's ``diagnostics()``; NaN where a later step lacks one).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import NamedTuple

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

#: One step's values of ``LOG_COLUMNS`` and ``EXTRA_COLUMNS``, by name (a missing or unknown
#: column is a TypeError where the row is built).
LogRow = NamedTuple("LogRow", [(name, float) for name in (*LOG_COLUMNS, *EXTRA_COLUMNS)])


class FlightLog:
    """One row per control step: a :class:`LogRow`, the fault values and the diagnostics.

    Parameters
    ----------
    n_rows : int
        Most rows the flight can log (its number of steps plus one).
    fault_columns : sequence of str
        The scenario's fault columns, in order.
    """

    def __init__(self, n_rows: int, fault_columns: Sequence[str]):
        self._recorded = (*LogRow._fields, *fault_columns)
        self._table = np.empty((n_rows, len(self._recorded)))
        self._diagnostic_names: tuple[str, ...] | None = None
        self._diagnostics = np.empty((n_rows, 0))
        self.rows = 0

    def record(self, row: LogRow, fault_values: Sequence[float], diagnostics: Mapping[str, float]) -> None:
        """Append a row: ``row``, the value in force of each fault column (in order) and the
        law's ``diagnostics``.

        Raises
        ------
        ValueError
            When ``fault_values`` does not have one value per fault column.
        """
        if len(row) + len(fault_values) != len(self._recorded):
            raise ValueError(f"a log row needs exactly the columns {self._recorded}, "
                             f"got {len(fault_values)} fault values")
        if self._diagnostic_names is None:
            self._diagnostic_names = tuple(diagnostics)
            self._diagnostics = np.empty((len(self._table), len(self._diagnostic_names)))
        k = self.rows
        self._table[k] = (*row, *fault_values)
        if self._diagnostic_names:
            get = diagnostics.get
            self._diagnostics[k] = [get(name, math.nan) for name in self._diagnostic_names]
        self.rows += 1

    def frame(self) -> pd.DataFrame:
        """The rows recorded so far, as a table with the columns in log order."""
        columns = {name: self._table[: self.rows, i].copy() for i, name in enumerate(self._recorded)}
        names = self._diagnostic_names or ()
        columns.update({name: self._diagnostics[: self.rows, i].copy() for i, name in enumerate(names)})
        return pd.DataFrame(columns)

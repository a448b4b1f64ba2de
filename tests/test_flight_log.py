"""The flight log: named columns in log order, diagnostics fixed by the first row, one table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fdm_bridge.flight.flight_log import EXTRA_COLUMNS, LOG_COLUMNS, FlightLog, LogRow

FAULTS = ("fault_thrust_scale",)


def values(t_s):
    return {name: t_s + i for i, name in enumerate((*LOG_COLUMNS, *EXTRA_COLUMNS))}


def row(t_s):
    return LogRow(**values(t_s))


def fault_values(t_s):
    return [t_s + len(LogRow._fields) + i for i in range(len(FAULTS))]


def test_rows_come_out_in_log_order_with_the_diagnostics_of_the_first_row():
    log = FlightLog(5, FAULTS)
    log.record(row(0.0), fault_values(0.0), {"action_updated": 1.0, "critic_updated": 0.0})
    log.record(row(0.05), fault_values(0.05), {"critic_updated": 1.0, "id_residual_sigma": 2.0})
    frame = log.frame()
    assert list(frame.columns) == [*LOG_COLUMNS, *EXTRA_COLUMNS, *FAULTS, "action_updated", "critic_updated"]
    assert len(frame) == 2 and frame["time_s"].tolist() == [0.0, 0.05]
    assert frame["cost"].tolist() == [LOG_COLUMNS.index("cost"), 0.05 + LOG_COLUMNS.index("cost")]
    assert frame["fault_thrust_scale"].tolist() == fault_values(0.0) + fault_values(0.05)
    assert frame["action_updated"].iloc[0] == 1.0 and math.isnan(frame["action_updated"].iloc[1])
    assert np.all(frame.dtypes == float)


@pytest.mark.parametrize("change", ["missing", "unknown"])
def test_a_row_must_name_exactly_the_logs_columns(change):
    named = values(0.0)
    if change == "missing":
        del named["cost"]
    else:
        named["thrust_lbf"] = 1.0
    with pytest.raises(TypeError):
        LogRow(**named)


@pytest.mark.parametrize("n_faults", [0, 2])
def test_a_row_must_give_one_value_per_fault_column(n_faults):
    with pytest.raises(ValueError, match="needs exactly the columns"):
        FlightLog(3, FAULTS).record(row(0.0), [1.0] * n_faults, {})

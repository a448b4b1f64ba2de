"""Step-response metrics on responses worked by hand."""

import numpy as np
import pandas as pd
import pytest

from fdm_bridge.flight.commands import ReferenceGenerator
from fdm_bridge.flight.loop import Flight
from fdm_bridge.flight.metrics import SUMMARY_KEYS, overshoot_pct, settling_time_s, steady_state_error, summarize
from fdm_bridge.flight.scenario_schema import Command

T = np.arange(0, 10.0001, 0.05)


def test_overshoot_relative_to_the_commanded_change():
    y = np.where(T < 1, 100 + 3.0 * T, 103.0)  # a 100 -> 103 command that peaks at 104.5 at 1.5 s
    y[np.isclose(T, 1.5)] = 104.5
    assert overshoot_pct(T, y, 103.0, 3.0, 0.0) == pytest.approx(50.0)
    assert overshoot_pct(T, 100 + 3 * (1 - np.exp(-T)), 103.0, 3.0, 0.0) == 0.0
    assert overshoot_pct(T, 100 - 2.0 * (T > 1), 98.0, -2.0, 0.0) == 0.0  # a decrease that does not pass it
    assert overshoot_pct(T, y, 100.0, 0.0, 0.0) is None  # no commanded change: nothing to be relative to


def test_settling_time_is_the_last_exit_from_the_band():
    err = np.where(T < 3.0, 1.0, 0.01)
    assert settling_time_s(T, err, 0.1, 0.0) == pytest.approx(3.0)
    assert settling_time_s(T, err, 0.1, 1.0) == pytest.approx(2.0)  # timed from the command onset
    assert settling_time_s(T, np.full_like(T, 0.01), 0.1, 0.0) == 0.0
    assert settling_time_s(T, np.where(T > 9.9, 1.0, 0.0), 0.1, 0.0) is None  # outside at the end


def test_steady_state_error_is_the_mean_over_the_last_tenth():
    err = np.where(T >= 9.0, 0.2, 5.0)
    assert steady_state_error(T, err) == pytest.approx(0.2)


def test_summary_has_the_contract_keys_and_nulls_for_no_change():
    log = pd.DataFrame({"time_s": T, "V_fps": 200 + 3 * (1 - np.exp(-T)), "V_cmd_fps": 203.0,
                        "gamma_deg": 0.0, "gamma_cmd_deg": 0.0, "alpha_deg": 2.0, "cost": T})
    ref = ReferenceGenerator(200.0, 0.0, [Command(channel="V_fps", shape="step", delta=3.0)])
    s = summarize(Flight(log, True, None, 10.0, False), ref, "x", "lqr", "model")
    assert tuple(s)[: len(SUMMARY_KEYS)] == SUMMARY_KEYS
    assert s["V_overshoot_pct"] == 0.0 and s["gamma_overshoot_pct"] is None
    assert s["V_settling_s"] == pytest.approx(-np.log(0.5 / 3.0), abs=0.05)  # 3 e^-t = 0.5 ft/s floor > 5 %
    assert s["gamma_settling_s"] == 0.0 and s["cost_total"] == pytest.approx(10.0)

"""Step-response metrics on responses worked by hand."""

import numpy as np
import pandas as pd
import pytest

from fdm_bridge.flight.commands import ReferenceGenerator
from fdm_bridge.flight.loop import Flight
from fdm_bridge.flight.metrics import (
    SUMMARY_KEYS,
    TRACKING_KEYS,
    mean_squared_increment,
    overshoot_pct,
    settling_time_s,
    steady_state_error,
    summarize,
    tracking_nmae,
)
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
                        "gamma_deg": 0.0, "gamma_cmd_deg": 0.0, "alpha_deg": 2.0, "cost": T,
                        "throttle_norm": 0.6, "elevator_deg": np.where(np.arange(T.size) % 2, 1.0, -1.0)})
    ref = ReferenceGenerator(200.0, 0.0, [Command(channel="V_fps", shape="step", delta=3.0)])
    s = summarize(Flight(log, True, None, 10.0, False), ref, "x", "lqr", "model")
    assert tuple(s)[: len(SUMMARY_KEYS)] == SUMMARY_KEYS
    assert s["V_overshoot_pct"] == 0.0 and s["gamma_overshoot_pct"] is None
    assert s["V_settling_s"] == pytest.approx(-np.log(0.5 / 3.0), abs=0.05)  # 3 e^-t = 0.5 ft/s floor > 5 %
    assert s["gamma_settling_s"] == 0.0 and s["cost_total"] == pytest.approx(10.0)
    # after the contract's keys: mean 3 e^-t / 3 ft/s range, about 20.5 / 201 at 0.05 s steps; 0 / 0.1 deg floor
    assert tuple(s)[-len(TRACKING_KEYS):] == TRACKING_KEYS
    assert s["V_nmae"] == pytest.approx(20.5 / 201, abs=1e-3) and s["gamma_nmae"] == 0.0
    assert s["throttle_smoothness"] == 0.0 and s["elevator_smoothness_deg2"] == pytest.approx(4.0)


def test_nmae_is_the_mean_absolute_error_over_the_command_range():
    # a 0 -> 2 deg step; errors 0, 1, 0.5, 0: mean 0.375 deg over a 2 deg range
    assert tracking_nmae([0.0, 1.0, 2.5, 2.0], [0.0, 2.0, 2.0, 2.0], 0.0, 0.1) == pytest.approx(0.1875)
    # the trim value counts in the range: a command held at 98 from a 100 ft/s trim spans 2 ft/s
    assert tracking_nmae([99.0, 98.0], [98.0, 98.0], 100.0, 0.5) == pytest.approx(0.25)
    # a doublet 0 -> +1 -> -1 -> 0 spans 2; errors 0.2 each
    assert tracking_nmae([0.2, 1.2, -0.8, 0.2], [0.0, 1.0, -1.0, 0.0], 0.0, 0.1) == pytest.approx(0.1)


def test_nmae_of_a_channel_without_command_is_relative_to_the_floor():
    assert tracking_nmae([0.05, -0.05, 0.05], [0.0, 0.0, 0.0], 0.0, 0.1) == pytest.approx(0.5)
    assert tracking_nmae([200.0, 201.0], [200.0, 200.1], 200.0, 0.5) == pytest.approx(0.9)  # 0.1 ft/s < floor


def test_smoothness_is_the_mean_squared_increment():
    assert mean_squared_increment(np.full(50, 0.7)) == 0.0
    assert mean_squared_increment([0.0, 1.0, 0.0, 1.0, 0.0]) == pytest.approx(1.0)
    assert mean_squared_increment([0.0, 3.0, 3.0, 0.0]) == pytest.approx(6.0)  # 9, 0, 9 over 3 steps
    assert np.isnan(mean_squared_increment([0.4]))


def test_a_flight_stopped_before_its_first_row_has_the_same_summary_keys():
    # the early return left out wall_time_s, and a campaign worker's summary.pop() failed on it
    ref = ReferenceGenerator(181.0, 0.0, [])
    s = summarize(Flight(pd.DataFrame(), False, "non-finite state at t = 0.00 s", 0.0, False), ref, "x", "lqr",
                  "model", wall_time_s=0.01)
    assert s["completed"] is False and s["reason"].startswith("non-finite") and s["wall_time_s"] == 0.01
    assert set(SUMMARY_KEYS) <= set(s)

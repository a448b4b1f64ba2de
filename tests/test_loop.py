"""The closed loop: timing of commands and faults, clean stops, stall detection."""

import math

import numpy as np
import pytest
from flying import fly_law

from controller.assumed.vectors import State
from controller.design.phase import design_at
from controller.laws.setpoint import TrimSetPoint
from controller.online.cost import CostMeter
from fdm_bridge.flight.commands import ReferenceGenerator, profile
from fdm_bridge.flight.flight_log import EXTRA_COLUMNS, LOG_COLUMNS
from fdm_bridge.flight.loop import fly, run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.flight.scenario_schema import Command
from fdm_bridge.flight.setup import FlightSetup

V0, H0 = 181.23, 3000.0


def scenario(duration_s=6.0, commands=(), faults=()):
    return parse_scenario(
        {"name": "loop-test", "duration_s": duration_s, "initial": {"V_fps": V0, "h_ft": H0},
         "command": list(commands), "fault": list(faults)},
        "<test>",
    )


class FakePlant:
    """Scripted plant: holds its trim state except where a test overrides ``state_at(t)``."""

    dt_s = 0.05

    def __init__(self, state_at=None, alpha_at=None, h_at=None):
        self.k = 0
        self.faults = []
        self._state_at = state_at or (lambda t: State(V0, 0.0, 0.0, math.radians(3.0)))
        self._alpha_at = alpha_at or (lambda t: math.radians(3.0))
        self._h_at = h_at or (lambda t: H0)

    @property
    def t(self):
        return self.k * self.dt_s

    def trim(self, V_fps, h_ft, gamma_rad=0.0):
        self.k = 0

    def step(self, throttle_norm, elevator_rad):
        self.k += 1

    def apply_fault(self, kind, value=None):
        self.faults.append((round(self.t, 9), kind, value))

    def failures_in_force(self):
        return {kind: value for _, kind, value in self.faults}

    def state(self):
        return self._state_at(self.t)

    @property
    def h_ft(self):
        return self._h_at(self.t)

    @property
    def alpha_rad(self):
        return self._alpha_at(self.t)

    @property
    def elevator_rad(self):
        return 0.0


class FakeLaw:
    """Trim controls, or whatever ``u_at(t)`` returns (to force NaNs and floating-point errors)."""

    name = "fake"

    def __init__(self, u_at=None):
        self._u_at = u_at or (lambda t: np.array([0.4, 0.0]))

    def reset(self):
        pass

    def step(self, t_s, x, h_ft, yc):
        return self._u_at(t_s)

    def diagnostics(self):
        return {}


@pytest.fixture(scope="module")
def meter_factory(design):
    point = design_at(design, V0, H0)
    return lambda: CostMeter(point, TrimSetPoint(design.params), 0.05)


def fly_fake(s, meter_factory, params, plant=None, law=None):
    return fly(FlightSetup.assemble(s, law or FakeLaw(), plant or FakePlant(), meter_factory(), params))


# --- command shapes -------------------------------------------------------------------------
def test_command_shapes_give_the_right_reference():
    t = np.array([0.0, 0.99, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 9.0])
    step = Command(channel="V_fps", shape="step", t_s=1.0, delta=5.0)
    ramp = Command(channel="V_fps", shape="ramp", t_s=1.0, delta=4.0, duration_s=4.0)
    doublet = Command(channel="gamma_deg", shape="doublet", t_s=1.0, delta=2.0, duration_s=2.0)
    sine = Command(channel="gamma_deg", shape="sine", t_s=1.0, delta=1.0, period_s=4.0)
    assert np.allclose(profile(step, t), [0, 0, 5, 5, 5, 5, 5, 5, 5])
    assert np.allclose(profile(ramp, t), [0, 0, 0, 1, 2, 3, 4, 4, 4])
    assert np.allclose(profile(doublet, t), [0, 0, 2, 2, -2, -2, 0, 0, 0])
    assert np.allclose(profile(sine, t), [0, 0, 0, 1, 0, -1, 0, 1, 0], atol=1e-12)
    # a step at 5 s is in force at the step that starts at 5 s, although 100 * 0.05 != 5 exactly
    assert profile(Command(channel="V_fps", shape="step", t_s=5.0, delta=1.0), 100 * 0.05) == 1.0


def test_commands_on_a_channel_add_up_and_degrees_become_radians():
    up = Command(channel="gamma_deg", shape="step", t_s=1.0, delta=2.0)
    down = Command(channel="gamma_deg", shape="step", t_s=3.0, delta=-2.0)
    speed = Command(channel="V_fps", shape="step", t_s=0.0, delta=3.0)
    ref = ReferenceGenerator(V0, 1.0, [up, down, speed])
    assert np.allclose(ref(0.0), [V0 + 3.0, math.radians(1.0)])
    assert np.allclose(ref(2.0), [V0 + 3.0, math.radians(3.0)])
    assert np.allclose(ref(4.0), [V0 + 3.0, math.radians(1.0)])
    assert ref.last_onset_s("gamma_deg") == 3.0 and ref.last_onset_s("V_fps") == 0.0


# --- timing -----------------------------------------------------------------------------------
def test_run_ends_at_its_end_time_with_the_required_columns(design):
    flight = run_scenario(scenario(6.0, [{"channel": "V_fps", "shape": "step", "delta": 3.0}]), "lqr", "model", design)
    assert flight.completed and flight.reason is None
    log = flight.log
    assert list(log.columns[: len(LOG_COLUMNS)]) == list(LOG_COLUMNS)
    assert list(log.columns[len(LOG_COLUMNS):]) == list(EXTRA_COLUMNS)
    assert len(log) == 121 and log["time_s"].iloc[-1] == pytest.approx(6.0) == flight.end_time_s
    assert np.allclose(np.diff(log["time_s"]), 0.05)
    assert np.all(np.diff(log["cost"]) >= 0)  # J accumulates a positive semi-definite utility


def test_fault_at_5_s_acts_from_5_s(design):
    faulted = scenario(8.0, faults=[{"t_s": 5.0, "kind": "thrust", "scale": 0.0}])
    clean, fail = (run_scenario(s, "lqr", "model", design).log for s in (scenario(8.0), faulted))
    before, at, after = fail["time_s"] < 5.0 - 1e-9, np.isclose(fail["time_s"], 5.0), fail["time_s"] > 5.0 + 1e-9
    assert np.array_equal(fail["V_fps"][before | at], clean["V_fps"][before | at])
    assert np.all(fail["V_fps"][after] < clean["V_fps"][after])  # no thrust from 5 s: slower at 5.05 s
    assert np.all(fail["fault_thrust_scale"][before] == 1.0) and np.all(fail["fault_thrust_scale"][at | after] == 0.0)


def test_faults_are_applied_once_at_the_first_step_at_or_after_their_time(meter_factory, params):
    plant = FakePlant()
    s = scenario(3.0, faults=[{"t_s": 2.0, "kind": "cdk", "scale": 0.9}, {"t_s": 0.0, "kind": "cm_q", "scale": 1.1},
                              {"t_s": 1.02, "kind": "alpha_stall", "deg": 9.0}])
    flight = fly_fake(s, meter_factory, params, plant=plant)
    assert plant.faults == [(0.0, "cm_q", 1.1), (1.05, "alpha_stall", 9.0), (2.0, "cdk", 0.9)]
    assert flight.log["alpha_stall_deg"].iloc[0] == pytest.approx(math.degrees(params.alpha_stall_rad))
    assert flight.log["alpha_stall_deg"].iloc[-1] == pytest.approx(9.0)


# --- clean stops --------------------------------------------------------------------------
def test_nan_control_stops_cleanly_and_keeps_the_log(meter_factory, params):
    law = FakeLaw(lambda t: np.array([0.4, math.nan if t > 1.0 + 1e-9 else 0.0]))
    flight = fly_fake(scenario(), meter_factory, params, law=law)
    assert not flight.completed and "non-finite control" in flight.reason and "1.05" in flight.reason
    assert flight.log["time_s"].iloc[-1] == pytest.approx(1.0) == flight.end_time_s


def test_nan_state_stops_cleanly(meter_factory, params):
    plant = FakePlant(state_at=lambda t: State(math.nan if t > 2.0 else V0, 0.0, 0.0, 0.05))
    flight = fly_fake(scenario(), meter_factory, params, plant=plant)
    assert not flight.completed and flight.reason.startswith("non-finite state")
    assert flight.end_time_s == pytest.approx(2.0)


def test_floating_point_errors_are_trapped_and_become_a_reason(meter_factory, params):
    def overflowing(t):
        big = np.float64(1e308)
        return np.array([0.4, big * 10.0 if t > 0.5 else 0.0])

    flight = fly_fake(scenario(), meter_factory, params, law=FakeLaw(overflowing))
    assert not flight.completed and flight.reason.startswith("floating-point error at t = 0.55 s")
    summary = summarize(flight, scenario().reference(), "loop-test", "fake", "fake")
    assert summary["completed"] is False and summary["end_time_s"] == pytest.approx(0.5)


def test_hitting_the_ground_stops(meter_factory, params):
    plant = FakePlant(h_at=lambda t: 50.0 - 100.0 * t)
    flight = fly_fake(scenario(), meter_factory, params, plant=plant)
    assert flight.reason.startswith("hit the ground") and flight.end_time_s == pytest.approx(0.55)


def test_leaving_the_envelope_stops(meter_factory, params):
    plant = FakePlant(state_at=lambda t: State(V0, 0.0, 0.0, math.radians(20.0 * t)))
    flight = fly_fake(scenario(), meter_factory, params, plant=plant)
    assert flight.reason.startswith("left the envelope: |theta| > 45 deg")
    assert flight.end_time_s == pytest.approx(2.3)


def test_brief_stall_sets_the_flag_but_the_run_goes_on(meter_factory, params):
    plant = FakePlant(alpha_at=lambda t: math.radians(16.0 if 1.0 <= t < 1.5 else 3.0))
    flight = fly_fake(scenario(), meter_factory, params, plant=plant)
    assert flight.completed and flight.stalled


def test_stall_held_for_a_second_stops_the_run(meter_factory, params):
    plant = FakePlant(alpha_at=lambda t: math.radians(16.0 if t >= 1.0 - 1e-9 else 3.0))
    flight = fly_fake(scenario(), meter_factory, params, plant=plant)
    assert not flight.completed and flight.stalled
    assert flight.reason.startswith("stalled past recovery: alpha above the stall angle 14.0 deg")
    assert flight.end_time_s == pytest.approx(2.0)


def test_a_stall_past_recovery_stops_the_run(design):
    """Thesis case 4's slow-down with the stall at 9 deg and the elevator jammed 15 deg up."""
    s = scenario(20.0, [{"channel": "V_fps", "shape": "step", "delta": -40.0}],
                 [{"kind": "alpha_stall", "deg": 9.0, "t_s": 0.0}, {"kind": "elevator_stuck", "deg": -15.0, "t_s": 1.0}])
    flight = run_scenario(s, "lqr", "model", design)
    assert not flight.completed and flight.stalled and flight.reason.startswith("stalled past recovery")
    log = flight.log
    past = log["alpha_deg"] > 9.0
    assert past.iloc[-21:].all()  # the last second of the log is past the stall angle
    assert flight.end_time_s < 20.0


def test_the_loops_floating_point_trap_does_not_leak(design):
    before = np.geterr()
    run_scenario(scenario(1.0), "lqr", "model", design)
    assert np.geterr() == before


# --- the yardstick's command ([cost] command) ---------------------------------------------------
def _with_cost(s, command):
    return parse_scenario({**s.model_dump(), "cost": {"command": command}}, "<test>")


def test_against_the_shaped_command_the_meters_integrals_are_the_pi_laws_own(design):
    # a 10 ft/s speed step, faster than the 2 ft/s^2 the laws' command is shaped at: against the
    # pilot's command the meter keeps the area between the two (a 5 s ramp's, -25 ft s)
    s = scenario(15.0, [{"channel": "V_fps", "shape": "step", "t_s": 1.0, "delta": 10.0}])
    xi = {}
    for command in ("pilot", "shaped"):
        flight, law, _ = fly_law(_with_cost(s, command), "pinn", design)
        assert flight.completed
        assert ((flight.log["throttle_norm"] > 0) & (flight.log["throttle_norm"] < 1)).all()  # integrated every step
        xi[command] = flight.log[["xi_V_ft", "xi_gamma_deg_s"]].iloc[-1].to_numpy()
        own = np.array([law.xi[0], math.degrees(law.xi[1])])
    assert np.array_equal(xi["shaped"], own)  # the same sums: the meter integrates what the law integrates
    assert xi["pilot"][0] - own[0] == pytest.approx(-25.0, abs=0.3)
    assert xi["pilot"][1] == pytest.approx(own[1], abs=1e-9)  # no flight-path command: no area


def test_a_command_within_the_rate_limits_costs_the_same_against_either(design):
    s = scenario(8.0, [{"channel": "V_fps", "shape": "ramp", "t_s": 1.0, "delta": 4.0, "duration_s": 5.0}])
    J = {c: run_scenario(_with_cost(s, c), "pinn", "model", design).log["cost"].iloc[-1] for c in ("pilot", "shaped")}
    assert J["shaped"] == pytest.approx(J["pilot"], rel=1e-9) and J["pilot"] > 0

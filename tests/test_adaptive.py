"""The adaptive law in flight (assumed-model plant; the JSBSim runs are in test_shipped_scenarios
and the README's results): gradients preserved, type 1, Table 1 after adaptation."""

from pathlib import Path

import numpy as np
import pytest
from flying import fly_law

from controller.assumed.linearize import linearize
from controller.assumed.modes import meets_table1
from controller.assumed.trim import trim
from controller.design.phase import closed_loop_modes, design_point
from fdm_bridge.flight.scenario import load_scenario

THESIS = Path(__file__).resolve().parent.parent / "scenarios" / "thesis"

NOMINAL_60S = """
name = "nominal-60s"
duration_s = 60.0
[initial]
V_fps = 211.74
h_ft = 5000.0
{commands}
"""
# a command every 5 s, alternating channels and signs: keeps the adaptation busy for 60 s
_STEPS = [("V_fps", 4.0), ("gamma_deg", 1.5), ("V_fps", -4.0), ("gamma_deg", -1.5)] * 3
COMMANDS = "\n".join(
    f'[[command]]\nchannel = "{ch}"\nshape = "step"\nt_s = {5.0 * i}\ndelta = {d}' for i, (ch, d) in enumerate(_STEPS)
)


@pytest.fixture(scope="module")
def nominal_run(design, tmp_path_factory):
    path = tmp_path_factory.mktemp("nominal") / "nominal.toml"
    path.write_text(NOMINAL_60S.format(commands=COMMANDS))
    return fly_law(load_scenario(path, design.params), "adaptive", design)[:2]


def test_nominal_adaptation_preserves_the_design_gradients(design, nominal_run):
    flight, law = nominal_run
    assert flight.completed and flight.log["action_weight_change_frac"].iloc[-1] > 0  # it did adapt
    flown = np.array([211.74, 5000.0])
    for pt in design.points:
        a = np.array([pt.linear.op.V_fps, pt.linear.op.h_ft])
        if np.linalg.norm((a - flown) / design.regions.scale) < 0.3:
            continue  # near the flown condition the law is meant to change
        J = law.networks.action.jacobian(np.zeros(6), a)
        K = -pt.gains
        assert np.max(np.abs(J - K) / np.abs(K).max(axis=1, keepdims=True)) < 0.05


def test_nominal_adaptation_costs_within_2_percent_of_the_pinn(design, tmp_path):
    for name in ("design_point", "interpolation_point"):
        s = load_scenario(THESIS / f"{name}.toml", design.params)
        adaptive = fly_law(s, "adaptive", design)[0].log["cost"].iloc[-1]
        pinn = fly_law(s, "pinn", design)[0].log["cost"].iloc[-1]
        assert adaptive <= 1.02 * pinn, (name, adaptive, pinn)


@pytest.mark.parametrize("case", ["case1_elevator", "case2_thrust", "case3_cm", "case3_cdk"])
def test_adapted_loop_meets_table1_and_is_type1(design, case, tmp_path):
    text = (THESIS / f"{case}.toml").read_text().replace("duration_s = 10.0", "duration_s = 60.0", 1)
    text = text.replace("duration_s = 12.0", "duration_s = 60.0", 1)
    path = tmp_path / f"{case}.toml"
    path.write_text(text)
    scenario = load_scenario(path, design.params)
    flight, law, plant = fly_law(scenario, "adaptive", design)
    assert flight.completed and flight.end_time_s == pytest.approx(60.0)
    last = flight.log.iloc[-1]
    # type 1: no steady-state error once the slow integral modes have settled
    assert abs(last["V_fps"] - last["V_cmd_fps"]) < 0.2
    assert abs(last["gamma_deg"] - last["gamma_cmd_deg"]) < 0.05
    # the failed aircraft (the plant's parameters) with the adapted law, linearised at the
    # final condition, against Table 1
    V, h, gamma = float(last["V_fps"]), float(last["h_ft"]), np.radians(float(last["gamma_deg"]))
    failed = linearize(trim(V, h, plant.params, gamma_rad=gamma), plant.params)
    point = design_point(failed, design.Fm, design.config, "final")
    gains = -law.networks.action.jacobian(np.zeros(6), np.array([V, h]))
    short, phugoid = closed_loop_modes(point.Aa, point.Ba, gains, point.dt_s)
    assert meets_table1(short, phugoid), (short, phugoid)

"""The adaptive critic with a model learned online (issue 8), against the oracle."""

from pathlib import Path

import numpy as np
import pytest
from flying import fly_law

from controller.online.identification import ID_PARAMETERS
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import load_scenario, parse_scenario

FAILURES = Path(__file__).resolve().parent.parent / "scenarios" / "failures"
THESIS = Path(__file__).resolve().parent.parent / "scenarios" / "thesis"


def _nominal(duration_s):
    steps = [("V_fps", 4.0), ("gamma_deg", 1.5), ("V_fps", -4.0), ("gamma_deg", -1.5)] * 3
    return parse_scenario(
        {"name": "nominal-id", "duration_s": duration_s, "initial": {"V_fps": 211.74, "h_ft": 5000.0},
         "command": [{"channel": c, "shape": "step", "t_s": 5.0 * i, "delta": d} for i, (c, d) in enumerate(steps)]},
        "<test>",
    )


@pytest.mark.parametrize("case", ["elevator_05", "elevator_03", "thrust_06", "cm_alpha_05", "thrust_06_midflight"])
def test_closes_the_gap_to_the_oracle_on_jsbsim(design, case):
    s = load_scenario(FAILURES / f"{case}.toml", design.params)
    J = {law: run_scenario(s, law, "jsbsim", design).log["cost"].iloc[-1] for law in ("pinn", "adaptive-id", "oracle")}
    if J["oracle"] <= 0.8 * J["pinn"]:
        assert (J["pinn"] - J["adaptive-id"]) / (J["pinn"] - J["oracle"]) >= 0.5, J
    else:
        assert J["adaptive-id"] <= J["pinn"], J


@pytest.mark.parametrize("plant", ["model", "jsbsim"])
def test_nominal_flight_costs_no_more_than_the_pinn(design, plant):
    s = load_scenario(THESIS / "design_point.toml", design.params)
    J = {law: run_scenario(s, law, plant, design).log["cost"].iloc[-1] for law in ("pinn", "adaptive-id")}
    assert J["adaptive-id"] <= 1.02 * J["pinn"], J


def test_nominal_estimates_stay_nominal_on_the_assumed_model(design):
    flight, law, _ = fly_law(_nominal(60.0), "adaptive-id", design)
    assert flight.completed
    assert np.all(np.abs(law.estimator.theta - 1.0) < 0.05), dict(zip(ID_PARAMETERS, law.estimator.theta))
    # the covariance stays bounded by the prior
    assert np.max(np.linalg.eigvalsh(law.estimator.P)) <= law.estimator.config.prior_std**2 * (1 + 1e-9)


@pytest.mark.parametrize("plant", ["model", "jsbsim"])
def test_a_midflight_thrust_loss_is_identified_within_5_s(design, plant):
    s = load_scenario(FAILURES / "thrust_06_midflight.toml", design.params)  # thrust x0.6 at 5 s
    flight, law, _ = fly_law(s, "adaptive-id", design, plant)
    log = flight.log
    before = log[(log["time_s"] > 3.0) & (log["time_s"] < 5.0)]
    window = log[(log["time_s"] > 5.0) & (log["time_s"] <= 10.0)]
    identified = np.abs(window["id_thrust_scale"] - 0.6) <= 0.06
    back = window["id_residual_sigma"] <= before["id_residual_sigma"].max()
    assert (identified | back).any(), (window["id_thrust_scale"].min(), window["id_thrust_scale"].max())
    assert np.all(np.isfinite(log.filter(like="id_").to_numpy()))

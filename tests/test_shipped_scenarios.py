"""Every shipped scenario on both plants with every law, floating-point errors trapped.

A run must end at its scenario's end time, or stop early for a physical reason (stall,
ground, envelope) recorded in its summary; a floating-point error, a NaN or a failing plant
is a bug and fails the test. Only the near-stall case (thesis case 4) may stop early: the
thesis's non-adaptive laws stall there (Figs 38-42).
"""

from pathlib import Path

import numpy as np
import pytest

from controller.laws.registry import LAW_NAMES
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1] / "scenarios"
# campaign files are another schema (tests/test_campaign.py); their base scenarios are scenarios
SCENARIOS = sorted(p for p in ROOT.rglob("*.toml") if "campaigns" not in p.parts or p.parent.name == "base")
PHYSICAL_STOPS = ("stalled past recovery", "hit the ground", "left the envelope")
MAY_STALL = {"case4-stall"}


def test_the_shipped_set_is_complete():
    names = {p.relative_to(ROOT).as_posix() for p in SCENARIOS}
    thesis = {f"thesis/{n}.toml" for n in ("design_point", "interpolation_point", "case1_elevator", "case2_thrust",
                                           "case3_cm", "case3_cdk", "case4_stall")}
    extras = {"doublet.toml", "ramp.toml", "midflight_failure.toml", "sequence.toml", "sine.toml"}
    assert thesis | extras <= names


@pytest.mark.parametrize("plant", [pytest.param("jsbsim", marks=pytest.mark.jsbsim), "model"])
@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_shipped_scenario_flies_with_every_law(design, path, plant):
    scenario = load_scenario(path)
    for law in LAW_NAMES:
        with np.errstate(all="raise"):
            flight = run_scenario(scenario, law, plant, design)
        summary = summarize(flight, scenario.reference(), scenario.name, law, plant)
        where = f"{scenario.name} / {law} / {plant}: {flight.reason}"
        if flight.completed:
            assert flight.log["time_s"].iloc[-1] == pytest.approx(scenario.duration_s), where
            assert flight.reason is None and summary["end_time_s"] == pytest.approx(scenario.duration_s)
        else:
            assert scenario.name in MAY_STALL, where
            assert flight.reason.startswith(PHYSICAL_STOPS), where
            assert flight.end_time_s < scenario.duration_s
        assert np.all(np.isfinite(flight.log[["V_fps", "gamma_deg", "alpha_deg", "h_ft", "cost"]].to_numpy())), where

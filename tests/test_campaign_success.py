"""Campaign success: end-of-run errors in still air, tracking nMAE in turbulence.

A short campaign on the assumed-model plant flies thesis case 1 in still air, light and severe
turbulence (5 s runs, to stay fast).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from fdm_bridge.campaigns.campaign import run_campaign
from fdm_bridge.campaigns.campaign_file import load_campaign
from fdm_bridge.campaigns.campaign_tables import (
    NMAE_LIMIT_GAMMA,
    NMAE_LIMIT_V,
    SSE_LIMIT_GAMMA_DEG,
    SSE_LIMIT_V_FPS,
    succeeded,
)
from fdm_bridge.flight.metrics import TRACKING_KEYS

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

GUSTS = """\
name = "gusts"
scenario = "base.toml"
laws = ["pinn"]
plant = "model"
runs = 3
seed = 3
duration_s = 5.0

[[vary]]
key = "plant.turbulence"
distribution = "grid"
values = ["none", "light", "severe"]
"""

#: A run that completed, did not stall, tracked well and ended off the command (a gust at the end).
TRACKED = {"completed": True, "stalled": False, "V_sse_fps": 1.5, "gamma_sse_deg": -0.3,
           "V_nmae": 3.0, "gamma_nmae": 0.2}


def test_turbulent_success_is_judged_on_tracking_still_air_on_the_end_of_run_error():
    assert succeeded(TRACKED, turbulent=True) and not succeeded(TRACKED)
    settled = TRACKED | {"V_sse_fps": -0.1, "gamma_sse_deg": 0.04, "V_nmae": 50.0, "gamma_nmae": 3.0}
    assert succeeded(settled) and not succeeded(settled, turbulent=True)
    assert not succeeded(TRACKED | {"gamma_nmae": NMAE_LIMIT_GAMMA + 0.01}, turbulent=True)
    assert not succeeded(TRACKED | {"V_nmae": NMAE_LIMIT_V + 0.01}, turbulent=True)
    assert not succeeded(TRACKED | {"stalled": True}, turbulent=True)
    assert not succeeded(TRACKED | {"completed": False}, turbulent=True)
    assert not succeeded(TRACKED | {"gamma_nmae": None}, turbulent=True)


@pytest.fixture(scope="module")
def gusts(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gusts")
    (folder / "base.toml").write_text((SCENARIOS / "thesis/case1_elevator.toml").read_text())
    (folder / "campaign.toml").write_text(GUSTS)
    run_campaign(load_campaign(folder / "campaign.toml"), folder / "out", workers=1, progress=False)
    return folder / "out" / "gusts"


def test_a_run_that_tracks_through_light_gusts_succeeds(gusts):
    table = pd.read_csv(gusts / "campaign.csv").set_index("plant.turbulence")
    light, severe, still = table.loc["light"], table.loc["severe"], table.loc["none"]
    # light gusts: tracked within the nMAE bounds, though its end-of-run errors are outside the still-air ones
    assert light["success"] and light["V_nmae"] <= NMAE_LIMIT_V and light["gamma_nmae"] <= NMAE_LIMIT_GAMMA
    assert abs(light["V_sse_fps"]) > SSE_LIMIT_V_FPS or abs(light["gamma_sse_deg"]) > SSE_LIMIT_GAMMA_DEG
    # severe gusts throw the flight path off by more than the bound
    assert not severe["success"] and severe["gamma_nmae"] > NMAE_LIMIT_GAMMA
    # still air keeps the end-of-run rule: 5 s is too short to settle to 0.05 deg
    assert still["success"] == (abs(still["V_sse_fps"]) <= SSE_LIMIT_V_FPS
                                and abs(still["gamma_sse_deg"]) <= SSE_LIMIT_GAMMA_DEG)
    assert not still["success"]
    # smoother controls in still air than in gusts
    assert still["elevator_smoothness_deg2"] < light["elevator_smoothness_deg2"] < severe["elevator_smoothness_deg2"]


def test_summary_has_the_medians_of_tracking_and_smoothness(gusts):
    table = pd.read_csv(gusts / "campaign.csv")
    summary = pd.read_csv(gusts / "campaign_summary.csv")
    for key in TRACKING_KEYS:  # written to 6 significant digits: up to 5e-6 relative
        assert summary.loc[0, f"{key}_median"] == pytest.approx(table[key].median(), rel=5e-6)
    assert summary.loc[0, "successes"] == 1

"""The thesis's claims for the initialised controller (Figs 14-15), flown on both plants."""

from pathlib import Path

import numpy as np
import pytest

from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import load_scenario

THESIS = Path(__file__).resolve().parent.parent / "scenarios" / "thesis"
COMMAND = {"V_fps": 3.0, "gamma_deg": 2.0}  # both scenarios: +3 ft/s and +2 deg


def _distance(log, ref):
    """Largest gap between two flights, per channel, as a fraction of the commanded change."""
    return {ch: float(np.max(np.abs(log[ch] - ref[ch]))) / size for ch, size in COMMAND.items()}


PLANTS = ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)]


@pytest.fixture(scope="module")
def flown():
    return {}


@pytest.fixture
def flights(flown, design, plant):
    """The logs of lqr, scheduled and pinn at both points on ``plant``, flown once per plant by
    the first test that asks (so under that test's ``jsbsim`` marker)."""
    if plant not in flown:
        for name in ("design_point", "interpolation_point"):
            s = load_scenario(THESIS / f"{name}.toml", design.params)
            for law in ("lqr", "scheduled", "pinn"):
                flown[plant, name, law] = run_scenario(s, law, plant, design).log
        flown[plant] = True
    return flown


@pytest.mark.parametrize("plant", PLANTS)
def test_pinn_flies_like_the_lqr_at_the_design_point(flights, plant):
    gap = _distance(flights[plant, "design_point", "pinn"], flights[plant, "design_point", "lqr"])
    assert max(gap.values()) < 0.02, gap


JSBSIM_FINDING = pytest.mark.xfail(
    strict=True,
    reason=(
        "finding: on JSBSim the claim fails by a hair (measured: pinn 0.334 %, scheduled 0.326 % of the "
        "commanded change from the LQR designed at 209 ft/s, 4,000 ft); the three laws' gains differ by "
        "under 0.6 %, and on JSBSim the plant-model mismatch, common to all three, shapes the responses"
    ),
)


@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=[pytest.mark.jsbsim, JSBSIM_FINDING])])
def test_pinn_at_least_as_close_as_scheduling_to_an_lqr_designed_at_the_interpolation_point(flights, plant):
    # the lqr law is designed at the scenario's initial condition (209 ft/s, 4,000 ft)
    ref = flights[plant, "interpolation_point", "lqr"]
    pinn = max(_distance(flights[plant, "interpolation_point", "pinn"], ref).values())
    scheduled = max(_distance(flights[plant, "interpolation_point", "scheduled"], ref).values())
    assert pinn <= scheduled, (pinn, scheduled)

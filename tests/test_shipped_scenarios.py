"""Every shipped scenario on both plants, floating-point errors trapped.

A run must end at its scenario's end time, or stop early for a physical reason (stall,
ground, envelope) recorded in its summary; a floating-point error, a NaN or a failing plant
is a bug and fails the test. Only the near-stall case (thesis case 4) may stop early: the
thesis's non-adaptive laws stall there (Figs 38-42).

What is flown (thinned from every scenario x every law x both plants, 266 flights, to 158):

* every law on both plants on a representative set (``EVERY_LAW``): the thesis's failure
  cases (every failure kind the shipped files use: elevator effectiveness, thrust, Cm_alpha
  with Cm_q, CDk), the stall case, a failure in mid-flight, and commands of every shape
  (step, a step sequence, ramp, doublet, sine); ``test_the_representative_set_covers`` checks
  that it still does when scenarios are added;
* every other shipped scenario on both plants with one law, the laws taken in turn, so that
  each file is known to load and fly (``ONE_LAW``). Dropped: their flights with the other six
  laws. They add no path the representative set does not exercise: the design and
  interpolation points are plain steps (and are flown by lqr, scheduled and pinn in
  test_thesis_claims.py), the issue-8 failures (scenarios/failures) are the same failure
  kinds at larger scales (flown by pinn, adaptive-id and oracle on JSBSim in
  test_identification.py), the campaign base is thesis case 3 with Cm_alpha alone, and the
  thrust loss in a climb repeats the thrust failure from a climbing trim.
"""

from pathlib import Path

import numpy as np
import pytest

from controller.design.aircraft import aircraft_design
from controller.laws.registry import LAW_NAMES
from fdm_bridge.flight.commands import SHAPES
from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.metrics import summarize
from fdm_bridge.flight.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1] / "scenarios"
# campaign files are another schema (tests/test_campaign.py); their base scenarios are scenarios
SCENARIOS = sorted(p for p in ROOT.rglob("*.toml") if "campaigns" not in p.parts or p.parent.name == "base")
PHYSICAL_STOPS = ("stalled past recovery", "hit the ground", "left the envelope")
MAY_STALL = {"case4-stall"}
PLANTS = [pytest.param("jsbsim", marks=pytest.mark.jsbsim), "model"]
EVERY_LAW = ("thesis/case1_elevator", "thesis/case2_thrust", "thesis/case3_cm", "thesis/case3_cdk",
             "thesis/case4_stall", "midflight_failure", "sequence", "ramp", "doublet", "sine")


def _key(path: Path) -> str:
    return path.relative_to(ROOT).with_suffix("").as_posix()


REPRESENTATIVE = [p for p in SCENARIOS if _key(p) in EVERY_LAW]
OTHERS = [p for p in SCENARIOS if _key(p) not in EVERY_LAW]
ONE_LAW = [(p, LAW_NAMES[i % len(LAW_NAMES)]) for i, p in enumerate(OTHERS)]


def test_the_shipped_set_is_complete():
    names = {p.relative_to(ROOT).as_posix() for p in SCENARIOS}
    thesis = {f"thesis/{n}.toml" for n in ("design_point", "interpolation_point", "case1_elevator", "case2_thrust",
                                           "case3_cm", "case3_cdk", "case4_stall")}
    extras = {"doublet.toml", "ramp.toml", "midflight_failure.toml", "sequence.toml", "sine.toml"}
    assert thesis | extras <= names
    assert {_key(p) for p in REPRESENTATIVE} == set(EVERY_LAW)


def test_the_representative_set_covers_every_shape_and_failure_kind():
    every, chosen = [load_scenario(p) for p in SCENARIOS], [load_scenario(p) for p in REPRESENTATIVE]
    assert {c.shape for s in chosen for c in s.command} == set(SHAPES)
    assert {f.kind for s in chosen for f in s.fault} == {f.kind for s in every for f in s.fault}
    assert any(f.t_s > 0 for s in chosen for f in s.fault)  # a failure in mid-flight
    assert any(len(s.command) >= 3 for s in chosen)  # a sequence of commands
    assert set(MAY_STALL) <= {s.name for s in chosen}


def _fly_and_check(path, law, plant):
    """Fly a shipped scenario as ``acfc run`` does: the laws of its own design aircraft's design
    (a stock aircraft's scenario with the Bonanza's design would take the Bonanza's model as
    the plant aircraft's: ``fdm_bridge.flight.setup.plant_model``)."""
    scenario = load_scenario(path)
    design = aircraft_design(scenario.design_aircraft)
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


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("law", LAW_NAMES)
@pytest.mark.parametrize("path", REPRESENTATIVE, ids=[_key(p) for p in REPRESENTATIVE])
def test_a_representative_scenario_flies_with_every_law(path, law, plant):
    _fly_and_check(path, law, plant)


@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize(("path", "law"), ONE_LAW, ids=[f"{_key(p)}-{law}" for p, law in ONE_LAW])
def test_every_other_shipped_scenario_flies(path, law, plant):
    _fly_and_check(path, law, plant)

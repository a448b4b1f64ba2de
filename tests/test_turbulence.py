"""Turbulence: MIL-F-8785C scales and intensities, Dryden gusts, seeded flights on both plants."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fdm_bridge.flight.loop import run_scenario
from fdm_bridge.flight.scenario import parse_scenario
from fdm_bridge.plants.turbulence import KNOT_FPS, LEVELS, DrydenGusts, dryden_scales

CASE1 = Path(__file__).resolve().parents[1] / "scenarios" / "thesis" / "case1_elevator.toml"


def test_low_altitude_scales_by_hand():
    # MIL-F-8785C Figs 10-11 at 500 ft, moderate (W20 = 30 kt): f = 0.177 + 0.000823 * 500 = 0.5885
    s = dryden_scales(500.0, LEVELS["moderate"])
    assert s.L_w_ft == 500.0
    assert s.L_u_ft == pytest.approx(500.0 / 0.5885**1.2)
    assert s.sigma_w_fps == pytest.approx(3.0 * KNOT_FPS)
    assert s.sigma_u_fps == pytest.approx(3.0 * KNOT_FPS / 0.5885**0.4)


def test_high_altitude_chart_and_continuity():
    assert dryden_scales(3750.0, LEVELS["light"]).sigma_w_fps == pytest.approx(7.4)
    assert dryden_scales(7500.0, LEVELS["severe"]).L_u_ft == 1750.0
    for level in LEVELS.values():
        for h in (1000.0, 2000.0):
            below, above = dryden_scales(h - 1e-6, level), dryden_scales(h + 1e-6, level)
            for name in ("L_u_ft", "L_w_ft", "sigma_u_fps", "sigma_w_fps"):
                assert getattr(below, name) == pytest.approx(getattr(above, name), abs=1e-3), (level.name, h, name)
    # intensity grows with severity at every altitude
    for h in (300.0, 3000.0, 12000.0):
        light, moderate, severe = (dryden_scales(h, LEVELS[n]).sigma_w_fps for n in ("light", "moderate", "severe"))
        assert light < moderate < severe


@pytest.mark.parametrize("level", sorted(LEVELS))
def test_dryden_gusts_have_the_specified_rms(level):
    # 200 ft: short scales (L_w = 200 ft, L_u = 730 ft), so 2,000 s hold 500-1,800 correlation
    # times (rms within ~5 %)
    gusts = DrydenGusts(LEVELS[level], 181.23, 200.0, 0.05, seed=11)
    n = 40_000
    u, w = np.empty(n), np.empty(n)
    for k in range(n):
        u[k], w[k] = gusts.u_g_fps, gusts.w_g_fps
        gusts.advance()
    assert np.std(u[1000:]) == pytest.approx(gusts.scales.sigma_u_fps, rel=0.10)
    assert np.std(w[1000:]) == pytest.approx(gusts.scales.sigma_w_fps, rel=0.10)
    # the vertical gust's spectrum keeps more high frequency than the first-order u filter:
    # its step-to-step change relative to its rms is larger
    assert np.std(np.diff(w)) / np.std(w) > np.std(np.diff(u)) / np.std(u)


def _scenario(plant: str, turbulence: str, seed: int):
    data = tomllib.loads(CASE1.read_text())
    data["plant"] = {"kind": plant, "turbulence": turbulence, "seed": seed}
    return parse_scenario(data, str(CASE1))


def _roughness(log: pd.DataFrame) -> tuple[float, float]:
    """Rms step-to-step change of airspeed (ft/s) and angle of attack (deg)."""
    return float(log["V_fps"].diff().std()), float(log["alpha_deg"].diff().std())


@pytest.mark.parametrize("plant", ["model", pytest.param("jsbsim", marks=pytest.mark.jsbsim)])
def test_turbulence_is_seeded_and_makes_a_measurable_difference(design, plant):
    calm = run_scenario(_scenario(plant, "none", 0), "pinn", plant, design)
    light = run_scenario(_scenario(plant, "light", 3), "pinn", plant, design)
    again = run_scenario(_scenario(plant, "light", 3), "pinn", plant, design)
    other = run_scenario(_scenario(plant, "light", 4), "pinn", plant, design)
    severe = run_scenario(_scenario(plant, "severe", 3), "pinn", plant, design)
    assert all(f.completed for f in (calm, light, again, other, severe))
    pd.testing.assert_frame_equal(light.log, again.log)  # same seed, identical log
    assert not np.allclose(light.log["alpha_deg"], other.log["alpha_deg"])
    V_calm, alpha_calm = _roughness(calm.log)
    V_light, alpha_light = _roughness(light.log)
    V_severe, alpha_severe = _roughness(severe.log)
    assert V_light > 20 * V_calm and alpha_light > 10 * alpha_calm
    assert V_severe > 2 * V_light and alpha_severe > 2 * alpha_light
    assert light.log["cost"].iloc[-1] > 3 * calm.log["cost"].iloc[-1]


@pytest.mark.jsbsim
def test_both_plants_fly_the_same_intensity(design):
    # JSBSim's Milspec and the model plant's Dryden gusts are different random sequences:
    # compare the rms step-to-step changes over a few seeds (measured ratios 0.9-1.1)
    ratios = []
    for seed in (1, 2, 3):
        model = _roughness(run_scenario(_scenario("model", "moderate", seed), "pinn", "model", design).log)
        jsbsim = _roughness(run_scenario(_scenario("jsbsim", "moderate", seed), "pinn", "jsbsim", design).log)
        ratios.append(np.array(model) / np.array(jsbsim))
    mean = np.mean(ratios, axis=0)
    assert mean == pytest.approx([1.0, 1.0], rel=0.25), mean


def test_still_air_model_plant_is_unchanged_by_the_gust_code(design):
    # turbulence "none" flies the model exactly as before: airspeed = inertial speed, alpha = theta - gamma
    log = run_scenario(_scenario("model", "none", 5), "pinn", "model", design).log
    assert np.allclose(log["alpha_deg"], log["theta_deg"] - log["gamma_deg"], atol=1e-9)
    assert math.isclose(log["V_fps"].iloc[0], 181.23, rel_tol=1e-9)

"""A lift-slope failure takes the lift's moment about the CG with it, alike on both plants.

JSBSim applies a lift force at the aircraft's aerodynamic reference point, so where that point
is not the CG (the stock pa28's lies 14 in behind it, ``lift_arm_mac`` -0.22) the lift-slope
failure also changes the pitch stiffness, and the aircraft's own ``Cm_alpha`` terms, which the
``cm_alpha`` failure scales, are only part of the stiffness about the CG. Before
``ModelParams.lift_arm_mac`` the assumed model's failures differed from JSBSim's there: a lift
slope x0.5 left the model's ``Cm_alpha`` unchanged where JSBSim's moved by +0.66, and
``cm_alpha`` x0.5 moved the model's by +1.17 against JSBSim's +0.51, so the oracle, told the
failure, was designed on another aircraft (5.8x the PINN's cost on a pa28 pair of them).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.assumed.model import failed_terms
from controller.assumed.params import load_params
from fdm_bridge.cli import main
from fdm_bridge.derive.aero_fit import _rate_fit, fit_lift_arm, perturbation_samples
from fdm_bridge.derive.probe import AeroProbe
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

pytestmark = pytest.mark.jsbsim

_CONDITION = {"pa28": (155.0, 2500.0), "bonanza": (200.0, 5000.0)}


def _stiffness(probe, params, trim, fault: str | None, scale: float) -> float:
    """dCm/dalpha of JSBSim's static moment about the CG (alpha-dot term removed) at ``trim``."""
    rows = []
    for d_deg in (-1.5, 0.0, 1.5):
        if fault == "cm_alpha_scale":
            probe.plant.set_property(jp.FAULT_MULTIPLIERS[fault].name, scale)
        s = probe.sample(trim.V_fps, trim.h_ft, trim.alpha_rad + math.radians(d_deg), 0.0, trim.elevator_rad,
                         lift_scale=scale if fault == "cl_alpha_scale" else 1.0)
        probe.plant.set_property(jp.FAULT_MULTIPLIERS["cm_alpha_scale"].name, 1.0)
        rows.append((s.alpha_rad, s.Cm - params.Cm_alphadot * s.adot_hat))
    a, cm = np.array(rows).T
    return float(np.polyfit(a, cm, 1)[0])


@pytest.fixture(scope="module", params=sorted(_CONDITION))
def trimmed(request):
    name = request.param
    plant = JSBSimPlant(name)
    trim = plant.trim(*_CONDITION[name], 0.0)
    return name, AeroProbe(plant, (1.0, 1.0)), load_params(aircraft=name), trim


@pytest.mark.parametrize("fault", ["cl_alpha_scale", "cm_alpha_scale"])
def test_a_pitch_stiffness_failure_is_the_same_on_jsbsim_and_on_the_assumed_model(trimmed, fault):
    name, probe, params, trim = trimmed
    clean = _stiffness(probe, params, trim, None, 1.0)
    on_jsbsim = _stiffness(probe, params, trim, fault, 0.5) - clean
    on_model = failed_terms(params.with_faults(**{fault: 0.5}))["Cm_alpha"] - params.Cm_alpha
    # measured: pa28 lift slope +0.655 / +0.644, Cm_alpha terms +0.511 / +0.531; Bonanza 0 / 0, +0.380 / +0.380
    assert on_model == pytest.approx(on_jsbsim, abs=0.05), (name, fault)
    if name == "pa28" and fault == "cl_alpha_scale":
        assert on_jsbsim > 0.5  # the lift behind the CG: less of it, less stiffness
    if name == "bonanza" and fault == "cl_alpha_scale":
        assert on_jsbsim == pytest.approx(0.0, abs=1e-9) and on_model == 0.0  # the lift at the CG


def test_the_derived_lift_arm_is_the_reference_points_geometry():
    # derive-model measures the arm with the plant's own failure; without one it takes the geometry
    plant = JSBSimPlant("pa28")
    trims = [plant.trim(*_CONDITION["pa28"], 0.0)]
    probe = AeroProbe(plant, (1.0, 1.0))
    groups = perturbation_samples(probe, trims)
    rates = (_rate_fit(groups, "CL"), _rate_fit(groups, "Cm"))
    measured, how = fit_lift_arm(probe, trims, rates, math.radians(10.0), load_params(aircraft="pa28").CL0)
    probe.lift_failure = False
    geometric, _ = fit_lift_arm(probe, trims, rates, math.radians(10.0), load_params(aircraft="pa28").CL0)
    assert "fault/cl-alpha-scale" in how
    assert measured["arm"] == pytest.approx(-0.224, abs=0.005)  # pa28.xml: AERORP 14.2 in aft of the CG, 63 in chord
    assert geometric["arm"] == pytest.approx(measured["arm"], abs=0.005)
    assert plant.get_property(jp.FAULT_MULTIPLIERS["cl_alpha_scale"].name) == 1.0  # the probe leaves it clean


def test_a_stock_aircraft_without_a_plant_file_gets_the_geometric_arm(tmp_path):
    # no acfc folder, so no failures to measure with (fdm_bridge.derive.stock)
    out = tmp_path / "m.toml"
    assert main(["derive-model", "--aircraft", "c172r", "--speeds", "150,170", "--altitudes", "2000",
                 "--gammas", "0,3", "--out", str(out)]) == 0
    assert "aerodynamic reference point about the CG (metrics/aero-rp-*-in" in out.read_text()
    assert abs(load_params(out).lift_arm_mac) < 0.05  # c172r.xml: AERORP 2.0 in ahead of and 22.2 in above the CG

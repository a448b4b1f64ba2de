"""The failure catalogue as the one source, and the lift-curve-slope failure (cl_alpha) it adds.

The catalogue's tables must agree with each other and with the aircraft; the new kind must
act in its physical direction on both plants (less lift at the same alpha: a higher trimmed
alpha, a sink after its onset) and not before its onset.
"""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np
import pytest

from controller.assumed.envelope import stall_speed_fps
from controller.assumed.failures import FAILURES, MULTIPLIERS, FailureMultipliers, apply_failures
from controller.assumed.model import cl_max, lift_static
from controller.assumed.trim import trim as trim_model
from controller.online.identification import ID_PARAMETERS
from fdm_bridge.errors import FaultError
from fdm_bridge.flight.scenario import ScenarioError, parse_scenario
from fdm_bridge.flight.yardstick import known_failures
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.faults import jsbsim_writes
from fdm_bridge.plants.model_plant import ModelPlant

V0_FPS, H0_FT = 181.23, 3000.0
ONSET_S = 2.0


def _scenario(faults):
    return parse_scenario({"name": "failures-test", "duration_s": 10.0, "initial": {"V_fps": V0_FPS, "h_ft": H0_FT},
                           "fault": faults}, "<test>")


# --- the catalogue's tables agree ---------------------------------------------------------------
def test_every_multiplier_has_exactly_one_kind_and_one_property():
    owners = [f.model_parameter for f in FAILURES.values() if f.model_parameter in MULTIPLIERS]
    assert sorted(owners) == sorted(MULTIPLIERS) == sorted(f.name for f in fields(FailureMultipliers))
    assert sorted(jp.FAULT_MULTIPLIERS) == sorted(MULTIPLIERS)
    assert jp.FAULT_MULTIPLIERS["cl_alpha_scale"].name == "fault/cl-alpha-scale"
    assert all(jp.CATALOGUE[p.name].writable for p in jp.FAULT_MULTIPLIERS.values())


def test_identification_learns_the_identifiable_multipliers_in_catalogue_order():
    assert ID_PARAMETERS == ("elevator_effectiveness", "thrust_scale", "cm_alpha_scale", "cm_q_scale", "cdk_scale")
    assert set(ID_PARAMETERS) <= set(MULTIPLIERS)
    assert "cl_alpha_scale" not in ID_PARAMETERS


def test_every_kind_has_its_jsbsim_writes(params):
    for fk in FAILURES.values():
        value = None if fk.value_optional else (9.0 if fk.unit == "deg" else 0.8)
        writes = jsbsim_writes(fk, value, params.elevator_max_rad / 2)
        assert writes and all(prop.writable for prop in writes)


def test_the_oracle_is_told_what_the_catalogue_says():
    s = _scenario([{"kind": "cl_alpha", "scale": 0.8, "t_s": 1.0}, {"kind": "elevator_stuck", "t_s": 2.0},
                   {"kind": "alpha_stall", "deg": 9.0, "t_s": 3.0}])
    told = known_failures(s)
    assert [(f.t_s, f.changes) for f in told] == [(1.0, {"cl_alpha_scale": 0.8}), (3.0, {"alpha_stall_rad": math.radians(9.0)})]


def test_apply_failures_converts_the_stall_angle_once(params):
    p = apply_failures(params, {"alpha_stall": 9.0, "cl_alpha": 0.8, "elevator_stuck": -3.0})
    assert p.alpha_stall_rad == math.radians(9.0) and p.failures.cl_alpha_scale == 0.8
    assert apply_failures(params, {}) is params


# --- cl_alpha in the assumed model -----------------------------------------------------------------
def test_cl_alpha_scales_the_lift_above_cl0_and_lowers_clmax(params):
    failed = params.with_faults(cl_alpha_scale=0.8)
    alpha = np.radians(np.linspace(-5.0, 20.0, 26))
    np.testing.assert_allclose(lift_static(alpha, failed) - params.CL0, 0.8 * (lift_static(alpha, params) - params.CL0),
                               rtol=1e-12, atol=1e-15)
    # the stall angle stays: CLmax = CL0 + 0.8 (CLmax_clean - CL0), so the stall speed rises
    assert cl_max(failed) == pytest.approx(params.CL0 + 0.8 * (cl_max(params) - params.CL0), rel=1e-12)
    ratio = stall_speed_fps(H0_FT, failed) / stall_speed_fps(H0_FT, params)
    assert ratio == pytest.approx(math.sqrt(cl_max(params) / cl_max(failed)), rel=1e-12) and ratio > 1.05


def test_cl_alpha_raises_the_trimmed_alpha_of_the_assumed_model(params):
    clean, failed = (trim_model(V0_FPS, H0_FT, p) for p in (params, params.with_faults(cl_alpha_scale=0.8)))
    # the lift above CL0 needed is nearly the same, so alpha ~ alpha_clean / 0.8 (elevator lift aside)
    assert failed.alpha_rad == pytest.approx(clean.alpha_rad / 0.8, rel=0.05)
    assert math.degrees(failed.alpha_rad - clean.alpha_rad) > 0.6


# --- cl_alpha on both plants ----------------------------------------------------------------------
def _sink_after_onset(plant_factory, duration_s=8.0):
    """Fly a clean and a failed plant on the clean trim controls; the failed one gets cl_alpha
    0.8 at ONSET_S. Returns ``(times, clean [gamma, h], failed [gamma, h])``."""
    logs = []
    for failed in (False, True):
        plant = plant_factory()
        info = plant.trim(V0_FPS, H0_FT)
        log = []
        for k in range(round(duration_s / plant.dt_s)):
            if failed and k * plant.dt_s >= ONSET_S - 1e-9 and "cl_alpha" not in plant.failures_in_force():
                plant.apply_fault("cl_alpha", 0.8)
            log.append((k * plant.dt_s, plant.gamma_rad, plant.h_ft))
            plant.step(info.throttle_norm, info.elevator_rad)
        logs.append(np.array(log))
    return logs[0][:, 0], logs[0][:, 1:], logs[1][:, 1:]


def _assert_sinks_only_after_onset(t, clean, failed):
    before = t <= ONSET_S + 1e-9
    assert np.array_equal(clean[before], failed[before])
    after = t > ONSET_S + 1.0
    assert np.all(failed[after, 0] < clean[after, 0] - math.radians(0.5))  # flight path bends down
    assert failed[-1, 1] < clean[-1, 1] - 20.0  # and the aircraft sinks (ft)


def test_cl_alpha_model_plant_sinks_after_onset_not_before():
    _assert_sinks_only_after_onset(*_sink_after_onset(ModelPlant))


def test_cl_alpha_model_plant_trims_at_a_higher_alpha():
    clean, failed = ModelPlant(), ModelPlant()
    failed.apply_fault("cl_alpha", 0.8)
    assert failed.failures_in_force() == {"cl_alpha": 0.8} and failed.params.failures.cl_alpha_scale == 0.8
    assert math.degrees(failed.trim(V0_FPS, H0_FT).alpha_rad - clean.trim(V0_FPS, H0_FT).alpha_rad) > 0.6


@pytest.mark.jsbsim
def test_cl_alpha_jsbsim_sinks_after_onset_not_before():
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

    _assert_sinks_only_after_onset(*_sink_after_onset(JSBSimPlant))


@pytest.mark.jsbsim
def test_cl_alpha_jsbsim_trims_at_a_higher_alpha_like_the_model(params):
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

    clean, failed = JSBSimPlant(), JSBSimPlant()
    failed.apply_fault("cl_alpha", 0.8)
    assert failed.get_property("fault/cl-alpha-scale") == 0.8
    rise_jsbsim = failed.trim(V0_FPS, H0_FT).alpha_rad - clean.trim(V0_FPS, H0_FT).alpha_rad
    rise_model = (trim_model(V0_FPS, H0_FT, params.with_faults(cl_alpha_scale=0.8)).alpha_rad
                  - trim_model(V0_FPS, H0_FT, params).alpha_rad)
    assert math.degrees(rise_jsbsim) > 0.6
    assert rise_jsbsim == pytest.approx(rise_model, rel=0.05)  # the same term in both (0.76 vs 0.77 deg)


# --- validation ---------------------------------------------------------------------------------
def test_scenario_accepts_cl_alpha_in_range():
    s = _scenario([{"kind": "cl_alpha", "scale": 0.8, "t_s": 1.0}])
    assert s.fault[0].value == 0.8


@pytest.mark.parametrize("fault, key, allowed", [
    ({"kind": "cl_alpha", "scale": 0.0}, "fault[0].scale", "> 0 and <= 2"),
    ({"kind": "cl_alpha", "scale": 2.5}, "fault[0].scale", "> 0 and <= 2"),
    ({"kind": "cl_alpha", "deg": 3.0}, "fault[0].deg", "takes 'scale'"),
    ({"kind": "cl_alpha"}, "fault[0].scale", "required"),
])
def test_scenario_rejects_cl_alpha_out_of_range(fault, key, allowed):
    with pytest.raises(ScenarioError) as err:
        _scenario([fault])
    msg = str(err.value)
    assert "\n" not in msg and f"'{key}'" in msg and allowed in msg, msg


@pytest.mark.parametrize("value", [0.0, 2.5, math.nan, None])
def test_plant_rejects_cl_alpha_out_of_range(value):
    with pytest.raises(FaultError, match="cl_alpha"):
        ModelPlant().apply_fault("cl_alpha", value)


def test_the_readme_fault_table_lists_every_kind_with_its_flags():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    rows = {line.split("|")[1].strip().strip("`"): [c.strip() for c in line.split("|")[4:6]]
            for line in readme.splitlines() if line.startswith("| `")}
    for fk in FAILURES.values():
        assert rows.get(fk.kind) == [("yes" if fk.told_to_oracle else "no"), ("yes" if fk.identifiable else "no")], fk.kind

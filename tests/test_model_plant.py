"""The assumed-model plant: trim, integration, control conditioning and the fault catalogue."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.assumed.propulsion import thrust_lbf
from controller.assumed.trim import trim as trim_model
from controller.errors import TrimError
from fdm_bridge.errors import FaultError, PlantError
from fdm_bridge.plants.model_plant import ModelPlant
from fdm_bridge.plants.plant import Plant

V0_FPS, H0_FT = 181.23, 3000.0


def run(plant, info, duration_s, elevator_delta_rad=0.0):
    for _ in range(int(round(duration_s / plant.dt_s))):
        plant.step(info.throttle_norm, info.elevator_rad + elevator_delta_rad)


def test_is_a_plant():
    plant = ModelPlant()
    plant.trim(V0_FPS, H0_FT)
    assert isinstance(plant, Plant)


def test_trim_is_the_assumed_model_trim_and_holds(params):
    plant = ModelPlant(params)
    info = plant.trim(V0_FPS, H0_FT)
    op = trim_model(V0_FPS, H0_FT, params)
    assert info.alpha_rad == op.alpha_rad and info.throttle_norm == op.u0[0] and info.elevator_rad == op.u0[1]
    run(plant, info, 10.0)
    assert plant.time_s == pytest.approx(10.0)
    np.testing.assert_allclose(plant.state().to_array(), op.x0, atol=1e-9)
    assert plant.h_ft == pytest.approx(H0_FT, abs=1e-6)


def test_altitude_integrates_rate_of_climb(params):
    plant = ModelPlant(params)
    gamma = math.radians(2.0)
    info = plant.trim(V0_FPS, H0_FT, gamma)
    plant.step(info.throttle_norm, info.elevator_rad)
    # trimmed climb: the state barely changes in one step, so dh = V sin(gamma) dt
    assert plant.h_ft - H0_FT == pytest.approx(V0_FPS * math.sin(gamma) * plant.dt_s, rel=1e-6)


def test_elevator_rate_limit_and_travel(params):
    plant = ModelPlant(params)
    info = plant.trim(V0_FPS, H0_FT)
    plant.step(info.throttle_norm, info.elevator_rad + math.radians(10.0))
    assert plant.elevator_rad - info.elevator_rad == pytest.approx(params.elevator_rate_radps * plant.dt_s)
    for _ in range(20):
        plant.step(info.throttle_norm, math.radians(40.0))
    assert plant.elevator_rad == pytest.approx(params.elevator_max_rad)


def test_throttle_is_clipped(params):
    a, b = ModelPlant(params), ModelPlant(params)
    ia, ib = a.trim(V0_FPS, H0_FT), b.trim(V0_FPS, H0_FT)
    a.step(2.0, ia.elevator_rad)
    b.step(1.0, ib.elevator_rad)
    assert a.state() == b.state()


def _after(kind, value, duration_s=5.0, elevator_delta_rad=0.0, fault_at_s=0.0):
    plant = ModelPlant()
    info = plant.trim(V0_FPS, H0_FT)
    run(plant, info, fault_at_s)
    plant.apply_fault(kind, value)
    run(plant, info, duration_s - fault_at_s, elevator_delta_rad)
    return plant


def test_thrust_fault_scales_thrust_and_decays_speed(params):
    plant = _after("thrust", 0.8, duration_s=0.0)
    assert plant.params.failures.thrust_scale == 0.8
    assert thrust_lbf(V0_FPS, H0_FT, 0.5, plant.params) == pytest.approx(0.8 * thrust_lbf(V0_FPS, H0_FT, 0.5, params))
    assert _after("thrust", 0.8).V_fps < V0_FPS - 0.5


@pytest.mark.parametrize("kind, field", [("cm_alpha", "cm_alpha_scale"), ("cm_q", "cm_q_scale"),
                                         ("cdk", "cdk_scale"), ("elevator_effectiveness", "elevator_effectiveness")])
def test_scale_faults_set_their_parameter(kind, field):
    assert getattr(_after(kind, 1.1, duration_s=0.0).params.failures, field) == 1.1


def test_elevator_effectiveness_halves_the_pitch_response():
    base = _after("elevator_effectiveness", 1.0, 1.0, math.radians(-2.0))
    failed = _after("elevator_effectiveness", 0.5, 1.0, math.radians(-2.0))
    assert failed.q_radps / base.q_radps == pytest.approx(0.5, abs=0.05)


def test_cdk_fault_changes_drag():
    assert _after("cdk", 1.5).V_fps < V0_FPS - 0.5 < V0_FPS + 0.5 < _after("cdk", 0.5).V_fps


def test_alpha_stall_fault_in_deg():
    plant = _after("alpha_stall", 9.0, duration_s=0.0)
    assert plant.params.alpha_stall_rad == pytest.approx(math.radians(9.0))


def test_elevator_stuck_at_current_deflection():
    plant = ModelPlant()
    info = plant.trim(V0_FPS, H0_FT)
    plant.apply_fault("elevator_stuck")
    run(plant, info, 2.0, math.radians(-5.0))
    assert plant.elevator_rad == info.elevator_rad
    assert abs(plant.q_radps) < 1e-9


def test_fault_at_5_s_acts_from_5_s():
    base, failed = ModelPlant(), ModelPlant()
    info = base.trim(V0_FPS, H0_FT)
    failed.trim(V0_FPS, H0_FT)
    run(base, info, 5.0)
    run(failed, info, 5.0)
    assert failed.state() == base.state()
    failed.apply_fault("thrust", 0.5)
    base.step(info.throttle_norm, info.elevator_rad)
    failed.step(info.throttle_norm, info.elevator_rad)
    assert failed.V_fps < base.V_fps


def test_errors():
    with pytest.raises(PlantError):
        ModelPlant().step(0.5, 0.0)
    with pytest.raises(TrimError):
        ModelPlant().trim(400.0, H0_FT)
    with pytest.raises(FaultError):
        ModelPlant().apply_fault("thrust", -0.1)
    with pytest.raises(FaultError):
        ModelPlant().apply_fault("wing_off", 1.0)
    with pytest.raises(FaultError):
        ModelPlant().apply_fault("elevator_stuck", 40.0)

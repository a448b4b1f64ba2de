"""The JSBSim Bonanza flown for real (no mocks): trim, free flight, each failure, the errors.

Reference numbers are the assumed model's (controller.assumed.trim) or an unfailed JSBSim run of
the same manoeuvre; each failure must move the response in the direction physics says.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.assumed.envelope import max_level_speed_fps, min_thrust_speed_fps
from controller.assumed.params import load_params
from controller.assumed.trim import trim as trim_model
from controller.errors import TrimError
from fdm_bridge.errors import AircraftNotFoundError, FaultError, PlantError, PlantTrimError, UnknownPropertyError
from fdm_bridge.plants.jsbsim_aircraft import FRAME_DT_S
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.plant import Plant

pytestmark = pytest.mark.jsbsim

V0_FPS, H0_FT = 181.23, 3000.0  # thesis cases 1-4


@pytest.fixture(autouse=True)
def _elsewhere(tmp_path, monkeypatch):
    """Run from an unrelated folder: the aircraft must be found independently of the cwd."""
    monkeypatch.chdir(tmp_path)


def fly(plant, trim_info, duration_s, elevator_delta_rad=0.0, step_at_s=0.0, faults_at=()):
    """Hold the trim controls (plus an elevator step) and log ``[t, V, gamma, q, alpha, h]``.

    ``faults_at`` is a sequence of ``(t_s, kind, value)`` applied when the time is reached.
    """
    pending = list(faults_at)
    log = []
    for _ in range(int(round(duration_s / plant.dt_s))):
        for f in [f for f in pending if plant.time_s >= f[0] - 1e-9]:
            plant.apply_fault(f[1], f[2])
            pending.remove(f)
        de = trim_info.elevator_rad + (elevator_delta_rad if plant.time_s >= step_at_s - 1e-9 else 0.0)
        plant.step(trim_info.throttle_norm, de)
        log.append((plant.time_s, plant.V_fps, plant.gamma_rad, plant.q_radps, plant.alpha_rad, plant.h_ft))
    return np.array(log)


T, V, GAMMA, Q, ALPHA, H = range(6)


def test_is_a_plant():
    plant = JSBSimPlant()
    plant.trim(V0_FPS, H0_FT)
    assert isinstance(plant, Plant)


@pytest.mark.parametrize("V_fps, h_ft", [(181.23, 3000.0), (211.74, 5000.0), (200.0, 10000.0)])
def test_trim_matches_assumed_model(V_fps, h_ft):
    plant = JSBSimPlant()
    info = plant.trim(V_fps, h_ft)
    op = trim_model(V_fps, h_ft, load_params())
    assert info.V_fps == pytest.approx(V_fps, abs=0.01)
    assert info.h_ft == pytest.approx(h_ft, abs=0.5)
    assert abs(info.gamma_rad) < 1e-4
    # same aerodynamics and mass: alpha and elevator agree closely (6-DOF and thrust line aside)
    assert abs(info.alpha_rad - op.alpha_rad) < math.radians(1.0)
    assert abs(info.elevator_rad - op.u0[1]) < math.radians(0.5)
    assert 0.0 < info.throttle_norm < 1.0
    assert plant.get_property("propulsion/engine/engine-rpm") == pytest.approx(2700.0, abs=1.0)  # governed, rated


def test_left_alone_after_trim_flies_60_s_bounded():
    plant = JSBSimPlant()
    info = plant.trim(V0_FPS, H0_FT)
    log = fly(plant, info, 60.0)
    assert log[-1, T] == pytest.approx(60.0)
    assert np.all(np.isfinite(log))
    assert np.max(np.abs(log[:, V] - V0_FPS)) < 2.0
    assert np.max(np.abs(log[:, GAMMA])) < math.radians(0.5)
    assert np.max(np.abs(log[:, Q])) < math.radians(0.5)
    assert np.max(np.abs(log[:, H] - H0_FT)) < 30.0
    assert abs(plant.get_property("attitude/phi-deg")) < 0.5  # wings held level (lateral SAS)


def _max_bank_in_a_manoeuvre_deg(sas_on: float) -> tuple[float, float]:
    """Max |bank| and heading change over 60 s: +0.15 throttle for 20 s, -1 deg elevator for 2 s."""
    plant = JSBSimPlant()
    info = plant.trim(V0_FPS, H0_FT)
    plant.set_property("fcs/lateral-sas-on", sas_on)
    worst = 0.0
    for k in range(round(60.0 / plant.dt_s)):
        t = k * plant.dt_s
        plant.step(info.throttle_norm + (0.15 if 5.0 <= t < 25.0 else 0.0),
                   info.elevator_rad - (math.radians(1.0) if 5.0 <= t < 7.0 else 0.0))
        worst = max(worst, abs(plant.get_property("attitude/phi-deg")))
    heading = (plant.get_property("attitude/psi-deg") + 180.0) % 360.0 - 180.0
    return worst, abs(heading)


def test_lateral_sas_holds_the_wings_level_through_a_longitudinal_manoeuvre():
    bank_on, heading_on = _max_bank_in_a_manoeuvre_deg(1.0)
    bank_off, heading_off = _max_bank_in_a_manoeuvre_deg(0.0)
    assert bank_on < 0.5 and heading_on < 2.0  # measured 0.24 deg, 0.8 deg
    assert bank_off > 2.0 and heading_off > 10.0  # the bare spiral: 5.1 deg, 27 deg


def _speed_change_after_10_s(kind, value):
    plant = JSBSimPlant()
    info = plant.trim(V0_FPS, H0_FT)
    return fly(plant, info, 10.0, faults_at=[(0.0, kind, value)])[-1, V] - V0_FPS


def test_thrust_loss_decays_speed():
    assert _speed_change_after_10_s("thrust", 0.8) < -1.0
    assert _speed_change_after_10_s("thrust", 1.0) == pytest.approx(0.0, abs=0.1)


def test_more_induced_drag_decays_speed_less_accelerates():
    assert _speed_change_after_10_s("cdk", 1.5) < -1.0
    assert _speed_change_after_10_s("cdk", 0.5) > 1.0


def _pitch_step(fault=None, delta_deg=-2.0):
    """Step response to an elevator step at 0.5 s, logged every JSBSim frame; fault before trim.

    The alpha column is the change from the trim angle of attack.
    """
    plant = JSBSimPlant(dt_s=FRAME_DT_S)
    if fault:
        plant.apply_fault(*fault)
    info = plant.trim(V0_FPS, H0_FT)
    log = fly(plant, info, 3.5, math.radians(delta_deg), step_at_s=0.5)
    log[:, ALPHA] -= info.alpha_rad
    return log


def test_elevator_effectiveness_halves_pitch_response():
    base, failed = _pitch_step(), _pitch_step(("elevator_effectiveness", 0.5))
    assert failed[:, Q].max() / base[:, Q].max() == pytest.approx(0.5, abs=0.05)
    assert failed[-1, ALPHA] / base[-1, ALPHA] == pytest.approx(0.5, abs=0.05)


def test_cm_alpha_raises_short_period_frequency():
    base, stiff = _pitch_step(), _pitch_step(("cm_alpha", 2.0))
    t_peak = lambda log: log[np.argmax(log[:, Q]), T] - 0.5  # noqa: E731
    # second-order step response: time to the q peak scales as 1/omega_n ~ 1/sqrt(Cm_alpha)
    assert t_peak(stiff) / t_peak(base) == pytest.approx(1 / math.sqrt(2.0), abs=0.1)
    # and the steady alpha change -Cm_de de / Cm_alpha halves
    assert stiff[-1, ALPHA] / base[-1, ALPHA] == pytest.approx(0.5, abs=0.1)


def test_cm_q_adds_pitch_damping():
    base, damped = _pitch_step(), _pitch_step(("cm_q", 2.0))
    overshoot = lambda log: log[:, ALPHA].max() / log[-1, ALPHA]  # noqa: E731
    assert overshoot(base) > 1.01
    assert overshoot(damped) < overshoot(base) - 0.01
    assert damped[:, Q].max() < 0.85 * base[:, Q].max()


def test_alpha_stall_9_deg_loses_lift_above_it():
    base, stalled = _pitch_step(delta_deg=-12.0), _pitch_step(("alpha_stall", 9.0), delta_deg=-12.0)
    alpha_trim = trim_model(V0_FPS, H0_FT, load_params()).alpha_rad  # within 0.05 deg of JSBSim's
    # identical while alpha is below 7 deg (the stall shape's linear part ends 2 deg below 9)
    linear_end = np.argmax(base[:, ALPHA] + alpha_trim > math.radians(7.0 - 0.1))
    assert linear_end > 0
    assert np.max(np.abs(stalled[:linear_end, GAMMA] - base[:linear_end, GAMMA])) < 1e-6  # trim round-off
    assert stalled[:, ALPHA].max() + alpha_trim > math.radians(9.0)
    assert stalled[:, GAMMA].max() < 0.5 * base[:, GAMMA].max()


def test_elevator_stuck_ignores_commands():
    plant = JSBSimPlant()
    info = plant.trim(V0_FPS, H0_FT)
    plant.apply_fault("elevator_stuck")
    fly(plant, info, 2.0, math.radians(-5.0))
    assert plant.elevator_rad == pytest.approx(info.elevator_rad, abs=1e-9)
    assert abs(plant.q_radps) < math.radians(0.2)


def test_fault_at_5_s_acts_from_5_s_not_before():
    plant_a, plant_b = JSBSimPlant(), JSBSimPlant()
    info_a, info_b = plant_a.trim(V0_FPS, H0_FT), plant_b.trim(V0_FPS, H0_FT)
    base = fly(plant_a, info_a, 8.0)
    failed = fly(plant_b, info_b, 8.0, faults_at=[(5.0, "thrust", 0.5)])
    before = base[:, T] <= 5.0 + 1e-9
    assert np.array_equal(base[before], failed[before])
    assert failed[-1, V] < base[-1, V] - 1.0


def test_writing_unknown_property_raises():
    plant = JSBSimPlant()
    with pytest.raises(UnknownPropertyError) as exc:
        plant.set_property("fault/elevator-efectiveness", 0.5)  # typo
    assert isinstance(exc.value, KeyError) and isinstance(exc.value, PlantError)
    assert not plant.has_property("fault/elevator-efectiveness")  # and it was not created
    with pytest.raises(UnknownPropertyError):
        plant.set_property("velocities/vt-fps", 100.0)  # in the catalogue, read-only


def test_unknown_fault_kind_raises():
    with pytest.raises(FaultError):
        JSBSimPlant().apply_fault("wing_off", 1.0)


def test_missing_aircraft_raises():
    with pytest.raises(AircraftNotFoundError):
        JSBSimPlant("no-such-aircraft")


def _envelope_points(altitudes_ft=(0.0, 4500.0, 9000.0, 15000.0), n=5):
    p = load_params()
    return [(float(V), h) for h in altitudes_ft
            for V in np.linspace(float(min_thrust_speed_fps(h, p)), max_level_speed_fps(h, p), n)]


def test_trims_across_the_envelope():
    """From the minimum-thrust speed to the maximum level speed (both ends included), 0-15,000 ft.

    The fast low-altitude corner is where JSBSim's engine steady-state search used to diverge
    (see prop_84in2v.xml, ixx). Each trim is an equilibrium: the engine governed at 2,700 rpm
    or on the fine-pitch stop, and the speed held over 1 s of free flight. (How long a trim
    takes is measured by benchmarks/bench_plant.py, not asserted.)
    """
    plant = JSBSimPlant()
    for V_fps, h_ft in _envelope_points():
        info = plant.trim(V_fps, h_ft)
        assert info.V_fps == pytest.approx(V_fps, abs=0.01)
        assert 0.0 < info.throttle_norm < 1.0
        rpm = plant.get_property("propulsion/engine/engine-rpm")
        blade_deg = plant.get_property("propulsion/engine/blade-angle")
        assert rpm == pytest.approx(2700.0, abs=1.0) or (rpm < 2700.0 and blade_deg <= 13.3 + 1e-6), (V_fps, h_ft)
        for _ in range(int(round(1.0 / plant.dt_s))):
            plant.step(info.throttle_norm, info.elevator_rad)
        assert plant.V_fps == pytest.approx(V_fps, abs=0.5), (V_fps, h_ft)


def test_trim_outside_envelope_raises_and_plant_stays_usable():
    plant = JSBSimPlant()
    with pytest.raises(PlantTrimError) as exc:
        plant.trim(400.0, H0_FT)
    assert isinstance(exc.value, TrimError)
    info = plant.trim(V0_FPS, H0_FT)  # a fresh FDM after the failed trim
    assert info.V_fps == pytest.approx(V0_FPS, abs=0.01)


def test_step_needs_trim_and_a_whole_number_of_frames():
    with pytest.raises(PlantError):
        JSBSimPlant().step(0.5, 0.0)
    with pytest.raises(PlantError):
        JSBSimPlant(dt_s=0.051)
    assert JSBSimPlant(dt_s=0.05).dt_s == pytest.approx(0.05)

"""Stock JSBSim aircraft as the plant: their plant adapters, trims, and every failure kind.

Each stock aircraft of ``aircraft/`` (the jsbsim package's c182, c172p and pa28, wrapped with
the failure system in the cache: ``fdm_bridge.plants.stock_wrapper``) trims at a condition of
its envelope with residual accelerations ~0 and holds it; the wrapper at its clean values flies
bit-identically to the stock aircraft; every failure kind acts in its physical direction from
its onset, not before. Static effects are read from JSBSim's own aerodynamic forces at a set
angle of attack (``run_ic``: the aerodynamics at that state, no time step).
"""

from __future__ import annotations

import functools
import math
import shutil
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from controller.assumed.vectors import IELEVATOR, ITHROTTLE, IV, IY_GAMMA, IY_V
from controller.design.config import load_design_config
from fdm_bridge.derive.lateral import roll_yaw_derivatives
from fdm_bridge.errors import PlantConfigError, UnknownAircraftError
from fdm_bridge.plants import plant_config
from fdm_bridge.plants.factory import make_plant
from fdm_bridge.plants.fault_system import P0_PSF
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT, JSBSimAircraft, definition_paths, propeller_limits
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.lateral_sas import (AILERON_SUM, BANK_LOOP_DAMPING_PER_S, RUDDER_SUM, SAS_ON,
                                          YAW_DAMPING_ADDED_RATIO, LateralConfig, add_lateral_sas, bank_gains,
                                          yaw_damper_gain)
from fdm_bridge.plants.plant_config import load_plant_config
from fdm_bridge.plants.stock_wrapper import stock_root

#: A cruise condition of each stock aircraft's envelope (V ft/s, h ft).
STOCK = {"c182": (180.0, 5000.0), "c172p": (170.0, 5000.0), "pa28": (180.0, 5000.0)}
ONSET_S = 0.5
STEP_DEG = -1.0  # elevator step (trailing edge up: nose up)
LIFT, DRAG = "forces/fwz-aero-lbs", "forces/fwx-aero-lbs"

jsb = pytest.mark.jsbsim
each_stock = pytest.mark.parametrize("aircraft", sorted(STOCK))


def _trimmed(aircraft, faults=()):
    plant = JSBSimPlant(aircraft)
    for kind, value in faults:
        plant.apply_fault(kind, value)
    return plant, plant.trim(*STOCK[aircraft])


@functools.lru_cache(maxsize=None)
def _fly(aircraft, fault=None, step_deg=0.0, duration_s=1.5, before=()):
    """Fly from trim holding the trim controls (an elevator step at ONSET_S); ``fault`` at
    ONSET_S, ``before`` applied before the trim. Returns rows (t, V, gamma, q, alpha, elevator),
    read-only (a deterministic flight, cached: the clean flights serve several tests)."""
    plant, info = _trimmed(aircraft, before)
    rows = []
    for k in range(round(duration_s / plant.dt_s)):
        t = k * plant.dt_s
        if fault is not None and abs(t - ONSET_S) < 1e-9:
            plant.apply_fault(*fault)
        de = info.elevator_rad + (math.radians(step_deg) if t >= ONSET_S - 1e-9 else 0.0)
        plant.step(info.throttle_norm, de)
        rows.append((plant.time_s, plant.V_fps, plant.gamma_rad, plant.q_radps, plant.alpha_rad, plant.elevator_rad))
    rows = np.array(rows)
    rows.flags.writeable = False
    return rows


def _static(plant, alpha_deg, prop):
    """JSBSim's ``prop`` with the aircraft set at ``alpha_deg`` (q = 0), its controls as trimmed."""
    plant.set_property("ic/alpha-rad", math.radians(alpha_deg))
    plant.reinitialize()
    return plant.get_property(prop)


# --- the adapters ----------------------------------------------------------------------------
def test_every_shipped_plant_toml_validates_and_stock_ones_name_shipped_jsbsim_aircraft():
    for name in ("bonanza", *STOCK, "j3cub"):
        cfg = load_plant_config(name)
        assert cfg.alpha.min_deg < 0 < cfg.alpha.stall_deg <= cfg.alpha.max_deg
        if cfg.jsbsim.source == "jsbsim":
            assert (stock_root() / "aircraft" / cfg.model / f"{cfg.model}.xml").is_file()
            assert cfg.failures.mechanism == "wrapper"


def _fake_aircraft(tmp_path, monkeypatch, text):
    folder = tmp_path / "fake"
    folder.mkdir()
    (folder / "plant.toml").write_text(text)
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    return folder


def test_a_plant_toml_missing_a_section_names_aircraft_and_key(tmp_path, monkeypatch):
    text = (plant_config.aircraft_dir("c182") / "plant.toml").read_text()
    cut = text[:text.index("[propeller]")] + text[text.index("[elevator]"):]
    _fake_aircraft(tmp_path, monkeypatch, cut)
    with pytest.raises(PlantConfigError, match=r"fake/plant.toml: \[propeller\]: missing"):
        load_plant_config("fake")


def test_a_bad_value_names_the_key_and_what_is_allowed(tmp_path, monkeypatch):
    text = (plant_config.aircraft_dir("c182") / "plant.toml").read_text().replace('mode = "advance"', 'mode = "turbo"')
    _fake_aircraft(tmp_path, monkeypatch, text)
    with pytest.raises(PlantConfigError, match=r"\[propeller\] mode: .*'governor_rpm', 'advance' or 'fixed_pitch'"):
        load_plant_config("fake")


def test_an_aircraft_without_plant_toml_is_a_typed_error(tmp_path, monkeypatch):
    folder = _fake_aircraft(tmp_path, monkeypatch, "")
    (folder / "plant.toml").unlink()
    with pytest.raises(PlantConfigError, match="aircraft 'fake': no plant.toml"):
        JSBSimPlant("fake")


def test_a_stock_name_the_jsbsim_package_lacks_is_a_typed_error(tmp_path, monkeypatch):
    text = (plant_config.aircraft_dir("c182") / "plant.toml").read_text().replace('model = "c182"', 'model = "c999"')
    _fake_aircraft(tmp_path, monkeypatch, text)
    with pytest.raises(UnknownAircraftError, match=r"\[jsbsim\] model: the jsbsim package .* has no aircraft 'c999'; "
                                                   r"allowed: .*c182"):
        JSBSimPlant("fake")


def test_a_failure_term_the_stock_aircraft_lacks_is_named(tmp_path, monkeypatch):
    text = (plant_config.aircraft_dir("c182") / "plant.toml").read_text().replace(
        'cm_q_scale = ["aero/coefficient/Cmq"]', 'cm_q_scale = ["aero/coefficient/Cmqq"]')
    _fake_aircraft(tmp_path, monkeypatch, text)
    with pytest.raises(PlantConfigError, match=r"\[failures\] cm_q_scale: 'aero/coefficient/Cmqq' is no function"):
        JSBSimPlant("fake")


@jsb
def test_an_acfc_aircraft_lacking_a_property_plant_toml_names_is_a_typed_error(tmp_path, monkeypatch):
    bonanza = plant_config.aircraft_dir("bonanza")
    folder = tmp_path / "fake"
    shutil.copytree(bonanza, folder)
    (folder / "bonanza.xml").rename(folder / "fake.xml")
    text = (folder / "plant.toml").read_text().replace('property = "fcs/governor-rpm-cmd"', 'property = "fcs/no-rpm"')
    (folder / "plant.toml").write_text(text)
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    with pytest.raises(PlantConfigError, match=r"aircraft 'fake' .*\[propeller\] property 'fcs/no-rpm' is not defined"):
        JSBSimPlant("fake")


# --- trim and flight -------------------------------------------------------------------------
@jsb
@each_stock
def test_stock_aircraft_trims_with_residuals_near_zero_and_holds_V_and_gamma(aircraft):
    plant, info = _trimmed(aircraft)
    V, h = STOCK[aircraft]
    assert info.V_fps == pytest.approx(V, abs=1e-6) and abs(info.gamma_rad) < 1e-6
    for prop, tol in (("accelerations/udot-ft_sec2", 1e-3), ("accelerations/wdot-ft_sec2", 1e-3),
                      ("accelerations/qdot-rad_sec2", 1e-6)):
        assert abs(plant.get_property(prop)) < tol, prop
    cfg = load_plant_config(aircraft)
    if cfg.propeller.mode == "advance":  # trimmed at the governed speed (or on the fine-pitch stop)
        max_rpm = propeller_limits(definition_paths(cfg)).max_rpm
        assert plant.get_property("propulsion/engine/engine-rpm") <= max_rpm + 0.5
    pressure_ratio = plant.get_property("atmosphere/P-psf") / P0_PSF
    assert plant.get_property("fcs/mixture-pos-norm") == pytest.approx(min(1.0, pressure_ratio), rel=1e-12)
    for _ in range(round(3.0 / plant.dt_s)):
        plant.step(info.throttle_norm, info.elevator_rad)
    assert abs(plant.V_fps - V) < 0.05 and abs(math.degrees(plant.gamma_rad)) < 0.02


@jsb
def test_pa28_trims_at_negative_alpha_thanks_to_the_alpha_min_written():
    plant, info = _trimmed("pa28")
    assert info.alpha_rad < 0.0  # JSBSim's own alpha-min is 0 without <alphalimits>


@jsb
def test_make_plant_builds_the_stock_aircraft_and_the_model_plant_ignores_it(params):
    assert isinstance(make_plant("jsbsim", params, aircraft="c172p"), JSBSimPlant)
    assert make_plant("model", params, aircraft="c172p").params is params


@jsb
def test_elevator_normalised_by_each_sides_own_limit():
    plant, info = _trimmed("c182")
    for de_deg in (-20.0, 20.0):
        plant.step(info.throttle_norm, math.radians(de_deg))
        assert math.degrees(plant.elevator_rad) == pytest.approx(de_deg, abs=1e-9)


@jsb
@pytest.mark.parametrize("aircraft", [*sorted(STOCK), "j3cub"])
def test_wrapper_at_clean_values_flies_bit_identically_to_the_stock_aircraft(aircraft):
    """The failure system is inert at its clean values and the lateral SAS switched off: the
    stock aircraft, given each frame the lever and mixture the wrapper's engine channel
    computed, flies the same numbers (the J3Cub too: its own Engines/ copied beside the
    wrapper, its Systems/ flight controls written inline, the SAS routed through them)."""
    import jsbsim

    wrapper = JSBSimAircraft(aircraft)
    wrapper.load({})
    wrapper.fdm[SAS_ON] = 0.0
    stock = jsbsim.FGFDMExec(str(stock_root()))
    stock.set_debug_level(0)
    stock.load_model(load_plant_config(aircraft).model)  # the JSBSim name (J3Cub for the folder j3cub)
    for fdm in (wrapper.fdm, stock):
        fdm["ic/terrain-elevation-ft"], fdm["ic/h-sl-ft"], fdm["ic/vt-fps"] = TERRAIN_FT, 5000.0, 170.0
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        fdm["fcs/throttle-cmd-norm"], fdm["fcs/elevator-cmd-norm"] = 0.7, -0.1
    for _ in range(240):
        wrapper.fdm.run()
        stock["fcs/throttle-cmd-norm"] = wrapper.get_property("fcs/throttle-pos-norm")
        stock["fcs/mixture-cmd-norm"] = wrapper.get_property("fcs/mixture-pos-norm")
        stock.run()
    assert wrapper.get_property("fcs/throttle-pos-norm") != 0.7  # the map acted (a power fraction, not the lever)
    for prop in ("velocities/vt-fps", "flight-path/gamma-rad", "velocities/q-rad_sec", "attitude/theta-rad",
                 "attitude/phi-rad", "propulsion/engine/thrust-lbs", "fcs/elevator-pos-rad"):
        assert wrapper.get_property(prop) == stock[prop], prop


def _max_bank_deg(aircraft, sas_on, turbulence=None, duration_s=30.0):
    """Max |bank| (deg) from trim, holding the trim controls with an elevator doublet (-1 deg
    for 2 s at 5 s, +1 deg for 2 s after), optionally in turbulence ``(level, seed)``."""
    plant = JSBSimPlant(aircraft)
    if turbulence is not None:
        plant.set_turbulence(*turbulence)
    info = plant.trim(*STOCK[aircraft])
    plant.set_property(SAS_ON, sas_on)
    worst = 0.0
    for k in range(round(duration_s / plant.dt_s)):
        t = k * plant.dt_s
        doublet = -1.0 if 5.0 <= t < 7.0 else 1.0 if 7.0 <= t < 9.0 else 0.0
        plant.step(info.throttle_norm, info.elevator_rad + math.radians(doublet))
        worst = max(worst, abs(plant.get_property("attitude/phi-deg")))
    return worst


@jsb
@each_stock
def test_lateral_sas_holds_the_stock_aircraft_wings_level(aircraft):
    """A stock aircraft has no lateral augmentation of its own: without the wrapper's SAS a
    longitudinal manoeuvre in turbulence rolls it off (its spiral mode); with it the wings stay
    near level, as the Bonanza's (measured over 30 s: in moderate turbulence off 11-29 deg, on
    1.0-3.5 deg; in still air off 2.4-9.6 deg, on 0.14-0.25 deg)."""
    for seed in (3, 11):
        on = _max_bank_deg(aircraft, 1.0, ("moderate", seed))
        off = _max_bank_deg(aircraft, 0.0, ("moderate", seed))
        assert on < 6.0 and off > 2.0 * on, (seed, on, off)
    still_on, still_off = _max_bank_deg(aircraft, 1.0), _max_bank_deg(aircraft, 0.0)
    assert still_on < 0.5 and still_off > 5.0 * still_on


@jsb
@each_stock
def test_lateral_sas_places_the_bank_loop_and_yaw_damping_it_was_derived_for(aircraft):
    """The wrapper's SAS, measured on the flying aircraft (its derivatives with the loops closed),
    gives the roll damping and the added yaw damping its gains were derived for: the wiring's
    signs and gains are right (``[lateral]`` from tools/lateral_sas.py)."""
    V, h = load_design_config(aircraft=aircraft).grid.extra_points[0]
    bare = roll_yaw_derivatives(aircraft, V, h)
    closed = roll_yaw_derivatives(aircraft, V, h, sas_on=True)
    assert closed["L_p"] == pytest.approx(-BANK_LOOP_DAMPING_PER_S, rel=0.02)
    assert closed["N_r"] == pytest.approx((1.0 + YAW_DAMPING_ADDED_RATIO) * bare["N_r"], rel=0.02)
    assert closed["L_da"] == pytest.approx(bare["L_da"], rel=0.02)  # the aileron path itself unchanged


@jsb
def test_the_method_reproduces_the_bonanzas_hand_derived_gains():
    """The Bonanza's SAS gains in bonanza.xml (1.0 rad/rad, 0.2 s, 0.2 s of surface, by hand from
    its coefficients at 181 ft/s, 3,000 ft) come back from the derivatives measured on it."""
    d = roll_yaw_derivatives("bonanza", 181.0, 3000.0)
    K_phi, K_p = bank_gains(d["L_da"], d["L_p"])
    aileron_norm_per_rad, rudder_norm_per_rad = 1.0 / 0.349, 1.0 / 0.436  # bonanza.xml
    assert K_phi == pytest.approx(1.0 * aileron_norm_per_rad, rel=0.03)
    assert K_p == pytest.approx(0.2 * aileron_norm_per_rad, rel=0.03)
    assert yaw_damper_gain(d["N_dr"], d["N_r"]) == pytest.approx(0.2 * rudder_norm_per_rad, rel=0.03)


def test_bank_gains_place_the_poles():
    K_phi, K_p = bank_gains(7.5, -6.4)
    poles = np.sort(np.roots([1.0, 6.4 + 7.5 * K_p, 7.5 * K_phi]).real)
    assert poles == pytest.approx([-8.09, -2.71], abs=0.01)
    assert yaw_damper_gain(-1.5, -0.5) * -1.5 == pytest.approx(1.5 * -0.5)


def test_lateral_on_an_acfc_aircraft_is_a_one_line_error(tmp_path, monkeypatch):
    text = (plant_config.aircraft_dir("bonanza") / "plant.toml").read_text()
    _fake_aircraft(tmp_path, monkeypatch, text + LATERAL)
    with pytest.raises(PlantConfigError, match=r"fake/plant.toml: \[lateral\]: for a stock aircraft .*allowed: no"):
        load_plant_config("fake")


@pytest.mark.parametrize("line, words", [
    ('bank_gain_per_rad = "2.0"', r"\[lateral\] bank_gain_per_rad: Input should be a valid number"),  # not converted
    ("bank_gain_per_rad = true", r"\[lateral\] bank_gain_per_rad: Input should be a valid number"),
    ('aileron_command = "fcs/elevator-cmd-norm"', r"\[lateral\] aileron_command: unknown key"),
])
def test_a_lateral_value_of_the_wrong_type_or_an_unknown_key_is_named(tmp_path, monkeypatch, line, words):
    key = line.split(" = ")[0]
    lateral = LATERAL.replace("bank_gain_per_rad = 2.0\n", "") if key == "bank_gain_per_rad" else LATERAL
    _fake_aircraft(tmp_path, monkeypatch, _stock_text("c182") + lateral + line + "\n")
    with pytest.raises(PlantConfigError, match=words):
        load_plant_config("fake")


def _stock_text(aircraft):
    text = (plant_config.aircraft_dir(aircraft) / "plant.toml").read_text()
    return text[:text.index("[lateral]")]


#: Gains of the SAS-routing tests (any: they check where the SAS goes, not how it flies).
SAS_GAINS = LateralConfig(bank_gain_per_rad=2.0, roll_rate_gain_per_radps=0.5, yaw_rate_gain_per_radps=0.5, source="t")


def test_the_sas_reads_the_pilots_commands_negated_too_and_names_an_fcs_without_them():
    root = ET.fromstring("<fdm_config><flight_control><property>fcs/x</property><channel name='Roll'>"
                         "<summer><input>fcs/aileron-cmd-norm</input></summer>"
                         "<summer><input> -fcs/aileron-cmd-norm </input></summer></channel>"
                         "<channel name='Yaw'><summer><input>fcs/rudder-cmd-norm</input></summer></channel>"
                         "</flight_control></fdm_config>")
    add_lateral_sas(root, SAS_GAINS, "p.toml")
    fcs = root.find("flight_control")
    assert [i.text for i in fcs.iter("input")] == [AILERON_SUM, "-" + AILERON_SUM, RUDDER_SUM]
    assert [c.tag for c in fcs][:3] == ["property", "property", "channel"]  # the switch, then the SAS first
    assert fcs[2].get("name") == "Lateral SAS (acfc)"
    no_yaw = ET.fromstring("<fdm_config><flight_control><channel><summer><input>fcs/aileron-cmd-norm</input>"
                           "</summer></channel></flight_control></fdm_config>")
    with pytest.raises(PlantConfigError, match=r"p.toml: \[lateral\]: .* reads JSBSim's pilot command 'fcs/rudder-cmd-norm'"):
        add_lateral_sas(no_yaw, SAS_GAINS, "p.toml")


def test_the_sas_routes_the_commands_a_system_reads_and_runs_before_its_channels():
    """The J3Cub's roll and yaw channels are in a ``<system>`` (run before ``<flight_control>``,
    which is empty): the SAS goes first in the system and routes the commands it reads."""
    root = ET.fromstring("<fdm_config><system name='Controls'><channel name='Roll'><summer>"
                         "<input>fcs/aileron-cmd-norm</input></summer></channel><channel name='Yaw'><summer>"
                         "<input>fcs/rudder-cmd-norm</input></summer></channel></system>"
                         "<flight_control name='FCS'/></fdm_config>")
    add_lateral_sas(root, SAS_GAINS, "p.toml")
    system = root.find("system")
    assert [i.text for i in system.iter("input")] == [AILERON_SUM, RUDDER_SUM]
    assert [c.tag for c in system][:2] == ["property", "channel"] and system[1].get("name") == "Lateral SAS (acfc)"
    assert len(root.find("flight_control")) == 0


LATERAL = '\n[lateral]\nbank_gain_per_rad = 2.0\nroll_rate_gain_per_radps = 0.5\nyaw_rate_gain_per_radps = 0.5\nsource = "test"\n'


# --- failures ----------------------------------------------------------------------------------
def _before_and_after(aircraft, fault, step_deg=0.0):
    clean, failed = _fly(aircraft, None, step_deg), _fly(aircraft, fault, step_deg)
    pre = failed[:, 0] <= ONSET_S + 1e-9
    assert np.array_equal(failed[pre], clean[pre])  # nothing before the onset
    return clean[~pre], failed[~pre]


@jsb
@each_stock
def test_thrust_loss_decelerates_from_onset(aircraft):
    clean, failed = _before_and_after(aircraft, ("thrust", 0.5))
    assert failed[-1, 1] < clean[-1, 1] - 0.5  # ft/s lost within 1 s


@jsb
@each_stock
def test_stuck_elevator_holds_its_deflection_against_a_step(aircraft):
    clean, failed = _before_and_after(aircraft, ("elevator_stuck", 1.0), STEP_DEG)
    assert np.all(failed[:, 5] == pytest.approx(math.radians(1.0), abs=1e-12))
    assert clean[-1, 5] != pytest.approx(math.radians(1.0), abs=1e-3)


def _step_response(aircraft, before=()):
    before = tuple(before)
    """Pitch-rate response to the elevator step (step flight minus no-step flight, same faults)."""
    return _fly(aircraft, None, STEP_DEG, before=before)[:, 3] - _fly(aircraft, None, 0.0, before=before)[:, 3]


@jsb
@each_stock
def test_elevator_effectiveness_half_halves_the_pitch_response_to_a_step(aircraft):
    i = round((ONSET_S + 0.15) / 0.05)  # 0.15 s after the step: before alpha and speed respond much
    ratio = _step_response(aircraft, [("elevator_effectiveness", 0.5)])[i] / _step_response(aircraft)[i]
    assert ratio == pytest.approx(0.5, abs=0.05)
    _before_and_after(aircraft, ("elevator_effectiveness", 0.5))


@jsb
@each_stock
def test_cm_q_lowered_damps_the_pitch_response_less(aircraft):
    assert np.max(_step_response(aircraft, [("cm_q", 0.3)])) > 1.1 * np.max(_step_response(aircraft))
    _before_and_after(aircraft, ("cm_q", 0.3), STEP_DEG)


@jsb
@each_stock
def test_cm_alpha_half_lowers_the_static_margin(aircraft):
    slopes = []
    for faults in ((), [("cm_alpha", 0.5)]):
        plant, _ = _trimmed(aircraft, faults)
        slopes.append(_static(plant, 6.0, "moments/m-aero-lbsft") - _static(plant, 2.0, "moments/m-aero-lbsft"))
    assert slopes[0] < 0 and slopes[1] > 0.85 * slopes[0]  # the restoring moment per alpha weaker
    _before_and_after(aircraft, ("cm_alpha", 0.5), STEP_DEG)


@jsb
@each_stock
def test_cl_alpha_half_halves_the_lift_slope_and_cdk_doubles_the_lift_dependent_drag(aircraft):
    values = {}
    for faults in ((), [("cl_alpha", 0.5)], [("cdk", 2.0)]):
        plant, _ = _trimmed(aircraft, faults)
        values[faults[0][0] if faults else "clean"] = [_static(plant, a, p) for p in (LIFT, DRAG) for a in (2.0, 6.0)]
    lift_slope = {k: v[1] - v[0] for k, v in values.items()}
    assert lift_slope["cl_alpha"] / lift_slope["clean"] == pytest.approx(0.5, abs=0.02)
    drag_rise = {k: v[3] - v[2] for k, v in values.items()}
    assert drag_rise["cdk"] / drag_rise["clean"] == pytest.approx(2.0, abs=0.15)
    _before_and_after(aircraft, ("cdk", 2.0))
    _before_and_after(aircraft, ("cl_alpha", 0.5))


@jsb
@each_stock
def test_a_lowered_stall_angle_makes_the_lift_peak_there(aircraft):
    alphas = np.arange(2.0, 20.01, 0.5)
    stall_deg = load_plant_config(aircraft).alpha.stall_deg
    peaks = {}
    for faults in ((), [("alpha_stall", 9.0)]):
        plant, _ = _trimmed(aircraft, faults)
        peaks[bool(faults)] = alphas[np.argmax([_static(plant, a, LIFT) for a in alphas])]
    assert peaks[False] == pytest.approx(stall_deg, abs=0.6)
    assert peaks[True] == pytest.approx(9.0, abs=0.6)


@jsb
def test_the_yardsticks_plant_equilibrium_is_the_stock_aircrafts_own_trim():
    from fdm_bridge.plants.reference import PlantEquilibrium

    def no_fallback(yc, h_ft):
        raise AssertionError("the stock aircraft trims here")

    yc = np.zeros(2)
    yc[IY_V], yc[IY_GAMMA] = 180.0, 0.0
    x0, u0 = PlantEquilibrium(JSBSimPlant("c182"), no_fallback)(yc, 5000.0)
    _, info = _trimmed("c182")
    assert x0[IV] == pytest.approx(180.0, abs=1e-6) and u0[ITHROTTLE] == pytest.approx(info.throttle_norm, abs=1e-9)
    assert u0[IELEVATOR] == pytest.approx(info.elevator_rad, abs=1e-9)

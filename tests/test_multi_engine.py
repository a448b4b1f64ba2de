"""A multi-engine stock aircraft (the jsbsim package's twin c310): every engine driven alike.

The controller writes one throttle (engine 0's command, ``[throttle] property``); the wrapper
maps it to every engine's lever, the advance lever and the trim's blade angle act on every
engine, the thrust fault on every thruster, and power and thrust are read as the sums
(``fdm_bridge.plants.engines``). Single-engine aircraft are unchanged (their names unindexed).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from fdm_bridge.derive.stock import StockJSBSim
from fdm_bridge.errors import PlantConfigError
from fdm_bridge.plants import fault_system
from fdm_bridge.plants.engines import each_engine, engine_property, total
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.plant_config import load_plant_config
from fdm_bridge.plants.stock_wrapper import stock_definition

CRUISE = (250.0, 5000.0)
ENGINES = 2


def test_per_engine_names_and_a_single_engine_unchanged():
    assert each_engine("fcs/throttle-pos-norm", 1) == ["fcs/throttle-pos-norm"]
    assert each_engine("fcs/advance-cmd-norm", 2) == ["fcs/advance-cmd-norm[0]", "fcs/advance-cmd-norm[1]"]
    assert engine_property("propulsion/engine/blade-angle", 1) == "propulsion/engine[1]/blade-angle"
    with pytest.raises(ValueError, match="unindexed"):
        engine_property("fcs/advance-cmd-norm[1]", 0)


def test_the_wrapper_maps_the_one_throttle_to_both_levers_and_reacts_on_both_thrusters():
    cfg = load_plant_config("c310")
    root = ET.parse(stock_definition(cfg)).getroot()
    fault_system.add_failure_system(root, cfg)
    mapped = next(c for c in root.iter("fcs_function") if c.get("name") == "fcs/throttle-map-norm")
    assert [o.text.strip() for o in mapped.findall("output")] == ["fcs/throttle-pos-norm[0]", "fcs/throttle-pos-norm[1]"]
    assert mapped.find("function/table/independentVar").text.strip() == "fcs/throttle-cmd-norm"
    forces = root.findall("external_reactions/force")
    assert [[p.text.strip() for p in f.iter("property")][-1] for f in forces] == [
        f"propulsion/engine[{i}]/thrust-lbs" for i in range(ENGINES)]


def test_auto_mixture_over_the_c310s_own_schedule_is_a_one_line_error():
    cfg = load_plant_config("c310")
    cfg = cfg.model_copy(update={"mixture": cfg.mixture.model_copy(update={"mode": "auto"})})
    with pytest.raises(PlantConfigError, match=r"\[mixture\] mode 'auto'.*schedules the mixture.*allowed: 'fcs'"):
        fault_system.add_failure_system(ET.parse(stock_definition(cfg)).getroot(), cfg)


@pytest.mark.jsbsim
def test_the_trim_gives_both_engines_one_throttle_and_both_follow_engine_0s_command():
    plant = JSBSimPlant("c310")
    info = plant.trim(*CRUISE)
    g = plant.get_property
    levers = [g(f"fcs/throttle-pos-norm[{i}]") for i in range(ENGINES)]
    assert levers[0] == levers[1] and 0.0 < levers[0] < 1.0
    assert g("fcs/throttle-cmd-norm[0]") == g("fcs/throttle-cmd-norm[1]") == info.throttle_norm
    assert [g(f"fcs/advance-cmd-norm[{i}]") for i in range(ENGINES)] == [0.9625] * ENGINES
    assert [g(f"propulsion/engine[{i}]/constant-speed-mode") for i in range(ENGINES)] == [1.0] * ENGINES
    assert g("gear/gear-pos-norm") == 0.0  # retractable gear flown up
    for _ in range(20):  # 1 s with 0.2 more of the one throttle
        plant.step(info.throttle_norm + 0.2, info.elevator_rad)
    after = [g(f"fcs/throttle-pos-norm[{i}]") for i in range(ENGINES)]
    assert after[0] == after[1] > levers[0]
    power = [g(f"propulsion/engine[{i}]/power-hp") for i in range(ENGINES)]
    assert power[0] == pytest.approx(power[1], rel=1e-6)
    assert total(plant, "propulsion/engine/power-hp") == pytest.approx(sum(power), rel=1e-12)


@pytest.mark.jsbsim
def test_an_indexed_advance_property_on_a_twin_names_the_key(tmp_path, monkeypatch):
    from fdm_bridge.plants import plant_config

    text = (plant_config.aircraft_dir("c310") / "plant.toml").read_text().replace(
        'property = "fcs/advance-cmd-norm"', 'property = "fcs/advance-cmd-norm[0]"')
    folder = tmp_path / "twin"
    folder.mkdir()
    (folder / "plant.toml").write_text(text)
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    with pytest.raises(PlantConfigError, match=r"\[propeller\] property: 'fcs/advance-cmd-norm\[0\]' names one engine"):
        JSBSimPlant("twin")


@pytest.mark.jsbsim
def test_derive_models_minimal_plant_drives_both_engines_with_the_gear_up():
    # the plant derive-model flies an aircraft with no acfc folder yet (fdm_bridge.derive.stock):
    # the trim's blade angle, the governor and the throttle on both engines, the c310's own
    # mixture schedule left to lean a full-rich command, the gear up
    plant = StockJSBSim("c310")
    plant.trim(*CRUISE)
    g = plant.get_property
    assert g("fcs/throttle-cmd-norm[0]") == g("fcs/throttle-cmd-norm[1]")
    assert g("propulsion/engine[0]/blade-angle") == g("propulsion/engine[1]/blade-angle")
    assert g("fcs/mixture-cmd-norm[0]") == g("fcs/mixture-cmd-norm[1]") == 1.0
    assert g("gear/gear-pos-norm") == 0.0
    plant.step(0.8, g("fcs/elevator-pos-rad"))
    assert g("fcs/throttle-cmd-norm[0]") == g("fcs/throttle-cmd-norm[1]") == 0.8
    assert abs(g("propulsion/engine[0]/thrust-lbs") - g("propulsion/engine[1]/thrust-lbs")) < 1.0

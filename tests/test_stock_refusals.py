"""Stock JSBSim aircraft that acfc cannot fly are refused in one line, before anything is written
or measured: a glider, a jet, a plant adapter whose failure mechanism does not fit its definition,
a stock system that overwrites the controller's throttle, an aircraft folder without an assumed
model, an engine that gives no power to the onboarding tool (found by flying the jsbsim package's
other aircraft as a new user would)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fdm_bridge.cli import main
from fdm_bridge.errors import AircraftDefinitionError, PlantConfigError, PlantError
from fdm_bridge.plants import plant_config
from fdm_bridge.plants.plant_config import load_plant_config
from fdm_bridge.plants.stock_wrapper import wrapped_definition

ROOT = Path(__file__).resolve().parents[1]
C172P = (ROOT / "aircraft" / "c172p" / "plant.toml").read_text()


def _stock(tmp_path, monkeypatch, model: str, text: str = C172P):
    """The c172p's plant adapter pointed at the stock ``model`` (a folder ``fake`` of ``tmp_path``)."""
    folder = tmp_path / "fake"
    folder.mkdir(exist_ok=True)
    (folder / "plant.toml").write_text(text.replace('model = "c172p"', f'model = "{model}"'))
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    return load_plant_config("fake")


def test_a_glider_and_a_ball_are_refused_for_having_no_engine(tmp_path, monkeypatch):
    for model in ("SGS", "ball"):
        with pytest.raises(AircraftDefinitionError) as err:
            wrapped_definition(_stock(tmp_path, monkeypatch, model))
        message = str(err.value)
        assert "\n" not in message and f"aircraft/{model}/{model}.xml: no propulsion/engine" in message
        assert "allowed: an aircraft with a propeller engine" in message


@pytest.mark.parametrize("model", ["737", "f16", "t6texan2"])
def test_a_jet_is_refused_for_its_thruster_not_for_a_propellers_missing_diameter(tmp_path, monkeypatch, model):
    with pytest.raises(AircraftDefinitionError) as err:
        wrapped_definition(_stock(tmp_path, monkeypatch, model))
    message = str(err.value)
    assert "engine/direct.xml: a <direct> thruster, not a <propeller>" in message and "diameter" not in message
    assert "allowed: engines that drive propellers" in message


def test_a_stock_definition_with_the_aircraft_xml_failure_mechanism_is_refused_on_reading(tmp_path, monkeypatch):
    # it was accepted, then the wrapper crashed (exit 1) looking for the terms it had not been given
    text = C172P[:C172P.index("[failures]")] + '[failures]\nmechanism = "aircraft_xml"\nsource = "claimed"\n'
    with pytest.raises(PlantConfigError) as err:
        _stock(tmp_path, monkeypatch, "c172p", text)
    message = str(err.value)
    assert message.startswith(str(tmp_path / "fake" / "plant.toml"))
    assert "[failures] mechanism 'aircraft_xml' with [jsbsim] source 'jsbsim'" in message
    assert message.endswith("allowed: mechanism = 'wrapper'")


def test_an_acfc_definition_with_the_wrapper_mechanism_is_refused_on_reading(tmp_path, monkeypatch):
    bonanza = (ROOT / "aircraft" / "bonanza" / "plant.toml").read_text()
    text = bonanza[:bonanza.index("[failures]")] + C172P[C172P.index("[failures]"):]
    folder = tmp_path / "fake"
    folder.mkdir()
    (folder / "plant.toml").write_text(text)
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    with pytest.raises(PlantConfigError, match=r"source 'acfc': an acfc definition is flown as written.*"
                                               r"allowed: mechanism = 'aircraft_xml'$"):
        load_plant_config("fake")


def test_a_stock_system_writing_the_throttle_command_is_refused_even_with_the_lever_override(tmp_path, monkeypatch):
    # the fokker50's engine control copies FlightGear's throttle (0 without FlightGear) into
    # fcs/throttle-cmd-norm[i] every frame: the controller's throttle never reached the engine
    text = C172P.replace("[throttle]\n", "[throttle]\noverride_stock_lever = true\n", 1)
    with pytest.raises(PlantConfigError) as err:
        wrapped_definition(_stock(tmp_path, monkeypatch, "fokker50", text))
    message = str(err.value)
    assert "\n" not in message
    assert ("[throttle] property: the stock 'fokker50' writes fcs/throttle-cmd-norm itself (output "
            "fcs/throttle-cmd-norm[0]") in message
    assert "allowed: an aircraft whose systems leave the throttle command to the pilot" in message


def test_an_aircraft_folder_without_an_assumed_model_says_so_at_the_command_line(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "roots" / "newplane"
    folder.mkdir(parents=True)
    (folder / "plant.toml").write_text(C172P)
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path / "roots"))
    out = tmp_path / "out"
    code = main(["run", str(ROOT / "scenarios" / "thesis" / "design_point.toml"), "--aircraft", "newplane",
                 "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and not out.exists()
    assert f"--aircraft 'newplane': unknown (its folder {folder} has no assumed_model.toml yet" in err
    assert "acfc derive-model --aircraft newplane writes it); allowed: " in err


def _throttle_tool():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import stock_throttle_table
    finally:
        sys.path.remove(str(ROOT / "tools"))
    return stock_throttle_table


def test_the_throttle_tool_refuses_an_engine_that_gives_no_power(monkeypatch):
    # the stock L410 and fokker50 (their turboprops not running after JSBSim's start) gave
    # 0.1-0.8 hp at full lever: the tool printed a map of all-zero levers and exited 0
    tool = _throttle_tool()
    cfg = load_plant_config("c172p")
    monkeypatch.setattr(tool, "shaft_power_hp", lambda *a: np.linspace(0.0, 0.1, tool.LEVERS.size))
    with pytest.raises(PlantError, match=r"aircraft 'c172p' \(.*plant.toml\): its engines give at most 0.1 hp at full "
                                         r"lever in a 170 ft/s head wind at 3000 ft \(not running"):
        tool.running_power_hp(cfg, 1, 170.0, 3000.0)
    monkeypatch.setattr(tool, "shaft_power_hp", lambda *a: np.full(tool.LEVERS.size, np.nan))  # a glider's NaN
    with pytest.raises(PlantError, match="at most nan hp"):
        tool.running_power_hp(cfg, 1, 170.0, 3000.0)


def test_the_throttle_tool_refuses_a_jet_in_one_line_without_printing_a_table(tmp_path):
    folder = tmp_path / "jet"
    folder.mkdir()
    (folder / "plant.toml").write_text(C172P.replace('model = "c172p"', 'model = "737"'))
    env = {**os.environ, "ACFC_AIRCRAFT_PATH": str(tmp_path)}
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "stock_throttle_table.py"), "jet", "--V-fps", "700"],
                          capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "a <direct> thruster, not a <propeller>" in done.stderr


@pytest.mark.jsbsim
def test_a_failed_jsbsim_trim_reports_the_engine_where_it_stopped():
    # beyond the Bonanza's maximum level speed (~300 ft/s at 5,000 ft): the trim's message used to
    # guess "outside the flight envelope?" alone, also where the engine was what failed (the pc7)
    from fdm_bridge.errors import PlantTrimError
    from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

    with pytest.raises(PlantTrimError) as err:
        JSBSimPlant("bonanza").trim(420.0, 5000.0)
    message = str(err.value)
    assert "\n" not in message and "JSBSim's full trim did not converge (outside the flight envelope" in message
    words = message.split("thrust ")[1].split()
    assert float(words[0]) > 0.0 and words[1:3] == ["lbf", "at"] and float(words[3]) > 0.0  # a running engine

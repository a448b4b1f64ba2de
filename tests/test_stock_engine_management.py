"""A stock aircraft's own engine management, as a new user meets it (the stock p51d, stop 21):
its flight controls writing the throttle lever themselves, an engine JSBSim's start leaves
stopped, and a geared constant-speed propeller (the governor holds the propeller's rpm)."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from controller.assumed.params import aircraft_dir
from fdm_bridge.errors import EngineStartError, PlantConfigError
from fdm_bridge.plants import jsbsim_trim, stock_wrapper
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_aircraft import JSBSimAircraft
from fdm_bridge.plants.plant_config import load_plant_config

TOOLS = Path(__file__).resolve().parents[1] / "tools"

#: The p51d's adapter as a new user writes it before measuring the map (the numbers: p51d.xml).
P51D_PLANT = """
[jsbsim]
source = "jsbsim"
model = "p51d"

[throttle]
property = "fcs/throttle-cmd-norm"
meaning = "lever"
{override}
source = "the lever"

[mixture]
mode = "held"
property = "fcs/mixture-cmd-norm"
value = 0.5
source = "Systems/mixture-control.xml: the normal-run position"

[propeller]
mode = "advance"
property = "fcs/advance-cmd-norm"
value = 1.0
source = "P51prop.xml"

[elevator]
teu_per_command_deg = 10.313
ted_per_command_deg = 8.594
min_deg = -10.313
max_deg = 8.594
source = "p51d.xml Elevator Control"

[alpha]
min_deg = -7.0
max_deg = 10.5
stall_deg = 10.5
source = "p51d.xml CLalpha"

[failures]
mechanism = "wrapper"
elevator_effectiveness = ["aero/coefficient/CLde", "aero/coefficient/Cmde"]
cm_alpha_scale = ["aero/coefficient/Cmalpha-wing"]
cm_q_scale = ["aero/coefficient/Cmq"]
cdk_scale = ["aero/coefficient/CDi"]
cl_alpha_scale = ["aero/coefficient/CLalpha"]
cl_alpha_zero_CL = 0.15035
stall_lift_slope_per_rad = 6.072
post_stall_slope_ratio = 0.3
source = "p51d.xml"
"""


def _p51d(tmp_path, monkeypatch, override: bool) -> str:
    folder = tmp_path / "aircraft" / "mustang"
    folder.mkdir(parents=True)
    (folder / "plant.toml").write_text(P51D_PLANT.format(override="override_stock_lever = true" if override else ""))
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    return "mustang"


def test_a_stock_fcs_writing_the_throttle_lever_is_refused_in_one_line_without_the_override(tmp_path, monkeypatch):
    cfg = load_plant_config(_p51d(tmp_path, monkeypatch, override=False))
    with pytest.raises(PlantConfigError) as err:
        stock_wrapper.wrapped_definition(cfg)
    message = str(err.value)
    assert "\n" not in message
    assert "writes the throttle lever itself (output fcs/throttle-pos-norm" in message
    assert "allowed: override_stock_lever = true" in message


@pytest.mark.jsbsim
def test_the_throttle_tool_measures_the_lever_the_wrapper_writes_over_a_stock_fcs(tmp_path, monkeypatch):
    # the stock p51d's manifold-pressure loop reads FlightGear's /engines/engine/mp-inhg (0 in
    # JSBSim alone) and holds the butterfly open whatever the command: measured on the stock
    # aircraft every lever gave the same power and every command mapped to lever 0
    name = _p51d(tmp_path, monkeypatch, override=True)
    env = {**os.environ, "ACFC_CACHE_DIR": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, str(TOOLS / "stock_throttle_table.py"), name, "--V-fps", "400"],
                          capture_output=True, text=True, env=env, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    # only the table (JSBSim's load-time notes on the p51d's systems, on stdout, are silenced)
    assert all(line.startswith(("#", "map_", "  [", "]")) for line in lines), lines[:5]
    rows = [[float(v) for v in line.strip(" [],").split(",")] for line in lines if line.startswith("  [")]
    assert len(rows) == 21
    assert 0.4 < rows[0][0] < rows[10][0] < rows[19][0] < rows[20][0]  # the power follows the lever
    sea_level = next(line for line in lines if line.split()[:2] == ["#", "0"])
    assert 2500.0 < float(sea_level.split()[2]) < 3500.0  # hp at full throttle, 400 ft/s


@pytest.mark.jsbsim
def test_an_engine_jsbsims_start_leaves_stopped_is_said_so_not_outside_the_envelope(tmp_path, monkeypatch):
    # P51prop.xml's rotor inertia (23.6 slug ft^2) makes JSBSim's 0.5 s steady-state engine
    # search diverge: set-running leaves the engine at 0 rpm, and every trim then failed with
    # "did not converge (outside the flight envelope?)"
    aircraft = JSBSimAircraft(_p51d(tmp_path, monkeypatch, override=True))
    with pytest.raises(EngineStartError) as err:
        jsbsim_trim.trim_aircraft(aircraft, "at 400 ft/s", 400.0, 5000.0, 0.0, math.radians(10.5), {})
    message = str(err.value)
    assert "\n" not in message
    assert "left engine 0 stopped" in message and "<ixx> 23.6164 slug ft^2, P51prop.xml" in message


@pytest.mark.jsbsim
def test_a_geared_constant_speed_propeller_trims_at_the_governors_propeller_rpm(tmp_path, monkeypatch):
    # the stock c182 with its propeller geared 1.25:1 and its governed range so (720-1,920 rpm):
    # JSBSim's governor holds the propeller at 1,920 rpm, the engine at its 2,400 (the trim held
    # the engine at the propeller's 1,920)
    stock = Path(stock_wrapper.stock_root())
    root = tmp_path / "jsbsim"
    shutil.copytree(stock / "aircraft" / "c182", root / "aircraft" / "c182")
    (root / "systems").symlink_to(stock / "systems")
    engines = root / "engine"
    engines.mkdir()
    for f in (stock / "engine").glob("*.xml"):
        (engines / f.name).symlink_to(f)
    prop = engines / "prop_81in2v.xml"
    tree = ET.parse(stock / "engine" / prop.name)
    for key, value in (("gearratio", "1.25"), ("minrpm", "720"), ("maxrpm", "1920")):
        element = tree.getroot().find(key)
        if element is None:
            element = ET.SubElement(tree.getroot(), key)
        element.text = value
    prop.unlink()
    tree.write(prop)
    monkeypatch.setattr(stock_wrapper, "stock_root", lambda: root)
    folder = tmp_path / "aircraft" / "geared"
    folder.mkdir(parents=True)
    shutil.copy(aircraft_dir("c182") / "plant.toml", folder)
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    monkeypatch.setenv("ACFC_CACHE_DIR", str(tmp_path / "cache"))
    aircraft = JSBSimAircraft("geared")
    jsbsim_trim.trim_aircraft(aircraft, "at 180 ft/s", 180.0, 5000.0, 0.0, math.radians(16.0), {})
    assert aircraft.get(jp.PROPELLER_RPM) == pytest.approx(1920.0, abs=jsbsim_trim.RPM_TOLERANCE)
    assert aircraft.get(jp.ENGINE_RPM) == pytest.approx(2400.0, abs=2 * jsbsim_trim.RPM_TOLERANCE)

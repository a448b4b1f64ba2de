"""A stock aircraft's flight controls as JSBSim alone runs them (the stock dr1, stop 21): a system
reading FlightGear's properties, and a pitch channel that leaves out JSBSim's pitch trim."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest

from controller.assumed.params import aircraft_dir
from fdm_bridge.errors import AircraftDefinitionError
from fdm_bridge.plants import jsbsim_trim, pitch_trim, stock_wrapper
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_aircraft import JSBSimAircraft
from fdm_bridge.plants.plant_config import load_plant_config

#: Its Systems/pushback.xml (FlightGear's ground pushback) reads these; JSBSim alone defines none.
PUSHBACK = ["/sim/model/pushback/position-norm", "/gear/gear/wow", "/sim/model/pushback/kp",
            "/sim/model/pushback/ki", "/sim/model/pushback/kd"]

DR1_PLANT = """
[jsbsim]
source = "jsbsim"
model = "dr1"
{declared}

[throttle]
meaning = "lever"
source = "the lever"

[mixture]
mode = "auto"
source = "no schedule"

[propeller]
mode = "fixed_pitch"
source = "engine/Dr1_propeller.xml"

[elevator]
teu_per_command_deg = 20.0535
ted_per_command_deg = 20.0535
min_deg = -20.0535
max_deg = 20.0535
source = "dr1.xml Elevator Control"

[alpha]
min_deg = -11.0
max_deg = 15.0
stall_deg = 15.0
source = "dr1.xml CLalpha"

[failures]
mechanism = "wrapper"
elevator_effectiveness = ["aero/coefficient/CLde", "aero/coefficient/Cmde"]
cm_alpha_scale = ["aero/coefficient/Cmalpha"]
cm_q_scale = ["aero/coefficient/Cmq"]
cdk_scale = ["aero/coefficient/CDi"]
cl_alpha_scale = ["aero/coefficient/CLalpha"]
cl_alpha_zero_CL = 0.2537
stall_lift_slope_per_rad = 3.566
post_stall_slope_ratio = 0.3
source = "dr1.xml"
"""


def _dr1(tmp_path, monkeypatch, declared: list[str]) -> str:
    folder = tmp_path / "aircraft" / "triplane"
    folder.mkdir(parents=True)
    line = f"flightgear_properties = {declared!r}".replace("'", '"') if declared else ""
    (folder / "plant.toml").write_text(DR1_PLANT.format(declared=line))
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    return "triplane"


def _trim(aircraft: JSBSimAircraft) -> None:
    jsbsim_trim.trim_aircraft(aircraft, "at 140 ft/s", 140.0, 3000.0, 0.0, math.radians(15.0), {})


@pytest.mark.jsbsim
def test_a_flightgear_property_a_stock_system_reads_is_one_line_naming_the_key(tmp_path, monkeypatch):
    # JSBSim's run_ic raised LogExceptionError "The property /sim/model/pushback/... does not exist": a traceback
    aircraft = JSBSimAircraft(_dr1(tmp_path, monkeypatch, []))
    with pytest.raises(AircraftDefinitionError) as err:
        _trim(aircraft)
    message = str(err.value)
    assert "\n" not in message and "JSBSim cannot run" in message
    assert "The property /sim/model/pushback/position-norm does not exist" in message
    assert "allowed: the property in [jsbsim] flightgear_properties" in message


@pytest.mark.jsbsim
def test_declared_flightgear_properties_and_the_pitch_trim_wired_in_trim_the_dr1(tmp_path, monkeypatch):
    # its "Pitch Trim Sum" has fcs/pitch-trim-cmd-norm commented out: JSBSim's trim, whose pitch
    # control that is, said "qdot doesn't appear to be trimmable" at every speed
    aircraft = JSBSimAircraft(_dr1(tmp_path, monkeypatch, PUSHBACK))
    _trim(aircraft)
    assert aircraft.get(jp.PITCH_TRIM_CMD) != 0.0  # the trim's pitch control now moves the elevator
    assert aircraft.get_property("accelerations/qdot-rad_sec2") == pytest.approx(0.0, abs=1e-3)
    assert aircraft.get_property("aero/alpha-deg") == pytest.approx(-0.38, abs=0.2)
    assert aircraft.get_property(pitch_trim.ELEVATOR_SUM) == pytest.approx(
        aircraft.get(jp.ELEVATOR_CMD) + aircraft.get(jp.PITCH_TRIM_CMD))


def test_the_pitch_trim_is_wired_only_where_the_stock_controls_ignore_it(tmp_path, monkeypatch):
    wired = {}
    for name in ("c172p", "c182", "pa28", "j3cub", "c310"):  # their pitch channels add it
        cfg = load_plant_config(name)
        root = ET.parse(stock_wrapper.stock_definition(cfg)).getroot()
        stock_wrapper.inline_systems(root, stock_wrapper.stock_definition(cfg))
        wired[name] = pitch_trim.add_pitch_trim(root, cfg.elevator.command_property)
    assert not any(wired.values()), wired
    cfg = load_plant_config(_dr1(tmp_path, monkeypatch, PUSHBACK))
    root = ET.parse(stock_wrapper.stock_definition(cfg)).getroot()
    assert pitch_trim.add_pitch_trim(root, cfg.elevator.command_property)
    inputs = [i.text.strip() for i in root.iter("input")]
    assert jp.ELEVATOR_CMD.name not in inputs and pitch_trim.ELEVATOR_SUM in inputs
    assert aircraft_dir("c182")  # the shipped aircraft are still found beside ACFC_AIRCRAFT_PATH

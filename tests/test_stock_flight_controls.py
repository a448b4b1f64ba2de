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
    # JSBSim's run_ic raised LogExceptionError "The property /sim/model/pushback/... does not exist": a
    # traceback; the definition's first load (fdm_bridge.plants.definition_probe) now finds them unbound
    with pytest.raises(AircraftDefinitionError) as err:
        JSBSimAircraft(_dr1(tmp_path, monkeypatch, []))
    message = str(err.value)
    assert "\n" not in message and "reads JSBSim properties that nothing defines" in message
    assert "/sim/model/pushback/position-norm" in message
    assert "the property in [jsbsim] flightgear_properties" in message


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


@pytest.mark.jsbsim
def test_an_elevator_actuator_is_measured_by_its_command_scale_not_at_dt_0(tmp_path, monkeypatch):
    # the stock c172x's pitch channel: 28 / 23 deg per command, then an actuator (lag 60 /s,
    # hysteresis 0.05 rad, bias 0.002 rad, clipped at +-0.34 rad); read at run_ic's dt = 0 both
    # sides were -0.34 rad, and derive-model wrote "elevator_max_deg must be > 0, got -19.48"
    from fdm_bridge.derive.stock import StockJSBSim

    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path))
    lo, hi = StockJSBSim("c172x").elevator_travel_rad
    assert (lo, hi) == pytest.approx((-28.0 * 0.01745, 23.0 * 0.01745), abs=1e-12)  # its aerosurface_scale
    # the same as the c172p's, which has no actuator (measured the old way, at dt = 0)
    assert StockJSBSim("c172p").elevator_travel_rad == pytest.approx((lo, hi), abs=1e-12)
    # its <output name="JSBout172B.csv"> opened nothing (it was written into the jsbsim package's folder)
    assert not (stock_wrapper.stock_root() / "JSBout172B.csv").exists()


@pytest.mark.jsbsim
def test_the_wrapper_leaves_out_the_stock_outputs(tmp_path, monkeypatch):
    # the c172x's <output> elements: a CSV written beside the wrapper (JSBout172B.csv, by every
    # flight at once) and sockets to localhost 1138 and 1140
    folder = tmp_path / "aircraft" / "x172"
    folder.mkdir(parents=True)
    text = (aircraft_dir("c172p") / "plant.toml").read_text()
    (folder / "plant.toml").write_text(text.replace('model = "c172p"', 'model = "c172x"'))
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    monkeypatch.setenv("ACFC_CACHE_DIR", str(tmp_path / "cache"))
    aircraft = JSBSimAircraft("x172")
    assert ET.parse(aircraft.paths.xml).getroot().find("output") is None
    jsbsim_trim.trim_aircraft(aircraft, "at 150 ft/s", 150.0, 3000.0, 0.0, math.radians(16.0), {})
    for _ in range(120):
        aircraft.fdm.run()
    assert not list((tmp_path / "cache").rglob("*.csv"))

"""The files a JSBSim definition names, found as JSBSim finds them (``definition_files``), and a
stock aircraft's own ``Engines/`` and ``Systems/`` in its wrapper (``stock_wrapper``): names
with spaces, with and without ``.xml``, the aircraft's own folder before the package's."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from fdm_bridge.errors import AircraftDefinitionError, PlantConfigError
from fdm_bridge.plants import stock_wrapper
from fdm_bridge.plants.definition_files import (
    engine_files,
    file_name,
    find_file,
    has_retractable_gear,
    thruster_file,
)
from fdm_bridge.plants.plant_config import load_plant_config

AIRCRAFT = """<fdm_config name="Cub"><propulsion><engine file="Continental A-65-8">
<thruster file="CM7445 MCCauley"/></engine></propulsion>
<system file="Conventional Controls.xml"/><flight_control name="FCS"/></fdm_config>"""


@pytest.fixture
def definition(tmp_path):
    """``Cub/Cub.xml`` with its engine and system files in its own folders, and a package
    ``engine/`` holding the same propeller name (which must lose)."""
    folder = tmp_path / "aircraft" / "Cub"
    (folder / "Engines").mkdir(parents=True)
    (folder / "Systems").mkdir()
    (folder / "Cub.xml").write_text(AIRCRAFT)
    (folder / "Engines" / "Continental A-65-8.xml").write_text("<piston_engine/>")
    (folder / "Engines" / "CM7445 MCCauley.xml").write_text("<propeller><maxpitch>22</maxpitch></propeller>")
    (folder / "Systems" / "Conventional Controls.xml").write_text(
        "<system name='Conventional Controls'><channel name='Pitch'/></system>")
    (tmp_path / "engine").mkdir()
    (tmp_path / "engine" / "CM7445 MCCauley.xml").write_text("<propeller/>")
    return folder / "Cub.xml"


def test_a_name_gets_xml_once_and_keeps_its_spaces():
    assert file_name(" Continental A-65-8 ") == "Continental A-65-8.xml"
    assert file_name("Conventional Controls.xml") == "Conventional Controls.xml"


def test_the_aircrafts_own_folders_come_first(definition, tmp_path):
    own = definition.parent / "Engines"
    assert engine_files(definition, tmp_path / "engine") == [own / "Continental A-65-8.xml",
                                                              own / "CM7445 MCCauley.xml"]
    assert thruster_file(definition, tmp_path / "engine") == own / "CM7445 MCCauley.xml"
    assert find_file(definition, "Conventional Controls.xml", "system", tmp_path) == (
        definition.parent / "Systems" / "Conventional Controls.xml")


def test_the_package_folder_is_the_fallback_and_a_missing_file_names_both(definition, tmp_path):
    (definition.parent / "Engines" / "CM7445 MCCauley.xml").unlink()
    assert thruster_file(definition, tmp_path / "engine") == tmp_path / "engine" / "CM7445 MCCauley.xml"
    with pytest.raises(PlantConfigError, match=r"engine file .Nope.xml. found neither in .*Cub/Engines nor in .*engine"):  # exit 2
        find_file(definition, "Nope", "engine", tmp_path / "engine")


def test_the_wrapper_writes_a_system_file_inline_in_its_place(definition, tmp_path, monkeypatch):
    monkeypatch.setattr(stock_wrapper, "stock_root", lambda: tmp_path)
    root = ET.parse(definition).getroot()
    stock_wrapper.inline_systems(root, definition)
    assert [c.tag for c in root] == ["propulsion", "system", "flight_control"]
    assert root.find("system").get("name") == "Conventional Controls" and root.find("system/channel") is not None


def test_the_j3cubs_wrapper_has_its_engines_and_its_controls_inline():
    """The stock J3Cub ships its engine, propeller and flight controls in its own folders, with
    spaces in their names; its wrapper holds them where JSBSim looks first."""
    paths = stock_wrapper.wrapped_definition(load_plant_config("j3cub"))
    assert (paths.xml.parent / "Engines" / "Continental A-65-8.xml").is_file()
    assert (paths.xml.parent / "Engines" / "CM7445 MCCauley.xml").is_file()
    root = ET.parse(paths.xml).getroot()
    assert [s.get("name") for s in root.findall("system")] == ["Conventional Controls"]
    assert not any(s.get("file") for s in root.findall("system"))


def test_engines_with_different_propellers_are_refused(definition, tmp_path):
    # every engine is driven alike (fdm_bridge.plants.engines), so one propeller's limits stand for all
    twin = AIRCRAFT.replace("</engine></propulsion>", '</engine><engine file="Continental A-65-8">'
                            '<thruster file="other prop"/></engine></propulsion>')
    definition.write_text(twin)
    with pytest.raises(AircraftDefinitionError, match="propellers differ"):
        thruster_file(definition, tmp_path / "engine")
    definition.write_text(twin.replace("other prop", "CM7445 MCCauley.xml"))  # the same file, named with .xml
    assert thruster_file(definition, tmp_path / "engine").name == "CM7445 MCCauley.xml"


def test_retractable_gear_is_a_nonzero_number_as_jsbsim_reads_it():
    gear = "<fdm_config><ground_reactions>{}</ground_reactions></fdm_config>"
    contact = "<contact type='BOGEY'><retractable>{}</retractable></contact>"
    assert has_retractable_gear(ET.fromstring(gear.format(contact.format("0") + contact.format(" 1 "))))
    assert not has_retractable_gear(ET.fromstring(gear.format(contact.format("0") + "<contact type='BOGEY'/>")))
    assert not has_retractable_gear(ET.fromstring(gear.format(contact.format("yes"))))  # not a number: fixed

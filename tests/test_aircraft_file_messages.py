"""An aircraft folder's files, edited as a user might, get one line that names the file, the key
or element, and what is allowed (found by fuzzing copies of the shipped aircraft's files: each
of these was refused, but for the wrong file, an internal reason or without what is allowed)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from controller.design.config import load_design_config
from controller.errors import ParameterError
from fdm_bridge.errors import AircraftDefinitionError, PlantConfigError
from fdm_bridge.plants import plant_config
from fdm_bridge.plants.definition_files import check_engine_numbers
from fdm_bridge.plants.plant_config import load_plant_config

AIRCRAFT = Path(__file__).resolve().parents[1] / "aircraft"


def _bonanza_engine(tmp_path, pattern: str, replacement: str) -> Path:
    """A copy of the Bonanza's definition with one edit of its engine file; its ``bonanza.xml``."""
    folder = tmp_path / "bonanza"
    shutil.copytree(AIRCRAFT / "bonanza", folder)
    engine = folder / "Engines" / "IO520B.xml"
    text, n = re.subn(pattern, replacement, engine.read_text())
    assert n == 1
    engine.write_text(text)
    return folder / "bonanza.xml"


@pytest.mark.parametrize("pattern, replacement, words", [
    # JSBSim read these as given: the load then failed naming bonanza.xml, not the engine file
    (r"29\.6 </maxmp>", "inf </maxmp>", ("<maxmp> 'inf' is not finite", "allowed: finite numbers")),
    (r"285\.0 </maxhp>", "nan </maxhp>", ("<maxhp> 'nan' is not finite",)),
    # the engine then gave no power, and the trim blamed the scenario and the propeller's inertia
    (r"520\.0 </displacement>", "-520.0 </displacement>", ("<displacement> -520.0; allowed: a number > 0",)),
    (r"285\.0 </maxhp>", "0 </maxhp>", ("<maxhp> 0; allowed: a number > 0",)),
    (r"4\.0 </cycles>", "1e-300 </cycles>", ("<cycles> 1e-300; allowed: 2 or 4",)),
])
def test_an_engine_number_jsbsim_would_take_as_given_is_refused_naming_the_engine_file(tmp_path, pattern,
                                                                                       replacement, words):
    definition = _bonanza_engine(tmp_path, pattern, replacement)
    with pytest.raises(AircraftDefinitionError) as err:
        check_engine_numbers(definition, definition.parent / "Engines")
    message = str(err.value)
    assert "\n" not in message and message.startswith(str(definition.parent / "Engines" / "IO520B.xml"))
    for word in words:
        assert word in message


def test_the_bonanzas_own_engine_files_pass_the_engine_checks():
    check_engine_numbers(AIRCRAFT / "bonanza" / "bonanza.xml", AIRCRAFT / "bonanza" / "Engines")


def _plant_file(tmp_path, monkeypatch, edit) -> str:
    folder = tmp_path / "fake"
    folder.mkdir()
    (folder / "plant.toml").write_text(edit((AIRCRAFT / "c172p" / "plant.toml").read_text()))
    monkeypatch.setattr(plant_config, "aircraft_dir", lambda name: folder)
    with pytest.raises(PlantConfigError) as err:
        load_plant_config("fake")
    assert "\n" not in str(err.value) and str(err.value).startswith(str(folder / "plant.toml"))
    return str(err.value)


def test_an_unknown_plant_key_or_section_names_what_is_allowed_there(tmp_path, monkeypatch):
    message = _plant_file(tmp_path, monkeypatch, lambda t: t.replace("stall_deg = ", "extra = 1\nstall_deg = ", 1))
    assert message.endswith("[alpha] extra: unknown key; allowed keys here: min_deg, max_deg, stall_deg, source")


def test_an_unknown_plant_section_names_the_sections(tmp_path, monkeypatch):
    message = _plant_file(tmp_path, monkeypatch, lambda t: "bogus = 1\n" + t)
    assert message.endswith("[bogus]: unknown key; allowed sections: jsbsim, throttle, mixture, propeller, elevator, "
                            "alpha, failures, lateral")


def test_a_plant_section_given_as_a_number_is_said_to_be_a_table(tmp_path, monkeypatch):
    def edit(text):
        start, end = text.index("[mixture]"), text.index("[propeller]")
        return "mixture = 3\n" + text[:start] + text[end:]
    message = _plant_file(tmp_path, monkeypatch, edit)
    assert message.endswith("[mixture]: must be a table (a [section] of keys), got 3")


@pytest.mark.parametrize("edit, words", [
    (lambda t: t.replace("dt_s = 0.05", "dt_s = 0.05\nextra = 1"),
     "'lqr.extra': unknown key; allowed keys here: time, dt_s"),
    (lambda t: "bogus = 1\n" + t, "'bogus': unknown key; allowed sections: grid, ideal_model, weights, lqr, command"),
    # a discrete design at 1e6 s overflowed the discretisation: "no design can be built (FloatingPointError)"
    (lambda t: t.replace("dt_s = 0.05", "dt_s = 1e6"), "'lqr.dt_s': Input should be less than or equal to 1"),
])
def test_a_design_file_key_gets_what_is_allowed(tmp_path, edit, words):
    path = tmp_path / "design.toml"
    path.write_text(edit((AIRCRAFT / "bonanza" / "design.toml").read_text()))
    with pytest.raises(ParameterError) as err:
        load_design_config(path)
    assert str(err.value) == f"{path}: {words}"


def test_a_trim_without_a_solution_says_why_the_solvers_convergence_is_not_enough(tmp_path, monkeypatch):
    # a wing chord of 1e6 ft (inside its bound): "no solution (residual 4.11e-10, The solution converged.)"
    from controller.assumed import params as params_module
    from controller.design.aircraft import aircraft_design

    folder = tmp_path / "roots" / "chord"
    shutil.copytree(AIRCRAFT / "bonanza", folder)
    model = folder / "assumed_model.toml"
    text = model.read_text()
    model.write_text(re.sub(r"^mac_ft = \{ value = 5.6", "mac_ft = { value = 1e6", text, flags=re.MULTILINE))
    monkeypatch.setenv(params_module.AIRCRAFT_PATH_VARIABLE, str(tmp_path / "roots"))
    with pytest.raises(ParameterError) as err:
        aircraft_design("chord")
    message = str(err.value)
    assert "\n" not in message and "no solution (residual" in message
    assert "above the 1e-10 accepted; the solver: " in message

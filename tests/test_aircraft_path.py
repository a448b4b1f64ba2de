"""``$ACFC_AIRCRAFT_PATH`` whatever it holds, and aircraft names up to their limit (found by
fuzzing the environment): an entry the system refuses was exit 1, a folder whose name is no
aircraft's was listed as known by the message refusing it, and two names of 100 characters
flew and then failed to write their figures (exit 1, a half-made output)."""

from __future__ import annotations

import shutil

from contract_helpers import SHORT, assert_bad_input, assert_complete_run, cli, write

from controller.assumed.params import MAX_AIRCRAFT_NAME, aircraft_dir, shipped_aircraft


def _aircraft(root, name: str):
    folder = root / name
    folder.mkdir(parents=True)
    for file in ("assumed_model.toml", "design.toml"):
        shutil.copy(aircraft_dir("bonanza") / file, folder / file)
    return folder


def test_a_search_path_entry_the_system_refuses_is_skipped(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path / ("x" * 300)))  # ENAMETOOLONG
    assert "bonanza" in shipped_aircraft()
    path = write(tmp_path, "short.toml", SHORT)
    code, err = cli(["run", path, "--law", "lqr", "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    assert_complete_run(tmp_path / "out" / "short", "lqr", "model")


def test_a_folder_named_as_no_aircraft_may_be_is_not_known(tmp_path, capsys, monkeypatch):
    _aircraft(tmp_path / "ap", "my c182")
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path / "ap"))
    assert "my c182" not in shipped_aircraft()
    path = write(tmp_path, "short.toml", SHORT)
    code, err = cli(["run", path, "--aircraft", "my c182", "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "--aircraft 'my c182'")
    assert "'my c182'" not in err.split("allowed")[-1]


def test_names_too_long_together_for_a_file_are_refused_before_the_flight(tmp_path, capsys, monkeypatch):
    plant, design = "a" * MAX_AIRCRAFT_NAME, "b" * MAX_AIRCRAFT_NAME
    _aircraft(tmp_path / "ap", plant), _aircraft(tmp_path / "ap", design)
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path / "ap"))
    path = write(tmp_path, "short.toml", SHORT)
    code, err = cli(["run", path, "--aircraft", plant, "--design-aircraft", design, "--law", "adaptive-id",
                     "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "the file name adaptive-id-model-aaa", "allowed: shorter aircraft")


def test_a_half_made_folder_named_as_a_shipped_aircraft_says_how_to_finish_it(tmp_path, capsys, monkeypatch):
    # it shadows the shipped c182 (the path is searched first); the line said only "file not found"
    folder = tmp_path / "ap" / "c182"
    folder.mkdir(parents=True)
    shutil.copy(aircraft_dir("c182") / "plant.toml", folder / "plant.toml")
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    path = write(tmp_path, "short.toml", SHORT)
    code, err = cli(["run", path, "--aircraft", "c182", "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", f"its folder {folder} has no assumed_model.toml yet",
                     "acfc derive-model --aircraft c182 writes it")


def test_a_plant_file_that_is_a_folder_is_named_as_one(tmp_path, capsys, monkeypatch):
    # it was "no plant.toml in FOLDER", as if the file were missing
    folder = _aircraft(tmp_path / "ap", "mine")
    (folder / "plant.toml").mkdir()
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    path = write(tmp_path, "short.toml", SHORT)
    code, err = cli(["run", path, "--aircraft", "mine", "--plant", "jsbsim", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", f"{folder / 'plant.toml'}: is a folder")

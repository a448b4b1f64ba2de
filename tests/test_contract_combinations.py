"""Bad input found by fuzzing combinations of otherwise valid keys and TOML's own edge cases
(stop 23): exit 2 with one line naming the file and the key, nothing written."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from contract_helpers import CAMPAIGN, MINE, ROOT, SHORT, assert_bad_input, cli, copy_c182, edit_once, write


_HUGE = "9" * 400  # a TOML integer has no size limit; no float holds it


@pytest.mark.parametrize("vary", [
    f'distribution = "choice"\nvalues = [{_HUGE}]',
    f'distribution = "grid"\nvalues = [0.5, -{_HUGE}]',
])
def test_an_integer_no_float_holds_in_a_campaigns_values_is_bad_input(tmp_path, capsys, vary):
    write(tmp_path / "in", "short.toml", SHORT)
    text = CAMPAIGN.replace('distribution = "uniform"\nlow = -1.0\nhigh = 1.0', vary)
    path = write(tmp_path / "in", "c.toml", text)
    code, err = cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), "'vary[0]'", "command[0].delta", "numbers within")
    assert len(err) < 400, err


def test_an_index_with_a_leading_zero_is_bad_input(tmp_path, capsys):
    """``command[00].delta`` beside ``command[0].delta`` would vary one value under two names
    (the second draw silently replacing the first)."""
    write(tmp_path / "in", "short.toml", SHORT)
    second = '\n[[vary]]\nkey = "command[00].delta"\ndistribution = "uniform"\nlow = 0.0\nhigh = 2.0\n'
    path = write(tmp_path / "in", "c.toml", CAMPAIGN + second)
    code, err = cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), "'vary[1].key'", "command[00].delta", "leading zero")


@pytest.mark.parametrize("pattern, replacement, words", [
    # each was flown (exit 0): JSBSim takes a negative inertia or weight as it is given
    (r"<iyy unit=\"SLUG\*FT2\"> 3000.0", '<iyy unit="SLUG*FT2"> -3000.0', ("<mass_balance><iyy> -3000.0", "> 0")),
    (r"<emptywt unit=\"LBS\"> 3100.0", '<emptywt unit="LBS"> -3100.0', ("<mass_balance><emptywt> -3100.0", "> 0")),
    # no trim anywhere, blamed on the scenario's initial condition
    (r"<iyy unit=\"SLUG\*FT2\"> 3000.0", '<iyy unit="SLUG*FT2"> 0.0', ("<mass_balance><iyy> 0.0", "> 0")),
    # the engine's start blamed for it
    (r"<contents unit=\"LBS\"> 300.0", '<contents unit="LBS"> -300.0', ("<propulsion/tank><contents> -300.0", ">= 0")),
])
@pytest.mark.jsbsim
def test_a_definition_with_an_impossible_mass_or_inertia_is_bad_input(tmp_path, capsys, my_bonanza, pattern,
                                                                      replacement, words):
    xml = my_bonanza / "my-bonanza.xml"
    edit_once(xml, pattern, replacement)
    scenario = write(tmp_path / "in", "s.toml", SHORT + '\n[plant]\naircraft = "my-bonanza"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    assert_bad_input(code, err, out, str(xml), *words)


def _campaign_into(tmp_path, make):
    """A two-run campaign file and its output folder ``out/camp/``, given what ``make(folder)``
    puts there first; returns ``(campaign file, out)``."""
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    (tmp_path / "out" / "camp").mkdir(parents=True)
    make(tmp_path / "out" / "camp")
    return path, tmp_path / "out"


@pytest.mark.parametrize("plan", [b"[]", b'"a plan"', b"3", b'{"fingerprint": "caf\xe9"}'])
def test_a_campaign_folder_whose_plan_is_no_json_object_is_another_campaigns(tmp_path, capsys, plan):
    # was exit 1 (AttributeError: 'list' object has no attribute 'get'; UnicodeDecodeError)
    path, out = _campaign_into(tmp_path, lambda folder: (folder / "campaign.json").write_bytes(plan))
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and "holds the results of a different campaign" in err, err
    assert sorted(p.name for p in (out / "camp").iterdir()) == ["campaign.json"]


@pytest.mark.parametrize("make, words", [
    # was exit 1 after the first flight (FileExistsError making runs/)
    (lambda folder: (folder / "runs").write_text(""), ("runs: is a file", "run files")),
    # was exit 2 after the first flight, with campaign.json written
    (lambda folder: (folder / "runs" / "00001-lqr.json").mkdir(parents=True), ("00001-lqr.json: is a folder",)),
])
def test_a_campaigns_run_files_that_cannot_be_written_are_refused_before_any_flight(tmp_path, capsys, make, words):
    path, out = _campaign_into(tmp_path, make)
    before = sorted(out.rglob("*"))
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1, err
    for word in words:
        assert word in err, err
    assert sorted(out.rglob("*")) == before


def test_a_named_pipe_among_a_campaigns_run_files_is_not_waited_for(tmp_path):
    # was a campaign blocked forever reading it (is it a finished task's result?)
    path, out = _campaign_into(tmp_path, lambda folder: ((folder / "runs").mkdir(),
                                                         os.mkfifo(folder / "runs" / "x.json")))
    argv = [sys.executable, "-m", "fdm_bridge.cli", "campaign", path, "--workers", "1", "--out", out]
    done = subprocess.run(list(map(str, argv)), check=False, env={**os.environ, "PYTHONPATH": str(ROOT)},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (out / "camp" / "runs" / "00001-lqr.json").is_file()


@pytest.mark.parametrize("damaged", ['{"status": "ok", "summary": 5}', '{"status": "ok"}', '{"status": ["ok"]}',
                                     '{"status": "failed"}'])
def test_a_run_file_with_a_status_but_no_result_is_flown_again(tmp_path, capsys, damaged):
    # the first was exit 1 (AttributeError building campaign.csv), the others a row of no flight taken as finished
    path, out = _campaign_into(tmp_path, lambda folder: None)
    assert cli(["campaign", path, "--workers", "1", "--out", out], capsys)[0] == 0
    run_file = out / "camp" / "runs" / "00001-lqr.json"
    good = run_file.read_text()
    run_file.write_text(damaged)
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert code == 0, err
    assert json.loads(run_file.read_text())["summary"] == json.loads(good)["summary"]


def test_a_folder_where_a_campaign_writes_a_figure_is_refused_before_any_flight(tmp_path, capsys):
    # was found at the end, after every flight, with the tables written
    path, out = _campaign_into(tmp_path, lambda folder: (folder / "vary-command-0-delta.png").mkdir())
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and "vary-command-0-delta.png: is a folder" in err, err
    assert sorted(p.name for p in (out / "camp").iterdir()) == ["vary-command-0-delta.png"]


@pytest.mark.parametrize("command, name", [("design", "operating_points.csv"), ("design", "design.json"),
                                           ("design", "envelope.png"), ("plant-vs-model", "plant_vs_model.csv"),
                                           ("plant-vs-model", "plant_vs_model.json"),
                                           ("plant-vs-model", "response_doublet_181fps_3000ft.png")])
@pytest.mark.jsbsim
def test_a_folder_where_design_or_plant_vs_model_writes_a_file_is_refused_before_the_work(tmp_path, capsys, command,
                                                                                         name):
    # was exit 1 at the end (IsADirectoryError), with the files before it written
    out = tmp_path / "out"
    (out / name).mkdir(parents=True)
    code, err = cli([command, "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and f"{name}: is a folder, where acfc writes a file" in err, err
    assert sorted(p.name for p in out.iterdir()) == [name]


@pytest.mark.parametrize("values", ["[nan]", "[0.5, inf]", "[true]"])
def test_a_campaign_value_that_is_no_number_is_named_by_its_key(tmp_path, capsys, values):
    # the key was 'vary[0].values[0].float': the union member pydantic tried, not a key of the file
    write(tmp_path / "in", "short.toml", SHORT)
    text = CAMPAIGN.replace('distribution = "uniform"\nlow = -1.0\nhigh = 1.0',
                            f'distribution = "choice"\nvalues = {values}')
    path = write(tmp_path / "in", "c.toml", text)
    code, err = cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    index = values.count(",")
    assert_bad_input(code, err, tmp_path / "out", str(path), f"'vary[0].values[{index}]':")


@pytest.mark.parametrize("value", [_HUGE, f"-{_HUGE}"])
def test_an_assumed_model_integer_no_float_holds_is_bad_input(tmp_path, capsys, monkeypatch, value):
    # was exit 1 (OverflowError in math.isfinite)
    mine = copy_c182(tmp_path, monkeypatch)
    edit_once(mine / "assumed_model.toml", r"(^CD0 = \{ value = )[-0-9.e]+", rf"\g<1>{value}")
    out = tmp_path / "design"
    code, err = cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "assumed_model.toml"), "drag.CD0", "1e+06")
    assert len(err) < 400, err


@pytest.mark.parametrize("breakage, words", [
    (lambda text: "[jsbsim\n", ("not valid TOML",)),  # exit 1 (TOMLDecodeError), read before the plant's reader
    (lambda text: text.encode() + b"# caf\xe9\n", ("not a UTF-8 text file",)),  # exit 1 (UnicodeDecodeError)
    (lambda text: "throttle = 'x'\n" + text.replace("[throttle]", "[throttle_]"), ("throttle",)),  # AttributeError
])
@pytest.mark.jsbsim
def test_derive_model_reads_a_plant_file_with_the_plants_reader(tmp_path, capsys, monkeypatch, breakage, words):
    mine = copy_c182(tmp_path, monkeypatch)
    path = mine / "plant.toml"
    broken = breakage(path.read_text())
    path.write_bytes(broken if isinstance(broken, bytes) else broken.encode())
    out = tmp_path / "out" / "model.toml"
    code, err = cli(["derive-model", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), *words)


@pytest.mark.jsbsim
def test_derive_model_refuses_a_path_for_a_stock_aircrafts_name(tmp_path, capsys):
    # ./c172p was derived (exit 0): the jsbsim package's aircraft/./c172p/./c172p.xml
    out = tmp_path / "out" / "model.toml"
    code, err = cli(["derive-model", "--aircraft", "./c172p", "--out", out], capsys)
    assert_bad_input(code, err, tmp_path / "out", "'./c172p'", "a path, not an aircraft's name")


@pytest.mark.parametrize("model", ["./c182", "c182/../c182"])
@pytest.mark.jsbsim
def test_a_plant_file_naming_its_jsbsim_model_by_a_path_is_bad_input(tmp_path, capsys, monkeypatch, model):
    mine = copy_c182(tmp_path, monkeypatch)
    edit_once(mine / "plant.toml", r'^model = "c182"', f'model = "{model}"')
    scenario = write(tmp_path / "in", "s.toml", SHORT.replace("211.74", "180.0") + f'\n[plant]\naircraft = "{MINE}"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "plant.toml"), "[jsbsim] model", "pattern")


@pytest.mark.parametrize("command", ["design", "plant-vs-model"])
@pytest.mark.parametrize("name", ["../aircraft/bonanza", "__pycache__", ""])
def test_an_unknown_aircraft_of_design_or_plant_vs_model_names_the_option(tmp_path, capsys, command, name):
    # the line was "aircraft '...' not found in ...": the option unnamed, as run's and compare's name it
    code, err = cli([command, "--aircraft", name, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", f"--aircraft '{name}': unknown; allowed: ", "bonanza, c172p")


@pytest.mark.parametrize("option, value, words", [
    ("--speeds", "-5,10", "--speeds '-5,10': allowed: speeds > 0 ft/s"),
    ("--altitudes", "-1000", "--altitudes '-1000': allowed: altitudes >= 0 ft"),
    ("--gammas", "45", "--gammas '45': allowed: within +-30 deg"),
])
@pytest.mark.parametrize("joined", [True, False])
def test_derive_model_names_the_grid_option_out_of_its_range(tmp_path, capsys, option, value, words, joined):
    # the three shared one message that named all three options; "--speeds -5,10" was "expected one argument"
    out = tmp_path / "d" / "m.toml"
    given = [f"{option}={value}"] if joined else [option, value]
    code, err = cli(["derive-model", "--aircraft", "c172p", *given, "--out", out], capsys)
    assert_bad_input(code, err, tmp_path / "d", words)


@pytest.mark.jsbsim
def test_derive_model_reads_a_list_of_flight_path_angles_that_starts_below_zero(tmp_path, capsys):
    # its own default, -3,0,3, typed after the option was "argument --gammas: expected one argument"
    out = tmp_path / "m.toml"
    assert cli(["derive-model", "--aircraft", "j3cub", "--speeds", "70,90", "--altitudes", "0", "--gammas", "-3,0",
                "--out", out], capsys)[0] == 0
    assert "flight-path angles\n# [-3.0, 0.0] deg" in out.read_text()


@pytest.mark.jsbsim
def test_derive_model_on_a_grid_with_one_condition_says_two_are_needed(tmp_path, capsys):
    out = tmp_path / "d" / "m.toml"
    code, err = cli(["derive-model", "--aircraft", "c172p", "--speeds", "150", "--altitudes", "5000", "--gammas", "0",
                     "--out", out], capsys)
    assert_bad_input(code, err, tmp_path / "d", "1 of 1 grid conditions trim (1 level)",
                     "allowed: a grid with at least two conditions that trim")

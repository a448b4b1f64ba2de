"""Bad input found by fuzzing the command line (session 22): each case broke the contract
(exit 1, a traceback, or files written before the error) before its fix; now exit 2 with
one line naming the file and key, and nothing written."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest
from contract_helpers import (
    CAMPAIGN,
    ROOT,
    SHORT,
    assert_bad_input,
    cli,
    copy_c182,
    edit_once,
    write,
)

from fdm_bridge.campaigns.campaign_file import load_campaign

J3CUB = '\n[law]\ndesign_aircraft = "j3cub"\n'  # laws designed on a Cub, flown at a Bonanza's 211 ft/s


@pytest.mark.parametrize("argv", [["run", "--law", "lqr"], ["run", "--law", "oracle"], ["run", "--law", "idhp"],
                                  ["compare", "--laws", "tecs,lqr"]])
def test_a_design_aircraft_that_cannot_trim_at_the_initial_condition_is_bad_input(tmp_path, capsys, argv):
    path = write(tmp_path / "in", "s.toml", SHORT + J3CUB)
    out = tmp_path / "out"
    code, err = cli([argv[0], path, *argv[1:], "--plant", "model", "--out", out], capsys)
    assert_bad_input(code, err, out, str(path), "'law.design_aircraft'", "j3cub")


def test_a_campaign_with_such_a_design_aircraft_is_bad_input(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    out = tmp_path / "out"
    code, err = cli(["campaign", path, "--design-aircraft", "j3cub", "--workers", "1", "--out", out], capsys)
    assert_bad_input(code, err, out, f"{path}: 'scenario'", "'law.design_aircraft'", "j3cub")


@pytest.fixture
def mine(tmp_path, monkeypatch):
    """A copy of the stock c182's folder on ``$ACFC_AIRCRAFT_PATH``, to be broken by a test."""
    return copy_c182(tmp_path, monkeypatch)


def _fly_mine(tmp_path, capsys, plant="jsbsim"):
    scenario = write(tmp_path / "in", "m.toml", SHORT.replace("211.74", "180.0") + '\n[plant]\naircraft = "my-c182"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", plant, "--law", "lqr", "--out", out], capsys)
    return code, err, out


@pytest.mark.parametrize("pattern, replacement, words", [
    # a throttle map whose lever falls as the command rises (more power asked, less given): was flown
    (r"^  \[0.3854, 0.3991,", "  [0.3854, 1e-300,", ("[throttle]", "map_levers at 3000 ft", "rise with the command")),
    (r"^  \[0.2413, (.*)\],$", r"  [0.9, \1],", ("[throttle]", "map_levers at 0 ft", "rise with the command")),
    # an elevator travel beyond what a full command deflects (JSBSim clips the command): was flown
    (r"^teu_per_command_deg = .*$", "teu_per_command_deg = 1e-300", ("[elevator]", "min_deg", "teu_per_command_deg")),
    (r"^max_deg = 22.99566110757559$", "max_deg = 30.0", ("[elevator]", "max_deg 30.0", "ted_per_command_deg")),
])
@pytest.mark.jsbsim
def test_a_plant_file_whose_controls_cannot_mean_what_it_says_is_bad_input(tmp_path, capsys, mine, pattern,
                                                                          replacement, words):
    edit_once(mine / "plant.toml", pattern, replacement)
    code, err, out = _fly_mine(tmp_path, capsys)
    assert_bad_input(code, err, out, str(mine / "plant.toml"), *words)


@pytest.mark.parametrize("vary", [
    'key = "fault[0].deg"\ndistribution = "uniform"\nlow = 1.0\nhigh = 5.0',  # the base's fault is a thrust scale
    'key = "command[0].period_s"\ndistribution = "choice"\nvalues = [0.5, 1.0]',  # the base's command is a step
    # the shape varied, but over shapes none of which has a period (a step, and a ramp with its duration)
    'key = "command[0].shape"\ndistribution = "choice"\nvalues = ["step", "ramp"]\n\n[[vary]]\nkey = "command[0].duration_s"\n'
    'distribution = "choice"\nvalues = [2.0]\n\n[[vary]]\n'
    'key = "command[0].period_s"\ndistribution = "choice"\nvalues = [5.0, 10.0]',
])
def test_a_campaign_key_that_no_run_takes_is_bad_input(tmp_path, capsys, vary):
    # was flown, with a column of values that changed nothing in campaign.csv and its plots
    fault = '\n[[fault]]\nt_s = 0.1\nkind = "thrust"\nscale = 0.9\n'
    write(tmp_path / "in", "short.toml", SHORT + fault)
    text = CAMPAIGN.split("[[vary]]")[0] + "[[vary]]\n" + vary + "\n"
    path = write(tmp_path / "in", "c.toml", text)
    out = tmp_path / "out"
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert_bad_input(code, err, out, str(path), f"'vary[{vary.count('[[vary]]')}].key'", "taken by no run")


def test_a_period_beside_a_varied_shape_is_flown_when_no_run_drew_a_sine(tmp_path, capsys):
    # a shipped benchmark file flown with few runs: the shape is drawn from step and sine, and
    # with this seed both runs drew a step; was refused as a key no run takes
    write(tmp_path / "in", "short.toml", SHORT)
    text = CAMPAIGN.replace("seed = 3", "seed = 0") + (
        '\n[[vary]]\nkey = "command[0].shape"\ndistribution = "choice"\nvalues = ["step", "sine"]\n'
        '\n[[vary]]\nkey = "command[0].period_s"\ndistribution = "uniform"\nlow = 5.0\nhigh = 10.0\n')
    path = write(tmp_path / "in", "c.toml", text)
    assert [run.values["command[0].shape"] for run in load_campaign(path).runs] == ["step", "step"]
    code, err = cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    assert code == 0, err


def test_a_propeller_more_than_100_percent_efficient_is_bad_input(tmp_path, capsys, mine):
    # was designed and flown: thrust power above the shaft power
    edit_once(mine / "assumed_model.toml", r"(^prop_efficiency = \{ value = )[-0-9.e]+", r"\g<1>1.3")
    code, err, out = _fly_mine(tmp_path, capsys, plant="model")
    assert_bad_input(code, err, out, str(mine / "assumed_model.toml"), "'propulsion.prop_efficiency'", "<= 1")



@pytest.mark.parametrize("breakage, words", [
    # malformed XML was exit 1 (ElementTree's ParseError)
    (lambda text: "", ("not well-formed XML", "line 1")),
    (lambda text: text[: len(text) // 2], ("not well-formed XML",)),
    (lambda text: "\x00binary", ("not well-formed XML",)),
    # a property read and never defined: JSBSim's destructor threw, std::terminate aborted the process
    (lambda text: text.replace('<property value="1.0"> fault/cm-q-scale </property>', ""),
     ("reads JSBSim properties that nothing defines", "fault/cm-q-scale")),
])
@pytest.mark.jsbsim
def test_a_jsbsim_definition_that_is_broken_is_bad_input(tmp_path, capsys, my_bonanza, breakage, words):
    xml = my_bonanza / "my-bonanza.xml"
    xml.write_text(breakage(xml.read_text()))
    scenario = write(tmp_path / "in", "s.toml", SHORT + '\n[plant]\naircraft = "my-bonanza"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    assert_bad_input(code, err, out, str(xml), *words)


@pytest.mark.jsbsim
def test_a_propeller_file_with_a_word_for_a_number_is_bad_input(tmp_path, capsys, my_bonanza):
    prop = my_bonanza / "Engines" / "prop_84in2v.xml"  # was exit 1 (float('thirty'))
    edit_once(prop, r"<maxpitch>\s*[-0-9.]+", "<maxpitch> thirty")
    scenario = write(tmp_path / "in", "s.toml", SHORT + '\n[plant]\naircraft = "my-bonanza"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    assert_bad_input(code, err, out, str(prop), "<maxpitch>", "not a number")


@pytest.mark.parametrize("name, pattern, replacement, words", [
    # each ended the process inside JSBSim (a segmentation fault, or an abort), with no line of acfc's
    ("prop_84in2v.xml", r'<table name="C_POWER".*?</table>', "", ("JSBSim", "my-bonanza.xml", "my-bonanza")),
    ("prop_84in2v.xml", r"(<diameter[^>]*>)[^<]*", r"\g<1> big ",
     ("prop_84in2v.xml", "<diameter> 'big'", "not a number")),
    ("IO520B.xml", r"(<maxhp>)[^<]*", r"\g<1> lots ", ("IO520B.xml", "<maxhp> 'lots'", "not a number")),
    # a propeller JSBSim reads as of no size: no trim anywhere, blamed on the scenario's initial condition
    ("prop_84in2v.xml", r"<diameter.*?</diameter>", "", ("prop_84in2v.xml", "<diameter> missing", "> 0")),
    ("prop_84in2v.xml", r"<ixx[ >].*?</ixx>", "", ("prop_84in2v.xml", "<ixx> missing", "> 0")),
    # a blade range the wrong way round: was flown (exit 0), JSBSim's governor clamping between them
    ("prop_84in2v.xml", r"(<minpitch>)[^<]*", r"\g<1> 35.0 ", ("prop_84in2v.xml", "<minpitch> 35 above <maxpitch>")),
])
@pytest.mark.parametrize("command", ["run", "plant-vs-model"])
@pytest.mark.jsbsim
def test_an_engine_or_propeller_file_jsbsim_cannot_read_is_bad_input(tmp_path, capsys, my_bonanza, name, pattern,
                                                                    replacement, words, command):
    path = my_bonanza / "Engines" / name
    text, n = re.subn(pattern, replacement, path.read_text(), count=1, flags=re.DOTALL)
    assert n == 1
    path.write_text(text)
    out = tmp_path / "out"
    if command == "run":
        scenario = write(tmp_path / "in", "s.toml", SHORT + '\n[plant]\naircraft = "my-bonanza"\n')
        code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    else:
        code, err = cli(["plant-vs-model", "--aircraft", "my-bonanza", "--out", out], capsys)
    assert_bad_input(code, err, out, *words)


@pytest.mark.parametrize("make, out, words", [
    # each was derived for seconds and then exit 1 (the rename failed), or replaced a device node
    (lambda d: (d / "dd").mkdir(), "dd", ("is a folder",)),
    (lambda d: os.mkfifo(d / "pipe"), "pipe", ("not a regular file",)),
    (lambda d: (d / "f").write_text("x"), "f/m.toml", ("is a file, not a folder",)),
    (lambda d: None, "sub/", ("names a folder",)),
])
def test_derive_model_refuses_an_out_it_cannot_write_before_deriving(tmp_path, capsys, make, out, words):
    make(tmp_path)
    before = sorted(tmp_path.rglob("*"))
    code, err = cli(["derive-model", "--aircraft", "bonanza", "--out", f"{tmp_path}/{out}", "--speeds", "180,200",
                     "--altitudes", "3000"], capsys)
    assert code == 2 and err.count("\n") == 1 and err.startswith("acfc: error: --out "), err
    for word in words:
        assert word in err, err
    assert sorted(tmp_path.rglob("*")) == before


@pytest.mark.parametrize("command, name", [("run", "lqr-model.csv"), ("run", "lqr-model.json"),
                                           ("run", "lqr-model-altitude.png"), ("compare", "comparison-model.csv")])
def test_a_folder_where_acfc_writes_a_file_is_bad_input_and_nothing_is_written(tmp_path, capsys, command, name):
    # was exit 1 after the flight (the rename onto a folder failed)
    path = write(tmp_path / "in", "s.toml", SHORT)
    out = tmp_path / "out"
    (out / "short" / name).mkdir(parents=True)
    law = ["--law", "lqr"] if command == "run" else ["--laws", "lqr"]
    code, err = cli([command, path, *law, "--plant", "model", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and "is a folder, where acfc writes a file" in err, err
    assert sorted(p.name for p in (out / "short").iterdir()) == [name]


@pytest.mark.parametrize("what", ["scenario", "design.toml"])
def test_a_named_pipe_nothing_writes_to_is_read_as_empty_not_waited_for(tmp_path, mine, what):
    # was a command blocked forever in open() (a scenario, or an aircraft file, that is a FIFO)
    scenario = write(tmp_path / "in", "s.toml", SHORT.replace("211.74", "180.0") + '\n[plant]\naircraft = "my-c182"\n')
    pipe = scenario if what == "scenario" else mine / "design.toml"
    pipe.unlink()
    os.mkfifo(pipe)
    argv = [sys.executable, "-m", "fdm_bridge.cli", "run", scenario, "--plant", "model", "--out", tmp_path / "out"]
    done = subprocess.run(list(map(str, argv)), check=False, env={**os.environ, "PYTHONPATH": str(ROOT)},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert str(pipe) in done.stderr and "required" in done.stderr.lower()
    assert not (tmp_path / "out").exists()


@pytest.mark.jsbsim
def test_a_definition_loaded_fine_is_probed_once_until_one_of_its_files_changes(tmp_path, monkeypatch, my_bonanza):
    from fdm_bridge.plants import definition_probe
    from fdm_bridge.plants.jsbsim_aircraft import JSBSimAircraft

    monkeypatch.setenv("ACFC_CACHE_DIR", str(tmp_path / "cache"))
    children = []
    run = definition_probe.subprocess.run
    monkeypatch.setattr(definition_probe.subprocess, "run", lambda *a, **k: children.append(a) or run(*a, **k))

    def load_in_a_new_process():
        definition_probe._CHECKED.clear()  # what a new process starts with
        JSBSimAircraft("my-bonanza")
        return len(children)

    assert load_in_a_new_process() == 1
    assert load_in_a_new_process() == 1  # remembered on disk: no child
    engine = my_bonanza / "Engines" / "IO520B.xml"
    engine.write_text(engine.read_text() + "\n<!-- changed -->\n")
    assert load_in_a_new_process() == 2  # another engine file: loaded in a child again


def test_an_empty_jsbsim_model_name_is_bad_input(tmp_path, capsys, mine):
    # was taken silently as the folder's name
    edit_once(mine / "plant.toml", r'^model = "c182"', 'model = ""')
    scenario = write(tmp_path / "in", "s.toml", SHORT.replace("211.74", "180.0") + '\n[plant]\naircraft = "my-c182"\n')
    out = tmp_path / "out"
    code, err = cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "plant.toml"), "[jsbsim] model", "at least 1 character")


@pytest.mark.parametrize("name", ["campaign.csv", "campaign_summary.csv"])
def test_a_folder_where_a_campaign_writes_its_table_is_refused_before_any_flight(tmp_path, capsys, name):
    # was found at the end, after every flight
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    out = tmp_path / "out"
    (out / "camp" / name).mkdir(parents=True)
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and "is a folder, where acfc writes a file" in err, err
    assert sorted(p.name for p in (out / "camp").iterdir()) == [name]

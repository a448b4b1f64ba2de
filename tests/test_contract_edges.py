"""Bad input at the edges of the contract (issue 16's rules), each found by flying a fuzzer
over the command line: exit 2 with one line naming the file or option, no floating-point
warning beside it, nothing left behind; a damaged result file is flown again."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from contract_helpers import (
    CAMPAIGN,
    MINE,
    SHORT,
    assert_bad_input,
    cli,
    copy_c182,
    edit_once,
    write,
)


def _quiet_cli(argv, capsys):
    """``cli`` with any RuntimeWarning (numpy's overflow and invalid-value warnings) an error:
    the one line on stderr must be the only one."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        return cli(argv, capsys)


@pytest.fixture
def mine(tmp_path, monkeypatch):
    """A copy of the stock c182's folder on ``$ACFC_AIRCRAFT_PATH``, to be broken by a test."""
    return copy_c182(tmp_path, monkeypatch)


def _fly_mine(tmp_path, capsys):
    scenario = write(tmp_path / "in", "m.toml", SHORT.replace("211.74", "180.0") + f'\n[plant]\naircraft = "{MINE}"\n')
    out = tmp_path / "out"
    code, err = _quiet_cli(["run", scenario, "--plant", "model", "--law", "lqr", "--out", out], capsys)
    return code, err, out


@pytest.mark.parametrize("command", ["design", "plant-vs-model"])
def test_an_output_that_is_a_file_is_bad_input_for_every_command(tmp_path, capsys, command):
    target = write(tmp_path, "f", "")
    code, err = cli([command, "--out", target], capsys)
    assert code == 2 and err.count("\n") == 1 and "is a file, not a folder" in err, err


@pytest.mark.parametrize("vary, words", [
    ('distribution = "uniform"\nlow = -1e308\nhigh = 1e308', ("vary[0]", "finite")),
    ('distribution = "grid"\nlow = -1e308\nhigh = 1e308\nn = 3', ("vary[0]", "finite")),
])
def test_a_range_whose_width_overflows_is_bad_input(tmp_path, capsys, vary, words):
    write(tmp_path / "in", "short.toml", SHORT)
    text = CAMPAIGN.replace('distribution = "uniform"\nlow = -1.0\nhigh = 1.0', vary)
    path = write(tmp_path / "in", "c.toml", text)
    code, err = _quiet_cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), *words)


@pytest.mark.parametrize("text, words", [
    (CAMPAIGN.replace('scenario = "short.toml"', 'scenario = "sh\\u0000ort.toml"'), ("'scenario'", "NUL")),
    (CAMPAIGN.replace("command[0].delta", "command[\u0660].delta"), ("vary[0].key", "cannot vary")),
])
def test_a_campaign_names_its_file_and_key_in_ascii(tmp_path, capsys, text, words):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", text)
    code, err = cli(["campaign", path, "--workers", "1", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", *words)


@pytest.mark.parametrize("extra, words", [
    ('[[command]]\nchannel = "V_fps"\nshape = "step"\nt_s = 0.0\ndelta = 1e308\n\n' * 2,
     ("commanded speed reaches inf",)),
    (('[[command]]\nchannel = "V_fps"\nshape = "step"\nt_s = 0.1\ndelta = 1e308\n\n'
      '[[command]]\nchannel = "V_fps"\nshape = "step"\nt_s = 0.2\ndelta = -1e308\n'),  # the sum loses the trim speed
     ("command[1].delta", "reaches 1e+308 ft/s at t = 0.1 s")),
    ('[[fault]]\nkind = "alpha_stall"\ndeg = 1e308\n', ("fault[0].deg", "< 90")),
    ('[[fault]]\nkind = "alpha_stall"\ndeg = 90.0\n', ("fault[0].deg", "< 90")),
    ('[law]\nkind = "adaptive"\n\n[law.dhp]\naction_step_init = 1e308\naction_step_max = 1e308\n',
     ("law.dhp.action_step_init", "less than or equal to 1")),
    ('[law]\nkind = "idhp"\n\n[law.idhp]\ncritic_step_init = 1e308\ncritic_step_max = 1e308\n',
     ("law.idhp.critic_step_init", "less than or equal to 1")),
])
def test_numbers_that_overflow_are_refused_without_a_warning(tmp_path, capsys, extra, words):
    path = write(tmp_path / "in", "s.toml", SHORT + "\n" + extra)
    code, err = _quiet_cli(["run", path, "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), *words)


def test_an_empty_law_name_is_bad_input(tmp_path, capsys):
    path = write(tmp_path / "in", "s.toml", SHORT)
    code, err = cli(["run", path, "--plant", "model", "--law", "", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "--law ''", "allowed: lqr")


@pytest.mark.parametrize("name", ["assumed_model.toml", "design.toml"])
def test_an_aircraft_file_that_is_not_utf8_is_named(tmp_path, capsys, mine, name):
    with open(mine / name, "ab") as fh:
        fh.write("# caf\u00e9\n".encode("latin-1"))
    code, err, out = _fly_mine(tmp_path, capsys)
    assert_bad_input(code, err, out, str(mine / name), "not a UTF-8 text file")


@pytest.mark.parametrize("name, pattern, replacement, words", [
    ("design.toml", r"^upper_margin_fps = .*$", "upper_margin_fps = 1e6", ("no design can be built", "no design band")),
    ("design.toml", r"^extra_points = .*$", "extra_points = [[1e6, 5000.0]]", ("no design can be built", "TrimError")),
    ("design.toml", r"^altitudes_ft = .*$", "altitudes_ft = [0.0, 1e308]", ("grid.altitudes_ft", "tropopause")),
    ("assumed_model.toml", r"(^Cm_alpha_per_rad = \{ value = )[-0-9.e]+", r"\g<1>5.0", ("no pitch damping",)),
    ("assumed_model.toml", r"(^alpha_stall_deg = \{ value = )[-0-9.e]+", r"\g<1>0.1", ("initial.h_ft", "ceiling")),
    ("assumed_model.toml", r"(^weight_lbf = \{ value = )[-0-9.e]+", r"\g<1>1e6", ("initial.h_ft", "ceiling")),
    ("assumed_model.toml", r"(^Iyy_slugft2 = \{ value = )[-0-9.e]+", r"\g<1>1e300", ("Iyy_slugft2", "1e+06")),
    ("assumed_model.toml", r"(^wing_area_ft2 = \{ value = )[-0-9.e]+", r"\g<1>1e6", ("initial.V_fps", "envelope")),
    ("design.toml", r"^speeds_per_altitude = .*$", "speeds_per_altitude = 10000", ("speeds_per_altitude", "50")),
    ("assumed_model.toml", r"(^lapse_offset = \{ value = )[-0-9.e]+", r"\g<1>-0.5", ("propulsion.lapse_offset",)),
    ("design.toml", r"^dt_s = .*$", "dt_s = 1e-9", ("lqr.dt_s", "the control loop's, 0.05 s")),
])
def test_aircraft_numbers_that_admit_no_design_or_flight_are_bad_input(tmp_path, capsys, mine, name, pattern,
                                                                       replacement, words):
    # each number passes its own check; together they leave no design band, no trim at a
    # design point, no damping for the ideal model, or no level flight at the scenario's altitude
    edit_once(mine / name, pattern, replacement)
    code, err, out = _fly_mine(tmp_path, capsys)
    assert_bad_input(code, err, out, *words)


def test_a_design_with_no_level_flight_says_so(tmp_path, capsys, mine):
    # a weight no engine lifts: no maximum level speed at the grid's first altitude (was "max nan ft/s")
    edit_once(mine / "assumed_model.toml", r"(^weight_lbf = \{ value = )[-0-9.e]+", r"\g<1>1e6")
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "no design band at h = 0.0 ft", "no level flight")
    assert "nan" not in err


def test_a_design_whose_minimum_thrust_speed_is_in_the_stall_says_so(tmp_path, capsys, mine):
    # the stock dr1's drag polar (derived: CDk 0.0066, CD0 0.033): its minimum-thrust speed,
    # the thesis's lower edge, is below the stall speed; the message was "no level flight there"
    edit_once(mine / "assumed_model.toml", r"(^CDk = \{ value = )[-0-9.e]+", r"\g<1>0.01")
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "no design band at h = 0.0 ft: its lower edge, the minimum-thrust "
                     "speed (eq 75)", "is below the stall speed", "has its minimum drag in the stall",
                     "allowed: [grid] stall_margin")


def test_a_stall_margin_puts_a_flat_polars_lower_edge_above_the_stall(tmp_path, capsys, mine):
    # the same polar with [grid] stall_margin = 1.3: the design is built, its lowest speed at
    # each altitude 1.3 x the stall speed (the maximum level speed searched from above the stall)
    from controller.assumed.envelope import stall_speed_fps
    from controller.assumed.params import load_params

    edit_once(mine / "assumed_model.toml", r"(^CDk = \{ value = )[-0-9.e]+", r"\g<1>0.01")
    edit_once(mine / "design.toml", r"^upper_margin_fps = .*$", "upper_margin_fps = 20.0\nstall_margin = 1.3")
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    points = np.loadtxt(tmp_path / "out" / "operating_points.csv", delimiter=",", skiprows=1, usecols=(0, 1))
    p = load_params(mine / "assumed_model.toml")
    for h in sorted(set(points[:-1, 1])):
        lowest = points[points[:, 1] == h, 0].min()
        assert lowest == pytest.approx(1.3 * float(stall_speed_fps(h, p)), rel=1e-9)


def test_derive_model_names_a_malformed_design_file(tmp_path, capsys, mine):
    (mine / "design.toml").write_text("[grid\n")
    out = tmp_path / "model.toml"
    code, err = cli(["derive-model", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "design.toml"), "not valid TOML")


def test_plant_vs_model_with_a_malformed_plant_file_leaves_no_folder(tmp_path, capsys, mine):
    (mine / "plant.toml").write_text("[jsbsim\n")
    out = tmp_path / "pvm"
    code, err = cli(["plant-vs-model", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "plant.toml"), "not valid TOML")
    assert not out.exists()


def test_a_damaged_run_file_is_flown_again_when_the_campaign_resumes(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    argv = ["campaign", path, "--workers", "1", "--out", tmp_path / "out"]
    assert cli(argv, capsys)[0] == 0
    damaged = min((tmp_path / "out" / "camp" / "runs").glob("*.json"))
    intact = damaged.read_text()
    damaged.write_text("{not json")
    code, err = cli(argv, capsys)
    assert code == 0, err
    assert damaged.read_text().startswith("{") and '"status"' in damaged.read_text()
    assert len(damaged.read_text()) >= 0.5 * len(intact)


def test_design_names_the_file_and_key_of_a_number_no_engine_has(tmp_path, capsys, mine):
    # a lapse offset of 1e300 passed every check and left the envelope's root finder no sign change
    # (refused by its magnitude now; 1e6 by its own rule)
    edit_once(mine / "assumed_model.toml", r"(^lapse_offset = \{ value = )[-0-9.e]+", r"\g<1>1e6")
    out = tmp_path / "design"
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "assumed_model.toml"), "propulsion.lapse_offset", "< 1")
    assert not out.exists()


_OWN_FAILURES = '[failures]\nmechanism = "aircraft_xml"\nsource = "the definition applies the faults"\n\n'


@pytest.mark.parametrize("pattern, replacement, words", [
    (r"^map_commands = \[0, 0.05,", "map_commands = [0.05, 0,", ("map_commands", "strictly increasing")),
    (r"^map_altitudes_ft = .*$", "map_altitudes_ft = [0, 3000, 6000, 9000, 15000, 12000]",
     ("map_altitudes_ft", "strictly increasing")),
    # an acfc definition (its failures its own) without the JSBSim file; with a stock aircraft's SAS
    (r'^source = "jsbsim"(?s:(.*))^\[failures\](?s:.*)', r'source = "acfc"\1' + _OWN_FAILURES,
     ("no JSBSim definition",)),
    (r'^source = "jsbsim"(?s:(.*))^\[failures\](?s:.*?)^\[lateral\]',
     r'source = "acfc"\1' + _OWN_FAILURES + "[lateral]", ("[lateral]: for a stock aircraft",)),
    (r'^source = "jsbsim"', 'source = "acfc"', ("[failures] mechanism 'wrapper' with [jsbsim] source 'acfc'",
                                                "allowed: mechanism = 'aircraft_xml'")),
    (r'^mechanism = "wrapper"(?s:.*?)^source', 'mechanism = "aircraft_xml"\nsource',  # was exit 1 in the wrapper
     ("[failures] mechanism 'aircraft_xml' with [jsbsim] source 'jsbsim'", "allowed: mechanism = 'wrapper'")),
    (r'^bank_gain_per_rad = .*$', 'bank_gain_per_rad = "5.0"', ("[lateral] bank_gain_per_rad", "valid number")),
    (r'^bank_gain_per_rad = .*$', "bank_gain_per_rad = 1e300", ("[lateral] bank_gain_per_rad", "100")),
    (r'^command_property = .*$', 'command_property = ""', ("[elevator] command_property",)),
    (r'^cm_alpha_scale = .*$', 'cm_alpha_scale = ["aero/coefficient/Cmalpha", "aero/coefficient/Cmalpha"]',
     ("[failures]", "cm_alpha_scale", "once")),
    (r'^teu_per_command_deg = .*$', "teu_per_command_deg = 1e300", ("[elevator] teu_per_command_deg", "90")),
    (r'^command_property = .*$', f'command_property = "fcs/{"e" * 5000}"',  # not echoed back whole
     ("[elevator] command_property", "at most 200 characters")),
])
def test_a_plant_file_jsbsim_cannot_load_is_bad_input(tmp_path, capsys, mine, pattern, replacement, words):
    edit_once(mine / "plant.toml", pattern, replacement)
    scenario = write(tmp_path / "in", "m.toml", SHORT.replace("211.74", "180.0") + f'\n[plant]\naircraft = "{MINE}"\n')
    code, err = _quiet_cli(["run", scenario, "--plant", "jsbsim", "--law", "lqr", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "plant.toml", *words)
    assert len(err) < 1000


@pytest.mark.parametrize("command", ["run", "compare", "campaign", "design", "plant-vs-model", "derive-model"])
def test_an_empty_out_is_bad_input_and_writes_nothing_in_the_current_folder(tmp_path, capsys, monkeypatch, command):
    scenario = write(tmp_path / "in", "s.toml", SHORT)
    campaign = write(tmp_path / "in", "c.toml", CAMPAIGN)
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    argv = {"run": ["run", scenario], "compare": ["compare", scenario], "campaign": ["campaign", campaign],
            "derive-model": ["derive-model", "--aircraft", "c172p"]}.get(command, [command])
    code, err = _quiet_cli([*argv, "--out", ""], capsys)
    assert_bad_input(code, err, here, "--out", "empty")


@pytest.mark.parametrize("key, value, limit", [("V_rate_fps2", "1e300", "322"), ("gamma_rate_dps", "1e300", "90"),
                                               ("V_rate_fps2", '"2.0"', "valid number"),  # was converted
                                               ("gamma_rate_dps", "true", "valid number")])  # was 1 deg/s
def test_a_command_rate_beyond_any_aircraft_or_not_a_number_is_bad_input(tmp_path, capsys, mine, key, value, limit):
    # a rate of 1e300 was accepted: a shaper that shapes nothing
    edit_once(mine / "design.toml", rf"^{key} = .*$", f"{key} = {value}")
    out = tmp_path / "design"
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "design.toml"), f"command.{key}", limit)


@pytest.mark.parametrize("key, value, words", [
    ("span_ft", "1e300", ("geometry.span_ft", "1e+06")),  # accepted before: no flight reads the span
    ("rated_rpm", "1e300", ("propulsion.rated_rpm", "1e+06")),
    ("alpha_stall_deg", "100.0", ("lift.alpha_stall_deg", "< 90")),
])
def test_an_assumed_model_number_no_aircraft_has_is_bad_input(tmp_path, capsys, mine, key, value, words):
    edit_once(mine / "assumed_model.toml", rf"(^{key} = \{{ value = )[-0-9.e]+", rf"\g<1>{value}")
    out = tmp_path / "design"
    code, err = _quiet_cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "assumed_model.toml"), *words)


@pytest.mark.parametrize("kind", ["thrust", "cdk", "elevator_effectiveness", "cm_alpha", "cm_q"])
def test_a_failure_multiplier_beyond_ten_is_bad_input(tmp_path, capsys, kind):
    # 1e307 was accepted and the flight stopped on a floating-point error at t = 0 (two
    # RuntimeWarnings beside it; in a campaign, a failed task)
    path = write(tmp_path / "in", "s.toml", SHORT + f'\n[[fault]]\nt_s = 0.0\nkind = "{kind}"\nscale = 1e307\n')
    code, err = _quiet_cli(["run", path, "--plant", "model", "--law", "pinn", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "fault[", "scale", "<= 10")

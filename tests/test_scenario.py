"""Scenario schema: every kind of bad input is one ScenarioError line naming file and key."""

import subprocess
import sys

import pytest

from controller.errors import ParameterError
from fdm_bridge.cli import main
from fdm_bridge.flight.scenario import ScenarioError, load_scenario

BASE = """\
name = "test-case"
description = "base scenario of the schema tests"
duration_s = 10.0

[initial]
V_fps = 181.23
h_ft = 3000.0

[plant]
kind = "model"

[law]
kind = "lqr"

[[command]]
channel = "gamma_deg"
shape = "step"
t_s = 0.0
delta = 2.0

[[command]]
channel = "V_fps"
shape = "ramp"
t_s = 1.0
delta = 5.0
duration_s = 4.0

[[fault]]
t_s = 0.0
kind = "thrust"
scale = 0.9

[[fault]]
t_s = 5.0
kind = "elevator_effectiveness"
scale = 0.9
"""


def _write(tmp_path, text, name="bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_base_scenario_is_valid(tmp_path):
    s = load_scenario(_write(tmp_path, BASE))
    assert s.name == "test-case" and s.plant.kind == "model" and s.law.kind == "lqr"
    assert [c.shape for c in s.command] == ["step", "ramp"]
    assert [f.value for f in s.fault] == [0.9, 0.9]
    assert s.n_steps() == 200


BAD = [
    # (what, edit of BASE, key named in the message, a word of what is allowed)
    ("unknown top-level key", lambda t: t.replace('duration_s = 10.0', 'duration_s = 10.0\nspeed = 3'), "speed", "allowed"),
    ("unknown key in a command", lambda t: t.replace("delta = 2.0", "delta = 2.0\ndelay = 1.0"), "command[0].delay", "allowed"),
    ("unknown key in a fault", lambda t: t.replace("scale = 0.9\n\n", "scale = 0.9\nonset = 1\n\n"), "fault[0].onset", "allowed"),
    ("unknown key in [law]", lambda t: t.replace('kind = "lqr"', 'kind = "lqr"\ngain = 2'), "law.gain", "allowed"),
    ("wrong type", lambda t: t.replace("h_ft = 3000.0", 'h_ft = "3000"'), "initial.h_ft", "number"),
    ("bool for a number", lambda t: t.replace("delta = 2.0", "delta = true"), "command[0].delta", "number"),
    ("unknown fault kind", lambda t: t.replace('kind = "thrust"', 'kind = "wing_icing"'), "fault[0].kind", "elevator_effectiveness"),
    ("unknown law", lambda t: t.replace('kind = "lqr"', 'kind = "pid"'), "law.kind", "lqr"),
    ("unknown plant", lambda t: t.replace('kind = "model"', 'kind = "xplane"'), "plant.kind", "jsbsim"),
    ("unknown channel", lambda t: t.replace('channel = "gamma_deg"', 'channel = "theta_deg"'), "command[0].channel", "gamma_deg"),
    ("unknown shape", lambda t: t.replace('shape = "step"', 'shape = "square"'), "command[0].shape", "doublet"),
    ("NaN", lambda t: t.replace("scale = 0.9\n\n", "scale = nan\n\n"), "fault[0].scale", "finite"),
    ("infinity", lambda t: t.replace("V_fps = 181.23", "V_fps = inf"), "initial.V_fps", "finite"),
    ("negative time", lambda t: t.replace("t_s = 1.0", "t_s = -1.0"), "command[1].t_s", "greater than or equal to 0"),
    ("time at the end", lambda t: t.replace("t_s = 5.0", "t_s = 10.0"), "fault[1].t_s", "before duration_s"),
    ("speed below stall", lambda t: t.replace("delta = 5.0", "delta = -90.0"), "command[1].delta", "stall"),
    ("speed above maximum", lambda t: t.replace("delta = 5.0", "delta = 150.0"), "command[1].delta", "maximum level speed"),
    ("initial speed below stall", lambda t: t.replace("V_fps = 181.23", "V_fps = 90.0"), "initial.V_fps", "stall"),
    ("on the ground", lambda t: t.replace("h_ft = 3000.0", "h_ft = 0.0"), "initial.h_ft", "above 0 ft"),
    ("below the ground", lambda t: t.replace("h_ft = 3000.0", "h_ft = -5.0"), "initial.h_ft", "above 0 ft"),
    ("above the ceiling", lambda t: t.replace("h_ft = 3000.0", "h_ft = 30000.0"), "initial.h_ft", "ceiling"),
    ("steep gamma command", lambda t: t.replace("delta = 2.0", "delta = 40.0"), "command[0].delta", "30"),
    ("negative scale", lambda t: t.replace("scale = 0.9\n\n", "scale = -0.5\n\n"), "fault[0].scale", ">= 0"),
    ("wrong fault parameter", lambda t: t.replace("scale = 0.9\n\n", "deg = 9.0\n\n"), "fault[0].deg", "scale"),
    ("alpha_stall without deg", lambda t: t + '\n[[fault]]\nkind = "alpha_stall"\n', "fault[2].deg", "required"),
    ("stuck elevator beyond travel", lambda t: t + '\n[[fault]]\nkind = "elevator_stuck"\ndeg = 40.0\n', "fault[2].deg", "travel"),
    ("bad name", lambda t: t.replace('name = "test-case"', 'name = "Test case"'), "name", "a-z0-9"),
    ("zero duration", lambda t: t.replace("duration_s = 10.0", "duration_s = 0.0"), "duration_s", "greater than or equal to 0.05"),
    ("missing required key", lambda t: t.replace("h_ft = 3000.0\n", ""), "initial.h_ft", "required"),
    ("missing delta", lambda t: t.replace("delta = 2.0\n", ""), "command[0].delta", "required"),
    ("ramp without duration", lambda t: t.replace("duration_s = 4.0\n", ""), "command[1].duration_s", "required"),
    ("step with a period", lambda t: t.replace("delta = 2.0", "delta = 2.0\nperiod_s = 3.0"), "command[0].period_s", "step"),
    ("unknown turbulence", lambda t: t.replace('kind = "model"', 'kind = "model"\nturbulence = "gale"'), "plant.turbulence", "'severe'"),
    ("unknown cost command", lambda t: t + '\n[cost]\ncommand = "both"\n', "cost.command", "'shaped'"),
    ("unknown cost key", lambda t: t + '\n[cost]\nshaper = true\n', "cost.shaper", "command"),
    ("negative turbulence seed", lambda t: t.replace('kind = "model"', 'kind = "model"\nseed = -1'), "plant.seed", "greater than or equal to 0"),
    ("command not a list", lambda t: t.replace("[[command]]", "[command]", 1).replace("[[command]]", "[command2]"), "command", "list"),
]


@pytest.mark.parametrize("what, edit, key, allowed", BAD, ids=[b[0] for b in BAD])
def test_bad_scenario_is_one_line_naming_file_and_key(tmp_path, what, edit, key, allowed):
    path = _write(tmp_path, edit(BASE))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(f"{path}: ")
    assert f"'{key}'" in msg, msg
    assert allowed in msg, msg


def test_scenario_error_is_a_value_error_and_a_parameter_error():
    assert issubclass(ScenarioError, ValueError) and issubclass(ScenarioError, ParameterError)


def test_unreadable_files(tmp_path):
    with pytest.raises(ScenarioError, match="not found"):
        load_scenario(tmp_path / "missing.toml")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(_write(tmp_path, "name = \n"))


@pytest.mark.parametrize(
    "argv_tail, expected",
    [
        ([], "fault[0].scale"),  # the NaN scale in the file
        (["--law", "pid"], "--law 'pid'"),
        (["--plant", "xplane"], "--plant 'xplane'"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, argv_tail, expected):
    path = _write(tmp_path, BASE.replace("scale = 0.9\n\n", "scale = nan\n\n") if not argv_tail else BASE)
    out = tmp_path / "out"
    for command in ("run", "compare"):
        tail = ["--laws", argv_tail[1]] if command == "compare" and argv_tail[:1] == ["--law"] else argv_tail
        assert main([command, str(path), "--out", str(out), *tail]) == 2
        err = capsys.readouterr().err
        named = expected.replace("--law ", "--laws ") if command == "compare" else expected  # the option given
        assert err.count("\n") == 1 and named in err and "Traceback" not in err
        assert not out.exists()


def test_cli_bad_file_from_the_shell(tmp_path):
    path = _write(tmp_path, BASE.replace("t_s = 1.0", "t_s = -1.0"))
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "fdm_bridge.cli", "run", str(path), "--out", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and str(path) in run.stderr and "command[1].t_s" in run.stderr
    assert "Traceback" not in run.stderr
    assert not out.exists() and run.stdout == ""


def test_adaptive_settings_reach_the_law_config(tmp_path):
    text = BASE.replace('[law]\nkind = "lqr"', '[law]\nkind = "adaptive"\n\n[law.dhp]\nbound = 0.02\nnewton_iterations = 2')
    s = load_scenario(_write(tmp_path, text))
    cfg = s.law.dhp.config()
    assert cfg.bound == 0.02 and cfg.newton_iterations == 2 and cfg.action_step_max == 1e-3  # default kept


@pytest.mark.parametrize(
    "settings, key",
    [("bond = 0.02", "law.dhp.bond"), ("bound = -1.0", "law.dhp.bound"),
     ("action_step_init = 1.0", "law.dhp"), ("newton_iterations = 1.5", "law.dhp.newton_iterations")],
)
def test_bad_adaptive_settings_are_one_line_errors(tmp_path, settings, key):
    text = BASE.replace('[law]\nkind = "lqr"', f'[law]\nkind = "adaptive"\n\n[law.dhp]\n{settings}')
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert str(path) in message and f"'{key}" in message and "\n" not in message

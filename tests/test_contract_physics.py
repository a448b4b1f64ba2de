"""Bad input that each check of its own let through although no aircraft has it (stop 22's
fuzzing pass): a gravity other than Earth's, pitch derivatives of the wrong sign, an elevator
turned past 90 deg, command rates at which no command ever arrives, a forgetting factor
shorter than the identified parameters, and a campaign whose aircraft admits no design (found
in every task after its progress lines, now before the first flight). Each is exit 2, one
line naming the file and the key, nothing written."""

from __future__ import annotations

import pytest
from contract_helpers import CAMPAIGN, MINE, SHORT, assert_bad_input, cli, copy_c182, edit_once, write

from controller.assumed.param_checks import G_RANGE_FPS2
from controller.assumed.params import load_params, shipped_aircraft


@pytest.fixture
def mine(tmp_path, monkeypatch):
    """A copy of the stock c182's folder on ``$ACFC_AIRCRAFT_PATH``, to be broken by a test."""
    return copy_c182(tmp_path, monkeypatch)


def _set_model_value(folder, key: str, value: str) -> None:
    edit_once(folder / "assumed_model.toml", rf"(^{key} = \{{ value = )[-0-9.e]+", rf"\g<1>{value}")


@pytest.mark.parametrize("key, value, words", [
    ("g_fps2", "1e-3", ("environment.g_fps2", "31.85..32.50")),  # designed, and stalled on JSBSim in 3.7 s
    ("g_fps2", "1e5", ("environment.g_fps2", "31.85..32.50")),
    ("g_fps2", "9.80665", ("environment.g_fps2", "ft/s^2")),  # standard gravity in m/s^2
    ("Cm_q_per_rad", "12.737857", ("pitch.Cm_q_per_rad", "< 0")),  # the c182's, of the wrong sign
    ("Cm_alphadot_per_rad", "13.0", ("pitch.Cm_alphadot_per_rad", "< -Cm_q_per_rad")),  # the sum > 0
    ("Cm_de_per_rad", "0.74772442", ("pitch.Cm_de_per_rad", "< 0")),  # left the envelope on JSBSim in 1.4 s
    ("Cm_de_per_rad", "0.0", ("pitch.Cm_de_per_rad", "< 0")),  # no pitch control
    ("elevator_max_deg", "1000.0", ("controls.elevator_max_deg", "<= 90")),
    ("elevator_min_deg", "-1000.0", ("controls.elevator_min_deg", ">= -90")),
    ("lift_arm_mac", "-2.5", ("pitch.lift_arm_mac", "+-1")),  # the lift 2.5 chords behind the CG
])
def test_an_assumed_model_no_aircraft_on_earth_has_is_bad_input(tmp_path, capsys, mine, key, value, words):
    # each was accepted before, and the design phase met Table 1 on every one of them
    _set_model_value(mine, key, value)
    out = tmp_path / "design"
    code, err = cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "assumed_model.toml"), *words)


def test_a_model_that_climbs_past_the_atmospheres_top_has_no_envelope(tmp_path, capsys, mine):
    # a weight of 1 lbf: "no flight envelope can be built (ValueError: f(a) and f(b) must have different signs)"
    _set_model_value(mine, "weight_lbf", "1")
    out = tmp_path / "design"
    code, err = cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, f"{mine}: no flight envelope can be built", "climb is still",
                     "at 36000 ft, the top of the atmosphere model: no service ceiling")


def test_a_positive_cm_alphadot_smaller_than_the_pitch_damping_is_a_model(tmp_path, mine):
    # either sign is an aircraft's (a canard's downwash on the wing; the shipped pa28's fit, +0.029)
    assert load_params(aircraft="pa28").Cm_alphadot > 0
    _set_model_value(mine, "Cm_alphadot_per_rad", "5.0")
    assert load_params(aircraft=MINE).Cm_alphadot == 5.0


def test_every_shipped_aircraft_has_earths_gravity_and_pitch_derivatives_of_the_right_sign():
    for name in shipped_aircraft():
        p = load_params(aircraft=name)
        assert G_RANGE_FPS2[0] <= p.g_fps2 <= G_RANGE_FPS2[1], name
        assert p.Cm_q < 0 and p.Cm_q + p.Cm_alphadot < 0 and p.Cm_de < 0, name


@pytest.mark.parametrize("key, value, words", [
    ("V_rate_fps2", "1e-300", ("command.V_rate_fps2", "at least 0.000278 ft/s^2")),  # the command never moved
    ("V_rate_fps2", "1e-4", ("command.V_rate_fps2", "3600 s")),  # 1 ft/s in 2.8 hours
    ("gamma_rate_dps", "1e-300", ("command.gamma_rate_dps", "at least 0.000278 deg/s")),
])
def test_a_command_rate_at_which_no_command_arrives_in_any_flight_is_bad_input(tmp_path, capsys, mine, key, value,
                                                                                words):
    edit_once(mine / "design.toml", rf"^{key} = .*$", f"{key} = {value}")
    out = tmp_path / "design"
    code, err = cli(["design", "--aircraft", MINE, "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "design.toml"), *words)


@pytest.mark.parametrize("pattern, replacement, words", [
    (r"^V_rate_fps2 = .*$", "V_rate_fps2 = -1.0", ("command.V_rate_fps2",)),
    (r"^dt_s = .*$", "dt_s = 0.1", ("lqr.dt_s", "0.05 s")),
])
def test_a_campaign_whose_aircraft_admits_no_design_is_refused_before_any_flight(tmp_path, capsys, mine, pattern,
                                                                                  replacement, words):
    # before: every task was flown, failed with the error, printed as progress, and the campaign exited 0
    edit_once(mine / "design.toml", pattern, replacement)
    write(tmp_path / "in", "short.toml", SHORT.replace("211.74", "180.0") + f'\n[plant]\naircraft = "{MINE}"\n')
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    out = tmp_path / "out"
    code, err = cli(["campaign", path, "--workers", "1", "--out", out], capsys)
    assert_bad_input(code, err, out, str(mine / "design.toml"), *words)
    assert "campaign:" not in err


def test_a_forgetting_factor_shorter_than_the_identified_parameters_is_bad_input(tmp_path, capsys):
    # forgetting = 1e-300 was flown: P / lam overflowed and the flight stopped at 0.5 s, exit 0
    path = write(tmp_path / "in", "s.toml", SHORT + '\n[law]\nkind = "idhp"\n\n[law.idhp]\nforgetting = 0.5\n')
    out = tmp_path / "out"
    code, err = cli(["run", path, "--plant", "model", "--out", out], capsys)
    assert_bad_input(code, err, out, str(path), "law.idhp", "0.8571 <= forgetting")

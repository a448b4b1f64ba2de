"""Bad input found by fuzzing combinations of otherwise valid keys and TOML's own edge cases
(session 24): exit 2 with one line naming the file and the key, nothing written."""

from __future__ import annotations

import shutil

import pytest
from contract_helpers import CAMPAIGN, SHORT, assert_bad_input, cli, edit_once, write

from controller.assumed.params import aircraft_dir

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


@pytest.fixture
def my_bonanza(tmp_path, monkeypatch):
    """A copy of the Bonanza's folder (its own JSBSim definition), ``my-bonanza``, to be broken."""
    folder = tmp_path / "aircraft" / "my-bonanza"
    shutil.copytree(aircraft_dir("bonanza"), folder)
    (folder / "bonanza.xml").rename(folder / "my-bonanza.xml")
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(folder.parent))
    return folder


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

"""Bad input found by fuzzing the command line (session 22): each case broke the contract
(exit 1, a traceback, or files written before the error) before its fix; now exit 2 with
one line naming the file and key, and nothing written."""

from __future__ import annotations

import pytest
from contract_helpers import CAMPAIGN, SHORT, assert_bad_input, cli, write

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

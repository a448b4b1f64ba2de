"""Bad input found by fuzzing combinations of otherwise valid keys and TOML's own edge cases
(session 24): exit 2 with one line naming the file and the key, nothing written."""

from __future__ import annotations

import pytest
from contract_helpers import CAMPAIGN, SHORT, assert_bad_input, cli, write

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

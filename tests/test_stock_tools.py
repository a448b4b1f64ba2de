"""The tools that onboard a new stock aircraft (``tools/stock_throttle_table.py``,
``tools/lateral_sas.py``) take any aircraft folder, not only the shipped three."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from controller.assumed.params import aircraft_dir

TOOLS = Path(__file__).resolve().parents[1] / "tools"


def _tool(name, *args, env=None):
    return subprocess.run([sys.executable, str(TOOLS / name), *args], capture_output=True, text=True, env=env, check=False)


def test_the_throttle_tool_asks_a_new_aircraft_for_its_reference_speed():
    done = _tool("stock_throttle_table.py", "j3cub")
    assert done.returncode == 2
    assert "aircraft 'j3cub': give its reference speed (--V-fps" in done.stderr.splitlines()[-1]


@pytest.mark.jsbsim
def test_the_sas_tool_needs_no_design_toml_when_told_the_condition(tmp_path):
    folder = tmp_path / "cub"
    folder.mkdir()
    shutil.copy(aircraft_dir("j3cub") / "plant.toml", folder)
    env = {**os.environ, "ACFC_AIRCRAFT_PATH": str(tmp_path)}
    done = _tool("lateral_sas.py", "cub", "--V-fps", "115", "--h-ft", "3000", env=env)
    assert done.returncode == 0, done.stderr
    assert "[lateral]" in done.stdout and "bank_gain_per_rad = " in done.stdout


def test_a_flat_rated_engines_commands_map_below_the_lever_where_its_power_stops_growing():
    # the DHC6's turboprops (measured, 250 ft/s, sea level): power linear to 941 hp at lever 0.90,
    # flat to the stop within 0.1 % (940 hp at 1); the full-throttle power is the plateau's
    sys.path.insert(0, str(TOOLS))
    try:
        import stock_throttle_table as tool
    finally:
        sys.path.remove(str(TOOLS))
    levers = tool.LEVERS
    power = np.where(levers <= 0.9, 5.0 + 936.0 * levers / 0.9, 941.0 + 0.3 * np.sin(40.0 * levers))
    power[-1] = 940.0
    mapped = tool.lever_for_fraction(power)
    assert mapped[-1] == pytest.approx(0.9, abs=0.02) and mapped[0] == 0.0
    assert np.all(np.diff(mapped) > 0)  # every command its own lever
    # a piston's curve, growing to the stop, maps the full command to it
    assert tool.lever_for_fraction(5.0 + 200.0 * levers**1.5)[-1] == 1.0


@pytest.mark.jsbsim
def test_the_sas_tool_says_in_one_line_where_the_aircraft_does_not_trim():
    done = _tool("lateral_sas.py", "j3cub", "--V-fps", "400", "--h-ft", "3000")
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert done.stderr.startswith("lateral_sas.py: error: JSBSim trim at V = 400.00 ft/s")

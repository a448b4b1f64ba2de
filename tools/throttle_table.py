"""Derive the throttle map of ``aircraft/bonanza/bonanza.xml`` from JSBSim's own piston engine.

The controller's ``throttle_norm`` (``fcs/throttle-cmd-norm``) is the fraction of the
full-throttle shaft power available at the current altitude and governed rpm, as in the
assumed model (``controller.assumed.propulsion.power_available_ftlbfps``). JSBSim's throttle
lever (``fcs/throttle-pos-norm``) sets the manifold pressure instead, and shaft power is far from
linear in it (friction and pumping losses, and a windmilling propeller that drives the
engine at small openings). This script measures the lever-to-power curve and prints the
table that the FCS of ``bonanza.xml`` uses to turn the command into a lever position.

Method ("wind tunnel"): a copy of the aircraft without the throttle map is loaded, trimmed
at ``(V, h)`` with the blade angle held, then held in place (``forces/hold-down``: JSBSim
zeroes the accelerations) in a head wind equal to ``V``, so that the engine and propeller
see the flight condition (ambient pressure, temperature, ram air, advance ratio) while the
governor holds its set rpm. The lever is swept from 0 to 1; after 3 s at each setting
(manifold lag 0.25 s, governor settled) the shaft power ``propulsion/engine/power-hp`` is
read. For each altitude the command ``c`` maps to the lever at which the power is
``c P_full``; ``c = 0`` is the lever of zero shaft power (below it the propeller would drive
the engine, which the assumed model's throttle cannot do).

Run ``python tools/throttle_table.py`` (about 20 s) and paste the table into bonanza.xml.
It also prints the full-throttle power beside the assumed model's and the spread of the
power fraction with airspeed.
"""

from __future__ import annotations

import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import jsbsim
import numpy as np

from controller.assumed.params import DEFAULT_AIRCRAFT, aircraft_dir, load_params
from controller.assumed.propulsion import power_available_ftlbfps
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT  # below sea level: sea-level points are in free air

AIRCRAFT = DEFAULT_AIRCRAFT
THROTTLE_MAP = "fcs/throttle-map-norm"  # the FCS component this script derives (removed while measuring)
ALTITUDES_FT = (0.0, 3000.0, 6000.0, 9000.0, 12000.0, 15000.0, 18000.0)
SPEED_FPS = 210.0  # middle of the design speeds; the fraction hardly depends on speed (printed)
CHECK_SPEEDS_FPS = (160.0, 260.0)
HIGH_COMMAND = 0.35  # the design points' trims are above this
LEVERS = np.round(np.linspace(0.0, 1.0, 51), 4)
COMMANDS = np.round(np.linspace(0.0, 1.0, 21), 4)
SETTLE_S = 3.0


def _unmapped_copy(workdir: Path) -> Path:
    """Copy the aircraft folder with the throttle-map component removed (lever = command)."""
    dst = workdir / AIRCRAFT
    shutil.copytree(aircraft_dir(AIRCRAFT), dst)
    tree = ET.parse(dst / f"{AIRCRAFT}.xml")
    for channel in tree.getroot().iter("channel"):
        for comp in list(channel):
            if comp.get("name") == THROTTLE_MAP:
                channel.remove(comp)
    tree.write(dst / f"{AIRCRAFT}.xml")
    return dst


def _wind_tunnel(folder: Path, V_fps: float, h_ft: float):
    """A JSBSim instance with the engine running at (V, h), held in place in a head wind."""
    fdm = jsbsim.FGFDMExec(root_dir=str(folder.parent))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(".")
    fdm.set_engine_path(f"{AIRCRAFT}/Engines")
    if not fdm.load_model(AIRCRAFT):
        raise RuntimeError(f"JSBSim could not load {folder}")
    fdm["ic/terrain-elevation-ft"] = TERRAIN_FT
    fdm["ic/h-sl-ft"] = h_ft
    fdm["ic/vt-fps"] = V_fps
    fdm.run_ic()
    fdm["propulsion/fuel_freeze"] = 1.0
    fdm["propulsion/engine/constant-speed-mode"] = 0.0
    fdm["propulsion/engine/blade-angle"] = 16.0
    fdm["propulsion/set-running"] = -1.0
    fdm["simulation/do_simple_trim"] = 1.0  # engine turning at a steady rpm
    fdm["propulsion/engine/constant-speed-mode"] = 1.0
    fdm["forces/hold-down"] = 1.0
    fdm["atmosphere/wind-north-fps"] = -V_fps  # heading north: a head wind of V
    return fdm


def shaft_power_hp(folder: Path, V_fps: float, h_ft: float) -> np.ndarray:
    """Steady shaft power (hp) at each lever of ``LEVERS``, governed rpm, at (V, h)."""
    fdm = _wind_tunnel(folder, V_fps, h_ft)
    frames = int(round(SETTLE_S / fdm.get_delta_t()))
    power = []
    for lever in LEVERS[::-1]:
        fdm["fcs/throttle-cmd-norm"] = float(lever)
        for _ in range(frames):
            fdm.run()
        power.append(fdm["propulsion/engine/power-hp"])
    return np.array(power[::-1])


def lever_for_fraction(power_hp: np.ndarray) -> np.ndarray:
    """Lever at which the power is each fraction of ``COMMANDS`` of the full-throttle power."""
    frac = power_hp / power_hp[-1]
    start = int(np.nonzero(frac < 0.0)[0][-1]) if np.any(frac < 0.0) else 0  # last lever below zero power
    f, lv = frac[start:], LEVERS[start:]
    if np.any(np.diff(f) <= 0):
        raise RuntimeError("power is not increasing with the lever above zero power")
    return np.interp(COMMANDS, f, lv)


def main() -> None:
    p = load_params(aircraft=AIRCRAFT)
    with tempfile.TemporaryDirectory() as tmp:
        folder = _unmapped_copy(Path(tmp))
        columns = []
        print(f"{'h_ft':>8} {'P_full_hp':>10} {'model_hp':>9} {'ratio':>6}  max |fraction(V) - command|, V = "
              f"{CHECK_SPEEDS_FPS} ft/s: all commands, commands >= {HIGH_COMMAND}")
        for h in ALTITUDES_FT:
            power = shaft_power_hp(folder, SPEED_FPS, h)
            columns.append(lever_for_fraction(power))
            spread = np.zeros(2)
            for v in CHECK_SPEEDS_FPS:  # fraction reached at the tabulated levers, at other speeds
                other = shaft_power_hp(folder, v, h)
                error = np.abs(np.interp(columns[-1], LEVERS, other / other[-1]) - COMMANDS)
                spread = np.maximum(spread, [error.max(), error[COMMANDS >= HIGH_COMMAND].max()])
            model_hp = power_available_ftlbfps(h, 1.0, p) / 550.0
            print(f"{h:8.0f} {power[-1]:10.1f} {model_hp:9.1f} {power[-1] / model_hp:6.3f}  {spread[0]:.3f} {spread[1]:.3f}")
    print("\n        <tableData>")
    print("                " + "".join(f"{h:8.0f}" for h in ALTITUDES_FT))
    for i, c in enumerate(COMMANDS):
        print(f"          {c:5.2f} " + "".join(f"{col[i]:8.4f}" for col in columns))
    print("        </tableData>")


if __name__ == "__main__":
    main()

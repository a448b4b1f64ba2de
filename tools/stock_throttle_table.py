"""Measure the throttle map of a stock JSBSim aircraft for its ``plant.toml``.

The controller's throttle 0..1 means the fraction of the full-throttle shaft power at the
current altitude (the assumed model's meaning, README "Units"); a stock aircraft's lever
(``fcs/throttle-cmd-norm``, passed to the engine unchanged by its FCS) sets the manifold
pressure instead. As ``tools/throttle_table.py`` does for the Bonanza, this measures the
lever-to-power curve of the stock engine and propeller (the stock definition in the wrapper the
plant flies, ``fdm_bridge.plants.stock_wrapper``, without a map: its lever is the command, and
at the clean values it flies as the stock aircraft), and prints the ``[throttle]`` keys of the
aircraft's ``plant.toml``; the wrapper (``fdm_bridge.plants.fault_system``) writes the map into
its flight controls. A stock definition writing the lever itself (the p51d) is measured with
the wrapper's lever over it, as flown (``[throttle] override_stock_lever``); without that key,
refused in one line.

Method ("wind tunnel"): the aircraft is loaded with the settings of its ``plant.toml``
(mixture, advance lever: governed at that lever's speed; a fixed pitch turns at whatever the
airspeed and lever give), started, held in place (``forces/hold-down``) in a head wind equal
to the reference speed, so that the engine and propeller see the flight condition, and the
lever is swept from 1 down to 0 (the engine first cranked by its starter for 3 s: a slow
head wind does not windmill a stopped engine up); after 3 s at each setting the shaft power
``propulsion/engine/power-hp`` is read (summed over the engines of a multi-engine aircraft, every
engine's lever, mixture and advance lever set alike: ``fdm_bridge.plants.engines``). Command ``c`` maps to the lever of ``c`` x the
full-throttle power; command 0 to the lever of zero shaft power, or (where the power stays
above zero) the lowest lever above which the power grows with the lever: below it the
windmilling propeller and the idle mixture make it flat or non-monotone (the fixed-pitch
c172p), and the commands below that lever's fraction all map to it. For a fixed pitch the fraction holds at the reference speed (the
rpm, and so the full-throttle power, follows the airspeed): the spread at other speeds is
printed.

Run ``python tools/stock_throttle_table.py c182`` (about 20 s) and paste the output into
``aircraft/c182/plant.toml``; for another aircraft give its reference speed, inside its envelope
(``--V-fps``: its cruise).
"""

from __future__ import annotations

import argparse
import xml.etree.ElementTree as ET

import jsbsim
import numpy as np

import bad_input
from fdm_bridge.errors import PlantError
from fdm_bridge.plants.engines import each_engine, engine_count
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT, quiet_stdout, run_ic
from fdm_bridge.plants.plant_config import PlantConfig, load_plant_config
from fdm_bridge.plants.stock_wrapper import wrapped_definition

ALTITUDES_FT = (0.0, 3000.0, 6000.0, 9000.0, 12000.0, 15000.0)
#: Reference speed of the shipped aircraft's maps (ft/s): its cruise, the tests' trim condition
#: (any other aircraft: ``--V-fps``).
SPEED_FPS = {"c182": 180.0, "c172p": 170.0, "pa28": 180.0, "c310": 250.0}
CHECK_OFFSETS_FPS = (-30.0, 30.0)
HIGH_COMMAND = 0.35
LEVERS = np.round(np.linspace(0.0, 1.0, 51), 4)
COMMANDS = np.round(np.linspace(0.0, 1.0, 21), 4)
SETTLE_S = 3.0
#: Power within this fraction of the largest counts as the full-throttle power (flat rating).
FLAT_RATED = 1e-3
#: Largest full-lever shaft power (hp) of engines taken as not running (the smallest shipped,
#: the J3Cub's, gives 43.2 hp at sea level: aircraft/j3cub/plant.toml).
MIN_FULL_POWER_HP = 1.0


def without_map(cfg: PlantConfig) -> PlantConfig:
    """``cfg`` with its throttle the lever itself (no map): what this tool measures."""
    lever = cfg.throttle.model_copy(update={"meaning": "lever", "map_altitudes_ft": None, "map_commands": None,
                                            "map_levers": None})
    return cfg.model_copy(update={"throttle": lever})


def shaft_power_hp(cfg, engines: int, V_fps: float, h_ft: float) -> np.ndarray:
    """Steady shaft power (hp, the sum over its ``engines``) at each lever of ``LEVERS`` at
    (V, h), held in a head wind; ``cfg`` as :func:`without_map` gives it."""
    jsbsim.FGJSBBase().debug_lvl = 0  # JSBSim's global level: no startup banner in the printed table

    def set_each(name: str, value: float) -> None:
        for prop in each_engine(name, engines):
            fdm[prop] = value

    paths = wrapped_definition(cfg)
    fdm = jsbsim.FGFDMExec(str(paths.root_dir))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(".")
    fdm.set_engine_path(str(paths.engine_dir))
    fdm.set_systems_path(str(paths.systems_dir))
    with quiet_stdout():  # JSBSim's load-time notes (the p51d's "already defined") are no part of the table
        fdm.load_model(paths.model)
    fdm["ic/terrain-elevation-ft"], fdm["ic/h-sl-ft"], fdm["ic/vt-fps"] = TERRAIN_FT, h_ft, V_fps
    run_ic(fdm, f"{paths.xml} (aircraft '{cfg.name}', {cfg.path})")
    fdm["propulsion/fuel_freeze"] = 1.0
    fdm["propulsion/set-running"] = -1.0
    if cfg.mixture.mode == "held":  # after the start, which resets it ('auto': the wrapper's schedule)
        set_each(cfg.mixture.property, cfg.mixture.value)
    if cfg.propeller.mode == "advance":
        set_each(cfg.propeller.property, cfg.propeller.value)
    fdm["forces/hold-down"] = 1.0
    fdm["atmosphere/wind-north-fps"] = -V_fps  # heading north: a head wind of V
    frames = int(round(SETTLE_S / fdm.get_delta_t()))
    power = []
    for lever in LEVERS[::-1]:
        set_each("fcs/throttle-cmd-norm", float(lever))
        if lever == 1.0:  # crank: a slow head wind does not windmill the stopped engine up to speed
            fdm["propulsion/starter_cmd"] = 1.0
            for _ in range(frames):
                fdm.run()
            fdm["propulsion/starter_cmd"] = 0.0
        for _ in range(frames):
            fdm.run()
        power.append(sum(fdm[p] for p in each_engine("propulsion/engine/power-hp", engines)))
    return np.array(power[::-1])


def running_power_hp(cfg: PlantConfig, engines: int, V_fps: float, h_ft: float) -> np.ndarray:
    """:func:`shaft_power_hp`, refused where the engines give no power at full lever.

    Raises
    ------
    PlantError
        Below :data:`MIN_FULL_POWER_HP`: an engine that does not run (a turboprop that JSBSim's
        start leaves spooled down: the stock L410 0.1 hp, the fokker50 0.8 hp), which would map
        every command to a lever of 0.
    """
    power = shaft_power_hp(cfg, engines, V_fps, h_ft)
    full_hp = float(np.max(power))  # NaN where JSBSim gave none (a glider's)
    if not full_hp > MIN_FULL_POWER_HP:
        raise PlantError(f"aircraft '{cfg.name}' ({cfg.path}): its engines give at most {full_hp:.1f} hp at "
                         f"full lever in a {V_fps:g} ft/s head wind at {h_ft:g} ft (not running after JSBSim's engine "
                         f"start?); allowed: an aircraft whose engines run there, at a reference speed (--V-fps) inside "
                         f"its envelope")
    return power


def lever_for_fraction(power_hp: np.ndarray) -> np.ndarray:
    """Lever at which the power is each fraction of ``COMMANDS`` of the full-throttle power.

    The full-throttle power is the largest: an engine flat-rated above some lever (the DHC6's
    turboprops: 941 hp from lever 0.90 on, within 0.1 %, 940 at 1) reaches it before the stop,
    and the commands map below the first lever within :data:`FLAT_RATED` of it (the levers
    above add nothing, and their power's last digits are not a shape to follow)."""
    top = int(np.nonzero(power_hp >= (1.0 - FLAT_RATED) * power_hp.max())[0][0])
    frac, levers = power_hp[:top + 1] / power_hp[top], LEVERS[:top + 1]
    falls = np.nonzero(np.diff(frac) <= 0.0)[0]  # below the last of these the power is not monotone
    start = int(falls[-1]) + 1 if falls.size else 0
    if np.any(frac[start:] < 0.0):
        start = int(np.nonzero(frac < 0.0)[0][-1])  # the last lever below zero power
    return np.interp(COMMANDS, frac[start:], levers[start:])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("aircraft")
    parser.add_argument("--V-fps", type=float, help="reference speed, ft/s (default: the shipped map's)")
    args = parser.parse_args()
    name, V = args.aircraft, args.V_fps if args.V_fps is not None else SPEED_FPS.get(args.aircraft)
    if V is None:
        parser.error(f"aircraft '{name}': give its reference speed (--V-fps, ft/s: its cruise); defaults exist "
                     f"for {', '.join(sorted(SPEED_FPS))}")
    cfg = without_map(load_plant_config(name))
    engines = engine_count(ET.parse(wrapped_definition(cfg).xml).getroot())  # refusals before the table
    columns, rows = [], []
    for h in ALTITUDES_FT:
        power = {dv: running_power_hp(cfg, engines, V + dv, h) for dv in (0.0, *CHECK_OFFSETS_FPS)}
        columns.append(lever_for_fraction(power[0.0]))
        spread = np.zeros(2)
        for dv in CHECK_OFFSETS_FPS:
            other = power[dv]
            error = np.abs(np.minimum(np.interp(columns[-1], LEVERS, other / other.max()), 1.0) - COMMANDS)
            spread = np.maximum(spread, [error.max(), error[COMMANDS >= HIGH_COMMAND].max()])
        rows.append(f"# {h:6.0f} {power[0.0].max():10.1f}  {spread[0]:.3f} {spread[1]:.3f}")
    print(f"# tools/stock_throttle_table.py {name} --V-fps {V:g} (jsbsim {jsbsim.__version__})")
    print(f"# {'h_ft':>6} {'P_full_hp':>10}  max |fraction(V +- 30 ft/s) - command|: all commands, >= {HIGH_COMMAND}")
    print("\n".join(rows))
    print(f"map_altitudes_ft = [{', '.join(f'{h:.0f}' for h in ALTITUDES_FT)}]")
    print(f"map_commands = [{', '.join(f'{c:g}' for c in COMMANDS)}]")
    print("map_levers = [  # a row per command, a column per altitude")
    for i in range(len(COMMANDS)):
        print("  [" + ", ".join(f"{col[i]:.4f}" for col in columns) + "],")
    print("]")


if __name__ == "__main__":
    bad_input.run(main, __file__)

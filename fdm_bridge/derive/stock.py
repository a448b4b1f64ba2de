"""A minimal plant for a JSBSim aircraft of the jsbsim package itself (``c172p``, ``c182``, ``pa28``).

What ``derive-model`` needs of a plant (``trim``, ``step``, property access, ``reinitialize``)
for an aircraft that has no acfc folder yet: the definition is found at run time in
``jsbsim.get_default_root_dir()/aircraft/NAME`` (never copied). Trim: a fresh FDM per trim,
the initial condition over terrain 1,000 ft below sea level (free air at every altitude of the
grid), fuel burn frozen, engines started, then the mixture and the propeller lever set (AFTER
``propulsion/set-running``, which resets the mixture) and JSBSim's own full trim
(``simulation/do_simple_trim``). Controls as the stock FCS takes them: the throttle is the
lever ``fcs/throttle-cmd-norm`` (not a fraction of power), the elevator command is normalised
by the travel on its own side (JSBSim's ``aerosurface_scale`` is zero-centred).

Every engine of a multi-engine aircraft is set alike (``fdm_bridge.plants.engines``), and
retractable gear is flown up. Mixture: ``p / p0`` (clipped to 1; 1, full rich, where the
definition's FCS schedules the mixture itself), the equivalence ratio of sea-level full rich held at
every altitude (JSBSim's piston model: equivalence ratio ``1.3 mixture p0 / p``), the same
schedule as ``aircraft/bonanza/bonanza.xml``'s auto-mixture, which says why. Propeller
lever (``fcs/advance-cmd-norm``, where the aircraft has one): 1, the governor's highest rpm.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import jsbsim

from controller.assumed.atmosphere import P0_PSF
from controller.assumed.params import MAX_AIRCRAFT_NAME
from fdm_bridge.errors import AircraftNotFoundError, PlantError, PlantTrimError, UnknownPropertyError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.definition_files import (
    has_retractable_gear,
    mixture_schedules,
    parse_xml,
    thruster_file,
    xml_number,
)
from fdm_bridge.plants.engines import each_engine, engine_count
from fdm_bridge.plants.jsbsim_aircraft import FRAME_DT_S, TERRAIN_FT, quiet_stdout
from fdm_bridge.plants.plant import CONTROL_DT_S, TrimInfo, frames_per_step

ADVANCE_CMD = "fcs/advance-cmd-norm"
RPM_TOLERANCE = 0.5  # rpm, as fdm_bridge.plants.jsbsim_trim
_MAX_PITCH_ITERATIONS = 10
ELEVATOR_PROBES = (0.25, 0.5)  # commands between which the elevator's scale is measured (inside any clip)
ELEVATOR_SETTLE_S = 1.5  # long enough for a lagged actuator to settle (the c172x's 60 /s: 1e-39 left)


def governor_range(definition: Path) -> tuple[float, float, float] | None:
    """``(minpitch, maxpitch, maxrpm)`` of a variable-pitch propeller, ``None`` for a fixed one."""
    path = thruster_file(definition, stock_root() / "engine")
    prop = parse_xml(path)
    if prop.findtext("maxpitch") is None or prop.findtext("maxrpm") is None:
        return None
    return xml_number(prop, "minpitch", path), xml_number(prop, "maxpitch", path), xml_number(prop, "maxrpm", path)


def stock_root() -> Path:
    """The jsbsim package's own data folder (``aircraft/``, ``engine/``)."""
    return Path(jsbsim.get_default_root_dir())


def stock_definition(name: str) -> Path:
    """``aircraft/NAME/NAME.xml`` of the jsbsim package; AircraftNotFoundError when absent, or
    when ``name`` is a path (``./c172p``: a name of acfc's is a folder name, never a path)."""
    if name in ("", ".", "..") or Path(name).name != name or len(name) > MAX_AIRCRAFT_NAME:
        what = "a path" if len(name) <= MAX_AIRCRAFT_NAME else f"over {MAX_AIRCRAFT_NAME} characters"
        raise AircraftNotFoundError(f"aircraft '{name[:MAX_AIRCRAFT_NAME]}': {what}, not an aircraft's name; allowed: "
                                    f"the name of a folder of {stock_root() / 'aircraft'} (c172p, c182, ...) or of "
                                    f"an acfc aircraft")
    path = stock_root() / "aircraft" / name / f"{name}.xml"
    if not path.is_file():
        raise AircraftNotFoundError(f"aircraft '{name}': no {path} in the jsbsim package")
    return path


class StockJSBSim:
    """A stock JSBSim aircraft behind the plant methods ``derive-model`` uses."""

    def __init__(self, name: str, dt_s: float = CONTROL_DT_S):
        self.definition = stock_definition(name)
        self.name = name
        self.dt_s = frames_per_step(dt_s, FRAME_DT_S) * FRAME_DT_S
        self._frames = frames_per_step(dt_s, FRAME_DT_S)
        self.fdm = None
        self._load()
        self.elevator_travel_rad = (self._elevator_at(-1.0), self._elevator_at(1.0))
        self.governor = governor_range(self.definition) if self.has_property(ADVANCE_CMD) else None
        root = parse_xml(self.definition)
        self.engines = engine_count(root)
        self._gear = has_retractable_gear(root)
        self._own_mixture = bool(mixture_schedules(root))

    def _set_each(self, name: str, value: float) -> None:
        """``name`` of every engine (``fdm_bridge.plants.engines``: the unindexed name for one)."""
        for prop in each_engine(name, self.engines):
            self.set_property(prop, value)

    def _load(self) -> None:
        jsbsim.FGJSBBase().debug_lvl = 0
        fdm = jsbsim.FGFDMExec(root_dir=str(stock_root()))
        fdm.set_debug_level(0)
        fdm.set_output_path(os.devnull)  # a definition's file outputs (the c172x's CSV) open nothing
        with quiet_stdout():
            loaded = fdm.load_model(self.name)
        if not loaded:
            raise PlantError(f"JSBSim could not load {self.definition}")
        fdm.set_dt(FRAME_DT_S)
        self.fdm = fdm

    def _elevator_at(self, norm: float) -> float:
        """Deflection (rad) per full command on the side of ``norm``: the slope between the
        positions at a quarter and a half command, each held down for :data:`ELEVATOR_SETTLE_S`.
        An actuator in the pitch channel (the c172x's: lag 60 /s, hysteresis 0.05 rad, bias 0.002
        rad, clipped at +-0.34 rad, under its 28 / 23 deg per command) neither moves at
        ``run_ic``'s dt = 0 (both sides read the first side's -0.34 rad), nor shows the command's
        scale at a full command (on its clip) or at one command (offset by the hysteresis and
        bias, the same at both of the slope's, approached from 0 alike)."""
        self.set_property(jp.PITCH_TRIM_CMD.name, 0.0)
        self.set_property(jp.ELEVATOR_CMD.name, 0.0)
        self.fdm.run_ic()
        self.set_property(jp.HOLD_DOWN.name, 1.0)
        positions = []
        for part in (math.copysign(c, norm) for c in ELEVATOR_PROBES):
            self.set_property(jp.ELEVATOR_CMD.name, part)
            for _ in range(round(ELEVATOR_SETTLE_S / FRAME_DT_S)):
                self.fdm.run()
            positions.append(self.get_property(jp.ELEVATOR_POS.name))
        self.set_property(jp.HOLD_DOWN.name, 0.0)
        return (positions[1] - positions[0]) / (ELEVATOR_PROBES[1] - ELEVATOR_PROBES[0])

    # --- properties ---------------------------------------------------------------------------
    def has_property(self, name: str) -> bool:
        """Whether the loaded aircraft defines ``name``."""
        return self.fdm.get_property_manager().hasNode(name)

    def get_property(self, name: str) -> float:
        """Read a property; UnknownPropertyError when the aircraft does not define it."""
        if not self.has_property(name):
            raise UnknownPropertyError(f"JSBSim property '{name}' is not defined by aircraft '{self.name}'")
        return self.fdm[name]

    def set_property(self, name: str, value: float) -> None:
        """Write a property; UnknownPropertyError when the aircraft does not define it."""
        if not self.has_property(name):
            raise UnknownPropertyError(f"JSBSim property '{name}' is not defined by aircraft '{self.name}'")
        self.fdm[name] = float(value)

    def reinitialize(self) -> None:
        """JSBSim's ``run_ic``: every force and moment evaluated at dt = 0."""
        if not self.fdm.run_ic():
            raise PlantError("JSBSim run_ic failed")

    # --- trim and stepping ----------------------------------------------------------------
    def trim(self, V_fps: float, h_ft: float, gamma_rad: float = 0.0) -> TrimInfo:
        """JSBSim's full trim at ``(V, h, gamma)`` in a fresh FDM (module docstring).

        A governed propeller is trimmed with its blade angle held and iterated (secant) until
        the trimmed engine turns at the governor's highest rpm, then handed back to the
        governor, as ``fdm_bridge.plants.jsbsim_trim`` does for the Bonanza and for the same
        reason (JSBSim's steady-state engine search cannot run the governor: measured here,
        the c182 and pa28 do not trim at most sea-level points with it on).
        """
        where = (f"{self.name}: JSBSim trim at V = {V_fps:.1f} ft/s, h = {h_ft:.0f} ft, "
                 f"gamma = {math.degrees(gamma_rad):.1f} deg")
        if self.governor is None:
            self._start(V_fps, h_ft, gamma_rad, None)
            self._full_trim(where)
        else:
            lo, hi, rpm = self.governor
            for attempt, blade in enumerate((lo + 2.0, 0.5 * (lo + hi), hi - 2.0)):
                try:
                    self._start(V_fps, h_ft, gamma_rad, blade)
                    self._blade_secant(where, blade, lo, hi, rpm)
                    break
                except PlantTrimError:
                    if attempt == 2:
                        raise
            self._set_each(jp.CONSTANT_SPEED.name, 1.0)
        g = self.get_property
        return TrimInfo(g(jp.TRUE_AIRSPEED.name), g(jp.ALTITUDE.name), g(jp.FLIGHT_PATH_ANGLE.name),
                        g(jp.ANGLE_OF_ATTACK.name), g(jp.PITCH_ANGLE.name), g("fcs/throttle-cmd-norm"),
                        g(jp.ELEVATOR_POS.name))

    def _start(self, V_fps: float, h_ft: float, gamma_rad: float, blade_deg: float | None) -> None:
        self._load()
        s = self.set_property
        for prop, value in ((jp.IC_TERRAIN, TERRAIN_FT), (jp.IC_ALTITUDE, h_ft), (jp.IC_AIRSPEED, V_fps),
                            (jp.IC_GAMMA, gamma_rad)):
            s(prop.name, value)
        if self._gear:  # retractable gear flown up, as the plant flies it (jsbsim_trim)
            s(jp.GEAR_CMD.name, 0.0)
        self.reinitialize()
        s(jp.FUEL_FREEZE.name, 1.0)
        if blade_deg is not None:
            self._set_each(jp.CONSTANT_SPEED.name, 0.0)
            self._set_each(jp.BLADE_ANGLE.name, blade_deg)
            self._set_each(ADVANCE_CMD, 1.0)
        s(jp.SET_RUNNING.name, -1.0)
        # an FCS that schedules its own mixture (the c310's) leans the command itself
        mixture = 1.0 if self._own_mixture else min(1.0, self.get_property("atmosphere/P-psf") / P0_PSF)
        self._set_each("fcs/mixture-cmd-norm", mixture)

    def _full_trim(self, where: str) -> float:
        try:
            with quiet_stdout():
                self.set_property(jp.DO_TRIM.name, 1.0)
        except jsbsim.TrimFailureError:
            raise PlantTrimError(f"{where}: JSBSim's full trim did not converge") from None
        return self.get_property(jp.PROPELLER_RPM.name)

    def _blade_secant(self, where: str, b0: float, lo: float, hi: float, target: float) -> None:
        r0 = self._full_trim(where)
        b1 = min(b0 + 2.0, hi)
        for _ in range(_MAX_PITCH_ITERATIONS):
            self._set_each(jp.BLADE_ANGLE.name, b1)
            r1 = self._full_trim(where)
            if abs(r1 - target) < RPM_TOLERANCE or (b1 <= lo and r1 < target) or (b1 >= hi and r1 > target):
                return
            slope = (r1 - r0) / (b1 - b0) if b1 != b0 else -100.0
            b0, r0 = b1, r1
            b1 = min(max(b1 - (r1 - target) / (slope if slope < 0 else -100.0), lo), hi)
        raise PlantTrimError(f"{where}: propeller speed {r1:.0f} rpm did not reach the governor's {target:.0f} rpm")

    def step(self, throttle_norm: float, elevator_rad: float) -> None:
        """Hold throttle lever (0..1) and elevator (rad, TED +, pitch trim zeroed) for ``dt_s``."""
        lo, hi = self.elevator_travel_rad
        norm = elevator_rad / (-lo if elevator_rad < 0 else hi)
        self.set_property(jp.PITCH_TRIM_CMD.name, 0.0)
        self._set_each("fcs/throttle-cmd-norm", min(max(throttle_norm, 0.0), 1.0))
        self.set_property(jp.ELEVATOR_CMD.name, min(max(norm, -1.0), 1.0))
        for _ in range(self._frames):
            if not self.fdm.run():
                raise PlantError(f"{self.name}: JSBSim run() failed")

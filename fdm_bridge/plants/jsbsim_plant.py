"""The actual plant: the JSBSim Bonanza of ``aircraft/<name>/``, trimmed and stepped at 20 Hz.

Conventions (set by ``bonanza.xml``; see ``properties.py``):

* elevator command ``fcs/elevator-cmd-norm = elevator_rad / |elevator_min|`` (25 deg full
  trailing edge up), positive trailing edge down; the FCS actuator rate-limits (60 deg/s)
  and clips the deflection to the travel (-25..+20 deg);
* throttle ``fcs/throttle-cmd-norm`` 0..1, the fraction of the full-throttle shaft power at
  the current altitude and governed rpm (the assumed model's meaning); the FCS maps it to
  JSBSim's lever through a table measured by ``tools/throttle_table.py``; mixture scheduled
  by the FCS; the propeller is governed to ``fcs/governor-rpm-cmd`` (2,700 rpm, rated);
* the terrain is 1,000 ft below sea level, so that sea-level design points are in free air
  (the atmosphere depends on the altitude above sea level only);
* fuel burn frozen, so the weight stays 3,400 lb;
* turbulence (:meth:`JSBSimPlant.set_turbulence`): JSBSim's Milspec model
  (``atmosphere/turb-type`` 3) at the intensities of ``fdm_bridge.plants.turbulence``, seeded
  through ``simulation/randomseed``, switched on after the trim (which is in still air).

Trim is JSBSim's full trim (a longitudinal-only trim leaves the propeller torque unbalanced
and a single-engine aircraft drifts off in roll and yaw). JSBSim's governor cannot be run
inside its own trim (the engine steady-state search marches with 0.5 s steps, at which the
governor loop is unstable and stalls the engine), so the blade angle is held during the
trim and adjusted by an outer secant iteration until the trimmed engine turns at the
governor's set speed; the governor is switched on afterwards, at equilibrium.

That search (``FGPropulsion::GetSteadyState``, called at every throttle change of the trim)
integrates the rotor speed by explicit Euler with a fixed 0.5 s step, which is stable only
while ``0.5 s * dQ/domega / Ixx < 2`` (``Q`` the propeller's absorbed torque). With the
propeller-only inertia of 1.8 slug ft^2 that bound was crossed above ~240 ft/s at and below
6,000 ft and the trim failed there; the rotating inertia in ``prop_84in2v.xml`` is sized so
the search converges over the whole envelope (measured: every point from the minimum-thrust
speed to the maximum level speed at 0-15,000 ft, and 20 ft/s beyond it in a 3 deg descent,
trims at the first start in 0.01-0.04 s).
"""

from __future__ import annotations

import math
import os
import sys
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from pathlib import Path

import jsbsim

from controller.assumed.failures import apply_failures
from controller.assumed.params import DEFAULT_AIRCRAFT, ModelParams, aircraft_dir, load_params
from controller.assumed.vectors import State
from controller.errors import ParameterError
from fdm_bridge.errors import AircraftNotFoundError, PlantError, PlantTrimError, UnknownPropertyError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.faults import jsbsim_writes, validate, value_in_force
from fdm_bridge.plants.plant import CONTROL_DT_S, TrimInfo, frames_per_step
from fdm_bridge.plants.turbulence import LEVELS, turbulence_setting

FRAME_DT_S = 1.0 / 120.0  # JSBSim's default integration step
RPM_TOLERANCE = 0.5  # rpm: trimmed engine speed vs governor set speed
TERRAIN_FT = -1000.0  # terrain elevation (ft above sea level): the gear is clear at h = 0
TURB_TYPE_MILSPEC = 3  # FGWinds::ttMilspec
_MAX_PITCH_ITERATIONS = 10


@contextmanager
def _quiet_stdout():
    """Send the process's file descriptor 1 to /dev/null for the duration (C++ output)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as sink:
            os.dup2(sink.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _propeller_pitch_limits_deg(folder: Path, name: str) -> tuple[float, float]:
    """Blade-angle range (deg) of the aircraft's propeller, read from its JSBSim files."""
    aircraft = ET.parse(folder / f"{name}.xml").getroot()
    thruster = aircraft.find("propulsion/engine/thruster")
    if thruster is None:
        raise PlantError(f"{folder / (name + '.xml')}: no propulsion/engine/thruster element")
    prop = ET.parse(folder / "Engines" / f"{thruster.get('file')}.xml").getroot()
    return float(prop.findtext("minpitch")), float(prop.findtext("maxpitch"))


class JSBSimPlant:
    """JSBSim Bonanza behind the ``Plant`` interface.

    Parameters
    ----------
    aircraft : str
        Folder name under ``aircraft/`` (found through ``controller.assumed.params.aircraft_dir``,
        independent of the working directory and of how acfc is installed).
    dt_s : float
        Controller step; must be a whole number of JSBSim frames (1/120 s).

    Raises
    ------
    AircraftNotFoundError
        When the aircraft folder or its ``<name>.xml`` does not exist.
    PlantError
        When ``dt_s`` is not a whole number of frames.
    """

    def __init__(self, aircraft: str = DEFAULT_AIRCRAFT, dt_s: float = CONTROL_DT_S):
        try:
            self._folder = aircraft_dir(aircraft)
        except ParameterError as exc:
            raise AircraftNotFoundError(str(exc)) from None
        if not (self._folder / f"{aircraft}.xml").is_file():
            raise AircraftNotFoundError(f"{self._folder}: no JSBSim definition {aircraft}.xml")
        try:
            self._frames = frames_per_step(dt_s, FRAME_DT_S)
        except ValueError as exc:
            raise PlantError(str(exc)) from None
        self.name = aircraft
        self.dt_s = self._frames * FRAME_DT_S
        self.params: ModelParams = load_params(aircraft=aircraft)
        self._pitch_limits_deg = _propeller_pitch_limits_deg(self._folder, aircraft)
        self._faults: dict[str, float] = {}  # property -> value, re-applied on every trim
        self._in_force: dict[str, float] = {}  # kind -> value (failures_in_force)
        self._turbulence: tuple[str, int] | None = None  # (level, seed), switched on after every trim
        self._fdm = None
        self._nodes: dict[str, object] = {}
        self._load()

    # --- loading and property access ------------------------------------------------------
    def _load(self) -> None:
        """Load a fresh FGFDMExec (a failed JSBSim trim leaves the old one unusable)."""
        jsbsim.FGJSBBase().debug_lvl = 0  # JSBSim's global level: no startup banner on stdout
        fdm = jsbsim.FGFDMExec(root_dir=str(self._folder.parent))
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(".")
        fdm.set_engine_path(f"{self.name}/Engines")
        try:
            loaded = fdm.load_model(self.name)
        except jsbsim.BaseError as exc:
            raise PlantError(f"JSBSim could not load {self._folder / self.name}.xml: {exc}") from None
        if not loaded:
            raise PlantError(f"JSBSim could not load {self._folder / self.name}.xml")
        fdm.set_dt(FRAME_DT_S)
        self._fdm, self._nodes, self._trimmed = fdm, {}, False
        for name, value in self._faults.items():
            self.set_property(name, value)

    def _node(self, name: str):
        node = self._nodes.get(name)
        if node is None:
            node = self._fdm.get_property_manager().get_node(name, False)
            if node is None:
                raise UnknownPropertyError(f"JSBSim property '{name}' is not defined by aircraft '{self.name}'")
            self._nodes[name] = node
        return node

    def has_property(self, name: str) -> bool:
        """Whether the loaded aircraft defines the property ``name``."""
        return self._fdm.get_property_manager().hasNode(name)

    def get_property(self, name: str) -> float:
        """Read a JSBSim property; raises UnknownPropertyError if it does not exist."""
        return self._node(name).get_double_value()

    def set_property(self, name: str, value: float) -> None:
        """Write an existing JSBSim property.

        Raises
        ------
        UnknownPropertyError
            When the property does not exist (JSBSim would silently create it), or when it is
            in the bridge's catalogue but not marked writable.
        """
        known = jp.CATALOGUE.get(name)
        if known is not None and not known.writable:
            raise UnknownPropertyError(f"JSBSim property '{name}' is read-only for the bridge")
        self._node(name)  # existence check
        self._fdm[name] = float(value)  # through FGFDMExec: C++ exceptions become Python ones

    def _set(self, prop: jp.JSBSimProperty, value: float) -> None:
        self.set_property(prop.name, value)

    def _get(self, prop: jp.JSBSimProperty) -> float:
        return self._node(prop.name).get_double_value()

    # --- trim -------------------------------------------------------------------------------
    def trim(self, V_fps: float, h_ft: float, gamma_rad: float = 0.0) -> TrimInfo:
        """Trim in steady straight flight (JSBSim full trim), engine governed, faults kept.

        Raises
        ------
        PlantTrimError
            When JSBSim's trim fails (e.g. beyond the power available) or the result is past
            the stall; the plant stays usable (a fresh FDM is loaded on the next trim).
        """
        where = f"JSBSim trim at V = {V_fps:.2f} ft/s, h = {h_ft:.0f} ft, gamma = {math.degrees(gamma_rad):.2f} deg"
        if not all(map(math.isfinite, (V_fps, h_ft, gamma_rad))) or V_fps <= 0:
            raise PlantTrimError(f"{where}: needs finite values and V > 0")
        lo, hi = self._pitch_limits_deg
        for attempt, blade_deg in enumerate((lo + 2.0, 0.5 * (lo + hi), hi - 2.0)):
            # fallbacks only: with the propeller's ixx (see its file) the first start trims the envelope
            self._load()
            self._set(jp.IC_TERRAIN, TERRAIN_FT)
            self._set(jp.IC_ALTITUDE, h_ft)
            self._set(jp.IC_AIRSPEED, V_fps)
            self._set(jp.IC_GAMMA, gamma_rad)
            if not self._fdm.run_ic():
                raise PlantError(f"{where}: JSBSim run_ic failed")
            self._set(jp.FUEL_FREEZE, 1.0)
            self._set(jp.ALPHA_MAX, self._alpha_stall_rad())
            self._set(jp.CONSTANT_SPEED, 0.0)
            self._set(jp.BLADE_ANGLE, blade_deg)
            self._set(jp.SET_RUNNING, -1.0)
            try:
                self._trim_blade_angle(where)
                break
            except PlantTrimError:
                if attempt == 2:
                    raise
        # hand the trim's pitch-trim over to the elevator command (same FCS sum)
        elevator_rad = self._get(jp.ELEVATOR_POS)
        self._set(jp.PITCH_TRIM_CMD, 0.0)
        self._set(jp.ELEVATOR_CMD, elevator_rad / self._elevator_norm_rad)
        self._set(jp.CONSTANT_SPEED, 1.0)
        if self._turbulence is not None:
            level, seed = LEVELS[self._turbulence[0]], self._turbulence[1]
            self._set(jp.RANDOM_SEED, seed)
            self._set(jp.TURB_TYPE, TURB_TYPE_MILSPEC)
            self._set(jp.TURB_W20, level.windspeed_20ft_fps)
            self._set(jp.TURB_SEVERITY, level.exceedance_index)
        info = TrimInfo(self.V_fps, self.h_ft, self.gamma_rad, self.alpha_rad, self.theta_rad,
                        self._get(jp.THROTTLE_CMD), elevator_rad)
        if info.alpha_rad > self._alpha_stall_rad() + 1e-6:
            raise PlantTrimError(f"{where}: needs alpha {math.degrees(info.alpha_rad):.1f} deg, past the stall")
        self._trimmed = True
        return info

    def _full_trim(self, where: str) -> float:
        """One JSBSim full trim at the current blade angle; returns the engine rpm.

        JSBSim's trimmer prints its failures to the process's standard output whatever the
        debug level; they become the typed error below, so the output is silenced here.
        """
        try:
            with _quiet_stdout():
                self._set(jp.DO_TRIM, 1.0)
        except jsbsim.TrimFailureError:
            raise PlantTrimError(f"{where}: JSBSim's full trim did not converge (outside the flight envelope?)") from None
        return self._get(jp.ENGINE_RPM)

    def _trim_blade_angle(self, where: str) -> None:
        """Secant iteration on the blade angle so that the trimmed rpm equals the governor's."""
        target = self._get(jp.GOVERNOR_RPM)
        lo, hi = self._pitch_limits_deg
        b0 = self._get(jp.BLADE_ANGLE)
        r0 = self._full_trim(where)
        b1 = min(b0 + 2.0, hi)
        for _ in range(_MAX_PITCH_ITERATIONS):
            self._set(jp.BLADE_ANGLE, b1)
            r1 = self._full_trim(where)
            if abs(r1 - target) < RPM_TOLERANCE:
                return
            if (b1 <= lo and r1 < target) or (b1 >= hi and r1 > target):
                return  # governor on its stop: it would hold this blade angle too
            slope = (r1 - r0) / (b1 - b0) if b1 != b0 else -100.0
            b0, r0 = b1, r1
            b1 = min(max(b1 - (r1 - target) / (slope if slope < 0 else -100.0), lo), hi)
        raise PlantTrimError(f"{where}: engine speed {r1:.0f} rpm did not reach the governor's {target:.0f} rpm")

    def reinitialize(self) -> None:
        """Re-initialise JSBSim from its ``ic/`` properties (one frame at dt = 0, which sets the
        state derivatives ``accelerations/*`` without advancing time; engine and actuator
        states are kept). Used for linearisation by central differences.

        Raises
        ------
        PlantError
            When JSBSim's ``run_ic`` fails.
        """
        if not self._fdm.run_ic():
            raise PlantError("JSBSim run_ic failed")

    # --- stepping -------------------------------------------------------------------------
    @property
    def _elevator_norm_rad(self) -> float:
        """Elevator deflection of a unit normalised command (full trailing-edge-up travel)."""
        return -self.params.elevator_min_rad

    def step(self, throttle_norm: float, elevator_rad: float) -> None:
        """Hold throttle (clipped to 0..1) and elevator (rad, TED +) for ``dt_s`` and advance.

        Raises
        ------
        PlantError
            Before a trim, on non-finite commands, or when a JSBSim frame fails.
        """
        if not self._trimmed:
            raise PlantError("step() before trim(): trim the plant first")
        if not (math.isfinite(throttle_norm) and math.isfinite(elevator_rad)):
            raise PlantError(f"non-finite command throttle={throttle_norm}, elevator={elevator_rad}")
        self._node(jp.THROTTLE_CMD.name).set_double_value(min(max(throttle_norm, 0.0), 1.0))
        norm = min(max(elevator_rad / self._elevator_norm_rad, -1.0), 1.0)
        self._node(jp.ELEVATOR_CMD.name).set_double_value(norm)
        for _ in range(self._frames):
            if not self._fdm.run():
                raise PlantError(f"JSBSim run() failed at t = {self.time_s:.3f} s")

    def set_turbulence(self, level: str, seed: int) -> None:
        """Fly in JSBSim's Milspec turbulence of ``level`` (``light``, ``moderate``, ``severe``)
        with JSBSim's generator seeded by ``seed``, or in still air for ``"none"``. Takes effect
        at the next :meth:`trim` (the trim is in still air).

        Raises
        ------
        PlantError
            For an unknown level.
        """
        self._turbulence = turbulence_setting(level, seed)

    # --- faults -----------------------------------------------------------------------------
    def apply_fault(self, kind: str, value: float | None = None) -> None:
        """Apply a failure of the fault catalogue; it acts from the next frame on.

        ``value`` is the scale, or an angle in deg for ``alpha_stall`` and ``elevator_stuck``
        (``None``: stuck at the current deflection). Faults persist across re-trims.
        """
        fk = validate(kind, value, self.params)
        if fk.kind == "elevator_stuck" and value is None and not self._trimmed:
            raise PlantError("elevator_stuck at its current deflection needs a trimmed plant")
        elevator_rad = self._get(jp.ELEVATOR_POS)
        for prop, v in jsbsim_writes(fk, value, elevator_rad).items():
            self.set_property(prop.name, v)
            self._faults[prop.name] = v
        self._in_force[kind] = value_in_force(fk, value, elevator_rad)

    def failures_in_force(self) -> dict[str, float]:
        """``{kind: value}`` of the failures applied so far (the last value of each kind)."""
        return dict(self._in_force)

    def _alpha_stall_rad(self) -> float:
        """The stall angle in force (the assumed model's, moved by an ``alpha_stall`` fault)."""
        return apply_failures(self.params, self._in_force).alpha_stall_rad

    # --- state ------------------------------------------------------------------------------
    @property
    def V_fps(self) -> float:
        """True airspeed (ft/s)."""
        return self._get(jp.TRUE_AIRSPEED)

    @property
    def gamma_rad(self) -> float:
        """Flight-path angle (rad)."""
        return self._get(jp.FLIGHT_PATH_ANGLE)

    @property
    def q_radps(self) -> float:
        """Pitch rate (rad/s)."""
        return self._get(jp.PITCH_RATE)

    @property
    def theta_rad(self) -> float:
        """Pitch attitude (rad)."""
        return self._get(jp.PITCH_ANGLE)

    @property
    def alpha_rad(self) -> float:
        """Angle of attack (rad)."""
        return self._get(jp.ANGLE_OF_ATTACK)

    @property
    def h_ft(self) -> float:
        """Altitude above sea level (ft)."""
        return self._get(jp.ALTITUDE)

    @property
    def time_s(self) -> float:
        """Simulation time since the trim (s)."""
        return self._get(jp.SIM_TIME)

    @property
    def elevator_rad(self) -> float:
        """Actual elevator deflection after the actuator (rad, TED +)."""
        return self._get(jp.ELEVATOR_POS)

    def state(self) -> State:
        """The controller's state ``[V, gamma, q, theta]``."""
        return State(self.V_fps, self.gamma_rad, self.q_radps, self.theta_rad)

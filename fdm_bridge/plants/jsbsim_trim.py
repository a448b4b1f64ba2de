"""JSBSim's full trim of the aircraft (the search of :meth:`fdm_bridge.plants.jsbsim_plant.JSBSimPlant.trim`):
a fixed-pitch propeller in one call (``simulation/do_simple_trim`` after ``run_ic``, engine
running), a governed one with its blade angle found by an outer iteration.

Every start writes, after ``run_ic``: fuel frozen, JSBSim's trim alpha limits (both: without
``<alphalimits>`` JSBSim's alpha-min is 0 and a negative-alpha trim fails), the engine started,
then a mixture ``plant.toml`` holds (``propulsion/set-running`` resets it, so a mixture written
before it would not be the one flown) and the advance lever of an ``advance`` propeller; the
engine settings on every engine (``fdm_bridge.plants.engines``: JSBSim's trim moves every
engine's throttle alike, ``FGTrim``'s throttle control writing each ``fcs/throttle-cmd-norm[i]``),
and retractable gear commanded up before ``run_ic`` (JSBSim's trim moves the gear to its command).

Trim is JSBSim's full trim (a longitudinal-only trim leaves the propeller torque unbalanced
and a single-engine aircraft drifts off in roll and yaw). JSBSim's governor cannot be run
inside its own trim (the engine steady-state search marches with 0.5 s steps, at which the
governor loop is unstable and stalls the engine), so the blade angle is held during the
trim and adjusted by an outer secant iteration until the trimmed propeller turns at the
governor's set speed; the governor is switched on afterwards, at equilibrium.

That search (``FGPropulsion::GetSteadyState``, called at every throttle change of the trim)
integrates the rotor speed by explicit Euler with a fixed 0.5 s step, which is stable only
while ``0.5 s * dQ/domega / Ixx < 2`` (``Q`` the propeller's absorbed torque). With the
propeller-only inertia of 1.8 slug ft^2 that bound was crossed above ~240 ft/s at and below
6,000 ft and the trim failed there; the rotating inertia in ``prop_84in2v.xml`` is sized so
the search converges over the whole envelope (measured: every point from the minimum-thrust
speed to the maximum level speed at 0-15,000 ft, and 20 ft/s beyond it in a 3 deg descent,
trims at the first start in 0.01-0.04 s).

bonanza.xml also trims governed in a plain JSBSim ``do_trim(1)``, through its FCS channel
"Governor in JSBSim's trim", which sets the blade angle while JSBSim's integration is suspended
(to within ~5 rpm of the governor's speed); this search switches that channel off
(``fcs/governor-in-trim`` = 0, on aircraft that have it) and keeps its own 0.5 rpm.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import jsbsim

from fdm_bridge.errors import EngineStartError, PlantError, PlantTrimError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.definition_files import thruster_file
from fdm_bridge.plants.engines import each_engine, set_each
from fdm_bridge.plants.jsbsim_aircraft import TERRAIN_FT, JSBSimAircraft, quiet_stdout

RPM_TOLERANCE = 0.5  # rpm: trimmed engine speed vs governor set speed
_MAX_PITCH_ITERATIONS = 10


def trim_aircraft(aircraft: JSBSimAircraft, where: str, V_fps: float, h_ft: float, gamma_rad: float,
                  alpha_max_rad: float, settings: dict[str, float]) -> None:
    """Trim a freshly loaded FDM at ``(V, h, gamma)``: JSBSim's full trim, for a governed
    propeller with the blade angle held at the value that turns the engine at the governor's
    speed (the governor left off).

    Each start loads the aircraft anew with ``settings`` (property -> value, the faults) and
    sets the initial condition over the terrain (module docstring); the trim's angle of attack
    is capped at ``alpha_max_rad``. The blade-angle iteration starts at 2 deg above the fine
    pitch stop, then (fallbacks only: with the Bonanza propeller's ixx, see its file, the first
    start trims the envelope) mid-range and 2 deg below the coarse stop.

    Raises
    ------
    PlantTrimError
        When no start trims; ``where`` names the flight condition in the message.
    PlantError
        When JSBSim's ``run_ic`` fails.
    """
    if aircraft.config.propeller.mode == "fixed_pitch":
        _start(aircraft, where, V_fps, h_ft, gamma_rad, alpha_max_rad, settings, None)
        _full_trim(aircraft, where)
        return
    limits = aircraft.propeller
    lo, hi = limits.min_pitch_deg, limits.max_pitch_deg
    for attempt, blade_deg in enumerate((lo + 2.0, 0.5 * (lo + hi), hi - 2.0)):
        _start(aircraft, where, V_fps, h_ft, gamma_rad, alpha_max_rad, settings, blade_deg)
        try:
            _trim_blade_angle(aircraft, where, (lo, hi), governed_rpm(aircraft))
            return
        except PlantTrimError:
            if attempt == 2:
                raise


def governed_rpm(aircraft: JSBSimAircraft) -> float:
    """The governor's set speed (rpm): the FCS's (``governor_rpm``) or the advance lever's."""
    prop, limits = aircraft.config.propeller, aircraft.propeller
    if prop.mode == "governor_rpm":
        return aircraft.get_property(prop.property)
    return limits.min_rpm + (limits.max_rpm - limits.min_rpm) * prop.value


def _start(aircraft: JSBSimAircraft, where: str, V_fps: float, h_ft: float, gamma_rad: float,
           alpha_max_rad: float, settings: dict[str, float], blade_deg: float | None) -> None:
    """Load, set the initial condition, ``run_ic``, start the engine (module docstring);
    ``blade_deg``: the blade angle held (governor off), None for a fixed pitch."""
    cfg = aircraft.config
    aircraft.load(settings)
    if aircraft.has_property(jp.GOVERNOR_IN_TRIM.name):  # the blade is held here, not governed by the FCS
        aircraft.set(jp.GOVERNOR_IN_TRIM, 0.0)
    aircraft.set(jp.IC_TERRAIN, TERRAIN_FT)
    aircraft.set(jp.IC_ALTITUDE, h_ft)
    aircraft.set(jp.IC_AIRSPEED, V_fps)
    aircraft.set(jp.IC_GAMMA, gamma_rad)
    if aircraft.retractable_gear:
        aircraft.set(jp.GEAR_CMD, 0.0)
    if not aircraft.run_ic():
        raise PlantError(f"{where}: JSBSim run_ic failed")
    aircraft.set(jp.FUEL_FREEZE, 1.0)
    aircraft.set(jp.ALPHA_MIN, math.radians(cfg.alpha.min_deg))
    aircraft.set(jp.ALPHA_MAX, alpha_max_rad)
    if blade_deg is not None:
        set_each(aircraft, jp.CONSTANT_SPEED.name, 0.0)
        set_each(aircraft, jp.BLADE_ANGLE.name, blade_deg)
    aircraft.set(jp.SET_RUNNING, -1.0)
    _check_running(aircraft, where)
    if cfg.mixture.mode == "held":
        set_each(aircraft, cfg.mixture.property, cfg.mixture.value)
    if cfg.propeller.mode == "advance":
        set_each(aircraft, cfg.propeller.property, cfg.propeller.value)
    elif cfg.propeller.mode == "governor_rpm" and cfg.propeller.value is not None:
        aircraft.set_property(cfg.propeller.property, cfg.propeller.value)


def _check_running(aircraft: JSBSimAircraft, where: str) -> None:
    """Raise :class:`EngineStartError` when JSBSim's engine start left an engine stopped.

    ``propulsion/set-running`` runs ``FGPropulsion::GetSteadyState`` (module docstring), whose
    0.5 s Euler steps of the rotor diverge where the propeller's rotating inertia is small for
    its torque: the rotor speed overshoots through zero and stays there (the stock p51d's
    ``<ixx>`` 23.6 slug ft^2, at 250-400 ft/s; measured, the search converges from ~100). The
    trim runs the same search at every throttle change, so no trim can follow."""
    for i, prop in enumerate(each_engine(jp.ENGINE_RUNNING.name, aircraft.engines)):
        if aircraft.get_property(prop) == 0.0:
            propeller = thruster_file(aircraft.paths.xml, aircraft.paths.engine_dir)
            ixx = ET.parse(propeller).getroot().findtext("ixx", "?").strip()
            raise EngineStartError(
                f"{where}: JSBSim's engine start (propulsion/set-running) left engine {i} stopped: its steady-state "
                f"search, 0.5 s steps of the rotor, diverges for this propeller's rotating inertia (<ixx> {ixx} slug "
                f"ft^2, {propeller.name}), and JSBSim's trim, which runs that search at every throttle change, cannot "
                f"trim it here")


def _full_trim(aircraft: JSBSimAircraft, where: str) -> float:
    """One JSBSim full trim at the current blade angle; returns the propeller rpm (what the governor holds: the engine rpm over the gear ratio).

    JSBSim's trimmer prints its failures to the process's standard output whatever the
    debug level; they become the typed error below, so the output is silenced here.
    """
    try:
        with quiet_stdout():
            aircraft.set(jp.DO_TRIM, 1.0)
    except jsbsim.TrimFailureError:
        thrust = sum(aircraft.get_property(p) for p in each_engine(jp.PROP_THRUST.name, aircraft.engines))
        rpm = aircraft.get(jp.PROPELLER_RPM)
        engine = (f"thrust {thrust:.0f} lbf at {rpm:.0f} propeller rpm" if math.isfinite(thrust + rpm)
                  else "its thrust and rpm not finite")
        raise PlantTrimError(f"{where}: JSBSim's full trim did not converge (outside the flight envelope, or an engine "
                             f"its trim cannot settle: {engine} where it stopped)") from None
    return aircraft.get(jp.PROPELLER_RPM)


def _trim_blade_angle(aircraft: JSBSimAircraft, where: str, pitch_limits_deg: tuple[float, float],
                      target: float) -> None:
    """Secant iteration on the blade angle so that the trimmed rpm equals the governor's ``target``."""
    lo, hi = pitch_limits_deg
    b0 = aircraft.get(jp.BLADE_ANGLE)
    r0 = _full_trim(aircraft, where)
    b1 = min(b0 + 2.0, hi)
    for _ in range(_MAX_PITCH_ITERATIONS):
        set_each(aircraft, jp.BLADE_ANGLE.name, b1)
        r1 = _full_trim(aircraft, where)
        if abs(r1 - target) < RPM_TOLERANCE:
            return
        if (b1 <= lo and r1 < target) or (b1 >= hi and r1 > target):
            return  # governor on its stop: it would hold this blade angle too
        slope = (r1 - r0) / (b1 - b0) if b1 != b0 else -100.0
        b0, r0 = b1, r1
        b1 = min(max(b1 - (r1 - target) / (slope if slope < 0 else -100.0), lo), hi)
    raise PlantTrimError(f"{where}: propeller speed {r1:.0f} rpm did not reach the governor's {target:.0f} rpm")

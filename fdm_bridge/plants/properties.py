"""Typed catalogue of the JSBSim properties the bridge reads or writes.

JSBSim names carry their unit (``-fps``, ``-rad``, ``-deg``); the catalogue repeats it and
says what each means, so the bridge's conversions can be checked in one place. Writes go
only to properties marked ``writable``; any write also checks that the aircraft defines the
property (see ``JSBSimPlant.set_property``).
"""

from __future__ import annotations

from dataclasses import dataclass

from controller.assumed.failures import FAILURES, MULTIPLIERS


@dataclass(frozen=True)
class JSBSimProperty:
    """One JSBSim property: its name, unit, meaning, and whether the bridge writes it."""

    name: str
    unit: str
    meaning: str
    writable: bool = False


# --- state read by the controller -----------------------------------------------------------
TRUE_AIRSPEED = JSBSimProperty("velocities/vt-fps", "ft/s", "true airspeed V")
FLIGHT_PATH_ANGLE = JSBSimProperty("flight-path/gamma-rad", "rad", "flight-path angle gamma (climb positive)")
PITCH_RATE = JSBSimProperty("velocities/q-rad_sec", "rad/s", "body pitch rate q")
PITCH_ANGLE = JSBSimProperty("attitude/theta-rad", "rad", "pitch attitude theta")
ANGLE_OF_ATTACK = JSBSimProperty("aero/alpha-rad", "rad", "angle of attack alpha (body x axis = fuselage reference line)")
GROUND_SPEED = JSBSimProperty("velocities/vg-fps", "ft/s", "speed over the ground, horizontal (inertial)")
DOWN_VELOCITY = JSBSimProperty("velocities/v-down-fps", "ft/s", "velocity over the ground, down component (inertial)")
ALTITUDE = JSBSimProperty("position/h-sl-ft", "ft", "altitude above sea level h")
SIM_TIME = JSBSimProperty("simulation/sim-time-sec", "s", "simulation time")

# --- controls ---------------------------------------------------------------------------------
THROTTLE_CMD = JSBSimProperty(
    "fcs/throttle-cmd-norm", "1",
    "throttle 0..1 = fraction of the full-throttle shaft power at this altitude (and governed rpm): "
    "bonanza.xml's throttle map, or a stock aircraft's wrapper's (plant.toml [throttle])",
    True,
)
THROTTLE_LEVER = JSBSimProperty("fcs/throttle-pos-norm", "1", "JSBSim's throttle lever (manifold pressure), set by the throttle map")
ELEVATOR_CMD = JSBSimProperty(
    "fcs/elevator-cmd-norm", "1",
    "elevator command -1..1, positive trailing edge down: elevator / the deflection of a full command on its "
    "side (plant.toml [elevator]; the Bonanza: 25 deg both sides)", True,
)
PITCH_TRIM_CMD = JSBSimProperty("fcs/pitch-trim-cmd-norm", "1", "pitch trim, added to the elevator command (set by JSBSim's trim)", True)
ELEVATOR_POS = JSBSimProperty("fcs/elevator-pos-rad", "rad", "elevator deflection after the rate-limited actuator, positive TED")
MIXTURE_POS = JSBSimProperty("fcs/mixture-pos-norm", "1", "mixture, scheduled by the FCS (or a wrapper's) auto-mixture")
GEAR_CMD = JSBSimProperty("gear/gear-cmd-norm", "1", "landing gear command, 1 down (JSBSim's default), 0 up: retractable gear is flown up", True)

# --- engine and propeller -------------------------------------------------------------------
ENGINE_RUNNING = JSBSimProperty("propulsion/engine/set-running", "1", "1 while the engine runs (JSBSim's Running)")
SET_RUNNING = JSBSimProperty("propulsion/set-running", "1", "-1 starts all engines (magnetos on, running)", True)
FUEL_FREEZE = JSBSimProperty("propulsion/fuel_freeze", "1", "1: no fuel burn, so the weight stays at 3,400 lb", True)
CONSTANT_SPEED = JSBSimProperty(
    "propulsion/engine/constant-speed-mode", "1",
    "1: the governor sets the blade angle; 0: blade angle held (used while trimming)", True,
)
BLADE_ANGLE = JSBSimProperty("propulsion/engine/blade-angle", "deg", "propeller blade angle at 0.75 R", True)
ENGINE_RPM = JSBSimProperty("propulsion/engine/engine-rpm", "rpm", "engine speed")
#: What JSBSim's governor holds (``minrpm + (maxrpm - minrpm) x advance`` of the propeller file):
#: the engine speed over the propeller's ``<gearratio>`` (the p51d's 2.38; 1 on direct drive).
PROPELLER_RPM = JSBSimProperty("propulsion/engine/propeller-rpm", "rpm", "propeller speed (engine / gear ratio)")
ENGINE_POWER = JSBSimProperty("propulsion/engine/power-hp", "hp", "engine shaft power")
PROP_THRUST = JSBSimProperty("propulsion/engine/thrust-lbs", "lbf", "propeller thrust (before the thrust fault)")
GOVERNOR_RPM = JSBSimProperty("fcs/governor-rpm-cmd", "rpm", "propeller governor set speed (bonanza.xml FCS)", True)
GOVERNOR_IN_TRIM = JSBSimProperty(
    "fcs/governor-in-trim", "1",
    "1: bonanza.xml's FCS governs the blade angle inside JSBSim's own trim; 0: the blade angle stays as set", True,
)

# --- initial conditions and trim ----------------------------------------------------------
IC_ALTITUDE = JSBSimProperty("ic/h-sl-ft", "ft", "initial altitude", True)
IC_AIRSPEED = JSBSimProperty("ic/vt-fps", "ft/s", "initial true airspeed", True)
IC_GAMMA = JSBSimProperty("ic/gamma-rad", "rad", "initial flight-path angle", True)
IC_TERRAIN = JSBSimProperty("ic/terrain-elevation-ft", "ft", "terrain elevation above sea level", True)
ALPHA_MIN = JSBSimProperty("aero/alpha-min-rad", "rad", "lower angle-of-attack limit of JSBSim's trim", True)
ALPHA_MAX = JSBSimProperty("aero/alpha-max-rad", "rad", "upper angle-of-attack limit of JSBSim's trim", True)
DO_TRIM = JSBSimProperty("simulation/do_simple_trim", "1", "writing 1 runs JSBSim's full trim", True)

# --- full state and its derivatives (linearisation by central differences) -----------------
BODY_U = JSBSimProperty("velocities/u-fps", "ft/s", "body x velocity u")
BODY_V = JSBSimProperty("velocities/v-fps", "ft/s", "body y velocity v")
BODY_W = JSBSimProperty("velocities/w-fps", "ft/s", "body z velocity w")
U_DOT = JSBSimProperty("accelerations/udot-ft_sec2", "ft/s^2", "du/dt in body axes")
V_DOT = JSBSimProperty("accelerations/vdot-ft_sec2", "ft/s^2", "dv/dt in body axes")
W_DOT = JSBSimProperty("accelerations/wdot-ft_sec2", "ft/s^2", "dw/dt in body axes")
Q_DOT = JSBSimProperty("accelerations/qdot-rad_sec2", "rad/s^2", "dq/dt")
ROLL_RATE = JSBSimProperty("velocities/p-rad_sec", "rad/s", "body roll rate p")
YAW_RATE = JSBSimProperty("velocities/r-rad_sec", "rad/s", "body yaw rate r")
SIDESLIP = JSBSimProperty("aero/beta-rad", "rad", "sideslip angle beta")
ROLL_ANGLE = JSBSimProperty("attitude/phi-rad", "rad", "bank angle phi")
HEADING = JSBSimProperty("attitude/psi-rad", "rad", "heading psi")
MASS = JSBSimProperty("inertia/mass-slugs", "slug", "aircraft mass")
IC_ALPHA = JSBSimProperty("ic/alpha-rad", "rad", "initial angle of attack", True)
IC_BETA = JSBSimProperty("ic/beta-rad", "rad", "initial sideslip", True)
IC_THETA = JSBSimProperty("ic/theta-rad", "rad", "initial pitch attitude", True)
IC_PHI = JSBSimProperty("ic/phi-rad", "rad", "initial bank angle", True)
IC_PSI = JSBSimProperty("ic/psi-true-rad", "rad", "initial heading", True)
IC_P = JSBSimProperty("ic/p-rad_sec", "rad/s", "initial roll rate", True)
IC_Q = JSBSimProperty("ic/q-rad_sec", "rad/s", "initial pitch rate", True)
IC_R = JSBSimProperty("ic/r-rad_sec", "rad/s", "initial yaw rate", True)
HOLD_DOWN = JSBSimProperty("forces/hold-down", "1", "1: JSBSim zeroes the accelerations (aircraft held in place)", True)
WIND_NORTH = JSBSimProperty("atmosphere/wind-north-fps", "ft/s", "wind toward north (negative: from the north)", True)

# --- turbulence (fdm_bridge/plants/turbulence.py; JSBSim FGWinds) ------------------------------------
RANDOM_SEED = JSBSimProperty("simulation/randomseed", "1", "seed of JSBSim's random generator (turbulence)", True)
TURB_TYPE = JSBSimProperty("atmosphere/turb-type", "1", "turbulence model: 0 none, 3 Milspec (MIL-STD-1797A Dryden), 4 Tustin", True)
TURB_W20 = JSBSimProperty("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps", "ft/s",
                          "wind speed at 20 ft of the low-altitude Milspec model", True)
TURB_SEVERITY = JSBSimProperty("atmosphere/turbulence/milspec/severity", "1",
                               "Milspec probability-of-exceedance index (0 off, 3 light, 4 moderate, 6 severe)", True)
TURB_NORTH = JSBSimProperty("atmosphere/turb-north-fps", "ft/s", "turbulence velocity toward north (the flight direction)")
TURB_DOWN = JSBSimProperty("atmosphere/turb-down-fps", "ft/s", "turbulence velocity downward")

# --- failures (bonanza.xml; fdm_bridge/plants/faults.py) -------------------------------------------
#: One property per failure multiplier of ``controller.assumed.failures``, named after its
#: field (``cl_alpha_scale`` -> ``fault/cl-alpha-scale``), multiplying the same term in bonanza.xml.
FAULT_MULTIPLIERS: dict[str, JSBSimProperty] = {
    f.model_parameter: JSBSimProperty(f"fault/{f.model_parameter.replace('_', '-')}", "1", f.meaning, True)
    for f in FAILURES.values() if f.model_parameter in MULTIPLIERS
}
FAULT_THRUST_SCALE = FAULT_MULTIPLIERS["thrust_scale"]
FAULT_ALPHA_STALL = JSBSimProperty("fault/alpha-stall-deg", "deg", "angle of attack of the lift peak", True)
FAULT_ELEVATOR_STUCK = JSBSimProperty("fault/elevator-stuck", "1", "1: elevator held at fault/elevator-stuck-rad", True)
FAULT_ELEVATOR_STUCK_RAD = JSBSimProperty("fault/elevator-stuck-rad", "rad", "deflection of a stuck elevator", True)

CATALOGUE: dict[str, JSBSimProperty] = {
    p.name: p for p in [*globals().copy().values(), *FAULT_MULTIPLIERS.values()] if isinstance(p, JSBSimProperty)
}

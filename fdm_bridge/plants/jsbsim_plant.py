"""The actual plant: the JSBSim aircraft of ``aircraft/<name>/``, trimmed and stepped at 20 Hz.

Conventions (each aircraft's ``plant.toml``, ``fdm_bridge.plants.plant_config``; no assumed
model is read):

* elevator command (``[elevator] command_property``) = elevator_rad / the deflection of a
  full command on its side, positive trailing edge down, clipped to -1..1 (the Bonanza:
  25 deg both sides, its FCS actuator rate-limiting at 60 deg/s and clipping to -25..+20
  deg; a stock c182: -28 / +23 deg, each side by its own limit);
* throttle (``[throttle]``) 0..1, the fraction of the full-throttle shaft power at the
  current altitude (the assumed model's meaning), mapped to JSBSim's lever by a table measured
  on the aircraft's own engine (the Bonanza's FCS, ``tools/throttle_table.py``; a stock
  aircraft's wrapper, ``tools/stock_throttle_table.py``); mixture scheduled by the FCS (the
  Bonanza) or the wrapper (``[mixture]``); the propeller governed (``[propeller]``: the
  Bonanza to ``fcs/governor-rpm-cmd``, 2,700 rpm, rated; the stock c182 and pa28 by their
  advance lever) or of fixed pitch (c172p);
* the trim's angle of attack within ``[alpha]`` (the upper limit: the stall angle in force);
* failures: the ``fault/*`` properties of the Bonanza's own definition, or of a stock
  aircraft's wrapper (``fdm_bridge.plants.stock_wrapper``);
* the terrain is 1,000 ft below sea level, so that sea-level design points are in free air
  (the atmosphere depends on the altitude above sea level only); fuel burn frozen;
* turbulence (:meth:`JSBSimPlant.set_turbulence`): JSBSim's Milspec model
  (``atmosphere/turb-type`` 3) at the intensities of ``fdm_bridge.plants.turbulence``, seeded
  through ``simulation/randomseed``, switched on after the trim (which is in still air);
* FlightGear (:meth:`JSBSimPlant.stream_to_flightgear`): JSBSim's own output, after the trim.

Trim: JSBSim's full trim, a governed propeller's blade angle iterated to the governor's speed
(``jsbsim_trim``); loading and property access: ``jsbsim_aircraft``.
"""

from __future__ import annotations

import math

from controller.assumed.params import DEFAULT_AIRCRAFT
from fdm_bridge.errors import PlantError, PlantTrimError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.engines import set_each
from fdm_bridge.plants.faults import ElevatorTravel, jsbsim_writes, validate, value_in_force
from fdm_bridge.plants.flightgear import FlightGearStream, RealTimePacer
from fdm_bridge.plants.jsbsim_aircraft import FRAME_DT_S, JSBSimAircraft
from fdm_bridge.plants.jsbsim_state import JSBSimStateReads
from fdm_bridge.plants.jsbsim_trim import trim_aircraft
from fdm_bridge.plants.plant import CONTROL_DT_S, TrimInfo, frames_per_step
from fdm_bridge.plants.trim_store import plant_fingerprint
from fdm_bridge.plants.turbulence import LEVELS, turbulence_setting

TURB_TYPE_MILSPEC = 3  # FGWinds::ttMilspec


class JSBSimPlant(JSBSimStateReads):
    """A JSBSim aircraft behind the ``Plant`` interface.

    Parameters
    ----------
    aircraft : str
        Folder name under ``aircraft/`` holding its ``plant.toml`` (found through
        ``controller.assumed.params.aircraft_dir``, independent of the working directory and of
        how acfc is installed).
    dt_s : float
        Controller step; must be a whole number of JSBSim frames (1/120 s).

    Attributes
    ----------
    limits : ElevatorTravel
        The elevator travel (what a stuck elevator's value is checked against).

    Raises
    ------
    PlantConfigError
        When the aircraft, its ``plant.toml`` or what it names is missing or malformed.
    AircraftNotFoundError
        When an ``acfc`` aircraft's ``<name>.xml`` does not exist.
    PlantError
        When ``dt_s`` is not a whole number of frames.
    """

    def __init__(self, aircraft: str = DEFAULT_AIRCRAFT, dt_s: float = CONTROL_DT_S):
        self._aircraft = JSBSimAircraft(aircraft)
        try:
            self._frames = frames_per_step(dt_s, FRAME_DT_S)
        except ValueError as exc:
            raise PlantError(str(exc)) from None
        self.name = aircraft
        self.dt_s = self._frames * FRAME_DT_S
        self._config = self._aircraft.config
        self.limits = ElevatorTravel.of(self._config)
        self._teu_rad = math.radians(self._config.elevator.teu_per_command_deg)
        self._ted_rad = math.radians(self._config.elevator.ted_per_command_deg)
        self._faults: dict[str, float] = {}  # property -> value, re-applied on every trim
        self._in_force: dict[str, float] = {}  # kind -> value (failures_in_force)
        self._turbulence: tuple[str, int] | None = None  # (level, seed), switched on after every trim
        self._pacer: RealTimePacer | None = None  # holds a flight sent to FlightGear to the wall clock
        self._trimmed = False
        self._aircraft.load(self._faults)
        self._aircraft.check_definition()

    # --- property access -------------------------------------------------------------------
    def has_property(self, name: str) -> bool:
        """Whether the loaded aircraft defines the property ``name``."""
        return self._aircraft.has_property(name)

    def get_property(self, name: str) -> float:
        """Read a JSBSim property; raises UnknownPropertyError if it does not exist."""
        return self._aircraft.get_property(name)

    def set_property(self, name: str, value: float) -> None:
        """Write a JSBSim property (UnknownPropertyError if absent or read-only; ``JSBSimAircraft``'s)."""
        self._aircraft.set_property(name, value)

    def _set(self, prop: jp.JSBSimProperty, value: float) -> None:
        self._aircraft.set(prop, value)

    def _get(self, prop: jp.JSBSimProperty) -> float:
        return self._aircraft.get(prop)

    # --- trim -------------------------------------------------------------------------------
    def trim(self, V_fps: float, h_ft: float, gamma_rad: float = 0.0) -> TrimInfo:
        """Trim in steady straight flight (JSBSim full trim), engine governed, faults kept.

        Raises
        ------
        PlantTrimError
            When JSBSim's trim fails (beyond the power available, say) or ends past the stall;
            the plant stays usable (a fresh FDM is loaded on the next trim).
        """
        where = f"JSBSim trim at V = {V_fps:.2f} ft/s, h = {h_ft:.0f} ft, gamma = {math.degrees(gamma_rad):.2f} deg"
        if not all(map(math.isfinite, (V_fps, h_ft, gamma_rad))) or V_fps <= 0:
            raise PlantTrimError(f"{where}: needs finite values and V > 0")
        self._trimmed = False
        trim_aircraft(self._aircraft, where, V_fps, h_ft, gamma_rad, self._alpha_stall_rad(), self._faults)
        # hand the trim's pitch-trim over to the elevator command (same FCS sum)
        elevator_rad = self._get(jp.ELEVATOR_POS)
        self._set(jp.PITCH_TRIM_CMD, 0.0)
        self.set_property(self._config.elevator.command_property, self._elevator_norm(elevator_rad))
        if self._config.propeller.mode != "fixed_pitch":
            set_each(self._aircraft, jp.CONSTANT_SPEED.name, 1.0)
        if self._turbulence is not None:
            level, seed = LEVELS[self._turbulence[0]], self._turbulence[1]
            self._set(jp.RANDOM_SEED, seed)
            self._set(jp.TURB_TYPE, TURB_TYPE_MILSPEC)
            self._set(jp.TURB_W20, level.windspeed_20ft_fps)
            self._set(jp.TURB_SEVERITY, level.exceedance_index)
        info = TrimInfo(self.V_fps, self.h_ft, self.gamma_rad, self.alpha_rad, self.theta_rad,
                        self.get_property(self._config.throttle.property), elevator_rad)
        if info.alpha_rad > self._alpha_stall_rad() + 1e-6:
            raise PlantTrimError(f"{where}: needs alpha {math.degrees(info.alpha_rad):.1f} deg, past the stall")
        if self._aircraft.stream is not None:
            self._aircraft.fdm.enable_output()
            self._pacer = RealTimePacer()
        self._trimmed = True
        return info

    def trim_fingerprint(self) -> str:
        """What this plant's trims depend on but the condition (``fdm_bridge.plants.trim_store``)."""
        paths = self._aircraft.paths
        return plant_fingerprint(self._config.path.parent, paths.root_dir / paths.model, self._faults,
                                 self._alpha_stall_rad())

    def reinitialize(self) -> None:
        """Re-initialise JSBSim from its ``ic/`` properties (one frame at dt = 0, which sets the
        state derivatives ``accelerations/*`` without advancing time; engine and actuator
        states are kept). Used for linearisation by central differences.

        Raises
        ------
        PlantError
            When JSBSim's ``run_ic`` fails.
        """
        if not self._aircraft.run_ic():
            raise PlantError("JSBSim run_ic failed")

    # --- stepping -------------------------------------------------------------------------
    def _elevator_norm(self, elevator_rad: float) -> float:
        """The elevator command of a deflection: normalised by its side's full-command deflection."""
        return elevator_rad / (self._teu_rad if elevator_rad < 0.0 else self._ted_rad)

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
        nodes = self._nodes()
        nodes.set_throttle(min(max(throttle_norm, 0.0), 1.0))
        nodes.set_elevator(min(max(self._elevator_norm(elevator_rad), -1.0), 1.0))
        run, pacer = nodes.fdm.run, self._pacer
        for _ in range(self._frames):
            if not run():
                raise PlantError(f"JSBSim run() failed at t = {self.time_s:.3f} s")
            if pacer is not None:
                pacer.wait(self.time_s)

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

    def stream_to_flightgear(self, stream: FlightGearStream | None) -> None:
        """Send the flown frames to FlightGear through JSBSim's FlightGear output, in real
        time (``None``: stop). Takes effect at the next :meth:`trim`: each trim start loads a
        fresh FDM with the output added and held off, and the output is switched on once
        trimmed, so the trim's own iterations send nothing and the first packet is the first
        flown frame's; from there every frame waits for the wall clock (:class:`RealTimePacer`)
        so that FlightGear shows the flight at its own pace.
        """
        self._aircraft.stream = stream
        self._pacer = None

    # --- faults -----------------------------------------------------------------------------
    def apply_fault(self, kind: str, value: float | None = None) -> None:
        """Apply a failure of the fault catalogue; it acts from the next frame on.

        ``value`` is the scale, or an angle in deg for ``alpha_stall`` and ``elevator_stuck``
        (``None``: stuck at the current deflection). Faults persist across re-trims.
        """
        fk = validate(kind, value, self.limits)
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
        """The stall angle in force (``plant.toml``'s, moved by an ``alpha_stall`` fault)."""
        return math.radians(self._in_force.get("alpha_stall", self._config.alpha.stall_deg))

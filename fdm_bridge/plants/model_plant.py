"""The assumed model as a plant: ``controller.assumed.model.derivatives`` integrated with RK4.

Same interface as ``JSBSimPlant``. The controls are conditioned like the JSBSim FCS does:
throttle clipped to 0..1, elevator command clipped to its travel and reached at the
actuator's rate limit (the ramp is resolved inside the RK4 step). Altitude is integrated
with the state (``dh/dt = V sin gamma``). Failures change the parameters through
``ModelParams.with_faults`` (``FailureKind.model_changes``); a stuck elevator is held here.

Turbulence (:meth:`ModelPlant.set_turbulence`, ``fdm_bridge.plants.turbulence``): Dryden gusts
``u_g`` (horizontal, positive with the motion) and ``w_g`` (positive down), held over each
step, change the air-relative velocity: the integrated ``V, gamma`` are then the inertial
(ground-relative) speed and flight-path angle, and the aerodynamic forces and moment act at
the airspeed ``V_a`` and angle of attack ``alpha_a = theta - gamma_a`` of the air-relative
velocity. The forces are evaluated by ``controller.assumed.model.derivatives`` at the air-relative
state and turned from the air-path axes into the inertial path axes; gravity acts on the
inertial path. Like JSBSim's ``vt-fps`` and ``alpha-rad``, the plant reports the airspeed
and the air-relative angle of attack, and the inertial flight-path angle.
"""

from __future__ import annotations

import math

import numpy as np

from controller.assumed.integrate import rk4_step
from controller.assumed.model import altitude_rate_fps, derivatives
from controller.assumed.params import ModelParams, load_params
from controller.assumed.trim import trim as trim_model
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE, State
from fdm_bridge.errors import PlantError
from fdm_bridge.plants.faults import ElevatorTravel, stuck_elevator_rad, validate, value_in_force
from fdm_bridge.plants.plant import CONTROL_DT_S, TrimInfo
from fdm_bridge.plants.turbulence import LEVELS, DrydenGusts, turbulence_setting

_IH = N_STATE  # altitude appended to the state inside the integrator


class ModelPlant:
    """Assumed 3-DOF longitudinal model behind the ``Plant`` interface.

    Parameters
    ----------
    params : ModelParams, optional
        Aircraft parameters; default the shipped ``bonanza`` assumed model.
    dt_s : float
        Integration and control step (s).

    Attributes
    ----------
    limits : ElevatorTravel
        The elevator travel (what a stuck elevator's value is checked against), the model's.
    """

    def __init__(self, params: ModelParams | None = None, dt_s: float = CONTROL_DT_S):
        if not (math.isfinite(dt_s) and dt_s > 0):
            raise PlantError(f"dt_s must be a positive number, got {dt_s}")
        self.params = params if params is not None else load_params()
        self.dt_s = float(dt_s)
        self.limits = ElevatorTravel(self.params.elevator_min_rad, self.params.elevator_max_rad)
        self._y = None  # [V, gamma, q, theta, h]
        self._elevator_rad = 0.0
        self._stuck_rad: float | None = None
        self._in_force: dict[str, float] = {}  # kind -> value (failures_in_force)
        self._time_s = 0.0
        self._turbulence: tuple[str, int] | None = None
        self._gusts: DrydenGusts | None = None

    def trim(self, V_fps: float, h_ft: float, gamma_rad: float = 0.0) -> TrimInfo:
        """Trim the assumed model (``controller.assumed.trim.trim``, failures included) and reset time.

        Raises
        ------
        controller.errors.TrimError
            When no steady flight exists at the condition.
        """
        op = trim_model(V_fps, h_ft, self.params, gamma_rad)
        self._y = np.append(op.x0, h_ft)
        self._elevator_rad = float(op.u0[IELEVATOR])
        self._time_s = 0.0
        self._gusts = None if self._turbulence is None else DrydenGusts(
            LEVELS[self._turbulence[0]], float(V_fps), float(h_ft), self.dt_s, self._turbulence[1])
        return TrimInfo(float(V_fps), float(h_ft), float(gamma_rad), op.alpha_rad, float(op.x0[ITHETA]),
                        float(op.u0[ITHROTTLE]), self._elevator_rad)

    def set_turbulence(self, level: str, seed: int) -> None:
        """Fly in Dryden turbulence of ``level`` (``light``, ``moderate``, ``severe``) drawn with
        ``seed``, or in still air for ``"none"``. Takes effect at the next :meth:`trim` (the
        trim is in still air; the gusts start at the trim condition's scales).

        Raises
        ------
        PlantError
            For an unknown level.
        """
        self._turbulence = turbulence_setting(level, seed)

    def _air_relative(self, x) -> tuple[float, float]:
        """Airspeed (ft/s) and air-path angle (rad) of the inertial state ``x`` in the gusts now."""
        g = self._gusts
        horizontal = x[IV] * math.cos(x[IGAMMA]) - g.u_g_fps
        vertical = x[IV] * math.sin(x[IGAMMA]) + g.w_g_fps
        return math.hypot(horizontal, vertical), math.atan2(vertical, horizontal)

    def _rates(self, y, throttle, elevator_rad):
        u = np.empty(N_CONTROL)
        u[ITHROTTLE], u[IELEVATOR] = throttle, elevator_rad
        x = y[:N_STATE]
        if self._gusts is None:
            return np.append(derivatives(x, u, self.params, y[_IH]), altitude_rate_fps(x))
        V_a, gamma_a = self._air_relative(x)
        x_a = x.copy()
        x_a[IV], x_a[IGAMMA] = V_a, gamma_a
        rates_a = derivatives(x_a, u, self.params, y[_IH])
        g = self.params.g_fps2
        along = rates_a[IV] + g * math.sin(gamma_a)  # thrust + aerodynamic force / m, air-path axes
        normal = V_a * rates_a[IGAMMA] + g * math.cos(gamma_a)
        d = gamma_a - x[IGAMMA]
        rates = rates_a.copy()
        rates[IV] = along * math.cos(d) - normal * math.sin(d) - g * math.sin(x[IGAMMA])
        rates[IGAMMA] = (along * math.sin(d) + normal * math.cos(d) - g * math.cos(x[IGAMMA])) / x[IV]
        return np.append(rates, altitude_rate_fps(x))

    def _elevator_at(self, start_rad: float, target_rad: float, t_s: float) -> float:
        """Rate-limited elevator ``t_s`` into the step (the actuator ramps toward the target)."""
        limit = self.params.elevator_rate_radps * t_s
        return start_rad + min(max(target_rad - start_rad, -limit), limit)

    def step(self, throttle_norm: float, elevator_rad: float) -> None:
        """Hold the controls for ``dt_s`` and advance one RK4 step.

        Raises
        ------
        PlantError
            Before a trim or on non-finite commands.
        """
        if self._y is None:
            raise PlantError("step() before trim(): trim the plant first")
        if not (math.isfinite(throttle_norm) and math.isfinite(elevator_rad)):
            raise PlantError(f"non-finite command throttle={throttle_norm}, elevator={elevator_rad}")
        p, h = self.params, self.dt_s
        throttle = min(max(throttle_norm, 0.0), 1.0)
        if self._stuck_rad is not None:
            target = self._stuck_rad
            e0 = e_half = e1 = target
        else:
            target = min(max(elevator_rad, p.elevator_min_rad), p.elevator_max_rad)
            e0 = self._elevator_rad
            e_half, e1 = self._elevator_at(e0, target, 0.5 * h), self._elevator_at(e0, target, h)
        elevator_at_node = {0.0: e0, 0.5: e_half, 1.0: e1}
        self._y = rk4_step(lambda y, c: self._rates(y, throttle, elevator_at_node[c]), self._y, h)
        self._elevator_rad = e1
        self._time_s += h
        if self._gusts is not None:
            self._gusts.advance()

    def apply_fault(self, kind: str, value: float | None = None) -> None:
        """Apply a failure of the fault catalogue from the next step on.

        ``value``: the scale, or an angle in deg for ``alpha_stall`` and ``elevator_stuck``
        (``None``: stuck at the current deflection). A failure with a model parameter sets
        it; the stuck elevator, which has none, is held by the plant.
        """
        fk = validate(kind, value, self.params)
        changes = fk.model_changes(value)
        if changes:
            self.params = self.params.with_faults(**changes)
        else:
            self._stuck_rad = stuck_elevator_rad(value, self._elevator_rad)
        self._in_force[kind] = value_in_force(fk, value, self._elevator_rad)

    def failures_in_force(self) -> dict[str, float]:
        """``{kind: value}`` of the failures applied so far (the last value of each kind)."""
        return dict(self._in_force)

    @property
    def V_fps(self) -> float:
        """True airspeed (ft/s), relative to the air (gusts included)."""
        if self._gusts is None:
            return float(self._y[IV])
        return self._air_relative(self._y)[0]

    @property
    def gamma_rad(self) -> float:
        """Flight-path angle (rad)."""
        return float(self._y[IGAMMA])

    @property
    def q_radps(self) -> float:
        """Pitch rate (rad/s)."""
        return float(self._y[IQ])

    @property
    def theta_rad(self) -> float:
        """Pitch attitude (rad)."""
        return float(self._y[ITHETA])

    @property
    def alpha_rad(self) -> float:
        """Angle of attack ``theta - gamma_a`` (rad), ``gamma_a`` the air-path angle."""
        return float(self._y[ITHETA]) - self.air_path_angle_rad

    @property
    def air_path_angle_rad(self) -> float:
        """Flight path relative to the air ``gamma_a`` (rad): ``gamma`` in still air."""
        if self._gusts is None:
            return float(self._y[IGAMMA])
        return self._air_relative(self._y)[1]

    @property
    def inertial_speed_fps(self) -> float:
        """Speed over the ground (ft/s): the state's inertial speed (the airspeed in still air)."""
        return float(self._y[IV])

    @property
    def h_ft(self) -> float:
        """Altitude (ft)."""
        return float(self._y[_IH])

    @property
    def time_s(self) -> float:
        """Time since the trim (s)."""
        return self._time_s

    @property
    def elevator_rad(self) -> float:
        """Actual (rate-limited) elevator deflection (rad, TED +)."""
        return self._elevator_rad

    def state(self) -> State:
        """The controller's state ``[V, gamma, q, theta]`` (airspeed, inertial flight-path angle)."""
        return State(self.V_fps, self.gamma_rad, self.q_radps, self.theta_rad)

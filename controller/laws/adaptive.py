"""The adaptive laws: the PINN adapted online by DHP (thesis ch. 5), with the assumed model
fixed (``adaptive``) or re-estimated from the flown data (``adaptive-id``, beyond the thesis)."""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import IGAMMA, ITHETA, ITHROTTLE, IV, IY_GAMMA, IY_V
from controller.design.phase import Design
from controller.design.schedule import MatrixSchedule
from controller.laws.pi import PILaw, control_limits, pinn_law
from controller.laws.setpoint import TrimSetPoint
from controller.laws.stuck_elevator import StuckElevatorMode
from controller.networks.pinn import initialise_networks
from controller.online.air_data import GustMeter, airspeed_in_still_air
from controller.online.dhp import DHP_MATRICES, DHPAdapter, DHPConfig
from controller.online.engine_response import ENGINE_DIRECTIONS
from controller.online.identification import (
    ID_OFFSETS,
    ID_PARAMETERS,
    IdentificationConfig,
    ParameterEstimator,
    applied_control,
)
from controller.online.model_supervisor import ModelSupervisor, SupervisorConfig
from controller.online.prediction import AssumedModelPrediction


class AdaptiveLaw(PILaw):
    """The adaptive critic: the PINN with its networks adapted online by DHP every step
    (thesis ch. 5; ``controller.online.dhp``). The integral states stay in the law, so it is type 1
    whatever the adaptation does.

    Parameters
    ----------
    design : Design
    dt_s : float
    config : DHPConfig
        Learning rates and bounds.
    """

    def __init__(self, design: Design, dt_s: float, config: DHPConfig = DHPConfig()):
        self.networks = initialise_networks(design)
        super().__init__("adaptive", TrimSetPoint(design.params), self.networks.action_parts, *control_limits(design, dt_s))
        self.adapter = DHPAdapter(
            self.networks,
            AssumedModelPrediction(design.params, dt_s),
            MatrixSchedule(design, DHP_MATRICES),
            1.0 if design.config.lqr.time == "discrete" else dt_s,
            config,
            u_limits=(self.u_min, self.u_max),
        )

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """Adapt the networks on the flown state (one DHP step), then apply the PI law with
        the adapted action network's output (the adapter's last evaluation of it)."""
        u_tilde = self.adapter.step(x, self.xi, xc, uc, yc, h_ft, a)
        return self._apply(x, x - xc, yc, uc, a, u_tilde)

    def diagnostics(self) -> dict[str, float]:
        """The DHP step's learning diagnostics (``controller.online.dhp.DHPAdapter.diagnostics``)."""
        return dict(self.adapter.diagnostics)


#: Largest change of a normalised parameter of the model in use before the set point and
#: prediction are rebuilt.
MODEL_UPDATE_THRESHOLD = 0.005


class AdaptiveIdLaw(AdaptiveLaw):
    """The adaptive critic with a model learned online (beyond the thesis).

    Every step, the learned model's failure multipliers and rate offsets are re-estimated from
    the flown data and the controls the plant applied (``controller.online.identification``);
    a supervisor (``controller.online.model_supervisor``) weighs the learned model against
    the nominal one by their recent prediction errors, and turns back to the nominal while
    the law works the controls far harder than the PINN, flown in the shadow on the same
    states, would, or holds the throttle on a stop the wrong way where the PINN does not
    (but while the throttle flies a stuck elevator's flight path); the model in use (nominal plus that
    weight times the learned change) gives both the set point (its trim at the command: the
    learned trim shift reaches the command state generator) and DHP's predictions and
    transition matrices. The networks adapt as in ``adaptive``.

    A stuck elevator (the measured deflection still while the law wants another one:
    ``controller.online.stuck_surface``) has its command held at the surface's deflection,
    and the throttle flies the flight path alone (``controller.laws.stuck_elevator``, designed
    on the model in use at the detection) wherever the held elevator has an equilibrium at
    the command; elsewhere the adaptive critic keeps the throttle.

    The loop reports the plant's elevator deflection, angle of attack, inertial speed and
    flight path relative to the air before each step (:meth:`observe_sensors`); without them
    the commanded elevator is taken as applied and the air as still.
    """

    def __init__(self, design: Design, dt_s: float, config: DHPConfig = DHPConfig(),
                 identification: IdentificationConfig = IdentificationConfig(),
                 supervision: SupervisorConfig = SupervisorConfig()):
        super().__init__(design, dt_s, config)
        self.name = "adaptive-id"
        self._identification, self._supervision = identification, supervision
        self._nominal = design.params
        self._design = design
        self._reference = pinn_law(design, dt_s)  # flown in the shadow: the supervisor's activity test
        self._travel = self.u_max - self.u_min
        self._start()

    def _start(self) -> None:
        self.estimator = ParameterEstimator(self._nominal, self.dt_s, self._identification)
        self.supervisor = ModelSupervisor(self.dt_s, self._supervision)
        self._previous = None  # (x, h, u commanded, elevator measured, gust angle, wind, air path's turn)
        self._elevator_rad = self._alpha_rad = self._inertial_speed_fps = self._air_path_rad = None
        self._gusts = GustMeter(self._identification.noise[0], self.dt_s, self._identification.noise_time_s)
        self._changes = (np.zeros(2), np.zeros(2))  # the last normalised control changes: law, reference
        # the last throttles' stops (law, reference), V - V_cmd and the energy rate error
        self._throttle_held = (0, 0, 0.0, 0.0)
        self._u_reference = None
        self._model_z = np.zeros_like(self.estimator.model_z)
        self._stuck = StuckElevatorMode(self.dt_s, self.u_min, self.u_max)

    def reset(self) -> None:
        super().reset()
        self._reference.reset()
        self._start()
        self._use()

    def observe_sensors(self, elevator_rad: float, alpha_rad: float, inertial_speed_fps: float | None = None,
                        air_path_angle_rad: float | None = None) -> None:
        """What the plant measures now beyond the state, before this step's :meth:`step` (the
        loop calls it): the elevator's deflection, the (aerodynamic) angle of attack, the speed
        over the ground and the flight path relative to the air (``controller.online.air_data``;
        None: the airspeed, and ``theta - alpha``)."""
        self._elevator_rad = float(elevator_rad)
        self._alpha_rad = float(alpha_rad)
        self._inertial_speed_fps = None if inertial_speed_fps is None else float(inertial_speed_fps)
        self._air_path_rad = None if air_path_angle_rad is None else float(air_path_angle_rad)

    def _use(self) -> None:
        """Rebuild the set point and the prediction from the model in use."""
        w = self.supervisor.weight
        params = self.estimator.params(w)
        self.set_point = TrimSetPoint(params, fallback=self.set_point)
        self.adapter.prediction = AssumedModelPrediction(params, self.dt_s)
        self._model_z = w * self.estimator.model_z

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        gust_alpha_rad = 0.0 if self._alpha_rad is None else self._alpha_rad - (x[ITHETA] - x[IGAMMA])
        wind_fps = 0.0 if self._inertial_speed_fps is None else x[IV] - self._inertial_speed_fps
        turn_rad = gust_alpha_rad if self._air_path_rad is None else x[IGAMMA] - self._air_path_rad
        if self._previous is not None:
            x_prev, h_prev, u_prev, elevator_prev, gust_prev, wind_prev, turn_prev = self._previous
            gust_step = 0.5 * (gust_prev + gust_alpha_rad)
            x_still = x.copy()
            x_still[IV] = airspeed_in_still_air(x[IV], wind_fps - wind_prev, 0.5 * (turn_prev + turn_rad),
                                                x_prev[IGAMMA], x[IGAMMA], self.dt_s, self._nominal.g_fps2)
            self.estimator.update(x_prev, applied_control(u_prev, elevator_prev),
                                  applied_control(u_prev, self._elevator_rad), h_prev, x_still, gust_step,
                                  self._gusts.update(wind_fps - wind_prev))
            if self.supervisor.step(self.estimator.innovation, self.estimator.innovation_nominal, *self._changes,
                                    self.estimator.noise_level, self.estimator.locked, self._throttle_held):
                self.estimator.restart()
            in_use = self.supervisor.weight * self.estimator.model_z
            if np.abs(in_use - self._model_z).max() > MODEL_UPDATE_THRESHOLD:
                self._use()
            self._stuck.observe(elevator_prev, self._elevator_rad, self._alpha_rad)
        u = super().step(t_s, x, h_ft, yc)
        u_reference = self._reference.step(t_s, x, h_ft, yc)
        if self._previous is not None:
            self._changes = ((u - self._previous[2]) / self._travel, (u_reference - self._u_reference) / self._travel)
        self._throttle_held = ((0, 0, 0.0, 0.0) if self._stuck.loop is not None  # the throttle flies the path
                               else (self._throttle_stop(u), self._throttle_stop(u_reference), float(x[IV] - yc[IY_V]),
                                     self._energy_rate_error(x, yc)))
        self._previous = (x, h_ft, u, self._elevator_rad, gust_alpha_rad, wind_fps, turn_rad)
        self._u_reference = u_reference
        return u

    def _energy_rate_error(self, x, yc) -> float:
        """The specific energy rate over the speed less the command's, ``gamma - gamma_cmd + dV/dt / g``
        (rad; the speed command's own rate neglected), with dV/dt from the last step's airspeeds."""
        V_rate = 0.0 if self._previous is None else (x[IV] - self._previous[0][IV]) / self.dt_s
        return float(x[IGAMMA] - yc[IY_GAMMA] + V_rate / self._nominal.g_fps2)

    def _throttle_stop(self, u) -> int:
        """+1 with the throttle of ``u`` on its upper stop, -1 on its lower, 0 between."""
        throttle = u[ITHROTTLE]
        return int(throttle >= self.u_max[ITHROTTLE]) - int(throttle <= self.u_min[ITHROTTLE])

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """The adaptive critic's control, or the throttle-only loop's while the elevator is
        stuck (``controller.laws.stuck_elevator.StuckElevatorMode``, on the model in use)."""
        return self._stuck.control(
            lambda: super(AdaptiveIdLaw, self)._control(x, h_ft, yc, xc, uc, a),
            lambda: self.estimator.params(self.supervisor.weight), self._design, x, h_ft, float(yc[IY_GAMMA]),
            self._elevator_rad, float(self._previous[2][ITHROTTLE]) if self._previous is not None else 0.0)

    def diagnostics(self) -> dict[str, float]:
        out = super().diagnostics()
        e, s = self.estimator, self.supervisor
        estimates = (*e.theta.tolist(), *e.offsets.tolist(), *e.engine_fractions.tolist())
        out.update(zip(ESTIMATE_COLUMNS, estimates))
        out.update(id_residual_sigma=e.residual_sigma, id_update_used=float(e.used), id_noise_level=e.noise_level,
                   id_gust_level=self._gusts.level,
                   id_weight=s.weight, id_error_learned=s.error_learned, id_error_nominal=s.error_nominal,
                   id_decision=float(s.decision), id_restarts=float(s.restarts),
                   id_changes=float(e.changes), id_too_active=float(s.too_active), id_wrong_way=float(s.wrong_way),
                   id_elevator_stuck=float(self._stuck.stuck),
                   id_throttle_only=float(self._stuck.loop is not None))
        return out


#: The units in the offsets' log column names.
OFFSET_UNITS = ("_fps2", "_radps", "_radps2")
#: The log columns of the estimate: the multipliers, the offsets (with their units) and the
#: engine fractions, in the estimator's order.
ESTIMATE_COLUMNS = (*(f"id_{name}" for name in ID_PARAMETERS),
                    *(f"id_{name}{unit}" for name, unit in zip(ID_OFFSETS, OFFSET_UNITS)),
                    *(f"id_engine_fraction_{d}" for d in ENGINE_DIRECTIONS))

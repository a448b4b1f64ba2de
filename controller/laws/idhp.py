"""The ``idhp`` law: incremental dual heuristic programming (Zhou, van Kampen and Chu 2018;
the TU Delft line flown on the Cessna Citation by Heyer, Kroezen and van Kampen 2020) on the
PINN (beyond the thesis).

The PI law of the PINN (``controller.laws.pi``: the same command shaping, set point,
integral states, saturation and conditional integration), whose action and critic networks
start from the PINN's algebraic initialisation and are updated every step by the DHP step
of ``controller.online.dhp`` (thesis eqs 120, 138-142, as IDHP updates its actor and
critic), with the prediction and its Jacobians taken from an incremental model identified online
(``controller.online.incremental_model``) instead of the assumed model. With both networks'
learning rates 0 the law is the PINN exactly, but for the stuck-elevator mode below.

The model is identified, and the prediction anchored, on still-air increments
(:meth:`IDHPLaw._still_air_increment`): the airspeed's increment less the longitudinal gust's
change and the along-path share of the normal force the vertical gust turns
(``controller.online.air_data``, as ``adaptive-id`` cleans its speed row), with the vertical
gust's angle ``gamma - gamma_air`` a measured input of the model (:func:`gust_column`). Measured
on JSBSim (c310, induced drag x2.05 at 0.55 s, light turbulence): with the raw increments the
normalised a-priori error was 1-9 against 0.002 in still air, ``G`` swung between the bounds
of its box and the actor hardly moved (cost 0.99 x the PINN's; 0.45 x in still air).

A stuck elevator is flown as ``adaptive-id`` flies it (``controller.laws.stuck_elevator``'s
``StuckElevatorMode``, on the assumed model): detected from the deflection the plant measures
(:meth:`IDHPLaw.observe_sensors`), the throttle then flies the flight path alone where the held
elevator has an equilibrium at the command.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.trim import trim
from controller.assumed.vectors import (
    CONTROL_FIELDS, IGAMMA, ITHETA, ITHROTTLE, IV, IY_GAMMA, N_OUTPUT, N_STATE, OUTPUT_STATE_INDEX,
    STATE_FIELDS,
)
from controller.design.phase import Design
from controller.design.schedule import MatrixSchedule
from controller.laws.pi import PILaw, control_limits
from controller.laws.stuck_elevator import StuckElevatorMode
from controller.laws.trim_map import TrimMapSetPoint
from controller.networks.pinn import initialise_networks
from controller.online.air_data import GustMeter, airspeed_in_still_air
from controller.online.dhp import DHP_MATRICES, DHPAdapter
from controller.online.idhp import IDHPConfig, IncrementalPrediction
from controller.online.incremental_model import IncrementalModel
from controller.online.prediction import AssumedModelPrediction


def prior_jacobians(design: Design, V_fps: float, h_ft: float, dt_s: float):
    """``(F0, G0)``: the assumed model's exact discrete Jacobians (``controller.online.prediction``)
    at its level trim at (V, h), the prior of the incremental model."""
    op = trim(V_fps, h_ft, design.params)
    _, _, Phi, Gam = AssumedModelPrediction(design.params, dt_s).step_with_jacobians(
        op.x0, np.zeros(N_OUTPUT), op.u0, op.x0[list(OUTPUT_STATE_INDEX)], h_ft)
    return Phi[:N_STATE, :N_STATE], Gam[:N_STATE]


def gust_column(F0) -> np.ndarray:
    """The prior effect of a step's vertical-gust increment on the state's increment: the pitch
    attitude's column of ``F0`` less its own integration (the assumed model's ``theta`` enters
    its forces and moment through ``alpha = theta - gamma`` alone, as the gust's angle does)."""
    column = np.array(F0, float)[:, ITHETA]
    column[ITHETA] -= 1.0
    return column


class IDHPLaw(PILaw):
    """The PINN adapted online through an incremental model identified online (module docstring).

    Parameters
    ----------
    design : Design
    V_fps, h_ft : float
        Initial condition: where the incremental model's prior is taken.
    dt_s : float
    config : IDHPConfig
    """

    def __init__(self, design: Design, V_fps: float, h_ft: float, dt_s: float, config: IDHPConfig = IDHPConfig()):
        self.networks = initialise_networks(design)
        super().__init__("idhp", TrimMapSetPoint(design.params), self.networks.action_parts,
                         *control_limits(design, dt_s))
        self.config = config
        F0, G0 = prior_jacobians(design, V_fps, h_ft, dt_s)
        self._prior = (F0, G0, config, dt_s, gust_column(F0))
        self.model = IncrementalModel(*self._prior)
        self.prediction = IncrementalPrediction(self.model, dt_s)
        self.adapter = DHPAdapter(
            self.networks, self.prediction, MatrixSchedule(design, DHP_MATRICES),
            1.0 if design.config.lqr.time == "discrete" else dt_s, config.dhp_config(),
            u_limits=(self.u_min, self.u_max), learns=(config.learns("action"), config.learns("critic")))
        self._learns = config.learns("action") or config.learns("critic")
        self._design = design
        self._start()

    def _start(self) -> None:
        # (still-air increment into the step, x, u, the step's mean vertical gust) of the last two steps
        self._history: list[tuple[np.ndarray, np.ndarray, np.ndarray, float]] = []
        self._stuck = StuckElevatorMode(self.dt_s, self.u_min, self.u_max)
        self._elevator_rad = self._elevator_before_rad = self._alpha_rad = None
        self._inertial_speed_fps = self._air_path_rad = None
        self._air = (0.0, 0.0)  # (wind, turn) at the last step (:meth:`_air_motion`)
        self._increment = None  # the still-air increment into this step
        self._gust_step_rad = 0.0  # the vertical gust over the step into this one (its ends' mean)
        self._gusts = GustMeter(self.config.noise[0], self.dt_s, self.config.noise_time_s)

    def reset(self) -> None:
        super().reset()
        self.model = IncrementalModel(*self._prior)
        self.prediction.model = self.model
        self._start()

    def observe_sensors(self, elevator_rad: float, alpha_rad: float, inertial_speed_fps: float | None = None,
                        air_path_angle_rad: float | None = None) -> None:
        """What the plant measures before this step's :meth:`step` (the loop calls it): the
        elevator's deflection and the angle of attack, for the stuck-elevator mode; the speed
        over the ground and the air path, for the still-air increments (None: still air)."""
        self._elevator_before_rad, self._elevator_rad = self._elevator_rad, float(elevator_rad)
        self._alpha_rad = float(alpha_rad)
        self._inertial_speed_fps = None if inertial_speed_fps is None else float(inertial_speed_fps)
        self._air_path_rad = None if air_path_angle_rad is None else float(air_path_angle_rad)

    def _air_motion(self, x) -> tuple[float, float]:
        """``(wind, turn)``: the airspeed less the speed over the ground (ft/s) and the flight path
        less the air path (rad), the gusts' longitudinal speed and vertical angle; 0 without
        the inertial and air data."""
        wind_fps = 0.0 if self._inertial_speed_fps is None else float(x[IV] - self._inertial_speed_fps)
        turn_rad = 0.0 if self._air_path_rad is None else float(x[IGAMMA] - self._air_path_rad)
        return wind_fps, turn_rad

    def _still_air_increment(self, x, x_prev, air_prev, air) -> np.ndarray:
        """``x - x_prev`` had the air not moved over the step: the airspeed's increment less the
        longitudinal gust's change and the along-path share of the normal force that the
        vertical gust turns (``controller.online.air_data.airspeed_in_still_air``)."""
        increment = x - x_prev
        increment[IV] = airspeed_in_still_air(x[IV], air[0] - air_prev[0], 0.5 * (air_prev[1] + air[1]), x_prev[IGAMMA],
                                              x[IGAMMA], self.dt_s, self._design.params.g_fps2) - x_prev[IV]
        return increment

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        """Identify (one step of the estimator on the last still-air increment), then the PI law
        with one DHP step through the incremental model."""
        x = np.asarray(x, float)
        air = self._air_motion(x)
        if self._history:
            air_prev = self._air
            self._increment = self._still_air_increment(x, self._history[-1][1], air_prev, air)
            self._gust_step_rad = 0.5 * (air_prev[1] + air[1])
            self._gusts.update(air[0] - air_prev[0])
        self._air = air
        if len(self._history) == 2:
            (_, _, u_pp, _), (dx_p, _, u_p, gust_p) = self._history
            self.model.update(dx_p, u_p - u_pp, self._increment, np.array([self._gust_step_rad - gust_p]),
                              self._gusts.level)
        self._stuck.observe(self._elevator_before_rad, self._elevator_rad, self._alpha_rad)
        u = super().step(t_s, x, h_ft, yc)
        self._history = (self._history + [(self._increment, x, u.copy(), self._gust_step_rad)])[-2:]
        return u

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """The incremental DHP control, or the throttle-only loop's while the elevator is stuck
        (module docstring)."""
        throttle_before = float(self._history[-1][2][ITHROTTLE]) if self._history else float(uc[ITHROTTLE])
        return self._stuck.control(lambda: self._learning_control(x, h_ft, yc, xc, uc, a), lambda: self._design.params,
                                   self._design, x, h_ft, float(yc[IY_GAMMA]), self._elevator_rad, throttle_before)

    def _learning_control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """One DHP step through the incremental model (anchored at the previous sample; at the
        first step, at the trimmed start: the state and the set point's control), then the
        saturated PI law with the updated actor's output. Without learning: the PINN."""
        if not self._learns:
            return super()._control(x, h_ft, yc, xc, uc, a)
        # anchored where the last step's still-air increment leads to x (x - x(k-1) in still air)
        self.prediction.anchor(*((x - self._increment, self._history[-1][2]) if self._history else (x, uc)))
        u_tilde = self.adapter.step(x, self.xi, xc, uc, yc, h_ft, a)
        return self._apply(x, x - xc, yc, uc, a, u_tilde)

    def diagnostics(self) -> dict[str, float]:
        """The DHP step's diagnostics, the model's residual (normalised a-priori error), the trace
        of its speed row's covariance and the identified control effectiveness ``G``
        (``idhp_G_<state>_<control>``)."""
        out = dict(self.adapter.diagnostics) if self._learns else {}  # floats already (DHPAdapter.diagnostics)
        out["idhp_elevator_stuck"] = float(self._stuck.stuck)
        out["idhp_throttle_only"] = float(self._stuck.loop is not None)
        out["idhp_rls_residual"] = self.model.residual
        out["idhp_cov_trace"] = self.model.speed_covariance_trace
        out.update(zip(G_COLUMNS, self.model.G.ravel().tolist()))
        return out


#: The log columns of the identified control effectiveness, ``idhp_G_<state>_<control>`` in
#: ``G``'s row-major order.
G_COLUMNS = tuple(f"idhp_G_{s}_{c}" for s in STATE_FIELDS for c in CONTROL_FIELDS)

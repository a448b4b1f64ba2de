"""The adaptive laws: the PINN adapted online by DHP (thesis ch. 5), with the assumed model
fixed (``adaptive``) or re-estimated from the flown data (``adaptive-id``, beyond the thesis)."""

from __future__ import annotations

import numpy as np

from controller.assumed.params import ModelParams
from controller.design.phase import Design
from controller.design.schedule import MatrixSchedule
from controller.laws.pi import PILaw, control_limits
from controller.laws.setpoint import TrimSetPoint
from controller.networks.pinn import initialise_networks
from controller.online.dhp import DHP_MATRICES, DHPAdapter, DHPConfig
from controller.online.identification import ID_PARAMETERS, IdentificationConfig, ParameterEstimator, elevator_rate_ok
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


#: Largest change of an estimated multiplier before the set point and prediction are rebuilt.
MODEL_UPDATE_THRESHOLD = 0.005


class AdaptiveIdLaw(AdaptiveLaw):
    """The adaptive critic with a model learned online (beyond the thesis).

    Every step, the failure multipliers of the assumed model are re-estimated from the
    flown data (``controller.online.identification``); the estimated model gives both the set point
    (its trim at the command: the learned trim shift reaches the command state generator)
    and DHP's predictions and transition matrices. The networks adapt as in ``adaptive``.
    """

    def __init__(self, design: Design, dt_s: float, config: DHPConfig = DHPConfig(),
                 identification: IdentificationConfig = IdentificationConfig()):
        super().__init__(design, dt_s, config)
        self.name = "adaptive-id"
        self.estimator = ParameterEstimator(design.params, dt_s, identification)
        self._identification = identification
        self._nominal = design.params
        self._previous = None  # (x, u, h, u before)
        self._model_theta = self.estimator.theta.copy()

    def reset(self) -> None:
        super().reset()
        self.estimator = ParameterEstimator(self._nominal, self.dt_s, self._identification)
        self._previous = None
        self._use(self.estimator.params())

    def _use(self, params: ModelParams) -> None:
        self.set_point = TrimSetPoint(params, fallback=self.set_point)
        self.adapter.prediction = AssumedModelPrediction(params, self.dt_s)
        self._model_theta = self.estimator.theta.copy()

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        if self._previous is not None:
            x_prev, u_prev, h_prev, u_before = self._previous
            inside = bool(np.all(u_prev > self.u_min) and np.all(u_prev < self.u_max))
            usable = inside and elevator_rate_ok(u_prev, u_before, self._nominal, self.dt_s)
            self.estimator.update(x_prev, u_prev, h_prev, x, usable)
            if np.max(np.abs(self.estimator.theta - self._model_theta)) > MODEL_UPDATE_THRESHOLD:
                self._use(self.estimator.params())
        u = super().step(t_s, x, h_ft, yc)
        u_before = self._previous[1] if self._previous is not None else u
        self._previous = (x, u, h_ft, u_before)
        return u

    def diagnostics(self) -> dict[str, float]:
        out = super().diagnostics()
        out.update({f"id_{name}": float(v) for name, v in zip(ID_PARAMETERS, self.estimator.theta)})
        out["id_residual_sigma"] = self.estimator.residual_sigma
        out["id_update_used"] = float(self.estimator.used)
        return out

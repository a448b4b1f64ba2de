"""Online identification of the assumed model's failure parameters (for ``adaptive-id``).

Choice: estimate the assumed model's own parameters, the multipliers of the fault catalogue
that it marks identifiable (``controller.assumed.failures``), ``theta = [elevator_effectiveness,
thrust_scale, cm_alpha_scale, cm_q_scale, cdk_scale]`` (1 when unfailed), rather than an incremental model by recursive least
squares (Zhou, van Kampen and Chu 2018). Reasons: five physically meaningful numbers
instead of 24 matrix entries, so a few seconds of ordinary flight determine them; a model
that stays a flight-mechanics model, whose trim at the command (the set point) and whose
RK4 prediction (DHP) follow from the estimate directly, so the learned trim shift reaches
the command state generator; and estimates that can be checked against the failure the
scenario injected.

Method: recursive Gauss-Newton (an extended Kalman filter for constant parameters). At
each step the one-step RK4 prediction of the flown state from the previous state and the
applied control, with the current estimate, is compared with the state flown; the
residual of ``[V, gamma, q]``, scaled by ``noise``, is regressed on its sensitivities to
``theta`` (one model evaluation per parameter, Euler over the step). What makes
identification fail in practice, and what is done about it:

* too little excitation: forgetting is applied only in steps that carry information
  (``sum of squared sensitivities >= excitation``), so an unexcited estimate keeps its
  value and its covariance instead of drifting and winding up;
* covariance wind-up: the covariance is bounded above by the prior (its eigenvalues are
  clipped to ``prior_std^2``);
* outliers: a step whose normalised residual exceeds ``outlier_sigma`` (chi-square on the
  three rows) is not used;
* actuator saturation and rate limits: a step whose elevator command moved faster than the
  actuator can follow, or whose control sat on a limit, is not used (the deflection or the
  power applied is not the one the model would compute from the command: rate limit, and
  on JSBSim the engine's manifold-pressure lag when the throttle is slammed to a stop);
* weakly determined combinations (thrust against induced drag in level flight, Cm_alpha
  against elevator power in a trim): every step also carries a weak pseudo-measurement of
  the nominal value (``prior_pull_std``), so a direction the data do not determine drifts
  back to nominal instead of wandering to a bound; where the data speak, they outweigh it
  by orders of magnitude;
* bounds: each multiplier stays in ``[lower, upper]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.assumed.failures import FAILURES
from controller.assumed.integrate import rk4_step
from controller.assumed.model import derivatives_at, flight_factors
from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, IV

#: The multipliers estimated: those the fault catalogue marks identifiable, in its order.
ID_PARAMETERS = tuple(f.model_parameter for f in FAILURES.values() if f.identifiable)
_ROWS = [IV, IGAMMA, IQ]


@dataclass(frozen=True)
class IdentificationConfig:
    """Settings of the estimator (module docstring).

    Attributes
    ----------
    forgetting : float
        Forgetting factor per informative step (0.99 at 20 Hz: a memory of ~5 s).
    prior_std : float
        Initial and largest standard deviation of each multiplier.
    noise : tuple of float
        Residual scale of ``[V (ft/s), gamma (rad), q (rad/s)]`` per step: model mismatch
        and unmodelled motion, not sensor noise (the states are measured exactly).
    excitation : float
        Least sum of squared scaled sensitivities for a step to count as informative.
    outlier_sigma : float
        Normalised residual beyond which a step is rejected.
    lower, upper : float
        Bounds of every multiplier.
    prior_pull_std : float
        Standard deviation of the per-step pseudo-measurement of the nominal value.
    """

    forgetting: float = 0.99
    prior_std: float = 0.3
    noise: tuple = (2e-3, 2e-5, 2e-4)
    excitation: float = 1e-2
    outlier_sigma: float = 30.0
    lower: float = 0.1
    upper: float = 2.0
    prior_pull_std: float = 0.5


class ParameterEstimator:
    """Recursive estimate of ``theta`` (module docstring)."""

    def __init__(self, nominal: ModelParams, dt_s: float, config: IdentificationConfig = IdentificationConfig()):
        self.nominal = nominal
        self.dt_s = dt_s
        self.config = config
        n = len(ID_PARAMETERS)
        self.theta = np.array([getattr(nominal.failures, name) for name in ID_PARAMETERS], dtype=float)
        self.theta_nominal = self.theta.copy()
        self.P = np.eye(n) * config.prior_std**2
        self._noise = np.asarray(config.noise, float)
        self.residual_sigma = 0.0
        self.used = False

    def params(self) -> ModelParams:
        """The assumed model with the current estimate."""
        return self.nominal.with_faults(**dict(zip(ID_PARAMETERS, map(float, self.theta))))

    def _predict(self, p: ModelParams, x, u, h_ft):
        f = flight_factors(h_ft, p)
        return rk4_step(lambda y, _c: derivatives_at(y, u, p, f), x, self.dt_s)

    def update(self, x_prev, u_prev, h_ft: float, x_now, usable: bool) -> None:
        """One estimation step from the previous state and applied control to the state now."""
        p = self.params()
        residual = (np.asarray(x_now, float) - self._predict(p, np.asarray(x_prev, float), u_prev, h_ft))[_ROWS]
        r = residual / self._noise
        f = flight_factors(h_ft, p)
        base = derivatives_at(x_prev, u_prev, p, f)[_ROWS]
        H = np.empty((len(_ROWS), len(ID_PARAMETERS)))
        for j, name in enumerate(ID_PARAMETERS):
            delta = 1e-4
            shifted = p.with_faults(**{name: float(self.theta[j] + delta)})
            H[:, j] = (derivatives_at(x_prev, u_prev, shifted, f)[_ROWS] - base) * self.dt_s / delta
        H = H / self._noise[:, None]
        # the pseudo-measurements of the nominal values (module docstring)
        n = len(ID_PARAMETERS)
        H = np.vstack([H, np.eye(n) / self.config.prior_pull_std])
        r = np.concatenate([r, (self.theta_nominal - self.theta) / self.config.prior_pull_std])
        S = H @ self.P @ H.T + np.eye(len(r))
        m = len(_ROWS)
        self.residual_sigma = float(np.sqrt(r[:m] @ np.linalg.solve(S[:m, :m], r[:m]) / m))
        self.used = bool(usable and self.residual_sigma <= self.config.outlier_sigma)
        if not self.used:
            return
        K = self.P @ H.T @ np.linalg.inv(S)
        self.theta = np.clip(self.theta + K @ r, self.config.lower, self.config.upper)
        P = self.P - K @ H @ self.P
        if np.sum(H[:m] ** 2) >= self.config.excitation:
            P = P / self.config.forgetting
        w, v = np.linalg.eigh(0.5 * (P + P.T))
        self.P = (v * np.clip(w, 1e-12, self.config.prior_std**2)) @ v.T


def elevator_rate_ok(u_prev, u_before, p: ModelParams, dt_s: float) -> bool:
    """Whether the elevator command moved no faster than the actuator can follow."""
    return abs(u_prev[IELEVATOR] - u_before[IELEVATOR]) <= p.elevator_rate_radps * dt_s

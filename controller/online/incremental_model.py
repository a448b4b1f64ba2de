"""The incremental model of the ``idhp`` law and its online estimate (Zhou, van Kampen and Chu,
"Incremental model based online dual heuristic programming for nonlinear adaptive control",
Control Engineering Practice, 2018: the model; the estimator is this project's).

A smooth plant sampled fast enough obeys, to first order about the previous sample,

    dx(k+1) = x(k+1) - x(k) ~ F dx(k) + G du(k) + D dd(k),

``dx(k) = x(k) - x(k-1)``, ``du(k) = u(k) - u(k-1)``, with ``F = df/dx``, ``G = df/du`` and ``D``
the effect of measured disturbances ``d`` (the law's: the vertical gust's angle; none by
default). Each output row ``r`` of ``Theta = [F G D]'`` is estimated, in units normalised by
:data:`INCREMENT_SCALE`, as

    argmin  sum_i lam^(k-i) w_r,i (y_r,i - phi_i' t)^2  +  sum_j (t_j - t0_j)^2 / s0_j^2,

``phi = [dx(k); du(k); dd(k)]``, ``y = dx(k+1)``: exponentially forgotten data (``forgetting``
``lam``) against a prior that is never forgotten. Zhou et al. forget the prior with the data
(plain recursive least squares); measured here on JSBSim that lets a closed loop's weakly
excited directions and the gusts drive the estimate (``G`` from one bound of its box to the
other within seconds in light turbulence, README "Incremental DHP").

* **Prior** ``t0``: the assumed model's exact discrete Jacobians at the initial trim
  (``controller.laws.idhp``), with a spread ``s0 = prior_std |t0 - I|`` per entry (a fraction
  of its magnitude in the increment dynamics ``F - I ~ A dt``, ``G ~ B dt``). Where the data do
  not excite an entry it stays at its prior: no covariance wind-up, no drift.
* **Weights** ``w_r = 1 / (noise_r^2 level_r)``: ``noise`` is each row's still-air residual
  scale per step, ``level_r`` (>= 1) the residual's variance about its recent mean in those
  units (``controller.online.residual_noise``: gusts scatter the residual, a failure shifts its
  mean), the flight-path, pitch-rate and attitude rows floored at the measured gust level
  (``controller.online.air_data.GustMeter``). A gust's pitching that the assumed model has no
  term for (JSBSim's rotary gust, the lift the gust angle leaves) so informs little, while the
  speed row, cleaned of the gust by the law, carries thrust and drag.
* **Box**: every entry stays within ``model_bound`` times its prior magnitude of its prior
  (sign kept; an entry the prior has at 0 stays 0).

The estimate is the exact solution of that problem, then clipped to the box (tested against numpy's least squares),
one small linear solve per row and step.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import N_CONTROL, N_STATE, STATE_SCALE
from controller.compiled import compiled
from controller.online.residual_noise import ResidualNoise

#: Scale of the per-step increments regressed on: ``[dV_fps, dgamma_rad, dq_radps, dtheta_rad,
#: dthrottle, delevator_rad]``, a typical deviation (``STATE_SCALE``; throttle 0.1, elevator
#: 0.02 rad) over one second.
INCREMENT_SCALE = np.concatenate([STATE_SCALE, [0.1, 0.02]]) * 0.05
#: Scale of a measured disturbance's increment (the vertical gust's angle, rad: as the pitch attitude's).
DISTURBANCE_SCALE = float(STATE_SCALE[3] * 0.05)
#: The rows the gust level floors: the flight path, the pitch rate and the attitude.
FLOORED_ROWS = np.array([False, True, True, True])
#: A held entry's prior information relative to the largest free one's (an entry the prior has at 0).
HELD_INFORMATION = 1e6


class IncrementalModel:
    """The estimate of ``dx(k+1) ~ F dx(k) + G du(k) + D dd(k)`` (module docstring).

    Parameters
    ----------
    F0 : ndarray (4, 4)
    G0 : ndarray (4, 2)
        Prior: the assumed model's discrete Jacobians at the initial trim.
    config : IDHPConfig
        Its ``forgetting``, ``prior_std``, ``model_bound``, ``noise``, ``noise_time_s`` and
        ``noise_mean_time_s`` (``controller.online.idhp``).
    dt_s : float
        The step.
    D0 : ndarray (4, n), optional
        Prior effect of the measured disturbances' increments (none by default).
    """

    def __init__(self, F0, G0, config, dt_s: float, D0=None):
        self.config = config
        D0 = np.zeros((N_STATE, 0)) if D0 is None else np.asarray(D0, float).reshape(N_STATE, -1)
        n_in = N_STATE + N_CONTROL + D0.shape[1]
        theta = np.hstack([np.asarray(F0, float), np.asarray(G0, float), D0]).T  # (n_in, 4) physical
        self._s_in = np.concatenate([INCREMENT_SCALE, np.full(D0.shape[1], DISTURBANCE_SCALE)])
        self._s_out = INCREMENT_SCALE[:N_STATE]
        self.theta_n = theta * self._s_in[:, None] / self._s_out[None, :]  # normalised parameters
        self.theta0_n = self.theta_n.copy()
        magnitude = np.abs(self.theta0_n - np.vstack([np.eye(N_STATE), np.zeros((n_in - N_STATE, N_STATE))]))
        reach = config.model_bound * magnitude
        self._lo, self._hi = self.theta0_n - reach, self.theta0_n + reach
        held = magnitude == 0.0
        info = 1.0 / (config.prior_std * np.where(held, 1.0, magnitude)) ** 2
        info[held] = HELD_INFORMATION * info[~held].max(initial=1.0)
        self._prior_information = info.T.copy()  # (4, n_in): per output row, per parameter
        self._information = np.zeros((N_STATE, n_in, n_in))  # the data's, per output row
        self._moment = np.zeros((N_STATE, n_in))
        self._still_air_noise = np.asarray(config.noise, float) / self._s_out  # the rows' residual scale, normalised
        self.noise = ResidualNoise(N_STATE, dt_s, config.noise_mean_time_s, config.noise_time_s, FLOORED_ROWS)
        self.residual = 0.0  # |a-priori error| of the last update, normalised
        self.speed_covariance_trace = float(np.sum(1.0 / self._prior_information[0]))  # the speed row's, now
        self.updates = 0
        self._no_disturbance = np.zeros(D0.shape[1])
        self._physical_of = (None, None)  # (theta_n, its physical parameters): F and G read them several times a step

    @property
    def F(self) -> np.ndarray:
        """Estimated ``F`` (4x4)."""
        return self._physical()[:N_STATE].T

    @property
    def G(self) -> np.ndarray:
        """Estimated ``G`` (4x2)."""
        return self._physical()[N_STATE:N_STATE + N_CONTROL].T

    @property
    def D(self) -> np.ndarray:
        """Estimated effect of the measured disturbances' increments (4 x their number)."""
        return self._physical()[N_STATE + N_CONTROL:].T

    def covariance(self, row: int) -> np.ndarray:
        """The posterior covariance of one output row's normalised parameters (the box aside)."""
        return np.linalg.inv(self._information[row] + np.diag(self._prior_information[row]))

    def _physical(self) -> np.ndarray:
        """``[F G D]'`` in physical units (read-only), computed once per estimate: :meth:`update`
        replaces ``theta_n``, never changes it in place."""
        if self._physical_of[0] is not self.theta_n:
            physical = self.theta_n * self._s_out[None, :] / self._s_in[:, None]
            physical.setflags(write=False)
            self._physical_of = (self.theta_n, physical)
        return self._physical_of[1]

    def update(self, dx, du, dx_next, dd=None, gust_level: float = 0.0) -> None:
        """One step on the regressor ``[dx(k); du(k); dd(k)]`` and the observed ``dx(k+1)``
        (``dd``: the measured disturbances' increments, none by default; ``gust_level``: the
        measured turbulence level, 0 in still air), each row weighted by its noise level."""
        dd = self._no_disturbance if dd is None else dd
        phi = np.concatenate([np.asarray(dx, float), np.asarray(du, float), np.asarray(dd, float)]) / self._s_in
        y = np.asarray(dx_next, float) / self._s_out
        e = y - phi @ self.theta_n
        self.noise.update(e / self._still_air_noise)
        weight = 1.0 / (self._still_air_noise ** 2 * self.noise.floored(gust_level))
        self.theta_n, self.speed_covariance_trace = weighted_step(
            self._information, self._moment, self._prior_information, self.theta0_n, phi, y, weight,
            self.config.forgetting, self._lo, self._hi)
        self.residual = float(np.sqrt(e @ e))
        self.updates += 1


@compiled
def weighted_step(information, moment, prior_information, theta0, phi, y, weight, lam, lo, hi):
    """Each output row's data information and moment forgotten by ``lam`` and given the row's
    weighted sample (in place); returns the estimate (module docstring): per row ``r`` the
    solution of ``(information_r + diag(prior_r)) t = moment_r + prior_r * theta0[:, r]``,
    clipped to ``[lo, hi]``; and the trace of the first row's (the speed's) posterior
    covariance, ``(information_0 + diag(prior_0))^-1`` (the law logs it)."""
    n = phi.shape[0]
    theta = np.empty_like(theta0)
    trace = 0.0
    for r in range(information.shape[0]):
        for i in range(n):
            moment[r, i] = lam * moment[r, i] + weight[r] * phi[i] * y[r]
            for j in range(n):
                information[r, i, j] = lam * information[r, i, j] + weight[r] * phi[i] * phi[j]
        a = information[r].copy()
        b = moment[r].copy()
        for i in range(n):
            a[i, i] += prior_information[r, i]
            b[i] += prior_information[r, i] * theta0[i, r]
        t = np.linalg.solve(a, b)
        for i in range(n):
            theta[i, r] = _clip(t[i], lo[i, r], hi[i, r])
        if r == 0:
            trace = np.trace(np.linalg.inv(a))
    return theta, trace


@compiled
def _clip(x: float, lo: float, hi: float) -> float:
    """numpy's ``clip`` of one float: NaN kept, a value equal to a bound gives the bound."""
    if x != x:
        return x
    above = x if x > lo else lo
    return above if above < hi else hi

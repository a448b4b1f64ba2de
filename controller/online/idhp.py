"""Incremental model of incremental dual heuristic programming (IDHP; Zhou, van Kampen and
Chu, "Incremental model based online dual heuristic programming for nonlinear adaptive
control", Control Engineering Practice, 2018: its incremental model and the model's online
identification; equation numbers of that paper are not cited, the text was not at hand).

A smooth plant ``x(k+1) = f(x(k), u(k))`` sampled fast enough obeys, to first order about
the previous sample (Zhou et al.'s first-order expansion),

    dx(k+1) = x(k+1) - x(k) ~ F dx(k) + G du(k),    dx(k) = x(k) - x(k-1), du(k) = u(k) - u(k-1),

with ``F = df/dx`` and ``G = df/du`` (exact for a linear plant). ``F`` and ``G`` are estimated
online by recursive least squares with exponential forgetting (as there): regressor
``phi = [dx(k); du(k)]``, parameters ``Theta = [F G]'``,

    e = dx(k+1)' - phi' Theta,   k = P phi / (lam + phi' P phi),
    Theta <- Theta + k e,        P <- (P - k phi' P) / lam.

Beyond the paper: (1) the estimate starts from the assumed model's exact discrete Jacobians
at the initial trim (``controller.online.prediction``), not from zeros, with ``P(0)`` the
prior's confidence; (2) RLS runs on increments normalised by ``INCREMENT_SCALE``, so one
``P(0)`` serves states of different units; (3) without excitation the forgetting would grow
``P`` without bound (wind-up: the next excitation then throws the estimate anywhere), so the
trace of ``P`` is capped at ``covariance_max`` (a covariance bound; the estimate itself is
never reset); (4) every entry of ``[F - I, G]`` (the increment dynamics: ``F - I ~ A dt``,
``G ~ B dt``) stays within ``model_bound`` times its prior magnitude of its prior (default
0.5: between half and 1.5 times the prior, sign kept; an entry the prior has at 0 stays 0),
a projection that keeps unmeasured disturbances (gusts, correlated with the regressors) from
driving the estimate where no failure of the physics could (a failure scales derivatives:
effectiveness, thrust, stiffness, damping). The result is the regularised, exponentially weighted least-squares solution
``argmin sum_i lam^(k-i) |e_i|^2 + lam^k |Theta - Theta0|^2_(P0^-1)`` while the cap is
inactive (tested against numpy's least squares).

:class:`IncrementalPrediction` is the one-step prediction of the augmented state the DHP
step needs (``controller.online.dhp``), built on that model, with ``Phi = F`` and
``Gam = G`` as the state rows of its Jacobians (as in Zhou et al.: the actor and the
critic are updated through the identified ``F`` and ``G``, not through a model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from controller.assumed.vectors import N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, STATE_SCALE, output_matrix
from controller.compiled import compiled
from controller.online.dhp import DHPConfig
from controller.online.prediction import INCREMENTAL, kernel_model

#: Scale of the per-step increments the RLS regresses on: ``[dV_fps, dgamma_rad, dq_radps,
#: dtheta_rad, dthrottle, delevator_rad]``, a typical deviation (``STATE_SCALE``; throttle
#: 0.1, elevator 0.02 rad) over one second; only the ratios between them and ``P(0)`` matter.
INCREMENT_SCALE = np.concatenate([STATE_SCALE, [0.1, 0.02]]) * 0.05


#: The least forgetting factor: RLS weighs the sample j steps old by ``lam^j``, a memory of
#: ``1 / (1 - lam)`` samples, and a least-squares estimate of each output's 6 parameters
#: (``[dx; du]``) needs at least 6 of them; below, ``P / lam`` grows without a bound the data
#: can hold (``forgetting = 1e-300`` overflowed it in the 10th step, a flight stopped at 0.5 s).
MIN_FORGETTING = 1.0 - 1.0 / (N_STATE + N_CONTROL)


@dataclass(frozen=True)
class IDHPConfig:
    """Settings of the ``idhp`` law (scenario file ``[law.idhp]``).

    Attributes
    ----------
    forgetting : float
        RLS forgetting factor ``lam`` (:data:`MIN_FORGETTING` <= lam <= 1; memory ~ 1 / (1 - lam) steps).
    covariance_init : float
        ``P(0) = covariance_init I`` (normalised units): the confidence in the prior.
    covariance_max : float
        Cap on ``trace P`` (anti-wind-up); at least ``covariance_init`` times the number of
        parameters per output (6).
    model_bound : float
        Largest relative change of an entry of ``[F - I, G]`` from its prior (> 0). Measured
        on JSBSim (README, "Incremental DHP"): with 1 a thrust loss from t = 0 drove the one-step throttle
        effectiveness (smaller than the static one: the engine and propeller lag) to 0, and
        the actor stopped using the throttle (1.47 x the PINN's cost); 0.5 keeps it at half.
    action_step_init, action_step_min, action_step_max, critic_step_init, critic_step_min, critic_step_max, bound,
    newton_iterations, target_tolerance
        The actor's and critic's Rprop steps and bound (``controller.online.dhp.DHPConfig``).
        A network whose three steps are 0 is not updated; with both at 0 the law is the PINN.
    """

    forgetting: float = 0.995
    covariance_init: float = 1.0
    covariance_max: float = 100.0
    model_bound: float = 0.5
    action_step_init: float = 1e-3
    action_step_min: float = 1e-6
    action_step_max: float = 1e-2
    critic_step_init: float = 1e-3
    critic_step_min: float = 1e-6
    critic_step_max: float = 1e-2
    bound: float = 0.3
    newton_iterations: int = 4
    target_tolerance: float = 1e-6

    def __post_init__(self):
        if not MIN_FORGETTING <= self.forgetting <= 1.0:
            raise ValueError(f"IDHPConfig: need {MIN_FORGETTING:.4g} <= forgetting <= 1 (a memory of at least the "
                             f"{N_STATE + N_CONTROL} parameters each output's RLS estimates), got {self.forgetting!r}")
        if not (self.covariance_init > 0 and self.covariance_max >= 6 * self.covariance_init):
            raise ValueError("IDHPConfig: need covariance_init > 0 and covariance_max >= 6 covariance_init")
        if not self.model_bound > 0:
            raise ValueError("IDHPConfig: need model_bound > 0")
        for name in ("action", "critic"):
            lo, init, hi = (getattr(self, f"{name}_step_{k}") for k in ("min", "init", "max"))
            if (lo, init, hi) != (0.0, 0.0, 0.0) and not 0 < lo <= init <= hi:
                raise ValueError(f"IDHPConfig: need 0 < {name}_step_min <= {name}_step_init <= {name}_step_max "
                                 f"(or all three 0: {name} not updated)")
        self.dhp_config()  # the learning settings' own rules

    def learns(self, network: str) -> bool:
        """Whether the ``"action"`` or ``"critic"`` network is updated."""
        return getattr(self, f"{network}_step_max") > 0.0

    def dhp_config(self) -> DHPConfig:
        """The DHP step's settings (a frozen network's steps replaced by any valid ones)."""
        names = {f.name for f in fields(DHPConfig)}
        values = {k: getattr(self, k) for k in names}
        for network in ("action", "critic"):
            if not self.learns(network):
                values.update({f"{network}_step_{k}": 1e-6 for k in ("min", "init", "max")})
        return DHPConfig(**values)


class IncrementalModel:
    """RLS estimate of the incremental model ``dx(k+1) ~ F dx(k) + G du(k)`` (module docstring).

    Parameters
    ----------
    F0 : ndarray (4, 4)
    G0 : ndarray (4, 2)
        Prior: the assumed model's discrete Jacobians at the initial trim.
    config : IDHPConfig
    """

    def __init__(self, F0, G0, config: IDHPConfig = IDHPConfig()):
        self.config = config
        theta = np.hstack([np.asarray(F0, float), np.asarray(G0, float)]).T  # (6, 4) physical
        self._s_in, self._s_out = INCREMENT_SCALE, INCREMENT_SCALE[:N_STATE]
        self.theta_n = theta * self._s_in[:, None] / self._s_out[None, :]  # normalised parameters
        self.theta0_n = self.theta_n.copy()
        identity = np.vstack([np.eye(N_STATE), np.zeros((N_CONTROL, N_STATE))])
        reach = config.model_bound * np.abs(self.theta0_n - identity)
        self._lo, self._hi = self.theta0_n - reach, self.theta0_n + reach
        self.P = config.covariance_init * np.eye(N_STATE + N_CONTROL)
        self.residual = 0.0  # |a-priori error| of the last update, normalised
        self.updates = 0
        self._physical_of = (None, None)  # (theta_n, its physical parameters): F and G read them several times a step

    @property
    def F(self) -> np.ndarray:
        """Estimated ``F`` (4x4)."""
        return self._physical()[:N_STATE].T

    @property
    def G(self) -> np.ndarray:
        """Estimated ``G`` (4x2)."""
        return self._physical()[N_STATE:].T

    def _physical(self) -> np.ndarray:
        """``[F G]'`` in physical units (read-only), computed once per estimate: :meth:`update`
        replaces ``theta_n``, never changes it in place."""
        if self._physical_of[0] is not self.theta_n:
            physical = self.theta_n * self._s_out[None, :] / self._s_in[:, None]
            physical.setflags(write=False)
            self._physical_of = (self.theta_n, physical)
        return self._physical_of[1]

    def update(self, dx, du, dx_next) -> None:
        """One RLS step (module docstring) on the regressor ``[dx(k); du(k)]`` and the
        observed ``dx(k+1)``; then the covariance cap and the projection on the model bound."""
        self.theta_n, P, self.residual = rls_step(
            self.theta_n, self.P, *(np.asarray(v, float) for v in (dx, du, dx_next)), self._s_in, self._s_out,
            self.config.forgetting, self._lo, self._hi)
        trace = float(np.trace(P))  # numpy's, whose order of summation a compiled loop need not keep
        if trace > self.config.covariance_max:
            P *= self.config.covariance_max / trace
        self.P = P
        self.updates += 1


@compiled
def rls_step(theta_n, P, dx, du, dx_next, s_in, s_out, lam, lo, hi):
    """The RLS step of :meth:`IncrementalModel.update` before the covariance cap, in one call:
    ``(Theta clipped to [lo, hi], the symmetrised P, |e|)``. The same values as numpy's
    ``phi = np.concatenate([dx, du]) / s_in``, ``e = dx_next / s_out - phi @ Theta``,
    ``Pphi = P @ phi``, ``gain = Pphi / (lam + phi @ Pphi)``, ``np.clip(Theta + np.outer(gain,
    e), lo, hi)``, ``P' = (P - np.outer(gain, Pphi)) / lam``, ``0.5 (P' + P'.T)`` and
    ``sqrt(e @ e)`` (numba's products call the same BLAS routines)."""
    phi = np.concatenate((dx, du)) / s_in
    e = dx_next / s_out - np.dot(phi, theta_n)
    Pphi = np.dot(P, phi)
    gain = Pphi / (lam + np.dot(phi, Pphi))
    theta = theta_n + np.outer(gain, e)
    for r in range(theta.shape[0]):
        for c in range(theta.shape[1]):
            theta[r, c] = _clip(theta[r, c], lo[r, c], hi[r, c])
    P_next = (P - np.outer(gain, Pphi)) / lam
    return theta, 0.5 * (P_next + P_next.T), math.sqrt(np.dot(e, e))


@compiled
def _clip(x: float, lo: float, hi: float) -> float:
    """numpy's ``clip`` of one float: NaN kept, a value equal to a bound gives the bound."""
    if x != x:
        return x
    above = x if x > lo else lo
    return above if above < hi else hi


class IncrementalPrediction:
    """One-step prediction of ``xa = [x, xi]`` from the incremental model (the interface of
    ``controller.online.prediction.AssumedModelPrediction``).

    ``x(k+1) = x(k) + F (x(k) - x(k-1)) + G (u - u(k-1))`` (the incremental model), with ``x(k-1)``
    and ``u(k-1)`` set by :meth:`anchor`; the integral ``xi(k+1) = xi + dt (H (x(k) + x(k+1)) / 2
    - yc)`` (trapezoidal, the law's own state). Jacobians: ``Phi = [[F, 0], [dt/2 H (I + F), I]]``,
    ``Gam = [G; dt/2 H G]``.
    """

    def __init__(self, model: IncrementalModel, dt_s: float):
        self.model = model
        self.dt_s = dt_s
        self._H = output_matrix()
        self._x_prev = self._u_prev = None

    def anchor(self, x_prev, u_prev) -> None:
        """The previous sample's state and applied control."""
        self._x_prev, self._u_prev = np.asarray(x_prev, float), np.asarray(u_prev, float)

    def step(self, x, xi, u, yc, h_ft: float):
        """Predicted ``(x(k+1), xi(k+1))`` for the absolute state, integral and control."""
        m = self.model
        x = np.asarray(x, float)
        xn = x + m.F @ (x - self._x_prev) + m.G @ (np.asarray(u, float) - self._u_prev)
        xin = np.asarray(xi, float) + self.dt_s * (self._H @ (0.5 * (x + xn)) - np.asarray(yc, float))
        return xn, xin

    def kernel_model(self, h_ft: float) -> tuple:
        """This prediction for the compiled DHP step (``controller.online.prediction.kernel_model``)."""
        m = self.model
        return kernel_model(INCREMENTAL, factors=(self.dt_s,), A=m.F, B=m.G, x_prev=self._x_prev, u_prev=self._u_prev,
                            H=self._H)

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        """Prediction and its Jacobians ``Phi`` (6x6) and ``Gam`` (6x2) (class docstring)."""
        xn, xin = self.step(x, xi, u, yc, h_ft)
        F, G, half = self.model.F, self.model.G, 0.5 * self.dt_s
        Phi, Gam = np.zeros((N_AUGMENTED, N_AUGMENTED)), np.zeros((N_AUGMENTED, N_CONTROL))
        Phi[:N_STATE, :N_STATE] = F
        Phi[N_STATE:, :N_STATE] = half * self._H @ (np.eye(N_STATE) + F)
        Phi[N_STATE:, N_STATE:] = np.eye(N_OUTPUT)
        Gam[:N_STATE] = G
        Gam[N_STATE:] = half * self._H @ G
        return xn, xin, Phi, Gam

"""One-step prediction of the augmented state for the online phase (method.md section 7).

``xa(k+1) = fD(xa(k), u~(k))``: one RK4 step over ``dt`` of the assumed model with the
control and the command held, integrating the output-error integral with it
(``dxi/dt = y - yc``), so that in the linear limit ``fD`` is the zero-order-hold model the
discrete design was solved for. Its Jacobians ``Phi = dfD/dxa`` and ``Gam = dfD/du~`` are the
exact derivatives of the RK4 map, by complex-step differentiation through its four stages
(one batched model evaluation per stage; exact to rounding, no step-size error).
"""

from __future__ import annotations

import numpy as np

from .model import derivatives_at, flight_factors
from .params import ModelParams
from .vectors import N_AUGMENTED, N_CONTROL, N_STATE, OUTPUT_STATE_INDEX

_COMPLEX_STEP = 1e-30


class AssumedModelPrediction:
    """RK4 prediction of ``[x, xi]`` with the assumed model (command and control held)."""

    def __init__(self, params: ModelParams, dt_s: float):
        self.params = params
        self.dt_s = dt_s
        n, m = N_AUGMENTED, N_CONTROL
        # perturbation directions of [x, xi, u] for the complex step: identity, plus a nominal column
        self._dirs = np.hstack([np.eye(n + m), np.zeros((n + m, 1))])
        self._control_dirs = self._dirs[:, n:]  # the two control directions and the nominal

    def _rates(self, z, u, yc, factors):
        x = z[:N_STATE]
        xdot = derivatives_at(x, u, self.params, factors)
        xi_dot = x[list(OUTPUT_STATE_INDEX)] - (yc[:, None] if z.ndim == 2 else yc)
        return np.concatenate([xdot, xi_dot], axis=0)

    def _rk4(self, z, u, yc, h_ft):
        dt = self.dt_s
        f = flight_factors(h_ft, self.params)
        k1 = self._rates(z, u, yc, f)
        k2 = self._rates(z + 0.5 * dt * k1, u, yc, f)
        k3 = self._rates(z + 0.5 * dt * k2, u, yc, f)
        k4 = self._rates(z + dt * k3, u, yc, f)
        return z + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def step(self, x, xi, u, yc, h_ft: float):
        """Predicted ``(x(k+1), xi(k+1))`` for the absolute state, integral and control."""
        z = self._rk4(np.concatenate([x, xi]), np.asarray(u, float), np.asarray(yc, float), h_ft)
        return z[:N_STATE], z[N_STATE:]

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        """Prediction and its exact Jacobians ``Phi`` (6x6) and ``Gam`` (6x2).

        Deviations from a held set point have the same Jacobians as the absolute variables.
        """
        n = N_AUGMENTED
        base = np.concatenate([x, xi, u])
        cols = base[:, None] + 1j * _COMPLEX_STEP * self._dirs
        z_next = self._rk4(cols[:n], cols[n:], np.asarray(yc, float), h_ft)
        jac = z_next[:, :-1].imag / _COMPLEX_STEP
        nominal = z_next[:, -1].real
        return nominal[:N_STATE], nominal[N_STATE:], jac[:, :n], jac[:, n:]


    def step_with_control_jacobian(self, x, xi, u, yc, h_ft: float):
        """Prediction and ``Gam`` only (3 columns instead of 9), at any control: what the
        full eq 138 needs (the tests' fsolve reference of the action target)."""
        n = N_AUGMENTED
        cols = np.concatenate([x, xi, u])[:, None] + 1j * _COMPLEX_STEP * self._control_dirs
        z_next = self._rk4(cols[:n], cols[n:], np.asarray(yc, float), h_ft)
        nominal = z_next[:, -1].real
        return nominal[:N_STATE], nominal[N_STATE:], z_next[:, :-1].imag / _COMPLEX_STEP


class LinearPrediction:
    """``xa(k+1) = Phi xa + Gam u~`` of a discrete design (for the fixed-point test and as a
    reference); ``x`` and ``u`` are then deviations from the set point."""

    def __init__(self, Phi, Gam):
        self.Phi, self.Gam = np.asarray(Phi), np.asarray(Gam)

    def step(self, x, xi, u, yc, h_ft: float):
        z = self.Phi @ np.concatenate([x, xi]) + self.Gam @ np.asarray(u, float)
        return z[:N_STATE], z[N_STATE:]

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        xn, xin = self.step(x, xi, u, yc, h_ft)
        return xn, xin, self.Phi, self.Gam



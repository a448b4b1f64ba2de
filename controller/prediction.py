"""One-step prediction of the augmented state for the online phase (method.md section 7).

``xa(k+1) = fD(xa(k), u~(k))``: one RK4 step over ``dt`` of the assumed model with the
control and the command held, integrating the output-error integral with it
(``dxi/dt = y - yc``), so that in the linear limit ``fD`` is the zero-order-hold model the
discrete design was solved for. Its Jacobians ``Phi = dfD/dxa`` and ``Gam = dfD/du~`` are the
exact derivatives of the RK4 map: the chain rule through its four stages with the model's
analytic Jacobians (``controller.model.derivatives_and_jacobian``), no step-size error.
"""

from __future__ import annotations

import numpy as np

from .model import flight_factors, rates, rates_and_jacobian
from .params import ModelParams
from .vectors import N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, OUTPUT_STATE_INDEX, output_matrix


class AssumedModelPrediction:
    """RK4 prediction of ``[x, xi]`` with the assumed model (command and control held)."""

    def __init__(self, params: ModelParams, dt_s: float):
        self.params = params
        self.dt_s = dt_s
        self._out = list(OUTPUT_STATE_INDEX)
        self._H = output_matrix()
        self._E = np.eye(N_STATE, N_STATE + N_CONTROL)  # dx/d[x, u] at the start of the step
        self._factors = (None, None)  # (h_ft, flight_factors) of the last altitude
        self._full = np.zeros((N_AUGMENTED, N_AUGMENTED + N_CONTROL))  # [Phi Gam]; dxi/dxi = I below
        self._full[N_STATE:, N_STATE:N_AUGMENTED] = np.eye(N_OUTPUT)

    def _flight_factors(self, h_ft: float):
        if self._factors[0] != h_ft:
            self._factors = (h_ft, flight_factors(h_ft, self.params))
        return self._factors[1]

    def step(self, x, xi, u, yc, h_ft: float):
        """Predicted ``(x(k+1), xi(k+1))`` for the absolute state, integral and control."""
        return self._rk4(x, xi, u, yc, h_ft, False)[:2]

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        """Prediction and its exact Jacobians ``Phi`` (6x6) and ``Gam`` (6x2).

        The model's state ``x`` does not depend on the integral, so the chain rule runs over
        ``w = [x, u]``. With ``J_i = [A_i B_i]`` the model's Jacobian at stage ``i`` and
        ``x_i = x + c_i dt k_(i-1)``, the stage rates have ``dk_1/dw = J_1`` and
        ``dk_i/dw = J_i + c_i dt A_i dk_(i-1)/dw``; the integral's row follows from
        ``sum_i w_i dx_i/dw = 6 E + dt (dk_1 + dk_2 + dk_3)/dw`` (``c_i w_i = 1`` for
        ``i = 2, 3, 4``), and ``dxi(k+1)/dxi = I``. Deviations from a held set point have the
        same Jacobians as the absolute variables.
        """
        return self._rk4(x, xi, u, yc, h_ft, True)

    def _rk4(self, x, xi, u, yc, h_ft: float, with_jacobians: bool):
        dt, p, f = self.dt_s, self.params, self._flight_factors(h_ft)
        x0 = [float(v) for v in x]
        u = [float(v) for v in u]
        stage_x, k_sum, out_sum = x0, [0.0] * N_STATE, [0.0] * N_STATE
        dks, frac = [], 0.0
        for weight, next_frac in _RK4_STAGES:
            if with_jacobians:
                k, jac = rates_and_jacobian(stage_x, u, p, f)
                dks.append(jac + (frac * dt) * (jac[:, :N_STATE] @ dks[-1]) if dks else jac)
            else:
                k = rates(stage_x, u, p, f)
            k_sum = [s + weight * v for s, v in zip(k_sum, k)]
            out_sum = [s + weight * v for s, v in zip(out_sum, stage_x)]
            stage_x, frac = [a + next_frac * dt * v for a, v in zip(x0, k)], next_frac
        x_next = np.array([a + dt / 6.0 * v for a, v in zip(x0, k_sum)])
        y_mean = np.array(out_sum)[self._out] / 6.0  # RK4's average of the outputs over the step
        xi_next = np.asarray(xi, float) + dt * (y_mean - np.asarray(yc, float))
        if not with_jacobians:
            return x_next, xi_next
        dk1, dk2, dk3, dk4 = dks
        dx_next = self._E + (dt / 6.0) * (dk1 + 2.0 * (dk2 + dk3) + dk4)
        dxi_next = dt * self._H @ (self._E + (dt / 6.0) * (dk1 + dk2 + dk3))
        full = self._full  # columns [x, xi, u]
        full[:N_STATE, :N_STATE], full[:N_STATE, N_AUGMENTED:] = dx_next[:, :N_STATE], dx_next[:, N_STATE:]
        full[N_STATE:, :N_STATE], full[N_STATE:, N_AUGMENTED:] = dxi_next[:, :N_STATE], dxi_next[:, N_STATE:]
        full = full.copy()
        return x_next, xi_next, full[:, :N_AUGMENTED], full[:, N_AUGMENTED:]


#: RK4's stages: (weight of the stage's rate, fraction of the step to the next stage).
_RK4_STAGES = ((1.0, 0.5), (2.0, 0.5), (2.0, 1.0), (1.0, 0.0))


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

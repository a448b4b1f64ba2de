"""One-step prediction of the augmented state for the online phase (method.md section 7).

``xa(k+1) = fD(xa(k), u~(k))``: one RK4 step over ``dt`` of the assumed model with the
control and the command held, integrating the output-error integral with it
(``dxi/dt = y - yc``), so that in the linear limit ``fD`` is the zero-order-hold model the
discrete design was solved for. Its Jacobians ``Phi = dfD/dxa`` and ``Gam = dfD/du~`` are the
exact derivatives of the RK4 map: the chain rule through its four stages with the model's
analytic Jacobians (``controller.assumed.model.model_kernel``), no step-size error; compiled, since
the online phase predicts several times per control step.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.integrate import RK4_NODES, RK4_WEIGHTS
from controller.assumed.model import flight_factors, model_kernel, packed_params
from controller.assumed.params import ModelParams
from controller.assumed.vectors import N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, OUTPUT_STATE_INDEX
from controller.compiled import compiled


#: The kinds of one-step prediction the compiled DHP step knows (``controller.online.dhp_kernel``).
ASSUMED_MODEL, INCREMENTAL, LINEAR = 0, 1, 2
_NONE_1D, _NONE_2D, _NONE_PARAMS = np.zeros(0), np.zeros((0, 0)), np.zeros(0)
_NONE_PARAMS.setflags(write=False)  # the type of packed_params' vector


def kernel_model(kind: int, params=_NONE_PARAMS, factors=_NONE_1D, A=_NONE_2D, B=_NONE_2D, x_prev=_NONE_1D,
                 u_prev=_NONE_1D, H=_NONE_2D) -> tuple:
    """A prediction as the compiled DHP step reads it (``controller.online.dhp_kernel.predict``):
    ``(kind, params, factors, A, B, x_prev, u_prev, H)``, the entries a kind does not use empty
    (one type for every kind, so the step is compiled once)."""
    return (kind, params, np.asarray(factors, float), *(np.ascontiguousarray(m, dtype=float) for m in (A, B)),
            *(np.asarray(v, float) for v in (x_prev, u_prev)), np.ascontiguousarray(H, dtype=float))


class AssumedModelPrediction:
    """RK4 prediction of ``[x, xi]`` with the assumed model (command and control held)."""

    def __init__(self, params: ModelParams, dt_s: float):
        self.params = params
        self.dt_s = dt_s
        self._packed = packed_params(params)
        self._factors = (None, None)  # (h_ft, flight_factors) of the last altitude
        self._kernel_model = kernel_model(ASSUMED_MODEL, self._packed)  # its empty entries, converted once

    def _flight_factors(self, h_ft: float):
        if self._factors[0] != h_ft:
            self._factors = (h_ft, flight_factors(h_ft, self.params))
        return self._factors[1]

    def step(self, x, xi, u, yc, h_ft: float):
        """Predicted ``(x(k+1), xi(k+1))`` for the absolute state, integral and control."""
        z = np.empty(N_AUGMENTED)
        self._run(x, xi, u, yc, h_ft, z, _NO_JACOBIAN)
        return z[:N_STATE], z[N_STATE:]

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        """Prediction and its exact Jacobians ``Phi`` (6x6) and ``Gam`` (6x2) (see
        :func:`rk4_kernel`). Deviations from a held set point have the same Jacobians as the
        absolute variables."""
        z, jac = np.empty(N_AUGMENTED), np.empty((N_AUGMENTED, N_AUGMENTED + N_CONTROL))
        self._run(x, xi, u, yc, h_ft, z, jac)
        return z[:N_STATE], z[N_STATE:], jac[:, :N_AUGMENTED], jac[:, N_AUGMENTED:]

    def kernel_model(self, h_ft: float) -> tuple:
        """This prediction at altitude ``h_ft`` for the compiled DHP step (:func:`kernel_model`)."""
        half_rho_S, eta_p_full = self._flight_factors(h_ft)
        kind, packed, _, *rest = self._kernel_model
        return (kind, packed, np.array((half_rho_S, eta_p_full, self.dt_s), float), *rest)

    def _run(self, x, xi, u, yc, h_ft, z, jac):
        half_rho_S, eta_p_full = self._flight_factors(h_ft)
        vec = [np.ascontiguousarray(v, dtype=np.float64) for v in (x, xi, u, yc)]
        rk4_kernel(*vec, self._packed, half_rho_S, eta_p_full, self.dt_s, z, jac)


_NO_JACOBIAN = np.empty((0, N_AUGMENTED + N_CONTROL))
_OUT = OUTPUT_STATE_INDEX


@compiled
def rk4_kernel(x, xi, u, yc, pv, half_rho_S, eta_p_full, dt, z, jac):
    """One RK4 step of ``[x, xi]`` into ``z`` and, unless ``jac`` has no rows, its exact
    Jacobian ``[Phi Gam]`` over ``[x, xi, u]`` into ``jac`` (6x8).

    The model's state ``x`` does not depend on the integral, so the chain rule runs over
    ``w = [x, u]``. With ``J_i = [A_i B_i]`` the model's Jacobian at stage ``i`` and
    ``x_i = x + c_i dt k_(i-1)``, the stage rates have ``dk_1/dw = J_1`` and
    ``dk_i/dw = J_i + c_i dt A_i dk_(i-1)/dw``; the integral's rows follow from
    ``xi(k+1) = xi + dt/6 sum_i w_i (H x_i - yc)``, and ``dxi(k+1)/dxi = I``.
    """
    n, nw = N_STATE, N_STATE + N_CONTROL
    with_jac = jac.shape[0] > 0
    k = np.empty(n)
    J = np.empty((n, nw)) if with_jac else np.empty((0, nw))
    dk = np.zeros((n, nw))
    dk_prev = np.zeros((n, nw))
    dx_sum = np.zeros((n, nw))  # sum_i w_i dx_i/dw
    dk_sum = np.zeros((n, nw))
    stage_x = x.copy()
    x_next = x.copy()
    y_sum = np.zeros(N_OUTPUT)
    weights, fracs = RK4_WEIGHTS, RK4_NODES
    for i in range(4):
        w = weights[i]
        if i > 0:
            for r in range(n):
                stage_x[r] = x[r] + fracs[i] * dt * k[r]
        model_kernel(stage_x, u, pv, half_rho_S, eta_p_full, k, J)
        for j in range(N_OUTPUT):
            y_sum[j] += w * stage_x[_OUT[j]]
        for r in range(n):
            x_next[r] += dt / 6.0 * w * k[r]
        if with_jac:
            for r in range(n):
                for c in range(nw):
                    acc = J[r, c]
                    if i > 0:
                        for m in range(n):
                            acc += fracs[i] * dt * J[r, m] * dk_prev[m, c]
                    dk[r, c] = acc
                    # dx_i/dw = E + c_i dt dk_(i-1)/dw
                    dx_sum[r, c] += w * ((1.0 if r == c else 0.0) + (fracs[i] * dt * dk_prev[r, c] if i > 0 else 0.0))
            dk_sum += w * dk
            dk_prev[:, :] = dk
    z[:n] = x_next
    for j in range(N_OUTPUT):
        z[n + j] = xi[j] + dt * (y_sum[j] / 6.0 - yc[j])
    if not with_jac:
        return
    jac[:, :] = 0.0
    for r in range(n):
        for c in range(n):
            jac[r, c] = (1.0 if r == c else 0.0) + dt / 6.0 * dk_sum[r, c]
        for c in range(N_CONTROL):
            jac[r, N_AUGMENTED + c] = dt / 6.0 * dk_sum[r, n + c]
    for j in range(N_OUTPUT):
        row = n + j
        jac[row, row] = 1.0
        for c in range(n):
            jac[row, c] = dt / 6.0 * dx_sum[_OUT[j], c]
        for c in range(N_CONTROL):
            jac[row, N_AUGMENTED + c] = dt / 6.0 * dx_sum[_OUT[j], n + c]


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

    def kernel_model(self, h_ft: float) -> tuple:
        """This map for the compiled DHP step (:func:`kernel_model`)."""
        return kernel_model(LINEAR, A=self.Phi, B=self.Gam)

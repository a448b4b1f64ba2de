"""Trim by Newton's method from a nearby trim (thesis eq 14), compiled.

A set point that follows a moving command (a ramp, a sine) re-trims every step, each time a
small move from the last trim. Newton's method on the trim equations
``dV/dt = dgamma/dt = dq/dt = 0`` over ``[alpha, throttle, elevator]``, with the model's
analytic Jacobian (``controller.assumed.model.model_kernel``), converges from there in two or
three iterations to the root ``controller.assumed.trim.solve_level_trim`` finds from scratch
(to rounding: both stop at a residual below ``RESIDUAL_TOL / 100``), at a twentieth of its
cost. Where it does not converge, lands more than :data:`MAX_ALPHA_MOVE_RAD` from the start, or
crosses the stall angle (where the lift peaks: the trim equations' other branch), the caller
solves from scratch.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.model import flight_factors, model_kernel, packed_params
from controller.assumed.params import ModelParams
from controller.assumed.trim import RESIDUAL_TOL, equilibrium
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE
from controller.compiled import compiled

#: Newton iterations tried before the caller solves from scratch.
MAX_ITERATIONS = 6
#: Largest move of the angle of attack from the starting trim accepted (rad).
MAX_ALPHA_MOVE_RAD = 0.02


@compiled
def _newton(z0, V_fps, gamma_rad, pv, half_rho_S, eta_p_full, tolerance, iterations):
    """``(converged, z)``: Newton iterates on ``z = [alpha, throttle, elevator]`` from ``z0``
    until the largest rate is below ``tolerance``."""
    x, u = np.zeros(N_STATE), np.zeros(N_CONTROL)
    rates, jac = np.empty(N_STATE), np.empty((N_STATE, N_STATE + N_CONTROL))
    rows = (IV, IGAMMA, IQ)
    columns = (ITHETA, N_STATE + ITHROTTLE, N_STATE + IELEVATOR)  # theta = gamma + alpha
    r, J = np.empty(3), np.empty((3, 3))
    z = z0.copy()
    for k in range(iterations + 1):
        x[IV], x[IGAMMA], x[IQ], x[ITHETA] = V_fps, gamma_rad, 0.0, gamma_rad + z[0]
        u[ITHROTTLE], u[IELEVATOR] = z[1], z[2]
        model_kernel(x, u, pv, half_rho_S, eta_p_full, rates, jac)
        largest = 0.0
        for i in range(3):
            r[i] = rates[rows[i]]
            largest = max(largest, abs(r[i]))
            for j in range(3):
                J[i, j] = jac[rows[i], columns[j]]
        if largest < tolerance:
            return True, z
        if not np.isfinite(largest) or k == iterations or np.linalg.det(J) == 0.0:
            return False, z
        z = z - np.linalg.solve(J, r)
    return False, z


def newton_equilibrium(params: ModelParams, V_fps: float, gamma_rad: float, h_ft: float, start):
    """The assumed model's equilibrium ``(x0, u0)`` at (V, gamma, h) by Newton's method from
    the trim ``start = (x, u)`` nearby, or None where it does not converge to a residual below
    ``RESIDUAL_TOL / 100`` within :data:`MAX_ITERATIONS`, moves alpha by more than
    :data:`MAX_ALPHA_MOVE_RAD` or crosses the stall angle (module docstring)."""
    x_start, u_start = start
    z0 = np.array([x_start[ITHETA] - x_start[IGAMMA], u_start[ITHROTTLE], u_start[IELEVATOR]], dtype=float)
    if not np.all(np.isfinite(z0)):
        return None
    half_rho_S, eta_p_full = flight_factors(h_ft, params)
    converged, z = _newton(z0, float(V_fps), float(gamma_rad), packed_params(params), half_rho_S, eta_p_full,
                           RESIDUAL_TOL * 1e-2, MAX_ITERATIONS)
    crossed_stall = (z[0] > params.alpha_stall_rad) != (z0[0] > params.alpha_stall_rad)  # the lift's other branch
    if not converged or abs(z[0] - z0[0]) > MAX_ALPHA_MOVE_RAD or crossed_stall:
        return None
    return equilibrium(z, V_fps, gamma_rad)

"""The closed linear loop of one design point: plant (F, G) with the PI law of Fig. 10.

Used to check that the design is type 1 (zero steady-state error to a step command) and
to show its step response. The plant is sampled exactly by zero-order hold at the law's
rate (the integral states with it, eqs 103-107), so the result does not depend on an
integration scheme.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from controller.assumed.vectors import N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, OUTPUT_STATE_INDEX
from controller.design.phase import PointDesign, augment


def step_response(pt: PointDesign, dyc, duration_s: float, dt_s: float = 0.05):
    """Response of the linear closed loop to a step ``dyc = [dV_fps, dgamma_rad]`` at t = 0.

    The law is ``u = u0 + CF dyc - CB dx - CI xi`` (Fig. 10, eqs 83-84), held over each step.

    Returns
    -------
    t_s : ndarray, shape (n,)
    dx : ndarray, shape (n, 4)
        State deviations from the trim.
    du : ndarray, shape (n, 2)
        Control deviations from the trim.
    """
    dyc = np.asarray(dyc, dtype=float)
    lm = pt.linear
    zero_q = np.zeros((N_STATE, N_STATE))
    Aa, Ba, _, _ = augment(lm.F, lm.G, zero_q, np.zeros((N_STATE, N_CONTROL)), np.zeros((N_OUTPUT, N_OUTPUT)))
    n, m = N_AUGMENTED, N_CONTROL
    ext = np.zeros((n + m + N_OUTPUT, n + m + N_OUTPUT))
    ext[:n, :n], ext[:n, n : n + m] = Aa, Ba
    ext[N_STATE:n, n + m :] = -np.eye(N_OUTPUT)  # d(xi)/dt = y - yc, yc held
    e = expm(ext * dt_s)
    phi, gam, gam_c = e[:n, :n], e[:n, n : n + m], e[:n, n + m :]
    steps = int(round(duration_s / dt_s)) + 1
    xa = np.zeros(n)
    t = np.arange(steps) * dt_s
    dx, du = np.zeros((steps, N_STATE)), np.zeros((steps, m))
    for k in range(steps):
        u = pt.CF @ dyc - pt.CB @ xa[:N_STATE] - pt.CI @ xa[N_STATE:]
        dx[k], du[k] = xa[:N_STATE], u
        xa = phi @ xa + gam @ u + gam_c @ dyc
    return t, dx, du


def output_error(dx: np.ndarray, dyc) -> np.ndarray:
    """Output minus command ``y - yc`` along a response (columns V, gamma)."""
    return dx[:, list(OUTPUT_STATE_INDEX)] - np.asarray(dyc, dtype=float)

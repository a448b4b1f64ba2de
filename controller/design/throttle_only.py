"""The PI-LQR of the throttle alone, for an aircraft whose elevator is stuck (beyond the thesis).

With the elevator held, the pitching moment balances at one angle of attack, so the elevator's
position sets the speed and the throttle the flight path
(``controller.assumed.trim.solve_fixed_elevator_trim``); one input holds one output, so the
loop keeps the flight-path integral only. The design is the thesis's restricted to that
input: implicit model following (eqs 97-101) with the throttle column of ``G`` and the
designer's ``Qm`` and throttle ``R0``, integral augmentation with the flight-path row of
``Hx`` and its ``Qxi`` (eqs 103-107), the Riccati equation in the design's time (continuous,
or the zero-order-hold model and exactly sampled cost at its ``dt``), as in
``controller.design.phase.design_point``.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import IGAMMA, ITHROTTLE, N_STATE
from controller.design.config import DesignConfig
from controller.design.phase import discretize, model_following_weights, solve_pi_lqr
from controller.errors import DesignError

#: Index of the flight-path channel in ``Qxi_diag`` (the outputs are ``[V, gamma]``).
_XI_GAMMA = 1


def throttle_only_gains(F: np.ndarray, G: np.ndarray, Fm: np.ndarray, config: DesignConfig) -> np.ndarray:
    """Gains ``K`` of the throttle-only PI-LQR at a held-elevator equilibrium.

    Parameters
    ----------
    F, G : ndarray
        The assumed model's Jacobians there (``controller.assumed.linearize.jacobians``).
    Fm : ndarray
        The design's ideal model (``Design.Fm``).
    config : DesignConfig
        The design's weights and Riccati time.

    Returns
    -------
    ndarray, shape (N_STATE + 1,)
        ``throttle~ = -K @ [x~, xi_gamma]`` (``xi_gamma`` the integral of the flight-path
        error, rad s).

    Raises
    ------
    DesignError
        When the Riccati equation has no stabilising solution.
    """
    w = config.weights
    Gt = G[:, [ITHROTTLE]]
    Q, M, R = model_following_weights(F, Gt, Fm, np.diag(w.Qm_diag), np.diag(w.R0_diag[ITHROTTLE:ITHROTTLE + 1]))
    n = N_STATE + 1
    Aa = np.zeros((n, n))
    Aa[:N_STATE, :N_STATE] = F
    Aa[N_STATE, IGAMMA] = 1.0
    Ba = np.vstack([Gt, np.zeros((1, 1))])
    Qa = np.zeros((n, n))
    Qa[:N_STATE, :N_STATE] = Q
    Qa[N_STATE, N_STATE] = w.Qxi_diag[_XI_GAMMA]
    Ma = np.vstack([M, np.zeros((1, 1))])
    dt = None if config.lqr.time == "continuous" else config.lqr.dt_s
    if dt is not None:
        Aa, Ba, Qa, Ma, R = discretize(Aa, Ba, Qa, Ma, R, dt)
    try:
        _, K = solve_pi_lqr(Aa, Ba, Qa, Ma, R, dt)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise DesignError(f"throttle-only PI-LQR: no stabilising solution ({exc})") from None
    return K[0]

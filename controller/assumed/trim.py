"""Trim of the assumed model at a flight condition (V, h, gamma) (thesis eq 14).

Unknowns ``[alpha, throttle, elevator]`` with ``q = 0`` and ``theta = gamma + alpha``;
equations ``dV/dt = dgamma/dt = dq/dt = 0``. Solved by scipy's hybrid Powell method and
polished by Newton steps until the residual is at rounding level. With the elevator held
(stuck) the same equations are solved for ``[V, alpha, throttle]`` instead
(:func:`solve_fixed_elevator_trim`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from controller.assumed.atmosphere import density_slugft3
from controller.assumed.model import cl_max, derivatives, failed_terms
from controller.assumed.params import ModelParams
from controller.assumed.propulsion import power_available_ftlbfps
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, N_CONTROL, N_STATE
from controller.errors import TrimError

RESIDUAL_TOL = 1e-10  # max |xdot| accepted (ft/s^2, rad/s, rad/s^2), far below 1e-8 of issue 2
_TRIMMED_ROWS = (IV, IGAMMA, IQ)


@dataclass(frozen=True)
class OperatingPoint:
    """A trimmed flight condition of the assumed model.

    Attributes
    ----------
    V_fps, h_ft, gamma_rad : float
        The requested condition.
    x0 : ndarray, shape (4,)
        Trim state ``[V, gamma, q, theta]``.
    u0 : ndarray, shape (2,)
        Trim control ``[throttle, elevator_rad]``.
    residual : ndarray, shape (4,)
        ``f(x0, u0)`` at the solution.
    iterations : int
        Function evaluations used by the solver.
    """

    V_fps: float
    h_ft: float
    gamma_rad: float
    x0: np.ndarray
    u0: np.ndarray
    residual: np.ndarray
    iterations: int

    @property
    def alpha_rad(self) -> float:
        """Trim angle of attack ``theta - gamma``."""
        return float(self.x0[ITHETA] - self.x0[IGAMMA])


def equilibrium(z, V_fps, gamma_rad):
    """``(x0, u0)`` of a trim solution ``z = [alpha, throttle, elevator]``."""
    return _unpack(z, V_fps, gamma_rad)


def _unpack(z, V_fps, gamma_rad):
    alpha, throttle, de = z
    x = np.zeros(N_STATE)
    x[IV], x[IGAMMA], x[IQ], x[ITHETA] = V_fps, gamma_rad, 0.0, gamma_rad + alpha
    u = np.zeros(N_CONTROL)
    u[ITHROTTLE], u[IELEVATOR] = throttle, de
    return x, u


def _initial_guess(V_fps, h_ft, gamma_rad, p: ModelParams):
    qbar_S = 0.5 * density_slugft3(h_ft) * V_fps**2 * p.S_ft2
    cl = p.W_lbf * np.cos(gamma_rad) / qbar_S
    failed = failed_terms(p)
    alpha = (cl - p.CL0) / failed["CL_alpha"]
    de = -(p.Cm0 + failed["Cm_alpha"] * alpha) / (failed["Cm_de"] or 1.0)
    required = (qbar_S * (p.CD0 + failed["CDk"] * cl**2) + p.W_lbf * np.sin(gamma_rad)) * V_fps
    available = failed["thrust_scale"] * p.prop_efficiency * power_available_ftlbfps(h_ft, 1.0, p)
    return np.array([alpha, required / max(available, 1e-9), de])


def solve_level_trim(V_fps: float, h_ft: float, p: ModelParams, gamma_rad: float = 0.0):
    """Solve the trim equations without checking the controls against their limits.

    Returns
    -------
    z : ndarray
        ``[alpha_rad, throttle_norm, elevator_rad]`` (throttle may exceed 1).
    residual : ndarray, shape (4,)
        ``f(x0, u0)`` at ``z``.
    nfev : int
        Function evaluations.
    message : str
        The solver's message.
    """

    def residual(z):
        x, u = _unpack(z, V_fps, gamma_rad)
        return derivatives(x, u, p, h_ft)[list(_TRIMMED_ROWS)]

    sol = root(residual, _initial_guess(V_fps, h_ft, gamma_rad, p), method="hybr", options={"xtol": 1e-13})
    z, nfev = sol.x, sol.nfev
    steps = np.full(3, 1e-6)
    for _ in range(4):  # Newton polish with a central-difference Jacobian
        r = residual(z)
        if not np.all(np.isfinite(r)) or np.max(np.abs(r)) < RESIDUAL_TOL * 1e-2:
            break
        jac = np.column_stack([(residual(z + dz) - residual(z - dz)) / (2 * s) for s, dz in zip(steps, np.diag(steps))])
        try:
            z = z - np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:  # flat lift curve at the stall: no Newton step exists
            break
        nfev += 7
    x0, u0 = _unpack(z, V_fps, gamma_rad)
    return z, derivatives(x0, u0, p, h_ft), int(nfev), str(sol.message)


def trim(V_fps: float, h_ft: float, p: ModelParams, gamma_rad: float = 0.0) -> OperatingPoint:
    """Trim the assumed model in steady straight flight.

    Parameters
    ----------
    V_fps : float
        True airspeed (ft/s).
    h_ft : float
        Altitude (ft).
    p : ModelParams
        Aircraft parameters (failures included).
    gamma_rad : float
        Flight-path angle (rad), default level flight.

    Raises
    ------
    TrimError
        When the solver fails, or the solution needs throttle outside 0..1, elevator beyond
        its travel, or an angle of attack past the stall.
    """
    where = f"trim at V = {V_fps:.2f} ft/s, h = {h_ft:.0f} ft, gamma = {np.degrees(gamma_rad):.2f} deg"
    if not (np.isfinite(V_fps) and np.isfinite(h_ft) and np.isfinite(gamma_rad)) or V_fps <= 0:
        raise TrimError(f"{where}: needs finite values and V > 0")
    z, res, nfev, message = solve_level_trim(V_fps, h_ft, p, gamma_rad)
    if not np.all(np.isfinite(res)) or np.max(np.abs(res)) > RESIDUAL_TOL:
        cl_needed = p.W_lbf * np.cos(gamma_rad) / (0.5 * density_slugft3(h_ft) * V_fps**2 * p.S_ft2)
        hint = f"; lift coefficient {cl_needed:.2f} needed, CLmax {cl_max(p):.2f}: below the stall speed" if cl_needed > cl_max(p) else ""
        raise TrimError(f"{where}: no solution (residual {np.max(np.abs(res)):.2e} above the {RESIDUAL_TOL:.0e} "
                        f"accepted; the solver: {message}){hint}")
    alpha, throttle, de = z
    if not 0.0 <= throttle <= 1.0:
        raise TrimError(f"{where}: needs throttle {throttle:.3f}, outside 0..1 (beyond the power available)")
    if not p.elevator_min_rad <= de <= p.elevator_max_rad:
        raise TrimError(f"{where}: needs elevator {np.degrees(de):.1f} deg, beyond its travel")
    if alpha > p.alpha_stall_rad:
        raise TrimError(f"{where}: needs alpha {np.degrees(alpha):.1f} deg, past the stall")
    x0, u0 = _unpack(z, V_fps, gamma_rad)
    return OperatingPoint(V_fps, h_ft, gamma_rad, x0, u0, res, nfev)


def solve_fixed_elevator_trim(gamma_rad: float, h_ft: float, p: ModelParams, elevator_rad: float, guess):
    """The equilibrium at flight-path angle ``gamma_rad`` with the elevator held at ``elevator_rad``.

    Eq 14 with the elevator given and the speed unknown: ``[V, alpha, throttle]`` with
    ``q = 0`` and ``theta = gamma + alpha`` such that ``dV/dt = dgamma/dt = dq/dt = 0``. A held
    elevator balances the pitching moment at one angle of attack, and so sets the speed; the
    throttle then sets the flight path. Controls unlimited (the throttle may exceed 1).

    Parameters
    ----------
    gamma_rad, h_ft : float
        Flight-path angle (rad) and altitude (ft).
    p : ModelParams
        Aircraft parameters (failures included).
    elevator_rad : float
        The held deflection.
    guess : array_like
        ``[V_fps, alpha_rad, throttle_norm]`` to start from (e.g. the flown state).

    Returns
    -------
    tuple of ndarray or None
        ``(x0, u0)``, or None where there is no solution (residual above ``RESIDUAL_TOL``), or
        it needs V <= 0 or an angle of attack past the linear lift range (``alpha_stall -
        stall_rounding``: no held-elevator equilibrium is flown into the stall).
    """

    z = _steady_solution(lambda z: _unpack_fixed(z, gamma_rad, elevator_rad), h_ft, p, guess)
    if z is None or z[1] > p.alpha_stall_rad - p.stall_rounding_rad:
        return None
    return _unpack_fixed(z, gamma_rad, elevator_rad)


def _steady_solution(unpack, h_ft: float, p: ModelParams, guess):
    """``z`` (speed first) at which the state and control ``unpack(z)`` are steady
    (``dV/dt = dgamma/dt = dq/dt = 0``), or None without a solution (residual above
    ``RESIDUAL_TOL``) or at ``V <= 0``."""

    def residual(z):
        return derivatives(*unpack(z), p, h_ft)[list(_TRIMMED_ROWS)]

    sol = root(residual, np.asarray(guess, float), method="hybr", options={"xtol": 1e-13})
    r = residual(sol.x)
    if not np.all(np.isfinite(r)) or np.max(np.abs(r)) > RESIDUAL_TOL or sol.x[0] <= 0.0:
        return None
    return sol.x


def _unpack_fixed(z, gamma_rad, elevator_rad):
    V, alpha, throttle = z
    return _unpack((alpha, throttle, elevator_rad), V, gamma_rad)


def balanced_equilibrium(gamma_rad: float, h_ft: float, p: ModelParams, alpha_rad: float, guess):
    """The model's steady flight at ``gamma_rad`` with its pitching moment balanced at the angle
    of attack ``alpha_rad`` (eq 14 with alpha given: ``[V, throttle, elevator]`` unknown): the
    balancing elevator and its equilibrium.

    With the elevator held, the plant's pitching moment settles its angle of attack within a
    short period. Where the plant's moment balance is not the model's (a thrust line or a
    slipstream on the tail, which the model has not: its moment balances at one angle of
    attack whatever the power), the model's own equilibrium at the held deflection sits at an
    angle of attack, and so a speed, the plant does not fly. The deflection that balances the
    model at the plant's measured angle of attack gives the model's equilibrium where the
    plant is: its lift sets the speed there, its drag and thrust the throttle.

    Parameters
    ----------
    gamma_rad, h_ft : float
        Flight-path angle (rad) and altitude (ft).
    p : ModelParams
        The model (failures included).
    alpha_rad : float
        The angle of attack to balance at.
    guess : array_like
        ``[V_fps, throttle_norm, elevator_rad]`` to start from (e.g. the flown state).

    Returns
    -------
    tuple of ndarray or None
        ``(x0, u0)`` (the balancing elevator is ``u0[IELEVATOR]``), or None where there is no
        solution, or it needs V <= 0 or an angle of attack past the linear lift range (as
        :func:`solve_fixed_elevator_trim`).
    """
    if alpha_rad > p.alpha_stall_rad - p.stall_rounding_rad:
        return None
    z = _steady_solution(lambda z: _unpack((alpha_rad, z[1], z[2]), z[0], gamma_rad), h_ft, p, guess)
    return None if z is None else _unpack((alpha_rad, z[1], z[2]), z[0], gamma_rad)

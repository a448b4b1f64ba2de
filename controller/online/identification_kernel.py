"""The identification's parametrisation and per-step numerics: the learned model's parameters
and their directions in the packed parameter vector, the controls the plant applied, and,
compiled, the one-step RK4 predictions of the learned and the nominal model, the
sensitivities of the learned one to its parameters, the estimate's information update, and
the whole estimation step from the predictions to the new estimate (:func:`estimation_step`).

The learned model is the assumed model's packed parameter vector moved along fixed
directions, ``pv = pv_nominal + D z`` (``controller.online.identification``), so no
``ModelParams`` is built per step: the kernel (``controller.assumed.model.model_kernel``)
is evaluated on vectors.
"""

from __future__ import annotations

import math

import numpy as np

from controller.assumed.failures import FAILURES
from controller.assumed.integrate import RK4_NODES, RK4_WEIGHTS
from controller.assumed.model import PACKED_INDEX, model_kernel, packed_params
from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, ITHROTTLE, N_CONTROL, N_STATE
from controller.compiled import compiled
from controller.online.residual_noise import floored_level, level_update

#: The multipliers estimated: those the fault catalogue marks identifiable, in its order.
ID_PARAMETERS = tuple(f.model_parameter for f in FAILURES.values() if f.identifiable)
#: The additive offsets estimated, of ``[dV/dt, dgamma/dt, dq/dt]`` (``ModelParams.rate_offsets``).
ID_OFFSETS = ("offset_V", "offset_gamma", "offset_q")


def parameter_directions(nominal: ModelParams, offset_unit) -> np.ndarray:
    """``D``: the packed parameter vector's change per unit of each normalised parameter.

    A multiplier's column is the change of ``packed_params`` when it goes from 1 to 2 (the
    failed terms are linear in their multiplier: ``controller.assumed.model.failed_terms``),
    an offset's the unit vector of its entry times its unit.
    """
    base = packed_params(nominal)
    D = np.zeros((base.size, len(ID_PARAMETERS) + len(ID_OFFSETS)))
    for j, name in enumerate(ID_PARAMETERS):
        D[:, j] = packed_params(nominal.with_faults(**{name: 2.0 * getattr(nominal.failures, name)})) - base
    for j, (name, unit) in enumerate(zip(ID_OFFSETS, offset_unit)):
        D[PACKED_INDEX[name], len(ID_PARAMETERS) + j] = unit
    return D


def applied_control(u_command, elevator_measured_rad: float | None) -> np.ndarray:
    """The control the plant applied: the throttle commanded, clipped to 0..1 (as both
    plants clip it), and the measured elevator deflection (the command where none is known)."""
    u = np.array(u_command, dtype=np.float64)
    u[ITHROTTLE] = min(max(u[ITHROTTLE], 0.0), 1.0)
    if elevator_measured_rad is not None:
        u[IELEVATOR] = elevator_measured_rad
    return u


@compiled
def rk4_ramped(x, u0, u1, rate, pv, half_rho_S, eta_p_full, dt, out):
    """One RK4 step of the model from ``x`` into ``out``, each control moving from ``u0`` to
    ``u1`` at its actuator's rate ``rate`` and then holding (a rate-limited actuator between
    two measurements: at the fraction ``c`` of the step, ``u0 + clip(u1 - u0, +-rate c dt)``)."""
    n = N_STATE
    no_jacobian = np.empty((0, N_STATE + N_CONTROL))
    k = np.empty(n)
    stage_x = x.copy()
    u = u0.copy()
    out[:] = x
    for i in range(4):
        c = RK4_NODES[i]
        for j in range(N_CONTROL):
            limit = rate[j] * c * dt
            u[j] = u0[j] + min(max(u1[j] - u0[j], -limit), limit)
        if i > 0:
            for r in range(n):
                stage_x[r] = x[r] + c * dt * k[r]
        model_kernel(stage_x, u, pv, half_rho_S, eta_p_full, k, no_jacobian)
        for r in range(n):
            out[r] += dt / 6.0 * RK4_WEIGHTS[i] * k[r]


@compiled
def predict_and_sensitivities(x, u0, u1, rate, pv, pv_nominal, D, half_rho_S, eta_p_full, dt, delta,
                              pred, pred_nominal, H, h_throttle):
    """The learned model's prediction into ``pred``, the nominal model's into
    ``pred_nominal`` (both :func:`rk4_ramped`), and ``H[:, j]``, the change of the learned
    model's one-step state increment per unit of parameter ``j`` (Euler over the step at the
    mean of the two controls, by a forward difference of size ``delta`` along ``D[:, j]``; the model is
    linear in the offsets and multipliers' terms, so the difference is exact but for the
    lift-drag coupling); ``h_throttle`` the same change per unit of throttle."""
    rk4_ramped(x, u0, u1, rate, pv, half_rho_S, eta_p_full, dt, pred)
    rk4_ramped(x, u0, u1, rate, pv_nominal, half_rho_S, eta_p_full, dt, pred_nominal)
    u = 0.5 * (u0 + u1)
    no_jacobian = np.empty((0, N_STATE + N_CONTROL))
    base = np.empty(N_STATE)
    shifted = np.empty(N_STATE)
    model_kernel(x, u, pv, half_rho_S, eta_p_full, base, no_jacobian)
    moved = pv.copy()
    for j in range(D.shape[1]):
        for i in range(pv.shape[0]):
            moved[i] = pv[i] + delta * D[i, j]
        model_kernel(x, u, moved, half_rho_S, eta_p_full, shifted, no_jacobian)
        for r in range(N_STATE):
            H[r, j] = (shifted[r] - base[r]) * dt / delta
    u[ITHROTTLE] += delta
    model_kernel(x, u, pv, half_rho_S, eta_p_full, shifted, no_jacobian)
    for r in range(N_STATE):
        h_throttle[r] = (shifted[r] - base[r]) * dt / delta


@compiled
def residual_sigma(H, J, R, e) -> float:
    """``sqrt(e' S^-1 e / m)``, ``S = H J^-1 H' + diag(R)``: the normalised residual ``e`` (m rows)
    against its predicted covariance, the parameters' (information ``J``, regressors ``H``) and
    the rows' noise ``R``."""
    S = np.dot(H, np.linalg.solve(J, np.ascontiguousarray(H.T))) + np.diag(R)
    return math.sqrt(np.dot(e, np.linalg.solve(S, e)) / e.shape[0])


@compiled
def information_step(J, J0, keep, z, H, R, e, used, z_lo, z_hi):
    """One step of the estimate ``(z, J)`` (``controller.online.identification``, module
    docstring): stabilised forgetting (the information decays by ``keep`` towards the prior's
    ``J0``, the estimate with it), then, if ``used``, the measurement's information added and the
    residual ``e``, relinearised at the forgotten estimate, fitted; ``z`` clipped to
    ``[z_lo, z_hi]``. Returns the new ``(z, J)``."""
    J_past = keep * J
    J_new = J_past + (1.0 - keep) * J0
    z_new = np.linalg.solve(J_new, np.dot(J_past, z))
    if used:
        Ht_Rinv = np.ascontiguousarray(H.T) / R
        J_new = J_new + np.dot(Ht_Rinv, H)
        z_new = z_new + np.linalg.solve(J_new, np.dot(Ht_Rinv, e - np.dot(H, z_new - z)))
    return np.minimum(np.maximum(z_new, z_lo), z_hi), J_new


@compiled
def forgotten(J, J0, n):
    """The information ``J`` with its first ``n`` parameters' back to the prior's ``J0``: the
    others keep their own (diagonal) information, not their correlation with the first."""
    out = J0.copy()
    for i in range(n, J.shape[0]):
        out[i, i] = J[i, i]
    return out


@compiled
def estimation_step(x_prev, u_prev, u_now, x_now, rate, pv, pv_nominal, D_model, half_rho_S, eta_p_full, dt, delta,
                    engine, rows, noise, noise_state, gust_level, J, J0, J_release, keep, z, z_bounds, tests, change,
                    n_multipliers, out):
    """One estimation step (``controller.online.identification``, ``ParameterEstimator.update``)
    from the predictions to the new estimate, as one compiled call.

    ``x_prev`` is the previous state with the gust's angle in its attitude, ``u_prev, u_now``
    the applied controls with the regression's throttle, ``pv`` the learned model's packed
    parameters; ``engine`` is ``(column of the engine fraction in use, the lagged throttle's
    mean less the throttle, the fractions' unit, the throttle's lead over its lagged value)``; ``noise_state`` the
    residual level's ``(level, mean, n, mean_time_s, time_s, floored_rows)``
    (``controller.online.residual_noise``, level and mean updated in place); ``tests`` is
    ``(outlier_sigma, change_sigma, change gain a step)``; ``J0`` the prior's information (the
    forgetting's target) and ``J_release`` the multipliers' after a detected change. ``out``
    receives the floored level. Returns ``(z, J, n, innovation, innovation_nominal, residual sigma, used, change, changed)``.
    """
    n_state, n_par = x_prev.shape[0], J.shape[0]
    pred, pred_nominal = np.empty(n_state), np.empty(n_state)
    H_full, h_throttle = np.zeros((n_state, n_par)), np.empty(n_state)  # the engine columns' 0 but the one in use
    predict_and_sensitivities(x_prev, u_prev, u_now, rate, pv, pv_nominal, D_model, half_rho_S, eta_p_full, dt, delta,
                              pred, pred_nominal, H_full, h_throttle)
    engine_index, lag_gap, engine_unit, throttle_lead = engine
    m = rows.shape[0]
    e, e_nominal, R, H = np.empty(m), np.empty(m), np.empty(m), np.empty((m, n_par))
    for i in range(m):
        r = rows[i]
        H_full[r, engine_index] = h_throttle[r] * lag_gap * engine_unit
        e[i] = (x_now[r] - pred[r]) / noise[i]
        e_nominal[i] = (x_now[r] - pred_nominal[r]) / noise[i]
    level, mean, count, mean_time_s, time_s, floored_rows = noise_state
    count = level_update(level, mean, count, e, dt, mean_time_s, time_s)
    floored_level(level, floored_rows, gust_level, out)
    for i in range(m):
        r = rows[i]
        R[i] = out[i] + (h_throttle[r] * throttle_lead / noise[i]) ** 2
        for j in range(n_par):
            H[i, j] = H_full[r, j] / noise[i]
    sigma = residual_sigma(H, J, R, e)
    known = count * dt > mean_time_s
    outlier_sigma, change_sigma, change_gain = tests
    used = known and sigma <= outlier_sigma
    change += change_gain * (sigma**2 - change)
    changed = change > change_sigma**2 and known
    if changed:  # the multipliers' information back to the released prior's (J_release)
        J = forgotten(J, J_release, n_multipliers)
        change = 0.0
    z_new, J_new = information_step(J, J0, keep, z, H, R, e, used, z_bounds[0], z_bounds[1])
    return z_new, J_new, count, np.dot(e, e), np.dot(e_nominal, e_nominal), sigma, used, change, changed

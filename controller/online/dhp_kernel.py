"""One whole DHP step in one compiled call (the algorithm of ``controller.online.dhp``).

A DHP step evaluates the networks' hidden layers six to eight times, predicts two to five
times and takes two Rprop steps on ~8,600 weights; as some sixty Python and compiled calls
its dispatch cost was most of the step. Here the step is one call: the networks are passed
as their arrays (``MirroredNetwork.arrays``, adapted in place), the Rprop states as theirs,
and the one-step prediction as ``(kind, pv, factors, A, B, x_prev, u_prev, H)``
(``controller.online.prediction.kernel_model``), ``kind`` one of

* ``ASSUMED_MODEL``, the assumed model's RK4 step (``controller.online.prediction``): ``pv``
  its packed parameters, ``factors = [rho S / 2, eta P_full, dt]`` at the altitude;
* ``INCREMENTAL``, ``x(k+1) = x + A (x - x_prev) + B (u - u_prev)`` with the trapezoidal
  integral through the output matrix ``H`` (``controller.online.idhp``); ``factors = [dt]``;
* ``LINEAR``, a linear map of the augmented state, ``xa(k+1) = A xa + B u`` (a discrete
  design's, for the fixed-point test).

The sigmoid is eq 50's exponential form (``controller.networks.sigmoid.node_outputs``), and
the step's small algebra ``controller.online.dhp_algebra``'s. numba's on-disk cache of this
module's functions holds the compiled code of those they call from other modules, and is
invalidated by a change of this file only: a change of a called function (``node_outputs``'
loop order at stop 24) reaches a cached installation when this file changes with it.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import N_AUGMENTED, N_CONTROL, N_STATE
from controller.compiled import compiled
from controller.networks.sigmoid import (
    layer_jacobian,
    layer_jacobian_times,
    layer_output,
    node_outputs,
    node_slopes,
    zero_node_outputs,
)
from controller.online import dhp_algebra
from controller.online.prediction import ASSUMED_MODEL, LINEAR, rk4_kernel

#: Entries of the diagnostics vector :func:`dhp_step` fills, in order.
DIAGNOSTICS = (
    "action_target_residual_rel", "action_target_gap_norm", "critic_target_gap_norm", "action_updated",
    "critic_updated", "action_weight_change_frac", "critic_weight_change_frac", "action_jacobian_error_rel",
    "critic_lambda_error_rel",
)
#: Status of a step: done, or the Newton matrix of the action target singular.
OK, SINGULAR = 0, 1


@compiled
def predict(model, x, xi, u, yc, z, jac):
    """``z = [x(k+1), xi(k+1)]`` and, unless ``jac`` has no rows, ``jac = [Phi Gam]`` (6x8)."""
    kind, pv, factors, A, B, x_prev, u_prev, H = model
    if kind == ASSUMED_MODEL:
        rk4_kernel(x, xi, u, yc, pv, factors[0], factors[1], factors[2], z, jac)
        return
    if kind == LINEAR:
        xa = np.empty(N_AUGMENTED)
        xa[:N_STATE], xa[N_STATE:] = x, xi
        z[:] = np.dot(A, xa) + np.dot(B, u)
        if jac.shape[0] > 0:
            jac[:, :N_AUGMENTED], jac[:, N_AUGMENTED:] = A, B
        return
    dt = factors[0]
    xn = x + np.dot(A, x - x_prev) + np.dot(B, u - u_prev)
    z[:N_STATE] = xn
    z[N_STATE:] = xi + dt * (np.dot(H, 0.5 * (x + xn)) - yc)
    if jac.shape[0] > 0:
        half = 0.5 * dt
        jac[:, :] = 0.0
        jac[:N_STATE, :N_STATE] = A
        jac[N_STATE:, :N_STATE] = half * np.dot(H, np.eye(N_STATE) + A)
        for j in range(N_AUGMENTED - N_STATE):
            jac[N_STATE + j, N_STATE + j] = 1.0
        jac[:N_STATE, N_AUGMENTED:] = B
        jac[N_STATE:, N_AUGMENTED:] = half * np.dot(H, B)


@compiled
def _layer(net, s0, n0, p, s, pn):
    """The network's hidden layer at deviation ``p`` into ``s`` and ``pn``; its output."""
    node_outputs(net[0], n0, p, net[4], s, pn)
    return layer_output(net[3], s, s0)


@compiled
def _zero(net, a):
    """``(n0, s0)`` of the network at scheduling input ``a``."""
    Wa, d, offset, scale = net[1], net[2], net[5], net[6]
    s0 = np.empty(d.shape[0])
    n0 = zero_node_outputs(Wa, d, a, offset, scale, s0)
    return n0, s0


@compiled
def _augmented_prediction(model, x, xi, xc, u, yc):
    z = np.empty(N_AUGMENTED)
    predict(model, x, xi, u, yc, z, np.empty((0, N_AUGMENTED + N_CONTROL)))
    return dhp_algebra.augmented(z[:N_STATE], xc, z[N_STATE:])


@compiled
def action_target(model, critic, x, xi, xc, uc, yc, a, u0, Ma, Ra, xa, newton_iterations, tolerance):
    """The Newton solution ``u~D`` of eq 138 (``controller.online.dhp``, point 1).

    Returns ``(status, u~D, xa(k+1), Phi, Gam, |g0|, |g|)`` with ``xa(k+1), Phi, Gam`` at the
    network's output ``u0``.
    """
    n0, s0 = _zero(critic, a)
    return _action_target(model, critic, n0, s0, np.empty(n0.shape[0]), np.empty(N_AUGMENTED), x, xi, xc, uc, yc,
                          u0, Ma, Ra, xa, newton_iterations, tolerance)


@compiled
def _action_target(model, critic, n0, s0, s, pn, x, xi, xc, uc, yc, u0, Ma, Ra, xa, newton_iterations, tolerance):
    """:func:`action_target` with the critic's zero-deviation layer ``(n0, s0)`` given and its
    layer evaluated into the buffers ``s, pn``."""
    z, jac = np.empty(N_AUGMENTED), np.empty((N_AUGMENTED, N_AUGMENTED + N_CONTROL))
    predict(model, x, xi, uc + u0, yc, z, jac)
    Phi, Gam = np.ascontiguousarray(jac[:, :N_AUGMENTED]), np.ascontiguousarray(jac[:, N_AUGMENTED:])
    xa_next = dhp_algebra.augmented(z[:N_STATE], xc, z[N_STATE:])
    lam = _layer(critic, s0, n0, xa_next, s, pn)
    JG = layer_jacobian_times(critic[3], node_slopes(s), critic[0], Gam, critic[4])
    dL_du_fixed, g, g0, H, converged = dhp_algebra.newton_start(Ma, xa, Ra, u0, Gam, lam, JG, tolerance)
    u, g_norm = u0, g0
    for _ in range(newton_iterations):
        if g_norm <= converged:
            break
        solvable, step, u_try = dhp_algebra.newton_step(H, g, u)
        if not solvable:
            return SINGULAR, u, xa_next, Phi, Gam, g0, g_norm
        lam_try = _layer(critic, s0, n0, _augmented_prediction(model, x, xi, xc, uc + u_try, yc), s, pn)
        # Broyden's update of H restores the dropped d(Gam)/du~ term: superlinear convergence
        better, g, g_norm, H = dhp_algebra.newton_try(dL_du_fixed, Ra, u_try, Gam, lam_try, g, g_norm, H, step)
        if not better:
            break
        u = u_try
    return OK, u, xa_next, Phi, Gam, g0, g_norm


@compiled
def _train(net, rprop, s, s0, pn, output, target, tolerance, floor, steps):
    """One modified-Rprop step of the network at its evaluated layer (``dhp_algebra.train_layers``);
    ``steps = [step_min, step_max, bound]``. Returns ``(moved, distance of V, of Wp)``."""
    V_w0, V_step, V_sign, Wp_w0, Wp_step, Wp_sign = rprop
    return dhp_algebra.train_layers(net[3], net[0], output, target, s, s0, pn, tolerance, floor, V_w0, V_step, V_sign,
                                    Wp_w0, Wp_step, Wp_sign, steps[0], steps[1], steps[2])


@compiled
def dhp_step(model, action, critic, action_rprop, critic_rprop, action_steps, critic_steps, learns, floors,
             x, xi, xc, uc, yc, a, Qa, Ma, Ra, gains, Pa, u_min, u_max, newton_iterations, newton_tolerance,
             target_tolerance, diagnostics):
    """One DHP adaptation at the flown state (``controller.online.dhp``, points 1-4), the
    networks and their Rprop states updated in place.

    ``learns`` = (action, critic) updated at all; ``floors`` = the dead band's floor per
    network; ``u_min``/``u_max`` empty for no control limits. Fills ``diagnostics``
    (:data:`DIAGNOSTICS`; the weight-change fractions only where a network moved, else -1)
    and returns ``(status, u~)``: the adapted action network's output at the flown state.
    """
    xa = dhp_algebra.augmented(x, xc, xi)
    n0, s0 = _zero(action, a)
    s, pn = np.empty(n0.shape[0]), np.empty(N_AUGMENTED)
    u0 = _layer(action, s0, n0, xa, s, pn)
    saturated = False
    for j in range(u_min.shape[0]):
        saturated = saturated or uc[j] + u0[j] > u_max[j] or uc[j] + u0[j] < u_min[j]
    cn0, cs0 = _zero(critic, a)  # once a step: the action target's and the critic update's
    cs, cpn = np.empty(cn0.shape[0]), np.empty(N_AUGMENTED)
    status, uD, xa_next, Phi, Gam, g0, g = _action_target(
        model, critic, cn0, cs0, cs, cpn, x, xi, xc, uc, yc, u0, Ma, Ra, xa, newton_iterations, newton_tolerance)
    if status != OK:
        return status, u0
    action_moved, d_action_V, d_action_Wp = False, -1.0, -1.0
    if learns[0] and not saturated:
        action_moved, d_action_V, d_action_Wp = _train(action, action_rprop, s, s0, pn, u0, uD, target_tolerance,
                                                       floors[0], action_steps)
    u_new = _layer(action, s0, n0, xa, s, pn) if action_moved else u0
    K_a = layer_jacobian(action[3], node_slopes(s), action[0], action[4])
    lam_next = _layer(critic, cs0, cn0, xa_next + np.dot(Gam, u_new - u0), cs, cpn)
    lamD = dhp_algebra.critic_target(Qa, xa, Ma, u_new, Phi, lam_next, K_a, Ra, Gam)
    lam = _layer(critic, cs0, cn0, xa, cs, cpn)
    critic_moved, d_critic_V, d_critic_Wp = False, -1.0, -1.0
    if learns[1]:
        critic_moved, d_critic_V, d_critic_Wp = _train(critic, critic_rprop, cs, cs0, cpn, lam, lamD,
                                                       target_tolerance, floors[1], critic_steps)
    action_gap, critic_gap, jacobian_error, lambda_error = dhp_algebra.diagnostic_norms(
        u0, uD, lam, lamD, K_a, gains, Pa, xa)
    diagnostics[0] = g / g0 if g0 > 0 else 0.0
    diagnostics[1], diagnostics[2] = action_gap, critic_gap
    diagnostics[3], diagnostics[4] = 1.0 if action_moved else 0.0, 1.0 if critic_moved else 0.0
    diagnostics[5] = max(d_action_V, d_action_Wp)
    diagnostics[6] = max(d_critic_V, d_critic_Wp)
    diagnostics[7], diagnostics[8] = jacobian_error, lambda_error
    return OK, u_new

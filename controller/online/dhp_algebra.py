"""The small linear algebra of a DHP step (``controller.online.dhp``), compiled, and called
from the compiled step (``controller.online.dhp_kernel``).

A DHP step does some fifty products, sums and norms of 2- to 6-element arrays. Each group of
them is one compiled function, computing the same values to the bit as the numpy expressions
written beside each (tested):

* numba's ``np.dot`` and ``np.vdot`` call the BLAS routines numpy's ``@`` and ``vdot``
  call, for the same operand layouts;
* numpy evaluates ``Gam.T @ v`` for ``Gam``, the strided (6, 2) view of the prediction's
  6 x 8 Jacobian, with its own loop (a plain sum over the rows in order: :func:`tdot_rows`),
  and ``Phi.T @ v`` for the (6, 6) view by BLAS on its contiguous copy (:func:`tdot_blas`);
* elementwise operations are the same IEEE operations in the same order (numba does not
  contract them into fused multiply-adds without ``fastmath``).

The networks' sigmoid is eq 50's exponential form (``controller.networks.sigmoid.node_outputs``),
within 2 ulp of numpy's ``tanh(n/2)``.
"""

from __future__ import annotations

import math

import numpy as np

from controller.compiled import compiled
from controller.networks.sigmoid import node_slopes
from controller.online.rprop import irprop_minus_step


@compiled
def norm(v) -> float:
    """Euclidean (Frobenius) norm, ``sqrt(vdot(v, v))``."""
    flat = v.ravel()
    return math.sqrt(np.vdot(flat, flat))


@compiled
def tdot_rows(M, v):
    """``M.T @ v`` summed over the rows of ``M`` in order (numpy's own loop for ``Gam``)."""
    out = np.zeros(M.shape[1])
    for c in range(M.shape[1]):
        total = 0.0
        for r in range(M.shape[0]):
            total += M[r, c] * v[r]
        out[c] = total
    return out


@compiled
def tdot_blas(M, v):
    """``M.T @ v`` by BLAS on ``M``'s contiguous copy (numpy's for ``Phi``)."""
    return np.dot(np.ascontiguousarray(M).T, v)


@compiled
def augmented(x, xc, xi):
    """``[x - xc, xi]``."""
    n = x.shape[0]
    out = np.empty(n + xi.shape[0])
    out[:n] = x - xc
    out[n:] = xi
    return out


@compiled
def newton_start(Ma, xa, Ra, u0, Gam, lam, JG, tolerance):
    """Eq 138 at the network's output: ``dL/du~`` less its ``u~`` term (``Ma' xa``), the
    residual ``g = Ma' xa + Ra u~ + Gam' lambda``, ``|g|``, the Newton matrix
    ``Ra + Gam' (dlambda/dxa Gam)`` and the convergence threshold."""
    dL = np.dot(Ma.T, xa)
    Ru = np.dot(Ra, u0)
    g = dL + Ru + tdot_rows(Gam, lam)
    g0 = norm(g)
    return dL, g, g0, Ra + np.dot(np.ascontiguousarray(Gam).T, JG), tolerance * (norm(Ru) + norm(dL) + g0)


@compiled
def newton_step(H, g, u):
    """``(solvable, step, u + step)`` with ``step = -H^-1 g``; a 2 x 2 ``H`` in closed form."""
    if H.shape != (2, 2):
        step = -np.linalg.solve(H, g)
        return True, step, u + step
    a, b, c, d = H[0, 0], H[0, 1], H[1, 0], H[1, 1]
    det = a * d - b * c
    step = np.empty(2)
    if det == 0.0:
        return False, step, u
    step[0] = -((d * g[0] - b * g[1]) / det)
    step[1] = -((a * g[1] - c * g[0]) / det)
    return True, step, u + step


@compiled
def newton_try(dL, Ra, u_try, Gam, lam_try, g, g_norm, H, step):
    """The residual at a Newton iterate; ``(better, g, |g|, H)`` with Broyden's update of
    ``H`` when ``|g|`` fell (else the inputs back)."""
    g_try = dL + np.dot(Ra, u_try) + tdot_rows(Gam, lam_try)
    g_try_norm = norm(g_try)
    if not g_try_norm < g_norm:
        return False, g, g_norm, H
    return True, g_try, g_try_norm, H + np.outer(g_try - g - np.dot(H, step), step) / np.dot(step, step)


@compiled
def critic_target(Qa, xa, Ma, u, Phi, lam_next, K_a, Ra, Gam):
    """Eq 141: ``dL/dxa + K_a' dL/du~ + (Phi + Gam K_a)' lambda(k+1)``."""
    dL_du = np.dot(Ma.T, xa) + np.dot(Ra, u) + tdot_rows(Gam, lam_next)
    return np.dot(Qa, xa) + np.dot(Ma, u) + tdot_blas(Phi, lam_next) + np.dot(K_a.T, dL_du)


@compiled
def train_layers(V, Wp, output, target, s, s0, pn, tolerance, floor,
                 V_w0, V_step, V_sign, Wp_w0, Wp_step, Wp_sign, step_min, step_max, bound):
    """One modified-Rprop step of ``E = 1/2 |z - target|^2`` on the output weights ``V`` and
    deviation-input weights ``Wp`` (in place, with their Rprop states), unless
    ``|z - target| <= tolerance max(|z|, floor)`` (the dead band); the node slopes are formed
    from ``s`` only past the dead band.

    Returns ``(moved, distance of V, distance of Wp)`` (``controller.online.rprop``; -1: no step).
    """
    err = output - target
    if norm(err) <= tolerance * max(norm(output), floor):
        return False, -1.0, -1.0
    back = np.dot(V.T, err) * node_slopes(s)  # error at the node inputs (before V moves)
    dV = irprop_minus_step(V, err, s - s0, V_w0, V_step, V_sign, step_min, step_max, bound)
    dWp = irprop_minus_step(Wp, back, pn, Wp_w0, Wp_step, Wp_sign, step_min, step_max, bound)
    return True, dV, dWp


@compiled
def diagnostic_norms(u0, uD, lam, lamD, K_a, gains, Pa, xa):
    """``|u0 - uD|``, ``|lam - lamD|``, ``|K_a + gains| / |gains|`` and
    ``|lam - Pa xa| / max(|Pa xa|, 1e-300)``."""
    Pxa = np.dot(Pa, xa)
    return (norm(u0 - uD), norm(lam - lamD), norm(K_a + gains) / norm(gains),
            norm(lam - Pxa) / max(norm(Pxa), 1e-300))

"""The lean step's compiled and scalar paths give numpy's values to the bit (issue 13), but for
the networks' sigmoid, evaluated in eq 50's exponential form (within 2 ulp of numpy's tanh).

The flown numbers must not change when the loop is made faster: each fast path is compared
with the numpy expression it replaced, for exact equality (a BLAS or numba upgrade that changes
an order of summation fails here before it moves a shipped scenario's cost).
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from controller.networks.pinn import initialise_networks
from controller.networks.sigmoid import sigmoid
from controller.online import dhp_algebra as da
from controller.online.prediction import AssumedModelPrediction
from controller.online.rprop import GROW, SHRINK, ModifiedRprop
from fdm_bridge.flight.commands import profile, profile_at


@pytest.mark.parametrize("shape", ["step", "ramp", "doublet", "sine"])
def test_scalar_command_profile_equals_the_array_profile(shape):
    cmd = SimpleNamespace(channel="gamma_deg", shape=shape, t_s=5.0, delta=-1.7, duration_s=3.3, period_s=4.1)
    times = np.arange(0, 1000) * 0.05
    assert [profile_at(cmd, t) for t in times] == [float(v) for v in profile(cmd, times)]


def _jacobians(params, rng):
    prediction = AssumedModelPrediction(params, 0.05)
    x = np.array([180.0, 0.0, 0.0, 0.05]) + rng.normal(size=4) * np.array([5.0, 0.02, 0.02, 0.02])
    xn, xin, Phi, Gam = prediction.step_with_jacobians(x, rng.normal(size=2), np.array([0.5, -0.05]), x[:2], 3000.0)
    return Phi, Gam


def test_dhp_algebra_equals_numpy_on_the_predictions_jacobian_views(params):
    rng = np.random.default_rng(7)
    for _ in range(50):
        Phi, Gam = _jacobians(params, rng)  # strided views of the 6 x 8 Jacobian, as in a step
        Qa, Pa = rng.normal(size=(6, 6)), rng.normal(size=(6, 6))
        Ma, Ra = rng.normal(size=12).reshape(6, 2), rng.normal(size=(2, 2)) + 3 * np.eye(2)
        xa, lam, u0, uD = rng.normal(size=6), rng.normal(size=6), rng.normal(size=2), rng.normal(size=2)
        K_a, gains, JG = rng.normal(size=(2, 6)), rng.normal(size=(2, 6)), rng.normal(size=(6, 2))

        def norm(v):
            return math.sqrt(float(np.vdot(v, v)))

        dL, g, g0, H, converged = da.newton_start(Ma, xa, Ra, u0, Gam, lam, JG, 1e-7)
        assert np.array_equal(dL, Ma.T @ xa)
        assert np.array_equal(g, Ma.T @ xa + Ra @ u0 + Gam.T @ lam) and g0 == norm(g)
        assert np.array_equal(H, Ra + Gam.T @ JG)
        assert converged == 1e-7 * (norm(Ra @ u0) + norm(dL) + g0)
        _, step, u_try = da.newton_step(H, g, u0)
        (h00, h01), (h10, h11) = H.tolist()
        det = h00 * h11 - h01 * h10  # the closed-form 2 x 2 solve the step replaced
        assert np.array_equal(step, -np.array([(h11 * g[0] - h01 * g[1]) / det, (h00 * g[1] - h10 * g[0]) / det]))
        assert np.array_equal(u_try, u0 + step)
        g_ref = dL + Ra @ u_try + Gam.T @ lam
        better, g_try, g_try_norm, H_next = da.newton_try(dL, Ra, u_try, Gam, lam, g, np.inf, H, step)
        assert better and np.array_equal(g_try, g_ref) and g_try_norm == norm(g_ref)
        assert np.array_equal(H_next, H + np.outer(g_ref - g - H @ step, step) / (step @ step))
        lamD = Qa @ xa + Ma @ uD + Phi.T @ lam + K_a.T @ (Ma.T @ xa + Ra @ uD + Gam.T @ lam)
        assert np.array_equal(da.critic_target(Qa, xa, Ma, uD, Phi, lam, K_a, Ra, Gam), lamD)
        assert da.diagnostic_norms(u0, uD, lam, lamD, K_a, gains, Pa, xa) == (
            norm(u0 - uD), norm(lam - lamD), norm(K_a + gains) / norm(gains),
            norm(lam - Pa @ xa) / max(norm(Pa @ xa), 1e-300))


def test_network_evaluations_equal_the_numpy_formulas(design, params):
    nets = initialise_networks(design)
    rng = np.random.default_rng(3)
    for net in (nets.action, nets.critic):
        for _ in range(20):
            p, a = rng.normal(size=6) * net.p_scale, np.array([150 + 100 * rng.random(), 10000 * rng.random()])
            layer = net.hidden(p, a)
            n0 = net.Wa @ net.schedule(a) + net.d
            pn = p / net.p_scale
            # eq 50's exponential form, within 2 ulp of numpy's tanh(n / 2)
            assert np.abs(layer.s - sigmoid(n0 + net.Wp @ pn)).max() <= 2 * np.finfo(float).eps
            assert np.abs(layer.s0 - sigmoid(n0)).max() <= 2 * np.finfo(float).eps
            assert np.array_equal(layer.p_normalised, pn)
            s = layer.s
            assert np.array_equal(net.output(layer), net.V @ (s - layer.s0))
            slope = 0.5 * (1.0 - s**2)
            assert np.array_equal(net.jacobian_at(layer), (net.V * slope) @ net.Wp / net.p_scale)
            _, Gam = _jacobians(params, rng)
            assert np.array_equal(net.jacobian_times(layer, Gam), net.V @ (slope[:, None] * (net.Wp @ (Gam / net.p_scale[:, None]))))


def _rprop_reference(W, a, b, w0, step, prev, step_min, step_max, bound):
    """iRprop- as first written: branches on the sign agreement."""
    distance = 0.0
    for r in range(W.shape[0]):
        for c in range(W.shape[1]):
            size = abs(w0[r, c])
            if size == 0.0:
                continue
            g = a[r] * b[c]
            sign = 1 if g > 0.0 else (-1 if g < 0.0 else 0)
            agreement = sign * prev[r, c]
            if agreement > 0:
                step[r, c] = min(step[r, c] * GROW, step_max * size)
            elif agreement < 0:
                step[r, c] = max(step[r, c] * SHRINK, step_min * size)
                sign = 0
            prev[r, c] = sign
            limit = bound * size
            W[r, c] = min(max(W[r, c] - sign * step[r, c], w0[r, c] - limit), w0[r, c] + limit)
            distance = max(distance, abs(W[r, c] - w0[r, c]) / limit)
    return distance


def test_branch_free_rprop_equals_the_branching_one():
    rng = np.random.default_rng(5)
    W0 = rng.normal(size=(30, 6)) * (rng.random((30, 6)) > 0.3)  # zeros are never adapted
    fast, slow = ModifiedRprop(W0, 1e-2, 1e-4, 1e-1, 0.05), ModifiedRprop(W0, 1e-2, 1e-4, 1e-1, 0.05)
    W_fast, W_slow = W0.copy(), W0.copy()
    for _ in range(200):
        a, b = rng.normal(size=30) * (rng.random(30) > 0.1), rng.normal(size=6)
        fast.update(W_fast, a, b)
        d = _rprop_reference(W_slow, a, b, slow.w0, slow.step, slow.prev_sign, 1e-4, 1e-1, 0.05)
        assert fast.distance == d
    assert np.array_equal(W_fast, W_slow) and np.array_equal(fast.step, slow.step)
    assert not np.array_equal(W_fast, W0)  # it did adapt


def test_compiled_information_update_equals_the_numpy_statement():
    """The identification's residual test and information step (``identification_kernel``)
    against their numpy statement, on random well-posed data (LAPACK's solves in another order
    of operations: equal to ~1e-12, not to the bit)."""
    from controller.online.identification_kernel import information_step, residual_sigma

    rng = np.random.default_rng(11)
    n, m = 13, 3
    for used in (True, False):
        for _ in range(20):
            A = rng.normal(size=(n, n))
            J, J0 = A @ A.T + n * np.eye(n), np.eye(n) * rng.uniform(1, 4)
            lam = rng.uniform(0.98, 1.0, n)
            keep = np.sqrt(np.outer(lam, lam))
            z, H, R, e = rng.normal(size=n) * 0.1, rng.normal(size=(m, n)), rng.uniform(0.5, 2, m), rng.normal(size=m)
            lo, hi = np.full(n, -0.3), np.full(n, 0.3)
            S = H @ np.linalg.inv(J) @ H.T + np.diag(R)
            assert residual_sigma(H, J, R, e) == pytest.approx(np.sqrt(e @ np.linalg.solve(S, e) / m), rel=1e-12)
            J_past = keep * J
            J_ref = J_past + (1 - keep) * J0
            z_ref = np.linalg.solve(J_ref, J_past @ z)
            if used:
                Ht_Rinv = H.T / R
                J_ref = J_ref + Ht_Rinv @ H
                z_ref = z_ref + np.linalg.solve(J_ref, Ht_Rinv @ (e - H @ (z_ref - z)))
            z_new, J_new = information_step(J, J0, keep, z, H, R, e, used, lo, hi)
            assert np.allclose(J_new, J_ref, rtol=1e-13, atol=0)
            assert np.allclose(z_new, np.clip(z_ref, lo, hi), rtol=1e-11, atol=1e-14)


def test_compiled_trim_interpolation_equals_the_numpy_formula():
    from controller.laws.trim_map import cubic_weights, interpolate

    rng = np.random.default_rng(13)
    for _ in range(50):
        stencil, t = rng.normal(size=(64, 6)), rng.random(3)

        def w(s):
            return np.array([-s * (s - 1) * (s - 2) / 6, (s + 1) * (s - 1) * (s - 2) / 2,
                             -(s + 1) * s * (s - 2) / 2, (s + 1) * s * (s - 1) / 6])

        assert all(np.array_equal(cubic_weights(s), w(s)) for s in t)
        wV, wg, wh = (w(s) for s in t)
        weights = (wV[:, None, None] * wg[None, :, None] * wh[None, None, :]).ravel()
        assert np.array_equal(interpolate(stencil, *t), weights @ stencil)

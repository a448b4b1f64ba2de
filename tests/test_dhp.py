"""DHP online step: fixed point on the linear model, Newton target, bounded weights."""

import numpy as np
import pytest
from scipy.optimize import fsolve

from controller.design.schedule import MatrixSchedule
from controller.networks.pinn import initialise_networks
from controller.online.dhp import DHP_MATRICES, DHPAdapter, DHPConfig, FlownStep
from controller.online.prediction import AssumedModelPrediction, LinearPrediction


def _adapter(design, prediction, config=DHPConfig()):
    nets = initialise_networks(design)
    return nets, DHPAdapter(nets, prediction, MatrixSchedule(design, DHP_MATRICES), 1.0, config)


@pytest.mark.parametrize("index", [0, 17, 36])
def test_fixed_point_on_the_linear_model(design, index):
    pt = design.points[index]
    a = (pt.linear.op.V_fps, pt.linear.op.h_ft)
    nets, dhp = _adapter(design, LinearPrediction(pt.Aa, pt.Ba))
    before = (nets.action.V.copy(), nets.action.Wp.copy(), nets.critic.V.copy(), nets.critic.Wp.copy())
    xa = 1e-4 * np.array([3.0, 0.035, 0.05, 0.05, 6.0, 0.05])  # small: the networks are linear there
    u0 = nets.action(xa, a)
    flown = FlownStep(xa[:4], xa[4:], np.zeros(4), np.zeros(2), np.zeros(2), a[1], a)
    uD, xa_next, Phi, Gam, g0, g = dhp.action_target(flown, u0, pt.Ma, pt.Ra)
    assert np.linalg.norm(uD - u0) <= 1e-6 * np.linalg.norm(u0)
    assert np.allclose(uD, -pt.gains @ xa, rtol=1e-6)
    dhp.step(xa[:4], xa[4:], np.zeros(4), np.zeros(2), np.zeros(2), a[1], a)
    assert dhp.diagnostics["critic_target_gap_norm"] <= 1e-6 * np.linalg.norm(pt.Pa @ xa)
    assert not dhp.diagnostics["action_updated"] and not dhp.diagnostics["critic_updated"]
    after = (nets.action.V, nets.action.Wp, nets.critic.V, nets.critic.Wp)
    assert all(np.array_equal(b, c) for b, c in zip(before, after))


def test_newton_target_matches_fsolve_reference(design, params):
    pt = design.points[36]  # 211.74 ft/s, 5,000 ft
    op = pt.linear.op
    a = (op.V_fps, op.h_ft)
    nets, dhp = _adapter(design, AssumedModelPrediction(params, 0.05))
    x = op.x0 + np.array([4.0, 0.03, 0.04, 0.06])
    xi = np.array([5.0, 0.04])
    xa = np.concatenate([x - op.x0, xi])
    u0 = nets.action(xa, a)
    yc = op.x0[:2]
    uD, *_ = dhp.action_target(FlownStep(x, xi, op.x0, op.u0, yc, op.h_ft, a), u0, pt.Ma, pt.Ra)

    def g(u):  # eq 138 in full, as the thesis solved it with fsolve: Gam at u
        xn, xin, _, Gam = dhp.prediction.step_with_jacobians(x, xi, op.u0 + u, yc, op.h_ft)
        return pt.Ma.T @ xa + pt.Ra @ u + Gam.T @ nets.critic(np.concatenate([xn - op.x0, xin]), a)

    reference = fsolve(g, u0, xtol=1e-13)
    # Newton holds Gam at the network's output (a dropped second derivative of fD): its
    # root is fsolve's to within that term, ~2e-4 of the target here
    assert np.allclose(uD, reference, rtol=1e-3, atol=1e-9)
    assert np.linalg.norm(g(uD)) < 1e-2 * np.linalg.norm(g(u0))  # 99 % of the optimality error gone


def test_weights_stay_within_their_bound(design, params):
    pt = design.points[36]
    op = pt.linear.op
    a = (op.V_fps, op.h_ft)
    cfg = DHPConfig(action_step_init=1e-2, action_step_max=1e-1, critic_step_init=1e-2, critic_step_max=1e-1, bound=0.01)
    nets, dhp = _adapter(design, AssumedModelPrediction(params, 0.05), cfg)
    rng = np.random.default_rng(0)
    with np.errstate(all="raise"):
        for _ in range(200):
            x = op.x0 + rng.normal(size=4) * np.array([5.0, 0.03, 0.05, 0.05])
            dhp.step(x, rng.normal(size=2) * np.array([5.0, 0.05]), op.x0, op.u0, op.x0[:2], op.h_ft, a)
    assert dhp.diagnostics["action_weight_change_frac"] <= 1.0 + 1e-12
    assert dhp.diagnostics["critic_weight_change_frac"] <= 1.0 + 1e-12
    assert dhp.diagnostics["action_weight_change_frac"] > 0.5  # it did move, up to the bound
    for net in (nets.action, nets.critic):
        assert np.all(np.isfinite(net.V)) and np.all(np.isfinite(net.Wp))


def test_adaptation_keeps_the_network_structure(design, params):
    pt = design.points[10]
    op = pt.linear.op
    a = (op.V_fps, op.h_ft)
    nets, dhp = _adapter(design, AssumedModelPrediction(params, 0.05))
    zero_V, zero_Wp = nets.action.V == 0, nets.action.Wp == 0
    for k in range(20):
        x = op.x0 + np.array([3.0, 0.02, 0.01, 0.03]) * np.cos(0.3 * k)
        dhp.step(x, np.array([2.0, 0.01]), op.x0, op.u0, op.x0[:2], op.h_ft, a)
    assert np.all(nets.action.V[zero_V] == 0) and np.all(nets.action.Wp[zero_Wp] == 0)


def test_compiled_step_is_eqs_138_141_in_numpy(design, params):
    """One step away from the fixed point, the compiled step's output and critic target are
    the numpy statement of eqs 138 (through the returned target) and 141."""
    import copy

    pt = design.points[36]
    op = pt.linear.op
    a = (op.V_fps, op.h_ft)
    nets, dhp = _adapter(design, AssumedModelPrediction(params, 0.05))
    x, xi = op.x0 + np.array([4.0, 0.03, 0.04, 0.06]), np.array([5.0, 0.04])
    xa = np.concatenate([x - op.x0, xi])
    before = copy.deepcopy(nets)
    u0 = before.action(xa, a)
    uD, xa_next, Phi, Gam, *_ = dhp.action_target(FlownStep(x, xi, op.x0, op.u0, op.x0[:2], op.h_ft, a), u0,
                                                    pt.Ma, pt.Ra)
    u_new = dhp.step(x, xi, op.x0, op.u0, op.x0[:2], op.h_ft, a)
    assert dhp.diagnostics["action_updated"] and dhp.diagnostics["critic_updated"]
    assert np.allclose(u_new, nets.action(xa, a), rtol=1e-12)  # the adapted network's output
    assert not np.array_equal(nets.action.V, before.action.V)
    K_a = nets.action.jacobian(xa, a)
    lam_next = before.critic(xa_next + Gam @ (u_new - u0), a)
    dL_du = pt.Ma.T @ xa + pt.Ra @ u_new + Gam.T @ lam_next
    lamD = pt.Qa @ xa + pt.Ma @ u_new + Phi.T @ lam_next + K_a.T @ dL_du
    gap = np.linalg.norm(before.critic(xa, a) - lamD)
    assert dhp.diagnostics["critic_target_gap_norm"] == pytest.approx(gap, rel=1e-9)
    assert dhp.diagnostics["action_target_gap_norm"] == pytest.approx(np.linalg.norm(u0 - uD), rel=1e-9)


def test_the_compiled_prediction_is_each_prediction_classes(design, params):
    """``dhp_kernel.predict`` on each kind's arrays (``kernel_model``) gives the prediction and
    Jacobians of the class it stands for: the assumed model's RK4, idhp's incremental model,
    a linear map."""
    from controller.laws.idhp import prior_jacobians
    from controller.online.dhp_kernel import predict
    from controller.online.idhp import IDHPConfig, IncrementalPrediction
    from controller.online.incremental_model import IncrementalModel

    pt = design.points[36]
    incremental = IncrementalPrediction(
        IncrementalModel(*prior_jacobians(design, 211.74, 5000.0, 0.05), IDHPConfig(), 0.05), 0.05)
    incremental.anchor(np.array([211.0, 0.01, 0.0, 0.05]), np.array([0.5, -0.01]))
    x, xi, u, yc = np.array([211.3, 0.012, 0.002, 0.051]), np.array([1.0, 0.1]), np.array([0.52, -0.012]), \
        np.array([212.0, 0.02])
    for prediction in (AssumedModelPrediction(params, 0.05), incremental, LinearPrediction(pt.Aa, pt.Ba)):
        xn, xin, Phi, Gam = prediction.step_with_jacobians(x, xi, u, yc, 5000.0)
        z, jac = np.empty(6), np.empty((6, 8))
        predict(prediction.kernel_model(5000.0), x, xi, u, yc, z, jac)
        np.testing.assert_allclose(z, np.concatenate([xn, xin]), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(jac, np.hstack([Phi, Gam]), rtol=1e-13, atol=1e-15)


def test_a_saturated_control_leaves_the_action_network_and_a_frozen_critic_stays(design, params):
    pt = design.points[36]
    op = pt.linear.op
    a = (op.V_fps, op.h_ft)
    x, xi = op.x0 + np.array([4.0, 0.03, 0.04, 0.06]), np.array([5.0, 0.04])
    nets = initialise_networks(design)
    limits = (op.u0 + 1.0, op.u0 + 2.0)  # the set point's control itself is below the lower limit
    dhp = DHPAdapter(nets, AssumedModelPrediction(params, 0.05), MatrixSchedule(design, DHP_MATRICES), 1.0,
                     u_limits=limits, learns=(True, False))
    before = [w.copy() for w in (nets.action.V, nets.action.Wp, nets.critic.V, nets.critic.Wp)]
    for _ in range(5):
        dhp.step(x, xi, op.x0, op.u0, op.x0[:2], op.h_ft, a)
    assert not dhp.diagnostics["action_updated"] and not dhp.diagnostics["critic_updated"]
    assert dhp.diagnostics["critic_target_gap_norm"] > 0  # there was something to learn
    after = (nets.action.V, nets.action.Wp, nets.critic.V, nets.critic.Wp)
    assert all(np.array_equal(b, c) for b, c in zip(before, after))
    free = DHPAdapter(initialise_networks(design), AssumedModelPrediction(params, 0.05),
                      MatrixSchedule(design, DHP_MATRICES), 1.0)
    free.step(x, xi, op.x0, op.u0, op.x0[:2], op.h_ft, a)
    assert free.diagnostics["action_updated"] and free.diagnostics["critic_updated"]

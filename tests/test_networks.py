"""Algebraically initialised networks: exact gradients, mirror image, linear range, combination."""

import numpy as np
import pytest

from controller.assumed.vectors import INTEGRAL_SCALE, STATE_SCALE
from controller.networks.algebraic import train_network
from controller.networks.pinn import initialise_networks
from controller.networks.sigmoid import ScheduleNormaliser, combine

DEVIATION = np.array([3.0, np.radians(2.0), np.radians(3.0), np.radians(3.0)])  # issue 4's
INTEGRALS = np.array([6.0, 0.05])  # typical: 3 ft/s for 2 s, 1.5 deg for 2 s (ft s, rad s)


@pytest.fixture(scope="module")
def nets(design):
    return initialise_networks(design)


def _between_points(design, n=40, seed=3):
    """Flight conditions between the design points (inside their hull, off the points)."""
    rng = np.random.default_rng(seed)
    pts = design.schedule_fps_ft
    out = []
    while len(out) < n:
        i, j, k = rng.choice(len(pts), 3, replace=False)
        w = rng.dirichlet([1, 1, 1])
        out.append(w @ pts[[i, j, k]])
    return out


def test_action_jacobian_equals_gains_at_every_design_point(design, nets):
    for pt in design.points:
        a = (pt.linear.op.V_fps, pt.linear.op.h_ft)
        J = nets.action.jacobian(np.zeros(6), a)
        K = np.hstack([-pt.CB, -pt.CI])
        assert np.max(np.abs(J[:, :4] - K[:, :4]) / np.abs(K[:, :4]).max(axis=1, keepdims=True)) < 1e-6
        assert np.max(np.abs(J[:, 4:] - K[:, 4:]) / np.abs(K[:, 4:]).max(axis=1, keepdims=True)) < 1e-6


def test_critic_jacobian_equals_riccati_matrix_at_every_design_point(design, nets):
    for pt in design.points:
        J = nets.critic.jacobian(np.zeros(6), (pt.linear.op.V_fps, pt.linear.op.h_ft))
        assert np.max(np.abs(J - pt.Pa) / np.abs(pt.Pa).max(axis=1, keepdims=True)) < 1e-6


def test_outputs_are_exactly_zero_at_zero_deviation_across_the_envelope(design, nets):
    for a in [*_between_points(design), (160.0, 0.0), (300.0, 18000.0)]:
        assert np.all(nets.action(np.zeros(6), a) == 0.0)
        assert np.all(nets.critic(np.zeros(6), a) == 0.0)


def test_networks_stay_near_linear_over_flown_deviations(design, nets):
    # Each output is compared with its linear value relative to sum_k |K_jk x_k|, the size of
    # its terms: a sum such as CB x~ can cancel to ~0 for one deviation, where a relative
    # error says nothing about linearity (at 284 ft/s, 0 ft the elevator row cancels to 1e-4).
    xa = np.concatenate([DEVIATION, INTEGRALS])
    for pt in design.points:
        a = (pt.linear.op.V_fps, pt.linear.op.h_ft)
        fb = nets.action_parts(DEVIATION, np.zeros(2), a)
        assert np.all(np.abs(fb - (-pt.CB @ DEVIATION)) <= 0.02 * (np.abs(pt.CB) @ DEVIATION))
        it = nets.action_parts(np.zeros(4), INTEGRALS, a)
        assert np.all(np.abs(it - (-pt.CI @ INTEGRALS)) <= 0.02 * (np.abs(pt.CI) @ INTEGRALS))
        lam = nets.critic(xa, a)
        assert np.all(np.abs(lam - pt.Pa @ xa) <= 0.02 * (np.abs(pt.Pa) @ np.abs(xa)))


def test_combining_changes_no_output(design, nets):
    # the combined action network is the sum of its feedback and integral parts
    rng = np.random.default_rng(1)
    for a in _between_points(design, 10):
        xt, xi = rng.normal(size=4) * STATE_SCALE, rng.normal(size=2) * INTEGRAL_SCALE
        both = nets.action_parts(xt, xi, a)
        assert np.allclose(both, nets.action_parts(xt, np.zeros(2), a) + nets.action_parts(np.zeros(4), xi, a), rtol=1e-12)


def test_combine_reproduces_each_scalar_network(design):
    pts = design.schedule_fps_ft
    sch = ScheduleNormaliser.from_points(pts)
    rng = np.random.default_rng(0)
    parts = [
        (train_network(pts, np.array([-p.CB[j] for p in design.points]), STATE_SCALE, sch, rng)[0], range(4), (j,))
        for j in range(2)
    ]
    net = combine(parts, 4, 2, STATE_SCALE)
    x = np.array([2.0, 0.01, -0.02, 0.03])
    for a in _between_points(design, 5):
        assert net(x, a)[0] == pytest.approx(parts[0][0](x, a)[0], rel=1e-13)
        assert net(x, a)[1] == pytest.approx(parts[1][0](x, a)[0], rel=1e-13)


def test_thesis_construction_is_exact_but_badly_conditioned(design):
    """The thesis's square construction (eq 68-71) meets the gradients, as method.md reports,
    but with two scheduling inputs it is ill-conditioned and far from linear."""
    pts = design.schedule_fps_ft
    sch = ScheduleNormaliser.from_points(pts)
    C = np.array([-p.CB[1] for p in design.points])
    net, rep = train_network(pts, C, STATE_SCALE, sch, np.random.default_rng(0), method="thesis", f=4.0)
    assert rep.n_nodes == len(pts) and rep.cond_S > 1e6
    for a, c in zip(pts, C):
        assert np.allclose(net.jacobian(np.zeros(4), a)[0], c, rtol=1e-6, atol=1e-9 * np.abs(c).max())
    off = max(abs(net(DEVIATION, a)[0] - c @ DEVIATION) / abs(c @ DEVIATION) for a, c in zip(pts, C))
    assert off > 0.5  # method.md: off by 225 % at this deviation; ours is as far off


def test_jacobian_product_and_reused_layer_agree_with_the_jacobian(design, nets):
    rng = np.random.default_rng(5)
    for a in _between_points(design, n=5):
        xa = rng.normal(size=6) * np.concatenate([DEVIATION, INTEGRALS])
        layer = nets.critic.hidden(xa, a)
        J = nets.critic.jacobian(xa, a)
        M = rng.normal(size=(6, 2))
        assert np.allclose(nets.critic.jacobian_times(layer, M), J @ M, rtol=1e-12, atol=1e-12 * np.abs(J @ M).max())
        assert np.array_equal(nets.critic.jacobian_at(layer), J)
        assert np.array_equal(nets.critic.output(layer), nets.critic(xa, a))

"""The compiled kernels' faster loops of stop 24 give the values of the loops they replaced, to
the bit (issue 13), in the manner of ``tests/test_loop_fast_paths.py``.

Each reference below is the replaced code, written out in plain Python (the same IEEE
operations in the same order; ``math.exp`` is the C library's, as the compiled code's): the
flown numbers must not change when the loop is made faster.
"""

import math

import numpy as np

from controller.networks.sigmoid import node_outputs, zero_node_outputs


def _same(a, b) -> bool:
    """Equal to the bit (signed zeros included)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


def _sigmoid_exp(n: float) -> float:
    """The replaced per-node sigmoid, ``1 - 2 / (e^n + 1)`` (the C library's ``exp`` gives inf
    where Python's raises)."""
    try:
        e = math.exp(n)
    except OverflowError:
        e = math.inf
    return 1.0 - 2.0 / (e + 1.0)


def _node_outputs_a_node_at_a_time(Wp, n0, p, p_scale):
    """``node_outputs`` before stop 24: each node's input summed over the deviation inputs in turn."""
    pn = [float(p[j]) / float(p_scale[j]) for j in range(p.shape[0])]
    s = []
    for i in range(Wp.shape[0]):
        n = float(n0[i])
        for j in range(len(pn)):
            n += float(Wp[i, j]) * pn[j]
        s.append(_sigmoid_exp(n))
    return np.array(s), np.array(pn)


def test_node_outputs_an_input_at_a_time_equal_a_node_at_a_time():
    rng = np.random.default_rng(25)
    for trial in range(40):
        nodes, inputs = int(rng.integers(1, 300)), int(rng.integers(1, 8))
        Wp = rng.normal(size=(nodes, inputs)) * 10.0 ** rng.uniform(-2, 1)
        Wp[rng.random(Wp.shape) < 0.4] = 0.0  # a combined network's zero blocks
        n0 = rng.normal(size=nodes) * 3.0
        p, p_scale = rng.normal(size=inputs) * 10.0 ** rng.uniform(-6, 2), rng.uniform(0.1, 5.0, inputs)
        if trial % 10 == 0:  # node inputs beyond the exponential's range, and exact zeros
            p[0], n0[: nodes // 2] = 1e6 * (-1) ** trial, 0.0
        s, pn = np.empty(nodes), np.empty(inputs)
        node_outputs(Wp, n0, p, p_scale, s, pn)
        s_ref, pn_ref = _node_outputs_a_node_at_a_time(Wp, n0, p, p_scale)
        assert _same(s, s_ref) and _same(pn, pn_ref)


def test_zero_node_outputs_equal_the_per_node_sigmoid():
    rng = np.random.default_rng(26)
    for _ in range(40):
        nodes = int(rng.integers(1, 300))
        Wa, d = rng.normal(size=(nodes, 2)) * 5.0, rng.normal(size=nodes)
        a, offset, scale = rng.normal(size=2), rng.normal(size=2), rng.uniform(0.5, 2.0, 2)
        s0 = np.empty(nodes)
        n0 = zero_node_outputs(Wa, d, a, offset, scale, s0)
        assert _same(n0, np.dot(Wa, (a - offset) / scale) + d)
        assert _same(s0, [_sigmoid_exp(float(n)) for n in n0])

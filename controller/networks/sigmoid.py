"""Sigmoidal networks of the controller, mirrored and combinable (thesis eqs 50-71, 121-137).

A network maps deviation inputs ``p`` (state deviations, integral states or the augmented
state, divided by their typical amplitudes) and scheduling inputs ``a`` (normalised V and h)
to outputs through one hidden layer:

    z(p, a) = V [ s(Wp p + Wa a + d) - s(Wa a + d) ],      s(n) = (e^n - 1)/(e^n + 1) = tanh(n/2)

The subtraction is the mirror image of Figs 12-13: the output is exactly zero at zero
deviation for every flight condition, not only at the design points, and the output bias
cancels. Several scalar networks with their own hidden nodes combine into one vector-output
network by stacking their hidden layers (block rows of the input weights, block columns of
the output weights, eqs 122-137): no output changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from controller.compiled import compiled


def sigmoid(n):
    """``s(n) = (e^n - 1)/(e^n + 1) = tanh(n/2)`` (thesis eq 50), bounded in (-1, 1)."""
    return np.tanh(0.5 * n)


def sigmoid_slope(n):
    """``s'(n) = (1 - s(n)^2) / 2``."""
    return 0.5 * (1.0 - np.tanh(0.5 * n) ** 2)


@dataclass(frozen=True)
class ScheduleNormaliser:
    """Maps ``a = [V_fps, h_ft]`` to centred, unit-scale scheduling inputs."""

    offset: np.ndarray
    scale: np.ndarray

    @classmethod
    def from_points(cls, points_fps_ft: np.ndarray) -> "ScheduleNormaliser":
        """Centre on the design points' mid-range, scale by their half-range."""
        lo, hi = points_fps_ft.min(axis=0), points_fps_ft.max(axis=0)
        return cls(offset=0.5 * (lo + hi), scale=0.5 * (hi - lo))

    def __call__(self, a) -> np.ndarray:
        return (np.asarray(a, float) - self.offset) / self.scale


class HiddenLayer:
    """One evaluation of a network's hidden layer at ``(p, a)``, for reuse.

    Attributes
    ----------
    s, s0 : ndarray, shape (H,)
        Node outputs at the deviation and at zero deviation (same ``a``).
    p_normalised : ndarray, shape (e,)
        The deviation inputs divided by their typical amplitudes.
    """

    __slots__ = ("s", "s0", "p_normalised", "_slope")

    def __init__(self, s: np.ndarray, s0: np.ndarray, p_normalised: np.ndarray):
        self.s, self.s0, self.p_normalised = s, s0, p_normalised
        self._slope = None

    @property
    def slope(self) -> np.ndarray:
        """``s'(n) = (1 - s^2) / 2`` at the deviation (evaluated once per layer)."""
        if self._slope is None:
            self._slope = node_slopes(self.s)
        return self._slope


@compiled
def _sigmoid_exp(n: float) -> float:
    """Eq 50's ``s(n) = (e^n - 1)/(e^n + 1)`` as ``1 - 2 / (e^n + 1)`` (:func:`node_outputs`)."""
    return 1.0 - 2.0 / (math.exp(n) + 1.0)


@compiled
def node_slopes(s):
    """``s'(n) = (1 - s^2) / 2`` from the node outputs ``s``."""
    return 0.5 * (1.0 - s * s)


@compiled
def node_outputs(Wp, n0, p, p_scale, s, pn):
    """The hidden layer at a deviation, in place: ``pn = p / p_scale`` and
    ``s = sigmoid(n0 + Wp pn)``, the sigmoid in eq 50's exponential form
    ``1 - 2 / (e^n + 1)`` (within 2 ulp of numpy's ``tanh(n/2)``; one exponential is a third of
    a ``tanh``'s cost, and the online phase evaluates ~6,000 nodes a control step). A node
    input beyond the exponential's range gives ``e^n = inf`` and ``s = 1`` exactly.

    Each node input is summed in the order ``n0 + Wp[:, 0] pn[0] + Wp[:, 1] pn[1] + ...``,
    an input at a time over all the nodes (independent sums, which the processor overlaps,
    where a node at a time waits on each addition), then their sigmoids: the same values as
    a node at a time."""
    e = p.shape[0]
    for j in range(e):
        pn[j] = p[j] / p_scale[j]
    s[:] = n0
    for j in range(e):
        pj = pn[j]
        for i in range(Wp.shape[0]):
            s[i] += Wp[i, j] * pj
    for i in range(s.shape[0]):
        s[i] = _sigmoid_exp(s[i])


@compiled
def zero_node_outputs(Wa, d, a, offset, scale, s0):
    """The hidden layer at zero deviation, in place: ``n0 = Wa (a - offset) / scale + d``
    (returned) and ``s0 = sigmoid(n0)`` (as :func:`node_outputs`)."""
    n0 = np.dot(Wa, (a - offset) / scale) + d
    for i in range(n0.shape[0]):
        s0[i] = _sigmoid_exp(n0[i])
    return n0


@compiled
def evaluate(Wp, Wa, d, V, p_scale, offset, scale, p, a):
    """``z(p, a) = V [s(n0 + Wp p / p_scale) - s(n0)]`` in one call (the arguments of
    :meth:`MirroredNetwork.arrays`): :func:`zero_node_outputs`, :func:`node_outputs` and the
    output product, the same values as the three calls."""
    s0, s, pn = np.empty(d.shape[0]), np.empty(d.shape[0]), np.empty(p.shape[0])
    n0 = zero_node_outputs(Wa, d, a, offset, scale, s0)
    node_outputs(Wp, n0, p, p_scale, s, pn)
    return layer_output(V, s, s0)


@compiled
def layer_output(V, s, s0):
    """``V (s - s0)``."""
    return np.dot(V, s - s0)


@compiled
def layer_jacobian(V, slope, Wp, p_scale):
    """``(V diag(s')) Wp / p_scale``."""
    return np.dot(V * slope, Wp) / p_scale


@compiled
def layer_jacobian_times(V, slope, Wp, M, p_scale):
    """``V (s' * (Wp (M / p_scale)))``."""
    return np.dot(V, slope[:, None] * np.dot(Wp, M / p_scale[:, None]))


@dataclass
class MirroredNetwork:
    """Mirrored sigmoidal network ``z(p, a)`` with physical-unit deviation inputs.

    ``Wa`` and ``d`` (the scheduling layer) are fixed once the network is built: online
    adaptation moves ``V`` and ``Wp`` only. The scheduling layer's outputs at the last ``a``
    are therefore cached (a control step evaluates a network several times at one ``a``).

    Attributes
    ----------
    Wp : ndarray, shape (H, e)
        Input-to-node weights of the (normalised) deviation inputs.
    Wa : ndarray, shape (H, 2)
        Input-to-node weights of the normalised scheduling inputs.
    d : ndarray, shape (H,)
        Node biases.
    V : ndarray, shape (m, H)
        Output weights.
    p_scale : ndarray, shape (e,)
        Typical amplitude of each deviation input (physical units per unit input).
    schedule : ScheduleNormaliser
        Normalisation of ``a``.
    """

    Wp: np.ndarray
    Wa: np.ndarray
    d: np.ndarray
    V: np.ndarray
    p_scale: np.ndarray
    schedule: ScheduleNormaliser
    _zero: tuple = field(default=(None, None, None), init=False, repr=False, compare=False)

    def _zero_layer(self, a):
        """``(n0, s(n0))`` at ``a``: the scheduling layer, cached for the last ``a``."""
        key = (float(a[0]), float(a[1]))
        if self._zero[0] != key:
            sched = self.schedule
            s0 = np.empty(self.d.shape[0])
            n0 = zero_node_outputs(self.Wa, self.d, np.array(key), sched.offset, sched.scale, s0)
            self._zero = (key, n0, s0)
        return self._zero[1], self._zero[2]

    def hidden(self, p, a) -> HiddenLayer:
        """The hidden layer at ``(p, a)`` (see :class:`HiddenLayer`)."""
        n0, s0 = self._zero_layer(a)
        p = np.asarray(p, float)
        s, pn = np.empty(n0.shape[0]), np.empty(p.shape[0])
        node_outputs(self.Wp, n0, p, self.p_scale, s, pn)
        return HiddenLayer(s=s, s0=s0, p_normalised=pn)

    def output(self, layer: HiddenLayer) -> np.ndarray:
        """``z`` from an evaluated hidden layer."""
        return layer_output(self.V, layer.s, layer.s0)

    def jacobian_at(self, layer: HiddenLayer) -> np.ndarray:
        """``dz/dp`` (physical units) from an evaluated hidden layer."""
        return layer_jacobian(self.V, layer.slope, self.Wp, self.p_scale)

    def jacobian_times(self, layer: HiddenLayer, M: np.ndarray) -> np.ndarray:
        """``(dz/dp) M`` from an evaluated hidden layer, without forming ``dz/dp``: cheaper
        when ``M`` has fewer columns than the network has deviation inputs."""
        return layer_jacobian_times(self.V, layer.slope, self.Wp, M, self.p_scale)

    def __call__(self, p, a) -> np.ndarray:
        """Outputs ``z(p, a)`` (exactly zero at ``p = 0``)."""
        return evaluate(*self.arrays(), np.asarray(p, float), np.asarray(a, float))

    def jacobian(self, p, a) -> np.ndarray:
        """``dz/dp`` in physical units, shape (m, e)."""
        return self.jacobian_at(self.hidden(p, a))

    def arrays(self) -> tuple:
        """``(Wp, Wa, d, V, p_scale, offset, scale)``: what a compiled evaluation reads (the
        online phase's, ``controller.online.dhp_kernel``); ``Wp`` and ``V`` are the network's
        own, adapted in place."""
        sched = self.schedule
        return (self.Wp, self.Wa, self.d, self.V, self.p_scale, np.asarray(sched.offset, float),
                np.asarray(sched.scale, float))

    @property
    def n_nodes(self) -> int:
        return self.Wp.shape[0]


def combine(parts, n_inputs: int, n_outputs: int, p_scale: np.ndarray) -> MirroredNetwork:
    """Stack networks into one vector-output network (eqs 122-137, Figs 18-19).

    Parameters
    ----------
    parts : sequence of (MirroredNetwork, input_index, output_index)
        Each part reads the combined deviation inputs ``input_index`` and adds its outputs
        to the combined outputs ``output_index``. All parts share one schedule normaliser.
    n_inputs, n_outputs : int
        Size of the combined deviation input and output.
    p_scale : ndarray, shape (n_inputs,)
        Typical amplitudes of the combined inputs; each part's must agree with it.
    """
    Wp_rows, Wa_rows, d_parts, V_cols = [], [], [], []
    schedule = parts[0][0].schedule
    for net, in_idx, out_idx in parts:
        in_idx, out_idx = list(in_idx), list(out_idx)
        if not np.allclose(p_scale[in_idx], net.p_scale) or net.schedule is not schedule:
            raise ValueError("parts must share input scaling and schedule normalisation")
        wp = np.zeros((net.n_nodes, n_inputs))
        wp[:, in_idx] = net.Wp
        v = np.zeros((n_outputs, net.n_nodes))
        v[out_idx, :] = net.V
        Wp_rows.append(wp)
        Wa_rows.append(net.Wa)
        d_parts.append(net.d)
        V_cols.append(v)
    return MirroredNetwork(
        Wp=np.vstack(Wp_rows), Wa=np.vstack(Wa_rows), d=np.concatenate(d_parts), V=np.hstack(V_cols),
        p_scale=np.asarray(p_scale, float), schedule=schedule,
    )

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

from dataclasses import dataclass, field

import numpy as np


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

    __slots__ = ("s", "s0", "p_normalised")

    def __init__(self, s: np.ndarray, s0: np.ndarray, p_normalised: np.ndarray):
        self.s, self.s0, self.p_normalised = s, s0, p_normalised

    @property
    def slope(self) -> np.ndarray:
        """``s'(n) = (1 - s^2) / 2`` at the deviation."""
        return 0.5 * (1.0 - self.s**2)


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
            n0 = self.Wa @ self.schedule(a) + self.d
            self._zero = (key, n0, sigmoid(n0))
        return self._zero[1], self._zero[2]

    def hidden(self, p, a) -> HiddenLayer:
        """The hidden layer at ``(p, a)`` (see :class:`HiddenLayer`)."""
        n0, s0 = self._zero_layer(a)
        pn = np.asarray(p, float) / self.p_scale
        return HiddenLayer(s=sigmoid(n0 + self.Wp @ pn), s0=s0, p_normalised=pn)

    def output(self, layer: HiddenLayer) -> np.ndarray:
        """``z`` from an evaluated hidden layer."""
        return self.V @ (layer.s - layer.s0)

    def jacobian_at(self, layer: HiddenLayer) -> np.ndarray:
        """``dz/dp`` (physical units) from an evaluated hidden layer."""
        return (self.V * layer.slope) @ self.Wp / self.p_scale

    def jacobian_times(self, layer: HiddenLayer, M: np.ndarray) -> np.ndarray:
        """``(dz/dp) M`` from an evaluated hidden layer, without forming ``dz/dp``: cheaper
        when ``M`` has fewer columns than the network has deviation inputs."""
        return self.V @ (layer.slope[:, None] * (self.Wp @ (M / self.p_scale[:, None])))

    def __call__(self, p, a) -> np.ndarray:
        """Outputs ``z(p, a)`` (exactly zero at ``p = 0``)."""
        return self.output(self.hidden(p, a))

    def jacobian(self, p, a) -> np.ndarray:
        """``dz/dp`` in physical units, shape (m, e)."""
        return self.jacobian_at(self.hidden(p, a))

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

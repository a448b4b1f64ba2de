"""Schedules of per-design-point matrices over the flight condition a = [V, h].

Rule: inside the convex hull of the design points (the IR), linear interpolation over the
Delaunay triangulation in normalised (V / 100 ft/s, h / 10,000 ft); outside it (the ER), the
matrices of the nearest design point in the same normalised coordinates, held constant.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from controller.compiled import compiled
from controller.design.phase import Design

#: Barycentric weights this far below zero still count as inside a triangle (rounding), as
#: in ``scipy.spatial.Delaunay.find_simplex``.
_INSIDE_TOLERANCE = 100 * np.finfo(float).eps


@compiled
def _blend(table, i, j, k, wi, wj, wk):
    """``wi table[i] + wj table[j] + wk table[k]``, summed left to right (numpy's values for
    the expression, in one call instead of five on ~70-element rows)."""
    row = np.empty(table.shape[1])
    for c in range(table.shape[1]):
        row[c] = wi * table[i, c] + wj * table[j, c] + wk * table[k, c]
    return row


class MatrixSchedule:
    """Interpolated design matrices, e.g. ``MatrixSchedule(design, ("CB", "CI"))(V, h)``.

    Parameters
    ----------
    design : Design
        The schedule's design points.
    names : sequence of str
        Attributes of :class:`controller.design.phase.PointDesign` to schedule (``CB``, ``CI``,
        ``Pa``, ``Qa``, ``Ma``, ``Ra``, ...).
    """

    def __init__(self, design: Design, names):
        self._scale = tuple(float(v) for v in design.regions.scale)
        pts = design.schedule_fps_ft / np.array(self._scale)
        first = design.points[0]
        self.shapes = [getattr(first, n).shape for n in names]
        ends = np.cumsum([getattr(first, n).size for n in names])
        self._parts = [slice(int(end - getattr(first, n).size), int(end)) for n, end in zip(names, ends)]
        self._table = np.array([np.concatenate([getattr(p, n).ravel() for n in names]) for p in design.points])
        self._points = pts
        self._tri = Delaunay(pts)
        self._transforms = self._tri.transform.tolist()  # per triangle: 2x2 inverse, then its reference corner
        self._corners = self._tri.simplices.tolist()
        self._cache = (None, None)
        self._simplex = -1

    def _barycentric(self, simplex: int, a) -> tuple[float, float, float]:
        """Barycentric weights of ``a`` in triangle ``simplex`` of the triangulation."""
        (t00, t01), (t10, t11), (r0, r1) = self._transforms[simplex]
        d0, d1 = a[0] - r0, a[1] - r1
        b0, b1 = t00 * d0 + t01 * d1, t10 * d0 + t11 * d1
        return b0, b1, 1.0 - b0 - b1

    def __call__(self, V_fps: float, h_ft: float) -> tuple:
        """The scheduled matrices at the flight condition, in the order of ``names``."""
        if self._cache[0] == (V_fps, h_ft):
            return self._cache[1]
        a = (float(V_fps) / self._scale[0], float(h_ft) / self._scale[1])
        weights = None
        if self._simplex >= 0:  # a flight moves slowly: try the last triangle first
            weights = self._barycentric(self._simplex, a)
            weights = weights if min(weights) >= -_INSIDE_TOLERANCE else None
        if weights is None:
            self._simplex = int(self._tri.find_simplex(np.array(a)))
            weights = self._barycentric(self._simplex, a) if self._simplex >= 0 else None
        if weights is not None:
            row = _blend(self._table, *self._corners[self._simplex], *weights)
        else:
            row = self._table[int(np.argmin(np.sum((self._points - np.array(a)) ** 2, axis=1)))]
        matrices = tuple([row[part].reshape(shape) for part, shape in zip(self._parts, self.shapes)])
        self._cache = ((V_fps, h_ft), matrices)
        return self._cache[1]


class GainSchedule(MatrixSchedule):
    """``CB(a)``, ``CI(a)``: the gain-scheduled PI-LQR."""

    def __init__(self, design: Design):
        super().__init__(design, ("CB", "CI"))

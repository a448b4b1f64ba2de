"""Schedules of per-design-point matrices over the flight condition a = [V, h].

Rule: inside the convex hull of the design points (the IR), linear interpolation over the
Delaunay triangulation in normalised (V / 100 ft/s, h / 10,000 ft); outside it (the ER), the
matrices of the nearest design point in the same normalised coordinates, held constant.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from .design import Design


class MatrixSchedule:
    """Interpolated design matrices, e.g. ``MatrixSchedule(design, ("CB", "CI"))(V, h)``.

    Parameters
    ----------
    design : Design
        The schedule's design points.
    names : sequence of str
        Attributes of :class:`controller.design.PointDesign` to schedule (``CB``, ``CI``,
        ``Pa``, ``Qa``, ``Ma``, ``Ra``, ...).
    """

    def __init__(self, design: Design, names):
        self.scale = design.regions.scale
        pts = design.schedule_fps_ft / self.scale
        first = design.points[0]
        self.shapes = [getattr(first, n).shape for n in names]
        self._table = np.array([np.concatenate([getattr(p, n).ravel() for n in names]) for p in design.points])
        self._points = pts
        self._tri = Delaunay(pts)
        self._cache = (None, None)

    def __call__(self, V_fps: float, h_ft: float) -> tuple:
        """The scheduled matrices at the flight condition, in the order of ``names``."""
        if self._cache[0] == (V_fps, h_ft):
            return self._cache[1]
        a = np.array([V_fps, h_ft]) / self.scale
        simplex = int(self._tri.find_simplex(a))
        if simplex >= 0:  # barycentric weights in the triangle holding a
            T = self._tri.transform[simplex]
            b = T[:2] @ (a - T[2])
            row = np.append(b, 1.0 - b.sum()) @ self._table[self._tri.simplices[simplex]]
        else:
            row = self._table[int(np.argmin(np.sum((self._points - a) ** 2, axis=1)))]
        out, start = [], 0
        for shape in self.shapes:
            size = int(np.prod(shape))
            out.append(row[start : start + size].reshape(shape))
            start += size
        self._cache = ((V_fps, h_ft), tuple(out))
        return self._cache[1]


class GainSchedule(MatrixSchedule):
    """``CB(a)``, ``CI(a)``: the gain-scheduled PI-LQR."""

    def __init__(self, design: Design):
        super().__init__(design, ("CB", "CI"))

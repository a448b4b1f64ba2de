"""The gain schedule: barycentric interpolation over the Delaunay triangulation (the IR), the
nearest design point outside it (the ER)."""

import numpy as np
from scipy.spatial import Delaunay

from controller.design.schedule import GainSchedule


class _Reference:
    """The rule written directly with scipy: find the triangle, weight its corners."""

    def __init__(self, design):
        self.scale = design.regions.scale
        self.points = design.schedule_fps_ft / self.scale
        self.table = np.array([np.concatenate([p.CB.ravel(), p.CI.ravel()]) for p in design.points])
        self.tri = Delaunay(self.points)

    def __call__(self, V_fps, h_ft):
        a = np.array([V_fps, h_ft]) / self.scale
        simplex = int(self.tri.find_simplex(a))
        if simplex < 0:
            return self.table[int(np.argmin(np.sum((self.points - a) ** 2, axis=1)))]
        T = self.tri.transform[simplex]
        b = T[:2] @ (a - T[2])
        return np.append(b, 1.0 - b.sum()) @ self.table[self.tri.simplices[simplex]]


def test_equals_the_rule_along_a_wandering_flight(design):
    # the schedule tries the last triangle first: along a path that crosses triangles and
    # leaves the hull it must give exactly what a fresh triangle search gives
    schedule = GainSchedule(design)
    reference = _Reference(design)
    tri = reference.tri
    lo, hi = design.schedule_fps_ft.min(axis=0), design.schedule_fps_ft.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.6 * (hi - lo)  # reaches 10 % beyond the points
    triangles = []
    for t in np.linspace(0.0, 1.0, 4000):  # a slow Lissajous sweep of the envelope and beyond
        V, h = centre + half * np.array([np.sin(2 * np.pi * 3 * t), np.sin(2 * np.pi * 2 * t + 0.5)])
        CB, CI = schedule(V, h)
        ref = reference(V, h)
        assert np.allclose(np.concatenate([CB.ravel(), CI.ravel()]), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
        triangles.append(int(tri.find_simplex(np.array([V, h]) / design.regions.scale)))
    assert -1 in triangles and len(set(triangles)) > 20  # both branches, most triangles


def test_design_points_give_their_own_gains(design):
    schedule = GainSchedule(design)
    for pt in design.points:
        CB, CI = schedule(pt.linear.op.V_fps, pt.linear.op.h_ft)
        assert np.allclose(CB, pt.CB, rtol=1e-12) and np.allclose(CI, pt.CI, rtol=1e-12)

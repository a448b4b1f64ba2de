"""Gain schedule: PI-LQR gains interpolated over the design points in (V, h).

Rule: inside the convex hull of the design points (the IR), linear interpolation over the
Delaunay triangulation in normalised (V / 100 ft/s, h / 10,000 ft); outside it (the ER), the
gains of the nearest design point in the same normalised coordinates, held constant.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

from .design import Design
from .vectors import N_CONTROL, N_OUTPUT, N_STATE


class GainSchedule:
    """``CB(a)``, ``CI(a)`` for a = [V_fps, h_ft]."""

    def __init__(self, design: Design):
        self.scale = design.regions.scale
        pts = design.schedule_fps_ft / self.scale
        table = np.array([np.concatenate([p.CB.ravel(), p.CI.ravel()]) for p in design.points])
        self._linear = LinearNDInterpolator(pts, table)
        self._nearest = NearestNDInterpolator(pts, table)
        self._cache = (None, None)

    def __call__(self, V_fps: float, h_ft: float):
        """Return ``(CB, CI)`` at the flight condition."""
        if self._cache[0] == (V_fps, h_ft):
            return self._cache[1]
        a = np.array([[V_fps, h_ft]]) / self.scale
        row = self._linear(a)[0]
        if not np.all(np.isfinite(row)):
            row = self._nearest(a)[0]
        n_cb = N_CONTROL * N_STATE
        gains = row[:n_cb].reshape(N_CONTROL, N_STATE), row[n_cb:].reshape(N_CONTROL, N_OUTPUT)
        self._cache = ((V_fps, h_ft), gains)
        return gains

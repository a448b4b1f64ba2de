"""Flight envelope of the assumed model and the design-point grid (eqs 72-75, Figs 8-9).

Lower speeds: the stall speed (eq 72) and the speed for minimum thrust (eq 75), which the
thesis uses as the lower edge of the design region to stay off the back side of the power
curve. Upper speed: the maximum level speed at full throttle. The textbook form of eq 74
(parabolic polar, ``T V = P_A``) is kept for cross-checking; the envelope itself is computed
from the model's own trim, so it includes the alpha dependence of lift and thrust.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import Delaunay

from controller.assumed.atmosphere import density_slugft3
from controller.assumed.model import cl_max
from controller.assumed.params import ModelParams
from controller.assumed.propulsion import power_available_ftlbfps, thrust_lbf
from controller.assumed.trim import solve_level_trim
from controller.errors import DesignError, EnvelopeError

SERVICE_CEILING_ROC_FPS = 100.0 / 60.0  # 100 ft/min, the service-ceiling definition
#: The service ceiling is searched up to here (the tropopause, the atmosphere model's top, rounded down).
CEILING_SEARCH_TOP_FT = 36000.0
_V_SEARCH_MAX_FPS = 600.0
#: The maximum-level-speed search starts at the minimum-thrust speed, or this multiple of the
#: stall speed where that is in the stall (a flat polar: the stock dr1's, Camel's).
LEVEL_SEARCH_STALL_RATIO = 1.1
#: There the best rate of climb is searched from the stall speed to this multiple of it (the
#: 0.6-1.6 x minimum-thrust-speed window would hold a few speeds or none above the stall).
CLIMB_SEARCH_STALL_RATIO = 2.5


def stall_speed_fps(h_ft, p: ModelParams, CL_max: float | None = None):
    """Stall speed ``sqrt(2 W / (rho S CL_max))`` (eq 72), ft/s true airspeed.

    ``CL_max``: ``cl_max(p)`` when given (a caller evaluating many altitudes of one model).
    """
    CL_max = cl_max(p) if CL_max is None else CL_max
    return np.sqrt(2.0 * p.W_lbf / (density_slugft3(h_ft) * p.S_ft2 * CL_max))


def min_thrust_speed_fps(h_ft, p: ModelParams):
    """Speed for minimum thrust (minimum drag), ``sqrt(2W/(rho S) sqrt(CDk/CD0))`` (eq 75)."""
    return np.sqrt(2.0 * p.W_lbf / (density_slugft3(h_ft) * p.S_ft2) * np.sqrt(p.failures.cdk_scale * p.CDk / p.CD0))


def max_speed_textbook_fps(h_ft: float, p: ModelParams) -> float:
    """Largest real root of eq 74: ``CD0 rho S V^4 / 2 + 2 W^2 CDk / (rho S) = P_A V``.

    ``P_A = eta P(h)`` at full throttle (constant-efficiency propeller). A cross-check of
    :func:`max_level_speed_fps`, which uses the full model.
    """
    rho = density_slugft3(h_ft)
    pa = p.failures.thrust_scale * p.prop_efficiency * power_available_ftlbfps(h_ft, 1.0, p)
    roots = np.roots([0.5 * p.CD0 * rho * p.S_ft2, 0.0, 0.0, -pa, 2.0 * p.W_lbf**2 * p.failures.cdk_scale * p.CDk / (rho * p.S_ft2)])
    real = roots[np.abs(roots.imag) < 1e-9].real
    return float(real.max()) if real.size else float("nan")


def _level_throttle(V_fps: float, h_ft: float, p: ModelParams) -> float:
    z, res, _, _ = solve_level_trim(V_fps, h_ft, p)
    return float(z[1]) if np.max(np.abs(res)) < 1e-8 else float("nan")


@functools.lru_cache(maxsize=256)
def max_level_speed_fps(h_ft: float, p: ModelParams) -> float:
    """Maximum level speed: where the trimmed throttle reaches 1 (model trim, eq 74's role).

    Returns NaN above the absolute ceiling (no speed with trim throttle <= 1). Memoised on
    ``(h_ft, p)`` (a model search; every flight's set-up and scenario check asks it).
    """
    v_lo = max(float(min_thrust_speed_fps(h_ft, p)), LEVEL_SEARCH_STALL_RATIO * float(stall_speed_fps(h_ft, p)))
    if not _level_throttle(v_lo, h_ft, p) < 1.0:
        return float("nan")
    v_hi = v_lo
    while _level_throttle(v_hi, h_ft, p) < 1.0:
        v_hi += 25.0
        if v_hi > _V_SEARCH_MAX_FPS:
            return float("nan")
    return float(brentq(lambda v: _level_throttle(v, h_ft, p) - 1.0, v_hi - 25.0, v_hi, xtol=1e-6))


def max_rate_of_climb_fps(h_ft: float, p: ModelParams) -> float:
    """Best rate of climb at full throttle, ``max_V (T V - D V) / W`` (eq 73).

    Drag from the polar at the level-flight lift coefficient (small climb angles).
    """
    rho = density_slugft3(h_ft)
    v_md, v_stall = float(min_thrust_speed_fps(h_ft, p)), float(stall_speed_fps(h_ft, p))
    if v_md < v_stall:  # a flat polar, its minimum-drag speed in the stall (the stock dr1's): above the stall
        speeds = np.linspace(v_stall, CLIMB_SEARCH_STALL_RATIO * v_stall, 201)[1:]
    else:
        speeds = np.linspace(0.6 * v_md, 1.6 * v_md, 201)
        speeds = speeds[speeds > v_stall]
    qbar_S = 0.5 * rho * speeds**2 * p.S_ft2
    drag = qbar_S * (p.CD0 + p.failures.cdk_scale * p.CDk * (p.W_lbf / qbar_S) ** 2)
    roc = (thrust_lbf(speeds, h_ft, 1.0, p) - drag) * speeds / p.W_lbf
    return float(roc.max())


def service_ceiling_ft(p: ModelParams) -> float:
    """Altitude at which the best rate of climb falls to 100 ft/min.

    Raises
    ------
    EnvelopeError
        When the best rate of climb is below 100 ft/min at sea level already, or still above
        it at :data:`CEILING_SEARCH_TOP_FT` (a model no aircraft of this class is: the c182's
        at a weight of 1 lbf climbed at 4.9e4 ft/min there).
    """
    def excess(h_ft: float) -> float:
        return max_rate_of_climb_fps(h_ft, p) - SERVICE_CEILING_ROC_FPS

    low, high = excess(0.0), excess(CEILING_SEARCH_TOP_FT)
    if not low > 0.0:
        raise EnvelopeError(f"its best rate of climb at sea level is {60.0 * (low + SERVICE_CEILING_ROC_FPS):.4g} "
                            f"ft/min, under the 100 ft/min of a service ceiling: it cannot climb (check its weight, "
                            f"power and drag)")
    if not high < 0.0:
        raise EnvelopeError(f"its best rate of climb is still {60.0 * (high + SERVICE_CEILING_ROC_FPS):.4g} ft/min "
                            f"at {CEILING_SEARCH_TOP_FT:.0f} ft, the top of the atmosphere model: no service ceiling "
                            f"(check its weight, power and drag)")
    return float(brentq(excess, 0.0, CEILING_SEARCH_TOP_FT, xtol=1.0))


@dataclass(frozen=True)
class Envelope:
    """Envelope boundaries against altitude (all ft/s true airspeed)."""

    h_ft: np.ndarray
    stall_fps: np.ndarray
    min_thrust_fps: np.ndarray
    max_level_fps: np.ndarray
    service_ceiling_ft: float


def flight_envelope(p: ModelParams, h_max_ft: float | None = None, n: int = 41) -> Envelope:
    """Tabulate stall, minimum-thrust and maximum level speed from sea level upward."""
    ceiling = service_ceiling_ft(p)
    h = np.linspace(0.0, h_max_ft if h_max_ft is not None else ceiling, n)
    return Envelope(
        h_ft=h,
        stall_fps=stall_speed_fps(h, p),
        min_thrust_fps=min_thrust_speed_fps(h, p),
        max_level_fps=np.array([max_level_speed_fps(float(hh), p) for hh in h]),
        service_ceiling_ft=ceiling,
    )


def design_grid(p: ModelParams, altitudes_ft, n_speeds: int, upper_margin_fps: float, extra_points=(),
                stall_margin: float | None = None) -> np.ndarray:
    """Design points ``[(V_fps, h_ft), ...]`` on and inside the design region.

    At each altitude, ``n_speeds`` speeds evenly spaced from the minimum-thrust speed (the
    thesis's lower edge, eq 75) to the maximum level speed less ``upper_margin_fps`` (so that
    the controller keeps some throttle in hand). ``extra_points`` (named design points, e.g.
    the thesis's) are appended. ``stall_margin``: the lower edge is at least that multiple of
    the stall speed (``[grid] stall_margin``; for a drag polar so flat that the minimum-thrust
    speed is in the stall, where every speed above the stall is on the front of the power curve,
    which is what the thesis's lower edge keeps the design to).
    """
    points = []
    for h in altitudes_ft:
        v_lo, v_stall = float(min_thrust_speed_fps(h, p)), float(stall_speed_fps(h, p))
        if stall_margin is not None:
            v_lo = max(v_lo, stall_margin * v_stall)
        if v_lo < v_stall:  # the lower edge in the stall
            raise DesignError(f"no design band at h = {h} ft: its lower edge, the minimum-thrust speed (eq 75) "
                              f"{v_lo:.1f} ft/s, is below the stall speed {v_stall:.1f} ft/s (a drag polar this flat, "
                              f"CDk / CD0 = {p.failures.cdk_scale * p.CDk / p.CD0:.3g}, has its minimum drag in the "
                              f"stall), where the assumed model has no level flight; allowed: [grid] stall_margin, "
                              f"the lower edge at least that multiple of the stall speed")
        v_max = max_level_speed_fps(float(h), p)
        if not math.isfinite(v_max):
            raise DesignError(f"no design band at h = {h} ft: the assumed model has no level flight there")
        v_hi = v_max - upper_margin_fps
        if not v_hi > v_lo:
            raise DesignError(f"no design band at h = {h} ft (min-thrust {v_lo:.1f} ft/s, maximum level speed "
                              f"{v_max:.1f} ft/s less the upper margin {upper_margin_fps:g} ft/s: {v_hi:.1f} ft/s)")
        points.extend((v, float(h)) for v in np.linspace(v_lo, v_hi, n_speeds))
    points.extend((float(v), float(h)) for v, h in extra_points)
    return np.array(points)


class Regions:
    """Operating (OP), interpolation (IR) and extrapolation (ER) regions (thesis ch. 4).

    OP: a design point (within ``tol`` in normalised units). IR: inside the convex hull of the
    design points in normalised (V, h). ER: anywhere else.
    """

    def __init__(self, points: np.ndarray, scale=(100.0, 10000.0), tol: float = 1e-6):
        self.points = np.asarray(points, float)
        self.scale = np.asarray(scale, float)
        self.tol = tol
        self._hull = Delaunay(self.points / self.scale)

    def classify(self, V_fps: float, h_ft: float) -> str:
        """Return ``"OP"``, ``"IR"`` or ``"ER"`` for a flight condition."""
        a = np.array([V_fps, h_ft]) / self.scale
        if np.min(np.linalg.norm(self.points / self.scale - a, axis=1)) < self.tol:
            return "OP"
        return "IR" if self._hull.find_simplex(a) >= 0 else "ER"

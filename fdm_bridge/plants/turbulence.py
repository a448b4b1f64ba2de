"""Atmospheric turbulence of MIL-F-8785C (sec. 3.7) at light, moderate and severe intensity.

Both plants fly the same intensities and scale lengths:

* the JSBSim plant switches on JSBSim's own ``Milspec`` turbulence (``atmosphere/turb-type``
  = 3, the MIL-STD-1797A discrete Dryden forms) with the wind speed at 20 ft and the
  probability-of-exceedance index of :data:`LEVELS`, seeded through ``simulation/randomseed``;
* the assumed-model plant draws Dryden gusts from :class:`DrydenGusts` (a numpy
  ``Generator`` seeded with the scenario's seed): the longitudinal gust ``u_g`` (first-order
  spectrum) and the vertical gust ``w_g`` (second-order spectrum), each discretised exactly
  for the control step and scaled to its MIL-F-8785C intensity.

Intensities and scales (:func:`dryden_scales`, the rules JSBSim also follows): below 1,000 ft
the low-altitude model (``L_w = h``, ``L_u = h / (0.177 + 0.000823 h)^1.2``,
``sigma_w = 0.1 W20``, ``sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4``, Figs 10-11); above
2,000 ft ``L_u = L_w = 1,750 ft`` and ``sigma_u = sigma_w`` from the medium/high-altitude
exceedance chart (Fig. 7); linear in altitude in between.

The two realisations are different random sequences (JSBSim's generator is not numpy's), so
the plants are compared statistically (intensity, spectrum), never sample by sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm, solve_discrete_lyapunov

from fdm_bridge.errors import PlantError

KNOT_FPS = 6076.12 / 3600.0  # 1 kt in ft/s (international nautical mile, 6,076.12 ft)
LOW_ALTITUDE_TOP_FT = 1000.0
HIGH_ALTITUDE_BOTTOM_FT = 2000.0
HIGH_ALTITUDE_SCALE_FT = 1750.0
MIN_ALTITUDE_FT = 10.0  # the low-altitude formulas are clipped here (they vanish at h = 0)

#: Altitudes (ft) of the medium/high-altitude intensity chart (MIL-F-8785C Fig. 7).
_CHART_ALTITUDES_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0)


@dataclass(frozen=True)
class TurbulenceLevel:
    """One turbulence intensity of MIL-F-8785C.

    Attributes
    ----------
    name : str
        ``light``, ``moderate`` or ``severe`` (the scenario's ``[plant] turbulence``).
    windspeed_20ft_fps : float
        Wind speed at 20 ft (``W20``) of the low-altitude model (ft/s).
    exceedance_index : int
        Row of the exceedance chart (JSBSim's ``atmosphere/turbulence/milspec/severity``):
        3 = probability 1e-2, 4 = 1e-3, 6 = 1e-5.
    sigma_high_fps : tuple of float
        The chart's rms gust intensity (ft/s) at :data:`_CHART_ALTITUDES_FT` for that row.
    """

    name: str
    windspeed_20ft_fps: float
    exceedance_index: int
    sigma_high_fps: tuple[float, ...]


LEVELS: dict[str, TurbulenceLevel] = {
    level.name: level
    for level in (
        TurbulenceLevel("light", 15.0 * KNOT_FPS, 3, (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4)),
        TurbulenceLevel("moderate", 30.0 * KNOT_FPS, 4, (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0)),
        TurbulenceLevel("severe", 45.0 * KNOT_FPS, 6, (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0)),
    )
}
#: Allowed values of ``[plant] turbulence``.
TURBULENCE_NAMES = ("none", *LEVELS)


def turbulence_setting(level: str, seed: int) -> tuple[str, int] | None:
    """A plant's turbulence setting: ``None`` for still air, else ``(level, seed)``.

    Raises
    ------
    PlantError
        For an unknown level.
    """
    if level == "none":
        return None
    if level not in LEVELS:
        raise PlantError(f"unknown turbulence '{level}'; allowed: {', '.join(TURBULENCE_NAMES)}")
    return level, int(seed)


@dataclass(frozen=True)
class DrydenScales:
    """Scale lengths (ft) and rms intensities (ft/s) of the longitudinal and vertical gusts."""

    L_u_ft: float
    L_w_ft: float
    sigma_u_fps: float
    sigma_w_fps: float


def dryden_scales(h_ft: float, level: TurbulenceLevel) -> DrydenScales:
    """MIL-F-8785C scale lengths and intensities at altitude ``h_ft`` (see the module docstring)."""
    h = max(float(h_ft), MIN_ALTITUDE_FT)
    sigma_high = float(np.interp(h, _CHART_ALTITUDES_FT, level.sigma_high_fps))
    if h <= LOW_ALTITUDE_TOP_FT:
        f = 0.177 + 0.000823 * h
        sigma_w = 0.1 * level.windspeed_20ft_fps
        return DrydenScales(h / f**1.2, h, sigma_w / f**0.4, sigma_w)
    if h <= HIGH_ALTITUDE_BOTTOM_FT:
        share = (h - LOW_ALTITUDE_TOP_FT) / (HIGH_ALTITUDE_BOTTOM_FT - LOW_ALTITUDE_TOP_FT)
        L = LOW_ALTITUDE_TOP_FT + share * (HIGH_ALTITUDE_SCALE_FT - LOW_ALTITUDE_TOP_FT)
        sigma = 0.1 * level.windspeed_20ft_fps + share * (sigma_high - 0.1 * level.windspeed_20ft_fps)
        return DrydenScales(L, L, sigma, sigma)
    return DrydenScales(HIGH_ALTITUDE_SCALE_FT, HIGH_ALTITUDE_SCALE_FT, sigma_high, sigma_high)


class _ShapingFilter:
    """Continuous shaping filter ``x' = A x + b n``, ``y = c x`` (unit white noise ``n``),
    discretised exactly for a step ``dt`` and scaled so that ``y`` has rms ``sigma``."""

    def __init__(self, A: np.ndarray, b: np.ndarray, c: np.ndarray, sigma: float, dt_s: float):
        n = A.shape[0]
        # Van Loan: the discrete transition and the covariance of the integrated noise
        M = np.zeros((2 * n, 2 * n))
        M[:n, :n], M[:n, n:], M[n:, n:] = -A, np.outer(b, b), A.T
        E = expm(M * dt_s)
        self.Phi = E[n:, n:].T
        Q = self.Phi @ E[:n, n:]
        Q = 0.5 * (Q + Q.T)
        P = solve_discrete_lyapunov(self.Phi, Q)  # stationary covariance
        self.c = c * (sigma / math.sqrt(float(c @ P @ c)))
        self.L = np.linalg.cholesky(Q)
        self.x = np.zeros(n)  # calm at the start, as JSBSim's filters are

    def advance(self, rng: np.random.Generator) -> None:
        self.x = self.Phi @ self.x + self.L @ rng.standard_normal(self.x.size)

    @property
    def value(self) -> float:
        return float(self.c @ self.x)


class DrydenGusts:
    """Longitudinal and vertical Dryden gusts (ft/s) for a flight at airspeed ``V_fps``.

    ``u_g`` (along the horizontal flight direction, positive with the motion: a tailwind)
    has the spectrum ``sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)``; ``w_g`` (positive
    down) ``sigma_w^2 (L_w / (pi V)) (1 + 3 (L_w w / V)^2) / (1 + (L_w w / V)^2)^2``
    (MIL-F-8785C sec. 3.7.2). The scales are those of the trim condition, held for the run
    (a gust field frozen at the mean flight condition). The filters start calm (zero
    gusts), as JSBSim's do, and build up over ``L / V`` (about 10 s at 1,750 ft and 180 ft/s).

    Parameters
    ----------
    level : TurbulenceLevel
        Intensity.
    V_fps, h_ft : float
        Airspeed and altitude that set the time constants ``L / V`` and the intensities.
    dt_s : float
        Step between samples (the gusts are held over each step).
    seed : int
        Seed of the numpy ``Generator``: the same seed gives the same gusts.
    """

    def __init__(self, level: TurbulenceLevel, V_fps: float, h_ft: float, dt_s: float, seed: int):
        self.scales = dryden_scales(h_ft, level)
        tau_u = self.scales.L_u_ft / V_fps
        tau_w = self.scales.L_w_ft / V_fps
        self._u = _ShapingFilter(np.array([[-1.0 / tau_u]]), np.array([1.0]), np.array([1.0]),
                                 self.scales.sigma_u_fps, dt_s)
        # (1 + sqrt(3) tau s) / (1 + tau s)^2 in controllable canonical form
        A_w = np.array([[0.0, 1.0], [-1.0 / tau_w**2, -2.0 / tau_w]])
        self._w = _ShapingFilter(A_w, np.array([0.0, 1.0]), np.array([1.0, math.sqrt(3.0) * tau_w]),
                                 self.scales.sigma_w_fps, dt_s)
        self._rng = np.random.default_rng(seed)

    @property
    def u_g_fps(self) -> float:
        """Longitudinal gust now (ft/s, positive with the motion)."""
        return self._u.value

    @property
    def w_g_fps(self) -> float:
        """Vertical gust now (ft/s, positive down)."""
        return self._w.value

    def advance(self) -> None:
        """Move to the next sample."""
        self._u.advance(self._rng)
        self._w.advance(self._rng)

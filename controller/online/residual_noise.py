"""The noise level of the identification's residual, per row, and its floor in turbulence (for
``controller.online.identification``).

The level is the residual's variance about its recent mean, in units of the rows' still-air
noise (the configuration's ``noise``; 1 at least): gusts scatter the residual, a failure shifts
its mean. Over the first ``noise_mean_time_s`` it is the plain average of the squared residuals
(nothing is learnt meanwhile: the level is not known yet); then an exponential average over
``noise_time_s`` of samples clipped to 9 times the level (robust to a failure's first steps,
whose mean the recent mean follows within ``noise_mean_time_s``).

In turbulence the flight-path and pitch rows are floored at the measured gust level
(``controller.online.air_data.GustMeter``: the longitudinal gust's variance a step over the
speed row's still-air noise). Their gust response holds what the assumed model has no term for
and no sensor gives: the gust gradient's pitch rate (MIL-F-8785C's ``q_g``, which JSBSim's
turbulence applies to its aerodynamic pitch rate: 2.1 deg/s rms in light turbulence on the
Bonanza at 210 ft/s, 4,000 ft, a lagged image of the gust angle's rate) and the lift and moment
left after the gust's angle of attack is seen. Small next to the gust's whole effect, it is
correlated with the regressors (the angle of attack the gust moves), and learnt it reads as a
change of ``Cm_alpha``, ``Cm_q`` and the elevator's effectiveness (measured on a nominal
JSBSim Bonanza flight in light turbulence, the speed row cleaned and the rows not floored:
``Cm_alpha`` 0.46-0.56, the effectiveness 0.5-0.6 and ``Cm_q`` 0.5-0.8 learnt within 16 s). Floored, those rows inform little while the
air moves, and the speed row, cleaned of the gust (``airspeed_in_still_air``), carries thrust
and drag. In still air the floor is 0 and nothing changes.
"""

from __future__ import annotations

import numpy as np

from controller.compiled import compiled

#: Which rows of ``[V, gamma, q]`` the gust level floors (the flight path and the pitch rate).
GUST_FLOORED_ROWS = np.array([False, True, True])


@compiled
def level_update(level, mean, n, e, dt_s, mean_time_s, time_s):
    """One step's normalised residual ``e`` into the level and the recent mean (in place,
    module docstring) after ``n`` steps; returns the new count of steps."""
    g = min(1.0, dt_s / mean_time_s)
    for r in range(e.shape[0]):
        mean[r] += g * (e[r] - mean[r])
    n += 1
    known = n * dt_s > mean_time_s
    a = dt_s / time_s if known else 1.0 / n
    for r in range(e.shape[0]):
        sample = min((e[r] - mean[r]) ** 2, 9.0 * level[r]) if known else e[r] ** 2
        level[r] = max(1.0, (1.0 - a) * level[r] + a * sample)
    return n


@compiled
def floored_level(level, floored_rows, gust_level, out):
    """``out``: the level with the rows ``floored_rows`` floored at ``gust_level``."""
    for r in range(level.shape[0]):
        out[r] = max(level[r], gust_level) if floored_rows[r] else level[r]


class ResidualNoise:
    """The residual's noise level per row (module docstring).

    Parameters
    ----------
    n_rows : int
        Rows of the residual.
    dt_s : float
        The step.
    mean_time_s, time_s : float
        ``noise_mean_time_s`` (the recent mean's time constant and the first window) and
        ``noise_time_s`` (the level's) of ``IdentificationConfig``.
    floored_rows : ndarray of bool
        The rows :meth:`floored` floors at the gust level (default :data:`GUST_FLOORED_ROWS`).

    Attributes
    ----------
    level, mean : ndarray
        The level and the residual's recent mean (updated in place by :func:`level_update`).
    n : int
        Steps taken.
    """

    def __init__(self, n_rows: int, dt_s: float, mean_time_s: float, time_s: float,
                 floored_rows: np.ndarray = GUST_FLOORED_ROWS):
        self.dt_s, self.mean_time_s, self.time_s = dt_s, mean_time_s, time_s
        self.floored_rows = floored_rows
        self.level = np.ones(n_rows)
        self.mean = np.zeros(n_rows)
        self.n = 0

    @property
    def known(self) -> bool:
        """Whether the level has been averaged over ``mean_time_s`` yet."""
        return self.n * self.dt_s > self.mean_time_s

    def update(self, e) -> None:
        """Take one step's normalised residual ``e``."""
        self.n = level_update(self.level, self.mean, self.n, np.asarray(e, float), self.dt_s, self.mean_time_s,
                              self.time_s)

    def floored(self, gust_level: float) -> np.ndarray:
        """The level with the rows ``floored_rows`` (by default the flight-path and pitch rows)
        floored at ``gust_level`` (module docstring)."""
        out = np.empty_like(self.level)
        floored_level(self.level, self.floored_rows, float(gust_level), out)
        return out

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

#: Which rows of ``[V, gamma, q]`` the gust level floors (the flight path and the pitch rate).
GUST_FLOORED_ROWS = np.array([False, True, True])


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
    """

    def __init__(self, n_rows: int, dt_s: float, mean_time_s: float, time_s: float):
        self.dt_s, self.mean_time_s, self.time_s = dt_s, mean_time_s, time_s
        self.level = np.ones(n_rows)
        self._mean = np.zeros(n_rows)
        self._n = 0

    @property
    def known(self) -> bool:
        """Whether the level has been averaged over ``mean_time_s`` yet."""
        return self._n * self.dt_s > self.mean_time_s

    def update(self, e) -> None:
        """Take one step's normalised residual ``e``."""
        self._mean += min(1.0, self.dt_s / self.mean_time_s) * (e - self._mean)
        self._n += 1
        if self.known:
            a = self.dt_s / self.time_s
            sample = np.minimum((e - self._mean) ** 2, 9.0 * self.level)
        else:
            a, sample = 1.0 / self._n, e**2
        self.level = np.maximum(1.0, (1.0 - a) * self.level + a * sample)

    def floored(self, gust_level: float) -> np.ndarray:
        """The level with the flight-path and pitch rows floored at ``gust_level`` (module docstring)."""
        return np.where(GUST_FLOORED_ROWS, np.maximum(self.level, gust_level), self.level)

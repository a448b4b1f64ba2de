"""The air's motion over a control step, read from the difference of air data and inertial data.

The assumed model (thesis eqs 143-149) flies through still air: its speed is both the
airspeed that sets the aerodynamic forces and the speed whose rate they set. In a gust the
two differ. The plant measures the airspeed (the pitot's ``V``), the angle of attack (the
vane's ``alpha``) and, from its inertial sensors, the flight-path angle ``gamma`` and the speed
over the ground, and the attitude (bank ``phi``, pitch ``theta``) and sideslip ``beta``; the
differences between them are the gust:

* the vertical gust turns the air path: ``gamma - gamma_air`` (:func:`air_path_angle_rad`; wings
  level ``alpha - (theta - gamma)``, which in a bank also holds the bank's geometry);
* the longitudinal gust is the airspeed less the inertial speed, ``w = V - V_inertial``.

A one-step prediction of the airspeed from the model, started at the measured airspeed, misses
the step's change of ``w`` (the gust itself, ~0.7 ft/s a step in light turbulence, 100 times
the still-air step's change of the speed) and the share of the aerodynamic normal force ``N``
that the turned air path puts along the inertial path, ``N sin(gamma - gamma_air) / m`` (lift is
normal to the air path, the speed's rate is along the ground path). :func:`airspeed_in_still_air`
removes both from the measured airspeed, so that a regression of the model's speed row sees the
forces, not the gust. :class:`GustMeter` measures how hard the air moves: the longitudinal gust's
mean square change a step, in units of the speed row's still-air noise (0 in still air; ~5,800
in light turbulence at 210 ft/s and 4,000 ft on the JSBSim Bonanza, 0.76 ft/s a step against a
noise of 0.01 ft/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


def air_path_angle_rad(alpha_rad: float, beta_rad: float, phi_rad: float, theta_rad: float) -> float:
    """The flight path relative to the air from the air data and the attitude (the down
    component of the air-relative velocity's direction, body axes rotated by bank and pitch):
    ``asin(cos a cos b sin theta - sin b sin phi cos theta - sin a cos b cos phi cos theta)``;
    ``theta - alpha`` wings level without sideslip. ``gamma`` less it is the angle the vertical
    gust turns the air path by, the bank's and sideslip's share of ``alpha - (theta - gamma)``
    excluded (a banked aircraft's lift is not turned along its path)."""
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    sin_g = (ca * cb * math.sin(theta_rad) - sb * math.sin(phi_rad) * math.cos(theta_rad)
             - sa * cb * math.cos(phi_rad) * math.cos(theta_rad))
    return math.asin(min(1.0, max(-1.0, sin_g)))


def airspeed_in_still_air(V_now_fps: float, wind_change_fps: float, gust_alpha_rad: float,
                          gamma_prev_rad: float, gamma_now_rad: float, dt_s: float, g_fps2: float) -> float:
    """The airspeed at the end of a step had the air not moved during it.

    ``V_now - dw - dt * (V dgamma/dt + g cos gamma) sin(gust_alpha)``: the measured airspeed
    less the step's change of the longitudinal gust ``dw`` (the change of airspeed less inertial
    speed) and less the along-path share of the normal force (module docstring), the normal
    acceleration ``N / m`` taken as the flight path's curvature plus gravity's normal component,
    over the step.

    Parameters
    ----------
    V_now_fps : float
        The measured airspeed at the step's end.
    wind_change_fps : float
        ``(V - V_inertial)`` at the step's end less at its start.
    gust_alpha_rad : float
        The vertical gust's angle ``gamma - gamma_air`` over the step (its ends' mean;
        ``gamma_air`` from :func:`air_path_angle_rad`).
    gamma_prev_rad, gamma_now_rad : float
        The (inertial) flight-path angle at the step's start and end.
    dt_s, g_fps2 : float
        The step and gravity.

    Returns
    -------
    float
        The airspeed (ft/s); ``V_now_fps`` itself in still air.
    """
    gamma_mid = 0.5 * (gamma_prev_rad + gamma_now_rad)
    normal_fps2 = V_now_fps * (gamma_now_rad - gamma_prev_rad) / dt_s + g_fps2 * math.cos(gamma_mid)
    return V_now_fps - wind_change_fps - dt_s * normal_fps2 * math.sin(gust_alpha_rad)


@dataclass
class GustMeter:
    """The measured turbulence level: the mean square of the step's change of the longitudinal
    gust (airspeed less inertial speed) over ``noise_fps`` squared, averaged exponentially over
    ``time_s`` (module docstring).

    Attributes
    ----------
    noise_fps : float
        The speed row's still-air noise a step (``IdentificationConfig.noise[0]``).
    dt_s, time_s : float
        The step and the averaging time (``IdentificationConfig.noise_time_s``).
    level : float
        The level now (0 before the first change and in still air).
    """

    noise_fps: float
    dt_s: float
    time_s: float
    level: float = field(default=0.0, init=False)

    def update(self, wind_change_fps: float) -> float:
        """Take one step's change of airspeed less inertial speed; return the level."""
        sample = (wind_change_fps / self.noise_fps) ** 2
        self.level += min(1.0, self.dt_s / self.time_s) * (sample - self.level)
        return self.level

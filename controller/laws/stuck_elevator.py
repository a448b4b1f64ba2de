"""The throttle-only PI law flown while the elevator is stuck (beyond the thesis).

A stuck elevator (``controller.online.stuck_surface``) leaves one control. The PI laws keep
flying both channels with the elevator dead, so their speed loop pulls the throttle against a
speed the stuck surface, not the throttle, sets: slowing down by cutting power steepens the
descent, and the aircraft can dive away (a c182 development run: -19 deg and 272 ft/s at the
end of a 30 s flight, from 198 ft/s level). This law flies the flight path with the throttle
instead: its set point is the assumed model's equilibrium at the commanded flight path
(``controller.assumed.trim.solve_fixed_elevator_trim``: the speed is what the held elevator
trims at) with the elevator at the deflection that balances the model's pitching moment at the
angle of attack the plant has settled at under the held one, measured at the engagement
(``controller.assumed.trim.balanced_equilibrium``; low-passed over a few seconds, its
departure from the model's shrunk against the gusts' scatter: ``AlphaMeter``; the held
deflection where no angle of attack is measured or none balances). The plant's moment balance is not the
model's (the stock j3cub, with its thrust line and slipstream, flies 119-124 ft/s at alpha
-2.8 deg with the elevator at +2.7 deg, the model's equilibrium there is 107 ft/s at -1.8
deg): a set point at the model's own speed has the loop pull the throttle against a speed
error the throttle cannot remove (on that run, cut to 0, the speed 14-19 ft/s low, flight-path
errors of -8 deg, 6x the PINN's cost), its gains the throttle-only PI-LQR designed there
at engagement (``controller.design.throttle_only``), its integral the flight-path error's, with the PI
laws' conditional anti-windup. The equilibrium is solved again when the command or the altitude
band (``controller.laws.setpoint.H_QUANTUM_FT``, as ``TrimSetPoint``'s) changes. The flight-path
integral starts at 0: on five c182 development runs a bumpless start (the integral set so
that the throttle does not jump at engagement) gave J / J_pinn 0.19, 1.53, 0.47, 0.48, 0.13
against 0.30, 0.93, 0.32, 0.52, 0.22 from 0, the larger tail from a wound integral.

The loop holds no speed, so it protects one: above the unfailed model's maximum level speed at
the altitude (where no throttle holds a level path, so only a dive is that fast) the throttle's
upper limit falls linearly to idle at ``StuckElevatorConfig.overspeed_idle`` times it, short of
the envelope's limit (``fdm_bridge.flight.limits.OVERSPEED_FACTOR``, 1.2, ~ the never-exceed
speed). Stuck nose down, the aircraft dives and the loop pulls full power to regain the path;
without the guard the phugoid then carried a pa28 past that limit, where the PINN, its speed
loop cutting power, completed (never-used draw of stop 25, moderate turbulence).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.assumed.envelope import max_level_speed_fps
from controller.assumed.linearize import jacobians
from controller.assumed.params import ModelParams
from controller.assumed.trim import balanced_equilibrium, solve_fixed_elevator_trim
from controller.assumed.vectors import IELEVATOR, IGAMMA, ITHETA, ITHROTTLE, IV
from controller.design.config import DesignConfig
from controller.design.throttle_only import throttle_only_gains
from controller.errors import DesignError
from controller.laws.setpoint import H_QUANTUM_FT
from controller.online.stuck_surface import StuckSurface


class ThrottleOnlyLoop:
    """The throttle-only PI law at one held elevator deflection; made by :meth:`engage`.

    Parameters
    ----------
    params : ModelParams
        The model the equilibria are solved on (the model in use at engagement).
    elevator_rad : float
        The deflection the model's equilibria are solved at: the held (stuck) one, or the one
        that balances the model where the plant's angle of attack has settled
        (``controller.assumed.trim.balanced_equilibrium``).
    gains : ndarray, shape (N_STATE + 1,)
        ``throttle~ = -gains @ [x~, xi_gamma]``.
    equilibrium : tuple of ndarray
        ``(x0, u0)`` at the engagement's command and altitude band.
    key : tuple
        ``(gamma_c, altitude band)`` of ``equilibrium``.
    throttle_limits : tuple of float
    dt_s : float
    overspeed_fps : tuple of float
        ``(onset, idle)``: the throttle's upper limit falls linearly from full at ``onset`` to
        idle at ``idle`` (NaN: no guard, above the unfailed model's ceiling).
    """

    def __init__(self, params: ModelParams, elevator_rad: float, gains: np.ndarray, equilibrium, key,
                 throttle_limits: tuple[float, float], dt_s: float, overspeed_fps: tuple[float, float]):
        self.params, self.elevator_rad, self.gains = params, elevator_rad, gains
        self.equilibrium, self._key = equilibrium, key
        self._low, self._high = throttle_limits
        self.dt_s = dt_s
        self.overspeed_fps = overspeed_fps
        self.xi_gamma = 0.0

    @classmethod
    def engage(cls, params: ModelParams, config: DesignConfig, Fm: np.ndarray, elevator_rad: float, x, h_ft: float,
               gamma_c_rad: float, throttle_now: float, throttle_limits: tuple[float, float], dt_s: float,
               alpha: AlphaMeter | None = None, unfailed: ModelParams | None = None, overspeed_idle: float = 1.1):
        """The loop at the flown state ``x`` (``x`` and ``throttle_now`` start the equilibrium's
        search), or None where the held elevator has no equilibrium at the command (then the
        caller keeps its own law) or the design fails. The flight-path integral starts at 0.
        The overspeed guard starts at ``unfailed``'s (default ``params``) maximum level speed at
        the engagement's altitude band (held for the loop's life, as the envelope's stop rule
        holds the initial altitude's) and idles the throttle at ``overspeed_idle`` times it.
        With the plant's angle of attack measured (``alpha``), the equilibria are the model's at
        the deflection that balances it where the plant has settled (``AlphaMeter.settled``,
        ``balanced_equilibrium``); at the held deflection where none does."""
        key = (gamma_c_rad, round(h_ft / H_QUANTUM_FT))
        h_band_ft = key[1] * H_QUANTUM_FT
        guess = (x[IV], x[ITHETA] - x[IGAMMA], throttle_now)
        equilibrium = solve_fixed_elevator_trim(gamma_c_rad, h_band_ft, params, elevator_rad, guess)
        if equilibrium is None:
            return None
        if alpha is not None and alpha.mean_rad is not None:
            settled = alpha.settled(equilibrium[0][ITHETA] - equilibrium[0][IGAMMA])
            found = balanced_equilibrium(gamma_c_rad, h_band_ft, params, settled, (x[IV], throttle_now, elevator_rad))
            if found is not None:
                elevator_rad, equilibrium = float(found[1][IELEVATOR]), found
        try:
            gains = throttle_only_gains(*jacobians(*equilibrium, params, h_ft), Fm, config)
        except DesignError:
            return None
        onset = max_level_speed_fps(float(h_band_ft), unfailed if unfailed is not None else params)
        return cls(params, elevator_rad, gains, equilibrium, key, throttle_limits, dt_s,
                   (onset, overspeed_idle * onset))

    def throttle_ceiling(self, V_fps: float) -> float:
        """The throttle's upper limit at airspeed ``V_fps`` (the overspeed guard)."""
        onset, idle = self.overspeed_fps
        if not V_fps > onset:  # also NaN: no guard
            return self._high
        return max(self._low, self._high * min(1.0, (idle - V_fps) / (idle - onset)))

    def throttle(self, x, h_ft: float, gamma_c_rad: float) -> float:
        """The throttle at the flown state ``x`` for the commanded flight path (one step)."""
        key = (gamma_c_rad, round(h_ft / H_QUANTUM_FT))
        if key != self._key:
            x0, u0 = self.equilibrium
            guess = (x0[IV], x0[ITHETA] - x0[IGAMMA], u0[ITHROTTLE])
            found = solve_fixed_elevator_trim(gamma_c_rad, key[1] * H_QUANTUM_FT, self.params, self.elevator_rad, guess)
            if found is not None:  # none at this command: keep the last one
                self.equilibrium = found
            self._key = key
        x0, u0 = self.equilibrium
        x_tilde = np.asarray(x, float) - x0
        raw = float(u0[ITHROTTLE] - self.gains[:-1] @ x_tilde - self.gains[-1] * self.xi_gamma)
        high = self.throttle_ceiling(float(x[IV]))
        throttle = min(max(raw, self._low), high)
        xi_next = self.xi_gamma + self.dt_s * (x[IGAMMA] - gamma_c_rad)
        push = -self.gains[-1] * (xi_next - self.xi_gamma)
        if not ((raw > high and push > 0.0) or (raw < self._low and push < 0.0)):
            self.xi_gamma = xi_next
        return throttle


@dataclass(frozen=True)
class StuckElevatorConfig:
    """Settings of :class:`StuckElevatorMode`.

    Attributes
    ----------
    alpha_time_s : float
        Time constant of :class:`AlphaMeter`'s low passes: several short periods (under a held
        elevator the moment balance settles the angle of attack within one), so that the
        gusts' scatter averages down, and under the phugoid's period (in which the angle of
        attack hardly moves). The surface sticks where the law had it, so the angle of
        attack before the detection is the held deflection's too.
    overspeed_idle : float
        The airspeed, in the unfailed model's maximum level speed at the altitude, at which
        the overspeed guard has idled the throttle (:class:`ThrottleOnlyLoop`): half-way to the
        envelope's limit (1.2), so that the phugoid a dive starts has room to peak.
    """

    alpha_time_s: float = 3.0
    overspeed_idle: float = 1.1


class AlphaMeter:
    """The plant's measured angle of attack, low-passed, and its scatter about that mean.

    Parameters
    ----------
    dt_s : float
    time_s : float
        The low passes' time constant (``StuckElevatorConfig.alpha_time_s``).
    """

    def __init__(self, dt_s: float, time_s: float):
        self._gain = min(1.0, dt_s / time_s)
        self.mean_rad: float | None = None
        self.variance_rad2 = 0.0

    def update(self, alpha_rad: float) -> None:
        """Take the angle of attack measured now."""
        if self.mean_rad is None:
            self.mean_rad = alpha_rad
            return
        self.variance_rad2 += self._gain * ((alpha_rad - self.mean_rad) ** 2 - self.variance_rad2)
        self.mean_rad += self._gain * (alpha_rad - self.mean_rad)

    def settled(self, model_rad: float) -> float:
        """The angle of attack the plant has settled at, given the model's own ``model_rad``
        at the held deflection: the measured mean's departure ``d`` from it, shrunk by
        ``d^2 / (d^2 + s^2)`` against the scatter ``s^2``. In still air the measured mean is
        taken; in turbulence the gusts move the mean of a few seconds by about their scatter,
        so a departure of that size is trusted only in part, a larger one (a moment balance
        the model has not) nearly in full."""
        d = self.mean_rad - model_rad
        total = d * d + self.variance_rad2
        return model_rad + (d * d * d / total if total > 0.0 else 0.0)


class StuckElevatorMode:
    """A learning law's stuck-elevator mode: the detection (``controller.online.stuck_surface``)
    from the deflection the law wanted and the one the plant measures, and the throttle-only
    loop flown while it lasts, wherever the held elevator has an equilibrium at the command
    (elsewhere the law keeps the throttle, its elevator command held at the surface: a command
    the surface does not follow moves nothing and only winds away).

    Parameters
    ----------
    dt_s : float
    u_min, u_max : ndarray
        The law's control limits ``[throttle, elevator]``.
    """

    def __init__(self, dt_s: float, u_min: np.ndarray, u_max: np.ndarray,
                 config: StuckElevatorConfig = StuckElevatorConfig()):
        self.dt_s, self.config = dt_s, config
        self.alpha = AlphaMeter(dt_s, config.alpha_time_s)
        self.surface = StuckSurface(dt_s, (u_min[IELEVATOR], u_max[IELEVATOR]))
        self._throttle_limits = (float(u_min[ITHROTTLE]), float(u_max[ITHROTTLE]))
        self.wanted_rad = None  # the law's elevator before it is held at a stuck surface
        self.loop: ThrottleOnlyLoop | None = None

    @property
    def stuck(self) -> bool:
        return self.surface.stuck

    def observe(self, measured_before_rad: float | None, measured_rad: float | None,
                alpha_rad: float | None = None) -> None:
        """The deflections measured at the last step and now, and the angle of attack now
        (None: not measured)."""
        if alpha_rad is not None:
            self.alpha.update(alpha_rad)
        if measured_before_rad is not None and measured_rad is not None:
            self.surface.update(self.wanted_rad, measured_before_rad, measured_rad)

    def control(self, law_control, params, design, x, h_ft: float, gamma_c_rad: float, elevator_rad: float,
                throttle_before: float) -> np.ndarray:
        """The control: the law's own (``law_control()``), or the throttle-only loop's while the
        elevator is stuck (engaged on ``params()``, the model in use, and ``design``'s
        configuration and ideal model at the first stuck step)."""
        if self.stuck:
            if self.loop is None:
                self.loop = ThrottleOnlyLoop.engage(params(), design.config, design.Fm, elevator_rad, x, h_ft,
                                                    gamma_c_rad, throttle_before, self._throttle_limits, self.dt_s,
                                                    self.alpha, design.params, self.config.overspeed_idle)
            if self.loop is not None:
                self.wanted_rad = elevator_rad
                return np.array([self.loop.throttle(x, h_ft, gamma_c_rad), elevator_rad])
        else:
            self.loop = None
        u = law_control()
        self.wanted_rad = float(u[IELEVATOR])
        if self.stuck:
            u[IELEVATOR] = elevator_rad
        return u

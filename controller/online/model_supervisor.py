"""The supervisor of a learned model: use it only while it predicts the plant better than
the nominal model (for ``adaptive-id``).

Both models' one-step prediction errors (squared, normalised; the learned model's taken
before the step's update, so both are honest predictions) are averaged over a recent window
(exponentially, time constant ``window_s``). The weight ``w`` given to the learned model
(the model used is nominal + ``w`` times the learned change) rises towards 1 while the
learned model's recent error is below ``better`` times the nominal's, falls towards 0 while
it is above ``worse`` times it, and holds in between; each at the rate ``1 / ramp_s``. It
starts at ``initial_weight``, 0: before the errors show the learned model predicting better
there is no evidence for it (a learned model taken at once, from a second of gusts or of a
plant's transient, made the law's first 1.5 s cost 34 times the PINN's on the stock c182).
While the weight is at 0 and the learned model still judged worse, the estimator is restarted
from the nominal model (the way back from a wrong lock), at most once per window.

A second test is on what the law does with the model, not only what the model predicts: a
model whose control effectiveness is wrong (a thrust traded against drag and a speed offset
towards its lower bound) can predict one step well and still make DHP drive the controls
bang-bang. Each control's activity (its back-and-forth motion: the recent mean of the
per-step change's magnitude less the magnitude of the recent mean change, normalised by its
travel, averaged over ``window_s``; a one-off jump of the set point, as when a failure is
learnt, moves one way and does not count) is compared with that of a reference law flown in
the shadow on the same states (the PINN: what the law would need without learning); while
any control's exceeds ``activity_ratio`` times the reference's plus ``activity_floor``,
the weight turns towards 0 (and the estimator is restarted when it gets there), and it is
held from rising for ``activity_hold_s`` after. Each new failure of the test in a flight
multiplies that hold by ``activity_hold_growth`` (up to ``activity_hold_max_s``): a learned
model that the law keeps working hard with is trusted for less each time, so that learning,
fallback and relearning cannot settle into a cycle that shakes the aircraft (measured on the
stock c172p in nominal flight: every ~5 s with a fixed hold).

A model can also be wrong without back-and-forth: one whose thrust is too small (a thrust
loss that the data left to a speed offset, or a lock) makes the law hold the throttle on
its upper stop while the aircraft flies ever faster than the command, and the steady
throttle passes the activity test. The throttle's effect on the speed has one sign on every
aircraft, so a throttle held on a stop that drives the speed further from its command (the
upper stop while faster than the command, the lower while slower) while the energy rate
(``gamma + dV/dt / g``, what the throttle sets) is already beyond the command's the same way,
and the reference law on the same states is off that stop, is used the wrong way (a climb
commanded while a little fast asks for full throttle: measured on never-used c172p and c310
runs, a speed-only test turned from a good model there, 0.23x -> 0.52x the PINN's cost):
while it is so for more than
``wrong_way_fraction`` of the recent window, the test fails as the activity test does (with
the same growing hold). The elevator has no such test: its effect on the flight path passes
through the angle of attack and the speed, and its misuse shows as activity.

Learned multipliers on their bounds together are where the bounds stopped a lock, not where
the data put them (gusts on the stock c182 ran elevator effectiveness to 2 and thrust to 0.1
together, predicting 30 % better than the nominal model and saturating the throttle); while
they are (``reject_locked``; the estimator's ``locked``), the weight turns towards 0 as for a
failed activity test. One multiplier alone on its bound may be a failure beyond it.

In turbulence the gusts dominate both models' errors and a 10 % difference over one window
is chance: the evidence for turning towards the learned model (not against it) is averaged
over a window lengthened by the gusts' residual spread over ``evidence_noise`` times the
still-air one (``window_s`` in still air), so that it must be sustained for longer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.compiled import compiled


@dataclass(frozen=True)
class SupervisorConfig:
    """Settings of :class:`ModelSupervisor` (module docstring)."""

    window_s: float = 1.0
    better: float = 0.9
    worse: float = 0.95
    ramp_s: float = 0.5
    activity_ratio: float = 4.0
    activity_floor: float = 0.005
    activity_hold_s: float = 2.0
    activity_hold_growth: float = 2.0
    activity_hold_max_s: float = 60.0
    wrong_way_fraction: float = 0.5
    evidence_noise: float = 20.0
    reject_locked: bool = True
    initial_weight: float = 0.0


@compiled
def activity_step(moves, a, change, reference_change, activity, activity_reference, ratio, floor) -> bool:
    """Average one step's control changes into ``moves`` (rows: the law's mean change and mean
    magnitude of change, the reference's) and the activities from them (in place; module
    docstring); whether any control's activity exceeds ``ratio`` times the reference's plus ``floor``."""
    over = False
    for j in range(change.shape[0]):
        moves[0, j] += a * (change[j] - moves[0, j])
        moves[1, j] += a * (abs(change[j]) - moves[1, j])
        moves[2, j] += a * (reference_change[j] - moves[2, j])
        moves[3, j] += a * (abs(reference_change[j]) - moves[3, j])
        activity[j] = moves[1, j] - abs(moves[0, j])
        activity_reference[j] = moves[3, j] - abs(moves[2, j])
        over = over or activity[j] > ratio * activity_reference[j] + floor
    return over


def held_wrong_way(stop: int, reference_stop: int, speed_error_fps: float, energy_rate_error_rad: float) -> bool:
    """Whether the throttle is held on a stop (``stop`` +1 upper, -1 lower, 0 neither) that
    drives the speed error ``V - V_cmd`` further from 0 while the energy rate is already beyond
    the command's the same way (``energy_rate_error_rad``: ``gamma - gamma_cmd + dV/dt / g``)
    and the reference law's throttle (``reference_stop``) is off that stop (module docstring)."""
    return (stop != 0 and reference_stop != stop and stop * speed_error_fps > 0.0
            and stop * energy_rate_error_rad > 0.0)


class ModelSupervisor:
    """The learned model's weight from the two models' recent errors (module docstring).

    Attributes
    ----------
    weight : float
        The weight of the learned model, 0..1.
    error_learned, error_nominal : float
        The recent mean squared normalised one-step errors.
    decision : int
        The last step's decision: +1 towards the learned model, -1 towards the nominal, 0 hold.
    restarts : int
        How many times the estimator was restarted.
    activity, activity_reference : ndarray, shape (2,)
        The recent back-and-forth motion per step of ``[throttle, elevator]`` (normalised by
        their travel) of the law and of the reference law (module docstring).
    too_active : bool
        Whether the last step's activity failed the test.
    wrong_way : bool
        Whether the throttle has been held on a stop the wrong way for more than
        ``wrong_way_fraction`` of the recent window (module docstring).
    trips : int
        How many times the activity or the wrong-way test has started failing in this flight.
    """

    def __init__(self, dt_s: float, config: SupervisorConfig = SupervisorConfig()):
        self.dt_s = dt_s
        self.config = config
        self.weight = config.initial_weight
        self.error_learned = self.error_nominal = 0.0
        self._evidence = np.zeros(2)  # the errors averaged over the evidence window: learned, nominal
        self.activity, self.activity_reference = np.zeros(2), np.zeros(2)
        self._moves = np.zeros((4, 2))  # recent mean change and mean |change|: law, reference
        self.too_active = self.wrong_way = False
        self._wrong_way_share = 0.0  # the recent fraction of steps with the throttle held on a stop the wrong way
        self.trips = 0
        self._hold = 0
        self.decision = 0
        self.restarts = 0
        self._steps = 0
        self._since_restart = 0

    def step(self, innovation_learned: float, innovation_nominal: float,
             control_change=(0.0, 0.0), reference_change=(0.0, 0.0), noise_level: float = 1.0,
             locked: bool = False, throttle_held=(0, 0, 0.0, 0.0)) -> bool:
        """Take one step's errors, the last normalised control changes of the law and of the
        reference law, the residual noise level (variance over the still-air one, the
        estimator's), whether learned multipliers are on their bounds together, and the last
        throttle's stops with the speed error (:func:`held_wrong_way`'s arguments) (module
        docstring); whether the estimator should restart."""
        c = self.config
        a = min(1.0, self.dt_s / c.window_s)
        self.error_learned += a * (innovation_learned - self.error_learned)
        self.error_nominal += a * (innovation_nominal - self.error_nominal)
        a_evidence = a / max(1.0, np.sqrt(noise_level) / c.evidence_noise)
        self._evidence[0] += a_evidence * (innovation_learned - self._evidence[0])
        self._evidence[1] += a_evidence * (innovation_nominal - self._evidence[1])
        over = activity_step(self._moves, a, np.asarray(control_change, float), np.asarray(reference_change, float),
                             self.activity, self.activity_reference, c.activity_ratio, c.activity_floor)
        self._wrong_way_share += a * (held_wrong_way(*throttle_held) - self._wrong_way_share)
        judged = self._steps * self.dt_s >= c.window_s  # enough changes averaged to judge
        was_failing = self.too_active or self.wrong_way
        self.too_active = judged and over
        self.wrong_way = judged and self._wrong_way_share > c.wrong_way_fraction
        failing = self.too_active or self.wrong_way
        if failing:
            self.trips += not was_failing
            hold_s = min(c.activity_hold_s * c.activity_hold_growth ** (self.trips - 1), c.activity_hold_max_s)
            self._hold = round(hold_s / self.dt_s)
        elif self._hold > 0:
            self._hold -= 1
        self._steps += 1
        self._since_restart += 1
        rate = self.dt_s / c.ramp_s
        if self._steps * self.dt_s < c.window_s:
            self.decision = 0  # too few errors averaged to judge
        elif self._evidence[0] < c.better * self._evidence[1] and self.error_learned < c.better * self.error_nominal:
            self.decision = 1
        elif self.error_learned > c.worse * self.error_nominal:
            self.decision = -1
        else:
            self.decision = 0
        if failing or (locked and c.reject_locked):
            self.decision = -1  # the law works the controls far harder than the reference with this model
            # or holds the throttle the wrong way, or the estimates are where the bounds stopped a lock
        elif self._hold > 0:
            self.decision = min(self.decision, 0)
        self.weight = min(1.0, max(0.0, self.weight + self.decision * rate))
        if self.weight == 0.0 and self.decision < 0 and self._since_restart * self.dt_s >= c.window_s:
            self._since_restart = 0
            self.restarts += 1
            self.error_learned = self.error_nominal
            self._evidence[0] = self._evidence[1]
            return True
        return False


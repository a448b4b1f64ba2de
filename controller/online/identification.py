"""Online identification of the assumed model (for ``adaptive-id``).

The learned model is the assumed model with two kinds of parameter:

* the failure multipliers the fault catalogue marks identifiable (``controller.assumed.failures``),
  ``[elevator_effectiveness, thrust_scale, cm_alpha_scale, cm_q_scale, cdk_scale]`` (1 when
  unfailed): what a failure changes;
* additive offsets of ``[dV/dt, dgamma/dt, dq/dt]`` (``ModelParams.rate_offsets``, 0 as
  designed): what a plant written by someone else differs by everywhere (propeller
  efficiency against advance ratio, a trim throttle 0.07 off on the JSBSim Bonanza), learnt
  rather than rejected as model error.

Rather than an incremental model by recursive least squares (Zhou, van Kampen and Chu 2018):
eight physically meaningful numbers, so that a few seconds of flight determine them, in a
flight-mechanics model whose trim (the set point) and RK4 prediction (DHP) follow from them.

Method: a Kalman filter for the parameters (recursive Gauss-Newton). At each step the
one-step RK4 prediction of the flown state from the previous one, with the controls the
plant actually applied (the measured elevator deflection, ramped between two measurements,
and the throttle clipped to its travel: saturated and rate-limited steps inform like any
other), is compared with the state flown; the residual of ``[V, gamma, q]``, scaled by
``noise``, is regressed on its sensitivities to the parameters (compiled differences on the
packed parameter vector, ``controller.online.identification_kernel``: no model is built per
step). Parameters are normalised (``z``: the multipliers' deviation from 1, the offsets in
units of ``offset_unit``) so that one prior covers them all. What keeps it from locking:

* stabilised forgetting (Kulhavy and Zarrop 1993), in information form: every step the
  information decays towards the prior's, ``J <- lam J + (1 - lam) J0``, and the estimate
  with it towards nominal, before the data's information is added. Directions the data keep
  exciting are held by the data; a combination they do not determine (thrust against
  induced drag and the speed offset at one condition) returns to its prior value and
  variance instead of running to a bound, and the covariance can never exceed the prior's;
  each update moves the estimate only along the directions the data excite (the
  information-weighted Gauss-Newton step);
* gusts seen, not guessed: the model's angle of attack is ``theta - gamma``, the plant's
  aerodynamic one ``theta - gamma_air``; the vertical gust's share (``gust_alpha_rad``: the
  measured angle of attack less ``theta - gamma``, the step ends' mean) is added to the
  predictions' pitch attitude, so both models predict the lift and moment a gust causes (left
  in the residual, correlated over seconds, they read as a change of ``Cm_alpha`` or of the
  elevator's effectiveness); the flown speed is the airspeed the step would have ended at in
  still air (``controller.online.air_data``, the law's job: the longitudinal gust and the lift
  the vertical one turns along the path taken out); in still air both are 0;
* turbulence as measurement noise: the residual's noise level, estimated online per row as
  its variance about its recent mean (``controller.online.residual_noise``: gusts scatter it,
  a failure shifts its mean), scales the measurement covariance, so gusts slow learning down
  instead of being read as failures; the flight-path and pitch rows' is floored at the
  turbulence level the air data measure (the law's ``gust_level``), what the model cannot
  predict of a gust's pitching being correlated with the regressors;
* the engine's response, two more parameters: the thrust follows a throttle change with a
  lag that the assumed model does not have and that differs between engines and directions
  (``controller.online.engine_response``); the regression's throttle is moved a fraction of the
  way to its lagged value, one fraction for a throttle moving up and one for down, estimated
  with the other parameters (prior 0: at once; forgotten slowly, ``engine_forgetting``); what
  the lag's shape leaves counts as residual noise in proportion to the change not yet followed;
* failures as rare events: while no change of the plant is detected, the multipliers' prior
  is ``multiplier_prior_std``, tighter than the offsets' ``prior_std``, so that what the data
  leave undetermined (thrust against induced drag and a speed offset at one throttle, a
  gust's share) stays near nominal or goes to the offsets, which describe a plant's
  mismatch everywhere, instead of running along the collinear direction (measured on JSBSim:
  a 0.79 thrust loss that the change test does not see moved thrust 1.16 -> 1.74 and the
  speed offset to -2 ft/s^2 in 0.5 s; in light turbulence, no failure, the stock c172p's
  thrust went to 0.54 in 4 s);
* a way back from a stale memory: a change of the plant (the residual, normalised by its
  expected spread including the gusts', persistently beyond ``change_sigma``) resets the
  failure multipliers' information to ``prior_std``'s (the stabilised forgetting then
  tightens it back towards ``multiplier_prior_std``'s over its memory), not the offsets' or
  the engine fractions':
  a failure changes what the multipliers describe, not what the aircraft differs by
  everywhere or how its engine follows the throttle, and an offset or a fraction free again
  would absorb part of the failure (a thrust loss with the throttle on its stop reads the
  same as a speed offset, and its first second like a lagging engine);
* outliers: a step whose residual, so normalised, exceeds ``outlier_sigma`` is not used;
* bounds: each multiplier stays in ``[lower, upper]``, each offset within
  ``offset_bound`` units.

Whether the learned model is used at all is the supervisor's decision
(``controller.online.model_supervisor``), from :attr:`ParameterEstimator.innovation` and
:attr:`ParameterEstimator.innovation_nominal`, both a-priori one-step errors.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from controller.assumed.model import flight_factors, packed_params
from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV
from controller.online.engine_response import (
    ENGINE_DIRECTIONS,
    ENGINE_FRACTION_PRIOR,
    ENGINE_FRACTION_UNIT,
    EngineLag,
)
from controller.online.identification_config import IdentificationConfig
from controller.online.identification_kernel import (
    ID_OFFSETS,
    ID_PARAMETERS,
    applied_control,
    estimation_step,
    forgotten,
    parameter_directions,
)
from controller.online.residual_noise import GUST_FLOORED_ROWS, ResidualNoise

__all__ = ["ID_OFFSETS", "ID_PARAMETERS", "IdentificationConfig", "ParameterEstimator", "applied_control"]

_ROWS = np.array([IV, IGAMMA, IQ])
_DELTA = 1e-4  # the sensitivities' difference step, in normalised units


class ParameterEstimator:
    """Recursive estimate of the learned model's parameters (module docstring).

    Attributes
    ----------
    z : ndarray, shape (10,)
        Normalised parameters (0 for the nominal model): five multipliers, three offsets and
        the engine fractions (up, down).
    innovation, innovation_nominal : float
        The last step's squared normalised one-step error of the learned model (before the
        step's update) and of the nominal model.
    """

    def __init__(self, nominal: ModelParams, dt_s: float, config: IdentificationConfig = IdentificationConfig()):
        self.nominal = nominal
        self.dt_s = dt_s
        self.config = config
        self._theta_nominal = np.array([getattr(nominal.failures, name) for name in ID_PARAMETERS], dtype=float)
        self._unit = np.asarray(config.offset_unit, float)
        # the model's parameters move the packed vector along D's columns; the engine fractions (last) do not
        self._D_model = parameter_directions(nominal, config.offset_unit)
        self._n_model = self._D_model.shape[1]
        self._D = np.hstack([self._D_model, np.zeros((self._D_model.shape[0], len(ENGINE_DIRECTIONS)))])
        self._pv_nominal = np.array(packed_params(nominal))
        self._pv = self._pv_nominal.copy()
        self._rate = np.full(2, np.inf)  # the actuators' rates: the throttle's is held, the elevator's
        self._rate[IELEVATOR] = nominal.elevator_rate_radps
        n = self._D.shape[1]
        self.z = np.zeros(n)
        # the prior's information, and what a detected change leaves the multipliers' (module docstring)
        self._J0, self._J_release = _prior_information(config, n, len(ID_PARAMETERS))
        self._J = self._J0.copy()
        # per-step forgetting of each pair of parameters (sqrt(lam_i lam_j): the engine's slower)
        lam = np.full(n, config.forgetting)
        lam[self._n_model:] = config.engine_forgetting
        self._keep = np.sqrt(np.outer(lam, lam))
        self._noise = np.asarray(config.noise, float)
        self._z_bounds = _parameter_bounds(config, self._theta_nominal, n - self._n_model)
        self._residual_noise = ResidualNoise(len(_ROWS), dt_s, config.noise_mean_time_s, config.noise_time_s)
        self._level = self._residual_noise.level.copy()  # the last step's, with the turbulence floor
        self._factors = (None, None)
        self._tests = (config.outlier_sigma, config.change_sigma, min(1.0, dt_s / config.change_time_s))
        self._engine_lag = EngineLag(dt_s, config.engine_lag_s)
        self.residual_sigma = 0.0
        self._change = 0.0  # the mean square normalised residual over change_time_s
        self.changes = 0
        self.innovation = self.innovation_nominal = 0.0
        self.used = False

    @property
    def theta(self) -> np.ndarray:
        """The multipliers' estimate, in the order of :data:`ID_PARAMETERS`."""
        return self._theta_nominal * (1.0 + self.z[:len(ID_PARAMETERS)])

    @property
    def locked(self) -> bool:
        """Whether two or more multipliers are on their bounds (``lower``, ``upper``) together:
        the signature of a lock (collinear parameters run out together, each stopped by its
        bound, not put there by the data). One alone may be a failure beyond its bound (a
        CDk x2.5 against the bound 2)."""
        theta = self.theta
        return np.count_nonzero((theta <= self.config.lower + 1e-9) | (theta >= self.config.upper - 1e-9)) >= 2

    @property
    def model_z(self) -> np.ndarray:
        """The normalised parameters of the learned model (multipliers, offsets; not the engine fractions)."""
        return self.z[:self._n_model]

    @property
    def engine_fractions(self) -> np.ndarray:
        """How far towards its lagged value the engine's throttle is, for a throttle moving up
        and down (:data:`ENGINE_DIRECTIONS`; 0: the engine follows at once)."""
        return ENGINE_FRACTION_PRIOR + ENGINE_FRACTION_UNIT * self.z[self._n_model:]

    @property
    def offsets(self) -> np.ndarray:
        """The offsets' estimate ``[ft/s^2, rad/s, rad/s^2]``, in the order of :data:`ID_OFFSETS`."""
        return self.z[len(ID_PARAMETERS):self._n_model] * self._unit

    @property
    def noise_level(self) -> float:
        """The residual variance over the still-air one, largest row with the last gust level's
        floor (``controller.online.residual_noise``; 1 in still air)."""
        return float(self._level.max())

    def params(self, weight: float = 1.0) -> ModelParams:
        """The assumed model with ``weight`` times the estimated change (1: the learned model)."""
        z = weight * self.model_z
        n = len(ID_PARAMETERS)
        theta = self._theta_nominal * (1.0 + z[:n])
        p = self.nominal.with_faults(**dict(zip(ID_PARAMETERS, map(float, theta))))
        return replace(p, rate_offsets=tuple(map(float, z[n:] * self._unit)))

    def restart(self) -> None:
        """Back to the nominal model and the prior covariance (the supervisor's way back); the
        engine fractions, which no failure changes and no model locks onto, are kept."""
        self.z[:self._n_model] = 0.0
        self._J = forgotten(self._J, self._J0, self._n_model)


    def _flight_factors(self, h_ft: float):
        if self._factors[0] != h_ft:
            self._factors = (h_ft, flight_factors(h_ft, self.nominal))
        return self._factors[1]

    def update(self, x_prev, u_prev, u_now, h_ft: float, x_now, gust_alpha_rad: float = 0.0,
               gust_level: float = 0.0) -> None:
        """One estimation step from the previous state to the state now, the applied control
        moving from ``u_prev`` to ``u_now`` over the step at the actuators' rate, the vertical
        gust's angle ``gust_alpha_rad`` over the step and the measured turbulence level (module
        docstring)."""
        u_prev, u_now, engine_index, lag_gap, throttle_lead = self._engine_response(u_prev, u_now)
        np.matmul(self._D, self.z, out=self._pv)
        self._pv += self._pv_nominal
        half_rho_S, eta_p_full = self._flight_factors(h_ft)
        x_prev = np.array(x_prev, dtype=np.float64)
        x_prev[ITHETA] += gust_alpha_rad  # the model's alpha is theta - gamma: now the aerodynamic one
        noise = self._residual_noise
        (self.z, self._J, noise.n, self.innovation, self.innovation_nominal, self.residual_sigma, self.used,
         self._change, changed) = estimation_step(
            x_prev, u_prev, u_now, np.asarray(x_now, float), self._rate, self._pv, self._pv_nominal, self._D_model,
            half_rho_S, eta_p_full, self.dt_s, _DELTA, (engine_index, lag_gap, ENGINE_FRACTION_UNIT, throttle_lead),
            _ROWS, self._noise, (noise.level, noise.mean, noise.n, noise.mean_time_s, noise.time_s, GUST_FLOORED_ROWS),
            float(gust_level), self._J, self._J0, self._J_release, self._keep, self.z, self._z_bounds, self._tests, self._change,
            len(ID_PARAMETERS), self._level)
        self.changes += int(changed)

    @property
    def P(self) -> np.ndarray:
        """The parameters' covariance (the inverse of their information; at most the prior's)."""
        return np.linalg.inv(self._J)

    def _engine_response(self, u_prev, u_now):
        """The controls of the step with the regression's throttle (module docstring); the index
        in ``z`` of the engine fraction used, the one of the direction the throttle has moved;
        the lagged throttle's mean over the step less the throttle (that fraction's regressor);
        and the throttle's lead over its lagged value at the step's end (the change not yet followed)."""
        throttle = float(u_prev[ITHROTTLE])
        lagged_mean, lagged_end = self._engine_lag.step(throttle)
        gap = lagged_mean - throttle
        index = self._n_model + int(gap > 0.0)  # up, or down: the lag is above the throttle
        u_prev, u_now = np.array(u_prev, dtype=np.float64), np.array(u_now, dtype=np.float64)
        fraction = ENGINE_FRACTION_PRIOR + ENGINE_FRACTION_UNIT * self.z[index]
        u_prev[ITHROTTLE] = u_now[ITHROTTLE] = throttle + fraction * gap
        return u_prev, u_now, index, gap, throttle - lagged_end


def _prior_information(config: IdentificationConfig, n: int, n_multipliers: int):
    """``(J0, J_release)``: the prior's information (the multipliers' ``multiplier_prior_std``, the
    others' ``prior_std``), and the same with the multipliers' at ``prior_std`` (a detected change)."""
    J_release = np.eye(n) / config.prior_std**2
    J0 = J_release.copy()
    J0[:n_multipliers, :n_multipliers] = np.eye(n_multipliers) / config.multiplier_prior_std**2
    return J0, J_release


def _parameter_bounds(config: IdentificationConfig, theta_nominal: np.ndarray, n_engine: int):
    """``(lower, upper)`` of the normalised parameters: the multipliers' ``[lower, upper]``,
    the offsets' ``+-offset_bound``, the engine fractions' ``[0, 1]``."""
    n_offsets = len(ID_OFFSETS)
    lower = np.concatenate([config.lower / theta_nominal - 1.0, np.full(n_offsets, -config.offset_bound),
                            np.full(n_engine, -ENGINE_FRACTION_PRIOR / ENGINE_FRACTION_UNIT)])
    upper = np.concatenate([config.upper / theta_nominal - 1.0, np.full(n_offsets, config.offset_bound),
                            np.full(n_engine, (1.0 - ENGINE_FRACTION_PRIOR) / ENGINE_FRACTION_UNIT)])
    return lower, upper

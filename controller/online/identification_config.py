"""Settings of the online identification of ``adaptive-id`` (``controller.online.identification``)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class IdentificationConfig:
    """Settings of the estimator (``controller.online.identification``'s docstring).

    Attributes
    ----------
    forgetting : float
        Stabilised forgetting factor per step (0.99 at 20 Hz: a memory of ~5 s, after which
        an unexcited parameter is back at its prior).
    engine_forgetting : float
        The same for the engine fractions (0.999: ~50 s), a property of the engine that the
        throttle's transients reveal only now and then.
    prior_std : float
        Initial and largest standard deviation of each normalised offset and engine fraction,
        and of each failure multiplier for a while after a detected change of the plant.
    multiplier_prior_std : float
        Standard deviation of each failure multiplier's prior while no change of the plant is
        detected (at most ``prior_std``): a failure is a rare event, so in steady operation
        the multipliers are held near their nominal values and the offsets carry what a plant
        differs by everywhere; a detected change gives them ``prior_std``, and the stabilised
        forgetting tightens it back over the memory ``1 / (1 - forgetting)``.
    noise : tuple of float
        Residual scale of ``[V (ft/s), gamma (rad), q (rad/s)]`` per step in still air:
        model mismatch and unmodelled motion (the states are measured exactly). A plant's
        mismatch is not white (it varies with the flight condition, slowly), so these are
        the scale of the mismatch itself (0.2 ft/s^2, 0.002 rad/s, 0.02 rad/s^2), not of
        sensor noise: smaller ones would count a slow mismatch as many independent
        measurements and let a drifting mismatch identify a weakly excited combination.
    change_sigma, change_time_s : float
        A change of the plant (a failure) is declared when the normalised residual's mean
        square over ``change_time_s`` exceeds ``change_sigma^2``; the failure multipliers'
        information is then reset to the prior's (the estimate kept), so that the new plant
        is learnt at once rather than averaged with the memory of the old one.
    offset_unit : tuple of float
        The offsets' normalising units ``[ft/s^2, rad/s, rad/s^2]``.
    offset_bound : float
        Largest magnitude of a normalised offset.
    noise_time_s : float
        Time constant of the residual-noise estimate.
    noise_mean_time_s : float
        Time constant of the residual's recent mean, and the first window, over which the
        noise level is averaged before any update.
    engine_lag_s : float
        Time constant of each of the ``ENGINE_STAGES`` first-order lags of the engine's
        slower response to the throttle (``controller.online.engine_response``); the engine fractions' prior is
        ``ENGINE_FRACTION_PRIOR`` +- ``prior_std`` normalised units of ``ENGINE_FRACTION_UNIT``.
    outlier_sigma : float
        Normalised residual beyond which a step is rejected.
    lower, upper : float
        Bounds of every multiplier.
    """

    forgetting: float = 0.99
    engine_forgetting: float = 0.999
    prior_std: float = 0.3
    multiplier_prior_std: float = 0.15
    noise: tuple = (1e-2, 1e-4, 1e-3)
    offset_unit: tuple = (4.0, 0.02, 0.3)
    offset_bound: float = 2.0
    noise_time_s: float = 3.0
    noise_mean_time_s: float = 0.5
    engine_lag_s: float = 0.5
    change_sigma: float = 2.0
    change_time_s: float = 0.25
    outlier_sigma: float = 30.0
    lower: float = 0.1
    upper: float = 2.0

    def __post_init__(self):
        if not 0.0 < self.multiplier_prior_std <= self.prior_std:
            raise ValueError("IdentificationConfig: need 0 < multiplier_prior_std <= prior_std")

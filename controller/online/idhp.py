"""Settings and one-step prediction of incremental dual heuristic programming (IDHP; Zhou,
van Kampen and Chu, "Incremental model based online dual heuristic programming for nonlinear
adaptive control", Control Engineering Practice, 2018; equation numbers of that paper are not
cited, the text was not at hand).

The plant's increments obey, to first order about the previous sample, ``dx(k+1) ~ F dx(k) +
G du(k)`` (Zhou et al.'s incremental model), estimated online by
``controller.online.incremental_model`` (beyond the paper: started from the assumed model's
Jacobians, a prior that is never forgotten, rows weighted by their noise, the vertical gust a
measured input). :class:`IncrementalPrediction` is the one-step prediction of the augmented
state the DHP step needs (``controller.online.dhp``), built on that model, with ``Phi = F``
and ``Gam = G`` as the state rows of its Jacobians (as in Zhou et al.: the actor and the
critic are updated through the identified ``F`` and ``G``, not through a model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from controller.assumed.vectors import N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, output_matrix
from controller.online.dhp import DHPConfig
from controller.online.incremental_model import IncrementalModel
from controller.online.prediction import INCREMENTAL, kernel_model

#: The measured disturbances the ``idhp`` law regresses on: the vertical gust's angle.
N_DISTURBANCE = 1
#: Parameters per output row of the law's incremental model: ``[dx; du; dd]``.
N_PARAMETERS = N_STATE + N_CONTROL + N_DISTURBANCE
#: The least forgetting factor: the estimator weighs the sample j steps old by ``lam^j``, a
#: memory of ``1 / (1 - lam)`` samples, and each row's :data:`N_PARAMETERS` parameters need at
#: least as many.
MIN_FORGETTING = 1.0 - 1.0 / N_PARAMETERS
#: The prior's spread, a fraction of each entry's magnitude: beyond, its information
#: (``1 / spread^2``) is out of a float's reach next to the data's.
PRIOR_STD_RANGE = (1e-6, 1e6)


@dataclass(frozen=True)
class IDHPConfig:
    """Settings of the ``idhp`` law (scenario file ``[law.idhp]``).

    Attributes
    ----------
    forgetting : float
        The data's forgetting factor ``lam`` (:data:`MIN_FORGETTING` <= lam <= 1; memory ~ 1 / (1 - lam) steps).
    prior_std : float
        The prior's spread: each entry of ``[F - I, G, D]`` has a standard deviation of this
        fraction of its prior magnitude (within :data:`PRIOR_STD_RANGE`;
        ``controller.online.incremental_model``).
    noise : tuple of float
        Still-air residual scale per step of ``[V (ft/s), gamma (rad), q (rad/s), theta (rad)]``:
        ``adaptive-id``'s (``IdentificationConfig.noise``, the scale of a plant's mismatch, not of
        sensor noise), the attitude's as the flight path's.
    noise_time_s, noise_mean_time_s : float
        Time constants of the residual's noise level and of its recent mean (as ``adaptive-id``'s).
    model_bound : float
        Largest relative change of an entry of ``[F - I, G, D]`` from its prior (> 0). Measured
        on JSBSim (README, "Incremental DHP"): with 1 a thrust loss from t = 0 drove the one-step throttle
        effectiveness (smaller than the static one: the engine and propeller lag) to 0, and
        the actor stopped using the throttle (1.47 x the PINN's cost); 0.5 keeps it at half.
    action_step_init, action_step_min, action_step_max, critic_step_init, critic_step_min, critic_step_max, bound,
    newton_iterations, target_tolerance
        The actor's and critic's Rprop steps and bound (``controller.online.dhp.DHPConfig``).
        A network whose three steps are 0 is not updated; with both at 0 the law is the PINN.
    """

    forgetting: float = 0.995
    prior_std: float = 0.5
    noise: tuple = (1e-2, 1e-4, 1e-3, 1e-4)
    noise_time_s: float = 3.0
    noise_mean_time_s: float = 0.5
    model_bound: float = 0.5
    action_step_init: float = 1e-3
    action_step_min: float = 1e-6
    action_step_max: float = 1e-2
    critic_step_init: float = 1e-3
    critic_step_min: float = 1e-6
    critic_step_max: float = 1e-2
    bound: float = 0.3
    newton_iterations: int = 4
    target_tolerance: float = 1e-6

    def __post_init__(self):
        if not MIN_FORGETTING <= self.forgetting <= 1.0:
            raise ValueError(f"IDHPConfig: need {MIN_FORGETTING:.4g} <= forgetting <= 1 (a memory of at least the "
                             f"{N_PARAMETERS} parameters of each row of the incremental model), "
                             f"got {self.forgetting!r}")
        positive = ("prior_std", "model_bound", "noise_time_s", "noise_mean_time_s")
        if not all(math.isfinite(getattr(self, k)) and getattr(self, k) > 0 for k in positive):
            raise ValueError(f"IDHPConfig: need {', '.join(positive)} finite and > 0")
        if not PRIOR_STD_RANGE[0] <= self.prior_std <= PRIOR_STD_RANGE[1]:
            raise ValueError(f"IDHPConfig: need {PRIOR_STD_RANGE[0]:g} <= prior_std <= {PRIOR_STD_RANGE[1]:g} (a prior "
                             f"spread whose information a float holds), got {self.prior_std!r}")
        if not (len(self.noise) == N_STATE and all(math.isfinite(v) and v > 0 for v in self.noise)):
            raise ValueError(f"IDHPConfig: need {N_STATE} finite noise scales > 0")
        for name in ("action", "critic"):
            lo, init, hi = (getattr(self, f"{name}_step_{k}") for k in ("min", "init", "max"))
            if (lo, init, hi) != (0.0, 0.0, 0.0) and not 0 < lo <= init <= hi:
                raise ValueError(f"IDHPConfig: need 0 < {name}_step_min <= {name}_step_init <= {name}_step_max "
                                 f"(or all three 0: {name} not updated)")
        self.dhp_config()  # the learning settings' own rules

    def learns(self, network: str) -> bool:
        """Whether the ``"action"`` or ``"critic"`` network is updated."""
        return getattr(self, f"{network}_step_max") > 0.0

    def dhp_config(self) -> DHPConfig:
        """The DHP step's settings (a frozen network's steps replaced by any valid ones)."""
        names = {f.name for f in fields(DHPConfig)}
        values = {k: getattr(self, k) for k in names}
        for network in ("action", "critic"):
            if not self.learns(network):
                values.update({f"{network}_step_{k}": 1e-6 for k in ("min", "init", "max")})
        return DHPConfig(**values)


class IncrementalPrediction:
    """One-step prediction of ``xa = [x, xi]`` from the incremental model (the interface of
    ``controller.online.prediction.AssumedModelPrediction``).

    ``x(k+1) = x(k) + F (x(k) - x(k-1)) + G (u - u(k-1))`` (the incremental model), with ``x(k-1)``
    and ``u(k-1)`` set by :meth:`anchor`; the integral ``xi(k+1) = xi + dt (H (x(k) + x(k+1)) / 2
    - yc)`` (trapezoidal, the law's own state). Jacobians: ``Phi = [[F, 0], [dt/2 H (I + F), I]]``,
    ``Gam = [G; dt/2 H G]``.
    """

    def __init__(self, model: IncrementalModel, dt_s: float):
        self.model = model
        self.dt_s = dt_s
        self._H = output_matrix()
        self._x_prev = self._u_prev = None

    def anchor(self, x_prev, u_prev) -> None:
        """The previous sample's state and applied control."""
        self._x_prev, self._u_prev = np.asarray(x_prev, float), np.asarray(u_prev, float)

    def step(self, x, xi, u, yc, h_ft: float):
        """Predicted ``(x(k+1), xi(k+1))`` for the absolute state, integral and control."""
        m = self.model
        x = np.asarray(x, float)
        xn = x + m.F @ (x - self._x_prev) + m.G @ (np.asarray(u, float) - self._u_prev)
        xin = np.asarray(xi, float) + self.dt_s * (self._H @ (0.5 * (x + xn)) - np.asarray(yc, float))
        return xn, xin

    def kernel_model(self, h_ft: float) -> tuple:
        """This prediction for the compiled DHP step (``controller.online.prediction.kernel_model``)."""
        m = self.model
        return kernel_model(INCREMENTAL, factors=(self.dt_s,), A=m.F, B=m.G, x_prev=self._x_prev, u_prev=self._u_prev,
                            H=self._H)

    def step_with_jacobians(self, x, xi, u, yc, h_ft: float):
        """Prediction and its Jacobians ``Phi`` (6x6) and ``Gam`` (6x2) (class docstring)."""
        xn, xin = self.step(x, xi, u, yc, h_ft)
        F, G, half = self.model.F, self.model.G, 0.5 * self.dt_s
        Phi, Gam = np.zeros((N_AUGMENTED, N_AUGMENTED)), np.zeros((N_AUGMENTED, N_CONTROL))
        Phi[:N_STATE, :N_STATE] = F
        Phi[N_STATE:, :N_STATE] = half * self._H @ (np.eye(N_STATE) + F)
        Phi[N_STATE:, N_STATE:] = np.eye(N_OUTPUT)
        Gam[:N_STATE] = G
        Gam[N_STATE:] = half * self._H @ G
        return xn, xin, Phi, Gam

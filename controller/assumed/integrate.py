"""The classical fourth-order Runge-Kutta step, the one integrator of the package.

Used by the model plant (``fdm_bridge.plants.model_plant``), the identification's one-step
prediction (``controller.online.identification``) and, through its tableau, the compiled
prediction with exact Jacobians (``controller.online.prediction``), which differentiates
through the same four stages.
"""

from __future__ import annotations

#: Stage nodes ``c_i`` (fraction of the step at which stage ``i`` is evaluated, each from the
#: previous stage's rate) and weights ``b_i`` (times ``dt/6``) of the classical RK4 tableau.
RK4_NODES = (0.0, 0.5, 0.5, 1.0)
RK4_WEIGHTS = (1.0, 2.0, 2.0, 1.0)


def rk4_step(rates, y, dt):
    """One classical RK4 step ``y(t + dt)`` of ``dy/dt = rates(y, c)``.

    Parameters
    ----------
    rates : callable
        ``rates(y, c)``: the derivative at state ``y`` and stage node ``c`` (the fraction of
        the step, 0, 0.5 or 1), for inputs that vary inside the step (a rate-limited actuator).
    y : numpy.ndarray
        State at the start of the step.
    dt : float
        Step.

    Returns
    -------
    numpy.ndarray
        ``y + dt/6 (k1 + 2 k2 + 2 k3 + k4)``.
    """
    k1 = rates(y, 0.0)
    k2 = rates(y + 0.5 * dt * k1, 0.5)
    k3 = rates(y + 0.5 * dt * k2, 0.5)
    k4 = rates(y + dt * k3, 1.0)
    return y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

"""The pre-trained neural controller (PINN, thesis ch. 4.3-4.5): action and critic networks
algebraically initialised from the PI-LQR design at every design point.

* Action network (eqs 122-133, Fig. 18): feedback networks (one per control, gradient the
  row of ``-CB``) on ``x~`` and integral networks (gradient the row of ``-CI``) on ``xi``,
  stacked into one network with input ``[x~; xi]`` and output ``u~`` (2).
* Critic (eqs 134-137, Fig. 19): six networks on ``xa``, network j with gradient row j of
  the Riccati matrix ``Pa`` (``Pd`` for a discrete design), stacked into one network with
  output ``lambda ~ Pa xa`` (6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.assumed.vectors import AUGMENTED_SCALE, INTEGRAL_SCALE, N_AUGMENTED, N_CONTROL, N_STATE, STATE_SCALE
from controller.design.phase import Design
from controller.networks.algebraic import TrainingReport, train_network
from controller.networks.sigmoid import MirroredNetwork, ScheduleNormaliser, combine

#: Hidden nodes per design point and input-to-node scale of the default construction: the
#: min-norm construction with these values has cond(B) ~ 1e4 and stays within 0.1 % of
#: linear at the deviations flown (acfc design reports it; method.md section 5).
NODES_PER_POINT = 4
NODE_SCALE = 2.0
STATE_INPUTS = tuple(range(N_STATE))
INTEGRAL_INPUTS = tuple(range(N_STATE, N_AUGMENTED))


@dataclass
class PinnNetworks:
    """Initialised action and critic networks, with the trainings' reports.

    ``action(concat(x~, xi), a) -> u~``; ``critic(xa, a) -> lambda``.
    """

    action: MirroredNetwork
    critic: MirroredNetwork
    reports: dict[str, TrainingReport]

    def action_parts(self, x_tilde, xi, a) -> np.ndarray:
        """``u~`` for separate state-deviation and integral inputs."""
        return self.action(np.concatenate([x_tilde, xi]), a)


def initialise_networks(
    design: Design, seed: int = 0, method: str = "min-norm", nodes_per_point: int = NODES_PER_POINT,
    f: float = NODE_SCALE,
) -> PinnNetworks:
    """Algebraically train every network of the controller at the design points."""
    rng = np.random.default_rng(seed)
    pts = design.schedule_fps_ft
    schedule = ScheduleNormaliser.from_points(pts)
    reports = {}

    def train(name, gradients, scale):
        net, rep = train_network(pts, gradients, scale, schedule, rng, method, nodes_per_point, f)
        reports[name] = rep
        return net

    action_parts = []
    for j in range(N_CONTROL):
        fb = train(f"feedback[{j}]", np.array([-p.CB[j] for p in design.points]), STATE_SCALE)
        it = train(f"integral[{j}]", np.array([-p.CI[j] for p in design.points]), INTEGRAL_SCALE)
        action_parts += [(fb, STATE_INPUTS, (j,)), (it, INTEGRAL_INPUTS, (j,))]
    critic_parts = [
        (train(f"critic[{j}]", np.array([p.Pa[j] for p in design.points]), AUGMENTED_SCALE), range(N_AUGMENTED), (j,))
        for j in range(N_AUGMENTED)
    ]
    return PinnNetworks(
        action=combine(action_parts, N_AUGMENTED, N_CONTROL, AUGMENTED_SCALE),
        critic=combine(critic_parts, N_AUGMENTED, N_AUGMENTED, AUGMENTED_SCALE),
        reports=reports,
    )

"""The control laws by name: what the closed loop needs from a law and the builder of each.

Every law but TECS is a PI law on the augmented state (``controller.laws.pi``): the fixed and
scheduled PI-LQR and the PINN, the adaptive critics (``controller.laws.adaptive``), incremental
DHP (``controller.laws.idhp``) and the oracle (``controller.laws.oracle``); TECS is the
energy-based baseline (``controller.laws.tecs``). A law's module is imported when the law is
first built: a run flies one law and need not load the others (the adaptive laws' online
identification, TECS).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

from controller.design.phase import Design
from controller.laws.oracle import OracleLaw
from controller.laws.pi import control_limits, lqr_law, pinn_law, scheduled_law

if TYPE_CHECKING:
    from controller.online.dhp import DHPConfig
    from controller.online.idhp import IDHPConfig

LAW_NAMES = ("lqr", "scheduled", "pinn", "adaptive", "adaptive-id", "oracle", "tecs", "idhp")


class ControlLaw(Protocol):
    """What the closed loop needs from a law."""

    name: str

    def reset(self) -> None:
        """Clear the integral states before a flight."""
        ...

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        """Controls ``[throttle, elevator_rad]`` (saturated) at time ``t_s`` of the flight for
        measured ``x`` and command ``yc``."""
        ...

    def diagnostics(self) -> dict[str, float]:
        """Learning diagnostics of the last step (empty for a law that does not learn)."""
        ...


def build_law(
    name: str, design: Design, V_fps: float, h_ft: float, dt_s: float, dhp: DHPConfig | None = None,
    failures=(), idhp: IDHPConfig | None = None,
) -> ControlLaw:
    """The law called ``name`` (one of ``LAW_NAMES``) for a flight starting at (V, h).

    ``dhp`` configures the adaptive laws' online phase (default ``DHPConfig()``);
    ``failures`` (``KnownFailure``) are told to the oracle, and to no other law; ``idhp``
    configures the ``idhp`` law (default ``IDHPConfig()``).
    """
    if name == "lqr":
        return lqr_law(design, V_fps, h_ft, dt_s)[0]
    if name == "scheduled":
        return scheduled_law(design, dt_s)
    if name == "pinn":
        return pinn_law(design, dt_s)
    if name in ("adaptive", "adaptive-id"):
        from controller.laws.adaptive import AdaptiveIdLaw, AdaptiveLaw
        from controller.online.dhp import DHPConfig

        law = AdaptiveLaw if name == "adaptive" else AdaptiveIdLaw
        return law(design, dt_s, dhp if dhp is not None else DHPConfig())
    if name == "oracle":
        return OracleLaw(design, V_fps, h_ft, dt_s, failures)
    if name == "tecs":
        from controller.laws.tecs import TECSLaw
        from controller.laws.tecs_gains import tecs_config_for

        return TECSLaw(design.params, *control_limits(design, dt_s), tecs_config_for(design.params))
    if name == "idhp":
        from controller.laws.idhp import IDHPLaw
        from controller.online.idhp import IDHPConfig

        return IDHPLaw(design, V_fps, h_ft, dt_s, idhp if idhp is not None else IDHPConfig())
    raise ValueError(f"unknown law '{name}'; allowed: {', '.join(LAW_NAMES)}")

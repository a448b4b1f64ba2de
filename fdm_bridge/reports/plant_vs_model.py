"""``acfc plant-vs-model``: how far the assumed model is from the JSBSim plant (issue 3, item 4).

At every design point (the grid of ``acfc design``) both plants are trimmed and linearised in
the controller's state ``[V, gamma, q, theta]``: the assumed model by
``controller.assumed.linearize``, the JSBSim aircraft by ``fdm_bridge.plants.jsbsim_linearize`` (central
differences of JSBSim's own equations, propeller quasi-steady; see there why not
``FGLinearization``). Their short-period and phugoid frequency and damping come from
``controller.assumed.modes.longitudinal_modes`` with the design's eigenvector scale. At two thesis
points (:func:`response_points`: an aircraft whose model does not reach them uses its design's
named points) the open-loop responses of both plants to an elevator doublet and a throttle
step are flown and overlaid.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
import pandas as pd

from controller.assumed.envelope import design_grid
from controller.assumed.linearize import CONTROL_UNITS, STATE_UNITS, linearize
from controller.assumed.modes import longitudinal_modes
from controller.assumed.params import DEFAULT_AIRCRAFT, ModelParams, aircraft_dir, load_params
from controller.assumed.trim import trim
from controller.assumed.vectors import (
    AUGMENTED_SCALE,
    CONTROL_FIELDS,
    IELEVATOR,
    IQ,
    ITHROTTLE,
    IV,
    N_STATE,
    STATE_FIELDS,
)
from controller.design.config import load_design_config
from controller.errors import TrimError
from fdm_bridge.errors import PlantTrimError
from fdm_bridge.flight.logs import atomic_write, atomic_write_text, check_file_name
from fdm_bridge.plants.jsbsim_linearize import METHOD, linearize_jsbsim
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.plants.model_plant import ModelPlant

QUANTITIES = (
    "alpha_trim_deg", "throttle_trim_norm", "elevator_trim_deg", "wn_sp_radps", "zeta_sp", "wn_p_radps", "zeta_p",
)
COLUMNS = ("V_fps", "h_ft") + tuple(f"{q}_{s}" for q in QUANTITIES for s in ("model", "jsbsim")) + ("jsbsim_trim_error",)
#: The thesis's two design points (cases 1-4; the design-point case).
RESPONSE_POINTS = ((181.23, 3000.0), (211.74, 5000.0))
DOUBLET_DEG, DOUBLET_HALF_S, DOUBLET_START_S, DOUBLET_DURATION_S = 1.0, 1.0, 1.0, 20.0
THROTTLE_STEP, THROTTLE_START_S, THROTTLE_DURATION_S = 0.1, 1.0, 90.0
_SHORT_ROWS, _PHUGOID_ROWS = (IQ,), (IV,)


@dataclass(frozen=True)
class PointComparison:
    """Both plants at one design point: the CSV row and the linear models."""

    row: dict
    F_model: np.ndarray
    G_model: np.ndarray
    F_jsbsim: np.ndarray | None
    G_jsbsim: np.ndarray | None


def _modes(F):
    short, phugoid = longitudinal_modes(F, AUGMENTED_SCALE[:N_STATE], _SHORT_ROWS, _PHUGOID_ROWS)
    return {"wn_sp_radps": short.wn_radps, "zeta_sp": short.zeta, "wn_p_radps": phugoid.wn_radps, "zeta_p": phugoid.zeta}


def compare_point(V_fps: float, h_ft: float, params: ModelParams, plant: JSBSimPlant) -> PointComparison:
    """Trim and linearise both plants at ``(V, h)`` in level flight.

    A JSBSim trim failure is recorded in the row (``jsbsim_trim_error``, JSBSim columns NaN),
    not raised: the table is meant to show where the plants differ.
    """
    lm = linearize(trim(V_fps, h_ft, params), params)
    model = {"alpha_trim_deg": math.degrees(lm.op.alpha_rad), "throttle_trim_norm": float(lm.op.u0[ITHROTTLE]),
             "elevator_trim_deg": math.degrees(lm.op.u0[IELEVATOR]), **_modes(lm.F)}
    row = {"V_fps": V_fps, "h_ft": h_ft, "jsbsim_trim_error": ""}
    F_j = G_j = None
    try:
        info = plant.trim(V_fps, h_ft)
    except PlantTrimError as exc:
        row["jsbsim_trim_error"] = str(exc)
        jsb = {q: float("nan") for q in QUANTITIES}
    else:
        F_j, G_j = linearize_jsbsim(plant, info.throttle_norm)
        jsb = {"alpha_trim_deg": math.degrees(info.alpha_rad), "throttle_trim_norm": info.throttle_norm,
               "elevator_trim_deg": math.degrees(info.elevator_rad), **_modes(F_j)}
    for q in QUANTITIES:
        row[f"{q}_model"], row[f"{q}_jsbsim"] = model[q], jsb[q]
    return PointComparison(row, lm.F, lm.G, F_j, G_j)


def design_points(aircraft: str = DEFAULT_AIRCRAFT) -> np.ndarray:
    """The design points ``[(V_fps, h_ft), ...]`` of ``acfc design`` for this aircraft."""
    folder = aircraft_dir(aircraft)
    params = load_params(folder / "assumed_model.toml")
    g = load_design_config(folder / "design.toml").grid
    return design_grid(params, g.altitudes_ft, g.speeds_per_altitude, g.upper_margin_fps, g.extra_points,
                       g.stall_margin)


def compare_all(points, aircraft: str = DEFAULT_AIRCRAFT, progress: TextIO | None = sys.stderr) -> list[PointComparison]:
    """:func:`compare_point` at each ``(V, h)``; one progress line per point on ``progress``."""
    params = load_params(aircraft_dir(aircraft) / "assumed_model.toml")
    plant = JSBSimPlant(aircraft)
    out = []
    for k, (V, h) in enumerate(points, 1):
        cmp = compare_point(float(V), float(h), params, plant)
        out.append(cmp)
        if progress is not None:
            r = cmp.row
            status = "JSBSim trim failed" if r["jsbsim_trim_error"] else (
                f"alpha {r['alpha_trim_deg_model']:.2f}/{r['alpha_trim_deg_jsbsim']:.2f} deg, "
                f"throttle {r['throttle_trim_norm_model']:.3f}/{r['throttle_trim_norm_jsbsim']:.3f}, "
                f"wn_sp {r['wn_sp_radps_model']:.2f}/{r['wn_sp_radps_jsbsim']:.2f} rad/s (model/JSBSim)")
            print(f"[{k}/{len(points)}] V = {V:.2f} ft/s, h = {h:.0f} ft: {status}", file=progress, flush=True)
    return out


def table(comparisons: list[PointComparison]) -> pd.DataFrame:
    """The rows of ``plant_vs_model.csv``."""
    return pd.DataFrame([c.row for c in comparisons], columns=list(COLUMNS))


def matrices_document(comparisons: list[PointComparison]) -> dict:
    """Both linear models at every point, with names, units and the JSBSim method."""
    as_list = lambda a: None if a is None else np.asarray(a).tolist()  # noqa: E731
    return {
        "state": list(STATE_FIELDS), "state_units": list(STATE_UNITS),
        "control": list(CONTROL_FIELDS), "control_units": list(CONTROL_UNITS),
        "jsbsim_linearisation": METHOD,
        "points": [
            {"V_fps": c.row["V_fps"], "h_ft": c.row["h_ft"], "F_model": as_list(c.F_model), "G_model": as_list(c.G_model),
             "F_jsbsim": as_list(c.F_jsbsim), "G_jsbsim": as_list(c.G_jsbsim)}
            for c in comparisons
        ],
    }


# --- open-loop responses ------------------------------------------------------------------------
def _doublet_rad(t_s: float) -> float:
    t = t_s - DOUBLET_START_S
    if 0.0 <= t < DOUBLET_HALF_S:
        return math.radians(DOUBLET_DEG)
    if DOUBLET_HALF_S <= t < 2 * DOUBLET_HALF_S:
        return -math.radians(DOUBLET_DEG)
    return 0.0


def fly_open_loop(plant, V_fps: float, h_ft: float, manoeuvre: str) -> pd.DataFrame:
    """Trim, then fly an elevator doublet (``"doublet"``) or a throttle step (``"throttle"``).

    Returns a log with ``time_s, V_fps, gamma_deg, q_dps, theta_deg, alpha_deg, h_ft,
    throttle_norm, elevator_deg`` (the commands held over each step).
    """
    info = plant.trim(V_fps, h_ft)
    duration = DOUBLET_DURATION_S if manoeuvre == "doublet" else THROTTLE_DURATION_S
    rows = [(0.0, plant.V_fps, plant.gamma_rad, plant.q_radps, plant.theta_rad, plant.alpha_rad, plant.h_ft,
             info.throttle_norm, info.elevator_rad)]
    for _ in range(int(round(duration / plant.dt_s))):
        t = plant.time_s
        if manoeuvre == "doublet":
            throttle, elevator = info.throttle_norm, info.elevator_rad + _doublet_rad(t)
        else:
            throttle = info.throttle_norm + (THROTTLE_STEP if t >= THROTTLE_START_S - 1e-9 else 0.0)
            elevator = info.elevator_rad
        plant.step(throttle, elevator)
        rows.append((plant.time_s, plant.V_fps, plant.gamma_rad, plant.q_radps, plant.theta_rad, plant.alpha_rad,
                     plant.h_ft, throttle, elevator))
    a = np.array(rows)
    deg = np.degrees
    return pd.DataFrame({
        "time_s": a[:, 0], "V_fps": a[:, 1], "gamma_deg": deg(a[:, 2]), "q_dps": deg(a[:, 3]),
        "theta_deg": deg(a[:, 4]), "alpha_deg": deg(a[:, 5]), "h_ft": a[:, 6], "throttle_norm": a[:, 7],
        "elevator_deg": deg(a[:, 8]),
    })


def plot_responses(logs: dict[str, pd.DataFrame], title: str, path: Path) -> None:
    """Overlay the plants' responses (speed, flight path, pitch rate, alpha, input) in one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (("V_fps", "V (ft/s)"), ("gamma_deg", "gamma (deg)"), ("q_dps", "q (deg/s)"),
              ("alpha_deg", "alpha (deg)"), ("elevator_deg", "elevator (deg)"), ("throttle_norm", "throttle (0..1)"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 11), sharex=True)
    for ax, (col, label) in zip(axes, panels):
        for (name, log), style in zip(logs.items(), ("-", "--")):
            ax.plot(log["time_s"], log[col], style, label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100, format="png")  # path: a temporary name (atomic_write)
    plt.close(fig)


def write_outputs(out_dir: Path, aircraft: str = DEFAULT_AIRCRAFT, points=None, progress: TextIO | None = sys.stderr) -> pd.DataFrame:
    """Write ``plant_vs_model.csv``, ``plant_vs_model.json`` and the response figures.

    ``points`` defaults to every design point. Returns the table.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    params = load_params(aircraft_dir(aircraft) / "assumed_model.toml")
    responses = response_points(aircraft, params)
    manoeuvres = (("doublet", f"elevator doublet +-{DOUBLET_DEG:g} deg"),
                  ("throttle", f"throttle step +{THROTTLE_STEP:g}"))
    figures = [_response_name(manoeuvre, V, h) for V, h in responses for manoeuvre, _ in manoeuvres]
    for name in ("plant_vs_model.csv", "plant_vs_model.json", *figures):  # before the comparisons, not after
        check_file_name(out_dir / name)
    comparisons = compare_all(design_points(aircraft) if points is None else points, aircraft, progress)
    df = table(comparisons)
    atomic_write_text(out_dir / "plant_vs_model.csv", df.to_csv(index=False))
    atomic_write_text(out_dir / "plant_vs_model.json", json.dumps(matrices_document(comparisons), indent=1))
    for V, h in responses:
        for manoeuvre, what in manoeuvres:
            try:
                logs = {"assumed model": fly_open_loop(ModelPlant(params), V, h, manoeuvre),
                        "JSBSim": fly_open_loop(JSBSimPlant(aircraft), V, h, manoeuvre)}
            except TrimError as exc:
                if progress is not None:
                    print(f"no {manoeuvre} response at V = {V} ft/s, h = {h:.0f} ft: {exc}", file=progress)
                continue
            title = f"Open loop, {what}, V = {V} ft/s, h = {h:.0f} ft"
            atomic_write(out_dir / _response_name(manoeuvre, V, h),
                         lambda tmp, logs=logs, title=title: plot_responses(logs, title, tmp))
    return df


def _response_name(manoeuvre: str, V: float, h: float) -> str:
    """File name of the open-loop response figure of ``manoeuvre`` at ``V`` ft/s, ``h`` ft."""
    return f"response_{manoeuvre}_{V:.0f}fps_{h:.0f}ft.png"


def response_points(aircraft: str, params: ModelParams) -> tuple[tuple[float, float], ...]:
    """Where the open-loop responses are flown: the thesis's two points (``RESPONSE_POINTS``)
    when this aircraft's model trims at both, else those it trims at and its design's named
    points (``design.toml`` ``[grid] extra_points``, inside its envelope)."""
    inside = []
    for V, h in RESPONSE_POINTS:
        try:
            trim(V, h, params)
            inside.append((V, h))
        except TrimError:
            continue
    if len(inside) == len(RESPONSE_POINTS):
        return RESPONSE_POINTS
    extra = load_design_config(aircraft_dir(aircraft) / "design.toml").grid.extra_points
    return tuple(inside) + tuple((float(V), float(h)) for V, h in extra if (V, h) not in inside)


def summary(df: pd.DataFrame) -> pd.DataFrame:
    """Max and median of ``jsbsim - model`` per quantity (relative for the modes), over trimmed points."""
    rows = []
    for q in QUANTITIES:
        diff = df[f"{q}_jsbsim"] - df[f"{q}_model"]
        relative = q.startswith(("wn_", "zeta_"))
        d = (diff / df[f"{q}_model"] * 100.0) if relative else diff
        d = d.dropna()
        rows.append({"quantity": q, "difference": "jsbsim/model - 1 (%)" if relative else "jsbsim - model",
                     "median": float(d.median()), "max_abs": float(d.abs().max()), "points": int(d.size)})
    return pd.DataFrame(rows)

"""Outputs of ``acfc design``: operating-point table, design matrices, envelope figure."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path

import numpy as np
import pandas as pd

from controller.assumed.envelope import Envelope
from controller.assumed.vectors import IELEVATOR, ITHROTTLE
from controller.design.phase import Design
from fdm_bridge.flight.logs import atomic_write, atomic_write_text, check_file_name
from fdm_bridge.flight.output_folder import claimed_folder

OPERATING_POINT_COLUMNS = (
    "V_fps", "h_ft", "region", "alpha_trim_deg", "throttle_trim_norm", "elevator_trim_deg",
    "zeta_sp_open", "wn_sp_open_radps", "zeta_p_open", "wn_p_open_radps",
    "zeta_sp_closed", "wn_sp_closed_radps", "zeta_p_closed", "wn_p_closed_radps",
    "meets_table1", "trim_residual_max",
)


def operating_points_table(design: Design) -> pd.DataFrame:
    """One row per design point: trim, open- and closed-loop modes, Table 1 verdict."""
    rows = []
    for pt in design.points:
        op = pt.linear.op
        rows.append(
            {
                "V_fps": op.V_fps,
                "h_ft": op.h_ft,
                "region": pt.region,
                "alpha_trim_deg": np.degrees(op.alpha_rad),
                "throttle_trim_norm": op.u0[ITHROTTLE],
                "elevator_trim_deg": np.degrees(op.u0[IELEVATOR]),
                "zeta_sp_open": pt.short_open.zeta,
                "wn_sp_open_radps": pt.short_open.wn_radps,
                "zeta_p_open": pt.phugoid_open.zeta,
                "wn_p_open_radps": pt.phugoid_open.wn_radps,
                "zeta_sp_closed": pt.short_closed.zeta,
                "wn_sp_closed_radps": pt.short_closed.wn_radps,
                "zeta_p_closed": pt.phugoid_closed.zeta,
                "wn_p_closed_radps": pt.phugoid_closed.wn_radps,
                "meets_table1": pt.meets_handling_qualities,
                "trim_residual_max": float(np.max(np.abs(op.residual))),
            }
        )
    return pd.DataFrame(rows, columns=list(OPERATING_POINT_COLUMNS))


def design_document(design: Design) -> dict:
    """The JSON document of ``design.json``: per point, the matrices as nested lists."""
    lqr = design.config.lqr
    doc = {
        "lqr_time": lqr.time,
        "dt_s": lqr.dt_s if lqr.time == "discrete" else None,
        "note": (
            "Aa, Ba, Qa, Ma, Ra are the system and weights the Riccati equation was solved for: "
            "the zero-order-hold model at dt_s with its exactly sampled cost (Van Loan) when dt_s "
            "is a number, the continuous augmented system (thesis eq 31) when it is null. "
            "State x = [V_fps, gamma_rad, q_radps, theta_rad]; xa = [x - xc, integral of "
            "(y - yc)]; u = [throttle_norm, elevator_rad]. Law: u = u0 + CF dyc - CB dx - CI xi."
        ),
        "state": list(design.points[0].linear.state_names),
        "state_units": list(design.points[0].linear.state_units),
        "control": list(design.points[0].linear.control_names),
        "control_units": list(design.points[0].linear.control_units),
        "Fm": design.Fm.tolist(),
        "points": [],
    }
    for pt in design.points:
        op = pt.linear.op
        doc["points"].append(
            {
                "V_fps": op.V_fps,
                "h_ft": op.h_ft,
                "region": pt.region,
                "dt_s": pt.dt_s,
                "x0": op.x0.tolist(),
                "u0": op.u0.tolist(),
                **{
                    name: getattr(pt, name).tolist() if name not in ("F", "G") else getattr(pt.linear, name).tolist()
                    for name in ("F", "G", "Aa", "Ba", "Qa", "Ra", "Ma", "CB", "CI", "CF", "Pa")
                },
            }
        )
    return doc


def plot_envelope(envelope: Envelope, design: Design, path: Path) -> None:
    """Figure of the flight envelope (Figs 8-9) with the design points and regions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.spatial import ConvexHull

    pts = design.schedule_fps_ft
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    h = envelope.h_ft
    ax.plot(envelope.stall_fps, h, "k--", label="stall speed (eq 72)")
    ax.plot(envelope.min_thrust_fps, h, "b-", label="minimum-thrust speed (eq 75)")
    ax.plot(envelope.max_level_fps, h, "r-", label="maximum level speed (full throttle)")
    ax.axhline(envelope.service_ceiling_ft, color="grey", lw=0.8, ls=":", label="service ceiling (100 ft/min)")
    hull = ConvexHull(pts / design.regions.scale)
    loop = np.append(hull.vertices, hull.vertices[0])
    ax.fill(pts[loop, 0], pts[loop, 1], color="tab:green", alpha=0.15, label="IR (interpolation region)")
    ax.plot(pts[:, 0], pts[:, 1], "ko", ms=4, label=f"OP (design points, {len(pts)})")
    ax.set_xlabel("true airspeed V [ft/s]")
    ax.set_ylabel("altitude h [ft]")
    ax.set_title("Assumed Bonanza model: flight envelope and design points\nER: inside the envelope, outside IR")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")  # path: a temporary name (atomic_write)
    plt.close(fig)


#: The files ``acfc design`` writes into its output folder.
DESIGN_FILES = ("operating_points.csv", "design.json", "envelope.png")


@contextlib.contextmanager
def design_folder(out_dir: Path):
    """``fdm_bridge.flight.output_folder.claimed_folder(out_dir)``, with no folder, device or
    pipe under the name of one of ``DESIGN_FILES`` (checked before the design: OutputError, one
    line, ``fdm_bridge.flight.logs.check_file_name``; a folder made for it is removed)."""
    with claimed_folder(Path(out_dir)) as folder:
        for name in DESIGN_FILES:
            check_file_name(folder / name)
        yield folder


def write_design_outputs(design: Design, envelope: Envelope, out_dir: Path) -> pd.DataFrame:
    """Write ``DESIGN_FILES`` into ``out_dir``, each through a temporary file and a rename."""
    out_dir.mkdir(parents=True, exist_ok=True)
    table = operating_points_table(design)
    atomic_write_text(out_dir / "operating_points.csv", table.to_csv(index=False, float_format="%.10g"))
    atomic_write_text(out_dir / "design.json", json.dumps(design_document(design), indent=1))
    atomic_write(out_dir / "envelope.png", lambda tmp: plot_envelope(envelope, design, tmp))
    return table

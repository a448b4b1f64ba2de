"""The ``acfc`` command line (interfaces.md): ``acfc design`` and the commands built on it.

Exit codes: 0 success, 2 bad input (one line on stderr naming the file, the key and what is
allowed), 1 internal error.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from controller.errors import ParameterError

EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT = 0, 1, 2


def _cmd_design(args: argparse.Namespace) -> int:
    from controller.config import load_design_config
    from controller.design import run_design
    from controller.envelope import flight_envelope
    from controller.params import aircraft_dir, load_params

    from .design_report import write_design_outputs

    folder = aircraft_dir(args.aircraft)
    params = load_params(folder / "assumed_model.toml")
    cfg = load_design_config(folder / "design.toml")
    start = time.perf_counter()
    design = run_design(params, cfg)
    elapsed = time.perf_counter() - start
    envelope = flight_envelope(params)
    out = Path(args.out)
    table = write_design_outputs(design, envelope, out)
    shown = table[
        ["V_fps", "h_ft", "alpha_trim_deg", "throttle_trim_norm", "elevator_trim_deg", "zeta_sp_closed", "zeta_p_closed"]
    ]
    print(shown.to_string(index=False, float_format=lambda v: f"{v:8.3f}"))
    n_ok = int(table["meets_table1"].sum())
    lqr = cfg.lqr.time + (f" (dt = {cfg.lqr.dt_s} s)" if cfg.lqr.time == "discrete" else "")
    print(
        f"\n{len(table)} design points, PI-LQR {lqr}, {n_ok}/{len(table)} meet MIL-F-8785C Class I "
        f"terminal (Table 1); service ceiling {envelope.service_ceiling_ft:.0f} ft; "
        f"design {elapsed:.2f} s\nwrote {out / 'operating_points.csv'}, {out / 'design.json'}, {out / 'envelope.png'}"
    )
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    """Argument parser of ``acfc``."""
    parser = argparse.ArgumentParser(prog="acfc", description="Adaptive critic flight control of a Bonanza")
    sub = parser.add_subparsers(dest="command", required=True)
    design = sub.add_parser("design", help="flight envelope, design points, PI-LQR, handling qualities")
    design.add_argument("--aircraft", default="bonanza", help="folder under aircraft/ (default bonanza)")
    design.add_argument("--out", default="acfc-out", help="output folder (default ./acfc-out)")
    design.set_defaults(func=_cmd_design)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``acfc`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ParameterError as exc:
        print(f"acfc: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())

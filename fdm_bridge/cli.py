"""The ``acfc`` command line (interfaces.md): ``acfc design``, ``run``, ``compare`` and the commands built on it.

Exit codes: 0 success (also a flight that stalled, diverged or hit the ground: a result), 2
bad input (one line on stderr naming the file or option, the key and what is allowed;
nothing written), 1 internal error (one line; the traceback with ``ACFC_TRACEBACK=1``), 130
interrupted by Ctrl-C (files already written are complete; a campaign resumes when run
again). Output cut short by its reader (``acfc run ... | head``) is not an error: exit 0.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import traceback
from pathlib import Path

from controller.assumed.params import DEFAULT_AIRCRAFT
from controller.errors import ParameterError
from fdm_bridge.derive.command import add_derive_parser, joined_number_lists

EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT = 0, 1, 2
EXIT_INTERRUPTED = 130  # the shell's code for a process stopped by Ctrl-C (128 + SIGINT)


def _cmd_design(args: argparse.Namespace) -> int:
    from controller.assumed.envelope import flight_envelope
    from controller.design.aircraft import aircraft_design, numbers_of
    from fdm_bridge.reports.design_report import design_folder, write_design_outputs

    _check_aircraft(args)
    with design_folder(Path(args.out)) as out:  # checked before the design: bad input leaves no folder
        start = time.perf_counter()
        design = aircraft_design(args.aircraft)
        elapsed = time.perf_counter() - start
        params, cfg = design.params, design.config
        with numbers_of(args.aircraft, "flight envelope"):
            envelope = flight_envelope(params)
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


#: Columns of the table printed by ``acfc run`` and ``acfc compare``.
_TABLE_COLUMNS = (
    "law", "completed", "end_time_s", "cost_total", "V_overshoot_pct", "gamma_overshoot_pct",
    "V_settling_s", "gamma_settling_s", "V_sse_fps", "gamma_sse_deg", "min_V_fps", "max_alpha_deg", "stalled",
)


def _load_flight_inputs(args: argparse.Namespace, laws: list[str]):
    """Check the options and the scenario (before any output), then build the design."""
    from controller.design.aircraft import aircraft_design
    from controller.laws.registry import LAW_NAMES
    from fdm_bridge.flight.flights import check_choice
    from fdm_bridge.flight.scenario import load_scenario
    from fdm_bridge.plants.factory import PLANT_KINDS

    for law in laws:
        check_choice("--law", law, LAW_NAMES)
    if args.plant is not None:
        check_choice("--plant", args.plant, PLANT_KINDS)
    _check_aircraft(args)
    scenario = load_scenario(args.scenario, aircraft=args.aircraft, design_aircraft=args.design_aircraft)
    return scenario, args.plant or scenario.plant.kind, aircraft_design(scenario.design_aircraft)


def _check_aircraft(args: argparse.Namespace) -> None:
    """``--aircraft`` and ``--design-aircraft`` (where the command has it) name shipped aircraft (one line, exit 2)."""
    from controller.assumed.params import missing_model_note, shipped_aircraft
    from fdm_bridge.flight.flights import check_choice

    for option, value in (("--aircraft", args.aircraft), ("--design-aircraft", getattr(args, "design_aircraft", None))):
        if value is not None:
            check_choice(option, value, shipped_aircraft(), missing_model_note(value))


def _print_table(table, folder: Path) -> None:
    import pandas as pd

    frame = pd.DataFrame(table)
    columns = list(_TABLE_COLUMNS)
    if "gap_closed" in frame and frame["gap_closed"].notna().any():
        columns.insert(columns.index("cost_total") + 1, "gap_closed")
    print(frame[columns].astype(object).fillna(float("nan")).to_string(index=False, na_rep="-", float_format="{:.3f}".format))
    for _, row in pd.DataFrame(table).iterrows():
        if row["reason"]:
            print(f"{row['law']}: stopped: {row['reason']}")
    print(f"wrote {folder}")


def _cmd_run(args: argparse.Namespace) -> int:
    from controller.laws.registry import LAW_NAMES
    from fdm_bridge.flight.flights import run_one
    from fdm_bridge.plants.flightgear import stream_of_options

    scenario, plant, design = _load_flight_inputs(args, [] if args.law is None else [args.law])
    stream = stream_of_options(args.flightgear, args.flightgear_rate, plant)
    law = args.law or (scenario.law.kind if scenario.law is not None else None) or LAW_NAMES[0]
    summary = run_one(scenario, law, plant, design, Path(args.out), args.scenario, stream)
    _print_table([summary], Path(args.out) / scenario.name)
    return EXIT_OK


def _law_list(text: str) -> list[str]:
    """``--laws lqr,pinn`` -> ``["lqr", "pinn"]``; an empty, doubled or unknown name is bad input."""
    from controller.laws.registry import LAW_NAMES

    laws = [name.strip() for name in text.split(",")]
    allowed = f"allowed: a comma-separated list of {', '.join(LAW_NAMES)}"
    if any(not name for name in laws):
        raise ParameterError(f"--laws '{text}': an empty law name; {allowed}")
    for name in laws:
        if name not in LAW_NAMES:
            raise ParameterError(f"--laws '{text}': unknown law '{name}'; {allowed}")
        if laws.count(name) > 1:
            raise ParameterError(f"--laws '{text}': '{name}' is listed twice; give each law once")
    return laws


def _cmd_compare(args: argparse.Namespace) -> int:
    from controller.laws.registry import LAW_NAMES
    from fdm_bridge.flight.flights import compare

    laws = _law_list(args.laws) if args.laws is not None else list(LAW_NAMES)
    scenario, plant, design = _load_flight_inputs(args, laws)
    table = compare(scenario, laws, plant, design, Path(args.out), args.scenario)
    _print_table(table.to_dict("records"), Path(args.out) / scenario.name)
    return EXIT_OK


def _cmd_plant_vs_model(args: argparse.Namespace) -> int:
    from fdm_bridge.flight.output_folder import claimed_folder
    from fdm_bridge.plants.jsbsim_linearize import METHOD
    from fdm_bridge.reports.plant_vs_model import summary, write_outputs

    _check_aircraft(args)
    with claimed_folder(Path(args.out)) as out:  # a malformed aircraft file found inside leaves no folder
        start = time.perf_counter()
        df = write_outputs(out, args.aircraft)
        elapsed = time.perf_counter() - start
    print(summary(df).to_string(index=False, float_format=lambda v: f"{v:.4f}"))
    failed = df[df["jsbsim_trim_error"] != ""]
    for _, row in failed.iterrows():
        print(f"JSBSim did not trim at V = {row['V_fps']:.2f} ft/s, h = {row['h_ft']:.0f} ft: {row['jsbsim_trim_error']}")
    print(f"\n{len(df)} design points ({len(df) - len(failed)} trimmed on both plants) in {elapsed:.1f} s; "
          f"JSBSim linearisation: {METHOD}\nwrote {out / 'plant_vs_model.csv'}, {out / 'plant_vs_model.json'} "
          f"and response_*.png")
    return EXIT_OK


def _cmd_derive_model(args: argparse.Namespace) -> int:
    from fdm_bridge.derive.command import derive_command

    derive_command(args.aircraft, args.out, args.altitudes, args.speeds, args.gammas)
    return EXIT_OK


def _cmd_campaign(args: argparse.Namespace) -> int:
    from fdm_bridge.campaigns.campaign import run_campaign
    from fdm_bridge.campaigns.campaign_file import load_campaign

    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers {args.workers}: must be an integer >= 1")
    _check_aircraft(args)
    if args.plant is not None:
        from fdm_bridge.flight.flights import check_choice
        from fdm_bridge.plants.factory import PLANT_KINDS

        check_choice("--plant", args.plant, PLANT_KINDS)
    campaign = load_campaign(args.campaign, aircraft=args.aircraft, design_aircraft=args.design_aircraft,
                             plant=args.plant)
    try:
        result = run_campaign(campaign, Path(args.out), workers=args.workers, scheduler=args.scheduler)
    except KeyboardInterrupt:
        print(f"acfc: interrupted; run the same command again to resume ({Path(args.out) / campaign.name})",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    columns = ["law", "runs", "failed", "completed", "stalled", "successes", "success_rate", "cost_median", "cost_p90"]
    print(result["summary"][columns].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    print(f"{result['flown']} tasks flown in {result['wall_time_s']:.1f} s, {result['skipped']} already finished; "
          f"wrote {result['folder']}")
    return EXIT_OK


class _UsageError(ParameterError):
    """A command line that argparse rejects."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as one line (``acfc: error: ...``) and exit 2, like every bad input."""

    def error(self, message: str):
        raise _UsageError(f"{message} (see '{self.prog} --help')")


def build_parser() -> argparse.ArgumentParser:
    """Argument parser of ``acfc``."""
    parser = _Parser(prog="acfc", description="Adaptive critic flight control of a Bonanza")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name, help_text, func, aircraft=False, flown=False):
        p = sub.add_parser(name, help=help_text)
        where = "a folder in the folders of $ACFC_AIRCRAFT_PATH or in the package's aircraft/"
        if aircraft:
            p.add_argument("--aircraft", default=DEFAULT_AIRCRAFT, help=f"{where} (default {DEFAULT_AIRCRAFT})")
        if flown:
            p.add_argument("--aircraft", help=f"the plant's aircraft, {where} (default: the file's [plant] aircraft, "
                                              f"else {DEFAULT_AIRCRAFT})")
            p.add_argument("--design-aircraft", help="the aircraft whose assumed model the laws are designed on "
                                                     "(default: the file's [law] design_aircraft, else the plant's)")
        p.add_argument("--out", default="acfc-out", help="output folder (default ./acfc-out)")
        p.set_defaults(func=func)
        return p

    plant_help = "jsbsim or model (default: the file's [plant] kind, else jsbsim)"
    command("design", "flight envelope, design points, PI-LQR, handling qualities", _cmd_design, aircraft=True)
    run = command("run", "fly a scenario file with one law", _cmd_run, flown=True)
    run.add_argument("scenario", help="scenario file (TOML)")
    run.add_argument("--law", help="control law (default: the file's [law] kind, else lqr)")
    run.add_argument("--plant", help=plant_help)
    run.add_argument("--flightgear", metavar="[HOST:]PORT",
                     help="send the flight to FlightGear (jsbsim plant; HOST default 127.0.0.1), started with "
                          "--fdm=null --native-fdm=socket,in,30,,PORT,udp")
    run.add_argument("--flightgear-rate", metavar="HZ", type=float,
                     help="packets a second to FlightGear, 0 < HZ <= 120 (default 30)")
    comp = command("compare", "fly a scenario file with several laws and compare them", _cmd_compare, flown=True)
    comp.add_argument("scenario", help="scenario file (TOML)")
    comp.add_argument("--laws", help="comma-separated laws (default: every law)")
    comp.add_argument("--plant", help=plant_help)
    command("plant-vs-model", "trim, linear models, modes and responses of both plants compared", _cmd_plant_vs_model,
            aircraft=True)
    add_derive_parser(sub, _cmd_derive_model)
    camp = command("campaign", "fly many sampled runs of a scenario with several laws (resumable)", _cmd_campaign,
                   flown=True)
    camp.add_argument("campaign", help="campaign file (TOML)")
    camp.add_argument("--plant", help="jsbsim or model (default: the file's plant, else the base scenario's)")
    engine = camp.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, help="local worker processes (default: every core)")
    engine.add_argument("--scheduler", help="address of a Dask distributed scheduler, e.g. tcp://host:8786")
    return parser


def _quiet_stdout() -> None:
    """After a broken pipe: send the rest of the output nowhere (the final flush must not fail)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``acfc`` console script (exit codes: module docstring)."""
    try:
        args = build_parser().parse_args(joined_number_lists(sys.argv[1:] if argv is None else list(argv)))
        if getattr(args, "out", None) == "":  # Path("") is the current folder: never written by accident
            raise ParameterError("--out: an empty path; allowed: a folder (or file, derive-model) name")
        try:
            return args.func(args)
        except SystemError as exc:  # Ctrl-C inside a compiled (numba) kernel arrives as the kernel's SystemError
            if isinstance(exc.__context__, KeyboardInterrupt):
                raise KeyboardInterrupt from None
            raise
    except ParameterError as exc:
        print(f"acfc: error: {exc}".replace("\n", " "), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("acfc: interrupted; the files written so far are complete", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_OK
    except Exception as exc:  # noqa: BLE001 (a genuine internal error: one line, the traceback on request)
        if os.environ.get("ACFC_TRACEBACK"):
            traceback.print_exc()
        print(f"acfc: internal error: {type(exc).__name__}: {exc}".replace("\n", " ")[:500]
              + " (set ACFC_TRACEBACK=1 for the traceback; please report it)", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())

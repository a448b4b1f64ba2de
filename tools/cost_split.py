"""How much of a flight's cost J is its integral-state term, law against law, on benchmark runs.

J (eq 120, ``controller.online.cost``) charges ``1/2 xi' Q_xi xi`` at every step, ``xi`` the
integral of the command error since the start, so an error made early is charged again at every
later step. This flies the named runs of campaign files with two laws and splits each J into
that term (the integral block of the yardstick's ``Qa``, without its cross terms) and the rest:

    python tools/cost_split.py CAMPAIGN_DIR CAMPAIGN:RUN [...] [--laws pinn adaptive-id]
    python tools/cost_split.py CAMPAIGN_DIR --from BENCH_OUT [...] [--above 1.10] [--laws ...]

``CAMPAIGN:RUN`` names a campaign file of ``CAMPAIGN_DIR`` (its file name without ``.toml``, or
its campaign's ``name``) and a run index; with
``--from``, the runs are those of the benchmark output folders (``tools/benchmark.py run``; a law
flown in two of them, the first's flight) where the second law's J exceeds ``--above`` times the
first's. Printed per run: both
J and their integral parts, the ratio with and without them, and the share of the difference
the integral parts make and each flight's share of steps with a control on its stop; then the
medians, and the same for the runs where either flight had a control on its stop for more than
5 % of the steps and for the others.
"""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd

from controller.design.aircraft import aircraft_design
from fdm_bridge.campaigns.campaign_file import parse_campaign
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.setup import set_up_flight


def flown_costs(scenario, law: str, plant: str, design) -> tuple[float, float, float]:
    """``(J, its integral-state term, the share of steps with a control on its stop)`` of one
    flight, the term with the flight's own meter's weights (``CostMeter.Qa``'s integral block,
    scaled as the meter scales it)."""
    setup = set_up_flight(scenario, law, plant, design)
    log = fly(setup).log
    return float(log["cost"].iloc[-1]), integral_cost(log, setup.meter.Qa[4:, 4:]), saturated_share(log, design.params)


def saturated_share(log: pd.DataFrame, params) -> float:
    """The share of the steps with the throttle or the elevator on a stop (within 1e-6 of it).
    While a control is there the PI laws hold their integrals (conditional integration) and
    the meter does not: what is integrated then stays in the cost until an error of the other
    sign cancels it."""
    throttle, elevator_rad = log["throttle_norm"].to_numpy(), np.radians(log["elevator_deg"].to_numpy())
    on_stop = ((throttle <= 1e-6) | (throttle >= 1.0 - 1e-6) | (elevator_rad <= params.elevator_min_rad + 1e-6)
               | (elevator_rad >= params.elevator_max_rad - 1e-6))
    return float(on_stop.mean())


def integral_cost(log: pd.DataFrame, Q_xi: np.ndarray) -> float:
    """``sum_k 1/2 xi_k' Q_xi xi_k`` over the steps, ``xi_k`` the meter's integrals before step k."""
    xi = np.column_stack([log["xi_V_ft"].to_numpy(), np.radians(log["xi_gamma_deg_s"].to_numpy())])
    before = np.vstack([np.zeros(2), xi[:-1]])  # the log holds them after each step
    return 0.5 * float(np.einsum("ki,ij,kj->", before, Q_xi, before))


def runs_above(bench_outs: list[Path], laws: list[str], above: float) -> list[str]:
    """``CAMPAIGN:RUN`` of the runs where ``laws[1]``'s J exceeds ``above`` times ``laws[0]``'s
    (a law flown in two of the folders: the first one's flight)."""
    files = [f for out in bench_outs for f in sorted(out.rglob("campaign.csv"))]
    frames = [pd.read_csv(f).assign(campaign=f.parent.name) for f in files]
    table = pd.concat(frames).drop_duplicates(["campaign", "run", "law"]).set_index(["campaign", "run", "law"])
    J = table["cost_total"].unstack("law")
    done = table["completed"].unstack("law").astype(bool)
    chosen = J[(done[laws[0]] & done[laws[1]]) & (J[laws[1]] > above * J[laws[0]])].index
    return [f"{campaign}:{run}" for campaign, run in chosen]


#: The share of steps on a stop above which a flight counts as saturated in the summary.
SATURATED = 0.05


def campaign_files(folder: Path) -> dict[str, Path]:
    """Each campaign file of ``folder`` by its stem and by its campaign's ``name``."""
    files = {}
    for path in sorted(folder.glob("*.toml")):
        files[path.stem] = path
        name = tomllib.loads(path.read_text()).get("name")
        if isinstance(name, str):
            files[name] = path
    return files


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("campaigns", type=Path)
    parser.add_argument("runs", nargs="*")
    parser.add_argument("--laws", nargs=2, default=["pinn", "adaptive-id"])
    parser.add_argument("--from", dest="bench_outs", type=Path, nargs="+")
    parser.add_argument("--above", type=float, default=1.10)
    args = parser.parse_args(argv)
    runs = args.runs + (runs_above(args.bench_outs, args.laws, args.above) if args.bench_outs else [])
    ratio, without, share, saturated = [], [], [], []
    files = campaign_files(args.campaigns)
    for item in runs:
        name, index = item.rsplit(":", 1)
        if name not in files:
            parser.error(f"{item}: no campaign file named {name!r} (by its file name or its 'name') in {args.campaigns}")
        path = files[name]
        campaign = parse_campaign(tomllib.loads(path.read_text()), path)
        scenario = campaign.runs[int(index)].scenario
        design = aircraft_design(scenario.design_aircraft)
        (J0, I0, S0), (J1, I1, S1) = (flown_costs(scenario, law, campaign.plant, design) for law in args.laws)
        saturated.append(max(S0, S1) > SATURATED)
        ratio.append(J1 / J0)
        without.append((J1 - I1) / (J0 - I0))
        share.append((I1 - I0) / (J1 - J0) if J1 != J0 else float("nan"))
        print(f"{item:24s} J {J0:9.2f} (integral {I0:9.2f})  {J1:9.2f} ({I1:9.2f})  ratio {ratio[-1]:.3f}, "
              f"without the integral parts {without[-1]:.3f}, share of the difference {share[-1]:.2f}; "
              f"on a stop {S0:.0%} / {S1:.0%} of the steps", flush=True)
    if runs:
        print(f"{len(runs)} runs: ratio median {np.median(ratio):.3f}; without the integral parts median "
              f"{np.median(without):.3f} (max {max(without):.3f}); share of the difference median "
              f"{np.nanmedian(share):.2f}")
        sat = np.array(saturated)
        for label, pick in ((f"a control on its stop > {SATURATED:.0%} of the steps in either flight", sat),
                            ("neither", ~sat)):
            if pick.any():
                print(f"  {label}: {int(pick.sum())} runs, ratio median {np.median(np.array(ratio)[pick]):.3f}, "
                      f"without the integral parts {np.median(np.array(without)[pick]):.3f}, share median "
                      f"{np.nanmedian(np.array(share)[pick]):.2f}")


if __name__ == "__main__":
    main()

"""``acfc campaign``: same numbers on any engine, resume after a kill, failed runs, bad files.

Small campaigns on the assumed-model plant with 2 s runs, to stay fast.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from fdm_bridge.campaigns.campaign import run_campaign
from fdm_bridge.campaigns.campaign_file import CampaignError, Run, load_campaign
from fdm_bridge.campaigns.campaign_plan import RUN_FOLDER
from fdm_bridge.cli import main

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

SMALL = """\
name = "small"
scenario = "base.toml"
laws = ["pinn", "adaptive"]
plant = "model"
runs = 4
seed = 7
duration_s = 2.0

[[vary]]
key = "fault[0].scale"
distribution = "uniform"
low = 0.3
high = 1.0

[[vary]]
key = "fault[0].t_s"
distribution = "normal"
mean = 0.5
std = 0.5
low = 0.0
high = 1.5

[[vary]]
key = "plant.turbulence"
distribution = "choice"
values = ["none", "light"]
"""


def _write_campaign(folder: Path, text: str, base: str = "thesis/case1_elevator.toml") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "base.toml").write_text((SCENARIOS / base).read_text())
    path = folder / "campaign.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return _write_campaign(tmp_path_factory.mktemp("small"), SMALL)


@pytest.fixture(scope="module")
def one_worker(small, tmp_path_factory):
    out = tmp_path_factory.mktemp("one")
    run_campaign(load_campaign(small), out, workers=1, progress=False)
    return out / "small"


def test_outputs_of_a_campaign(one_worker):
    table = pd.read_csv(one_worker / "campaign.csv")
    assert len(table) == 8 and set(table["law"]) == {"pinn", "adaptive"}
    assert list(table.columns[:9]) == ["run", "law", "plant", "status", "error", "fault[0].scale", "fault[0].t_s",
                                       "plant.turbulence", "plant.seed"]
    assert (table["status"] == "ok").all() and table["completed"].all()
    # the laws of a run fly the same sampled values, turbulence seed included
    for _, pair in table.groupby("run"):
        assert pair[["fault[0].scale", "fault[0].t_s", "plant.turbulence", "plant.seed"]].nunique().max() == 1
    assert table["fault[0].scale"].between(0.3, 1.0).all() and table["fault[0].t_s"].between(0.0, 1.5).all()
    summary = pd.read_csv(one_worker / "campaign_summary.csv")
    assert list(summary["law"]) == ["pinn", "adaptive"]
    pinn = table[table["law"] == "pinn"]
    # the summary is written to 6 significant digits (campaign_tables.py, "%.6g"): half a unit of the
    # 6th digit is up to 5e-6 relative
    assert summary.loc[0, "cost_median"] == pytest.approx(pinn["cost_total"].median(), rel=5e-6)
    assert summary.loc[0, "cost_p90"] == pytest.approx(pinn["cost_total"].quantile(0.9), rel=5e-6)
    # J / J_pinn run by run: 1 for pinn itself; adaptive's is its cost over pinn's on the same run
    assert summary.loc[0, "cost_vs_pinn_median"] == 1.0 and summary.loc[0, "cost_vs_pinn_p95"] == 1.0
    ratio = table[table["law"] == "adaptive"].set_index("run")["cost_total"] / pinn.set_index("run")["cost_total"]
    assert summary.loc[1, "cost_vs_pinn_median"] == pytest.approx(ratio.median(), rel=5e-6)
    assert summary.loc[1, "cost_vs_pinn_p95"] == pytest.approx(ratio.quantile(0.95), rel=5e-6)
    # 2 s runs never settle to 0.05 deg: success counts what it says
    assert summary.loc[0, "success_rate"] == pinn["success"].mean()
    for name in ("vary-fault-0-scale.png", "vary-fault-0-t-s.png", "vary-plant-turbulence.png"):
        assert (one_worker / name).stat().st_size > 10_000


def test_same_numbers_with_two_workers_and_a_dask_cluster(small, one_worker, tmp_path):
    from dask.distributed import LocalCluster

    expected = (one_worker / "campaign.csv").read_text()
    run_campaign(load_campaign(small), tmp_path / "two", workers=2, progress=False)
    assert (tmp_path / "two" / "small" / "campaign.csv").read_text() == expected
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        run_campaign(load_campaign(small), tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert (tmp_path / "dask" / "small" / "campaign.csv").read_text() == expected


def test_a_different_seed_draws_different_runs(small):
    a = load_campaign(small)
    b_text = small.read_text().replace("seed = 7", "seed = 8")
    b_path = small.with_name("other.toml")
    b_path.write_text(b_text)
    b = load_campaign(b_path)
    assert [r.values for r in a.runs] != [r.values for r in b.runs]
    assert [r.values for r in a.runs] == [r.values for r in load_campaign(small).runs]


def test_a_run_that_cannot_be_trimmed_is_refused_before_anything_is_flown(tmp_path):
    # a 10 deg climb at 181 ft/s needs more than full power: the file is bad input (issue 16, class 3)
    text = SMALL.replace("runs = 4", "runs = 2").replace('laws = ["pinn", "adaptive"]', 'laws = ["pinn"]')
    text += '\n[[vary]]\nkey = "initial.gamma_deg"\ndistribution = "grid"\nvalues = [0.0, 10.0]\n'
    path = _write_campaign(tmp_path / "c", text)
    with pytest.raises(CampaignError, match=r"run 1: 'initial.gamma_deg': .*beyond the power available.*allowed"):
        load_campaign(path)


def test_a_run_that_raises_is_recorded_and_the_campaign_goes_on(tmp_path):
    # run 1's scenario is changed after validation to a 10 deg climb at 181 ft/s, which needs
    # more than full power: the plant's trim raises in that run
    text = SMALL.replace("runs = 4", "runs = 2").replace('laws = ["pinn", "adaptive"]', 'laws = ["pinn"]')
    campaign = load_campaign(_write_campaign(tmp_path / "c", text))
    base = campaign.runs[1].scenario
    climb = base.model_copy(update={"initial": base.initial.model_copy(update={"gamma_deg": 10.0})})
    campaign.runs[1] = Run(1, campaign.runs[1].values, climb)
    run_campaign(campaign, tmp_path / "out", workers=1, progress=False)
    table = pd.read_csv(tmp_path / "out" / "small" / "campaign.csv")
    assert list(table["status"]) == ["ok", "failed"]
    assert "TrimError" in table.loc[1, "error"] and "beyond the power available" in table.loc[1, "error"]
    assert not table.loc[1, "success"] and table.loc[0, "completed"]
    record = json.loads((tmp_path / "out" / "small" / RUN_FOLDER / "00001-pinn.json").read_text())
    assert record["status"] == "failed" and "Traceback" in record["traceback"]
    summary = pd.read_csv(tmp_path / "out" / "small" / "campaign_summary.csv")
    assert summary.loc[0, "failed"] == 1 and summary.loc[0, "completed"] == 1


def test_a_killed_campaign_resumes_without_repeating_finished_runs(tmp_path, capsys):
    text = SMALL.replace("runs = 4", "runs = 30").replace('laws = ["pinn", "adaptive"]', 'laws = ["pinn"]')
    path = _write_campaign(tmp_path / "c", text)
    out = tmp_path / "out"
    runs = out / "small" / RUN_FOLDER
    proc = subprocess.Popen([sys.executable, "-m", "fdm_bridge.cli", "campaign", str(path), "--workers", "1",
                             "--out", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(runs.glob("*.json"))) < 3:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the campaign and its worker, mid-flight
    proc.wait()
    before = {p.name: p.stat().st_mtime_ns for p in runs.glob("*.json")}
    assert 3 <= len(before) < 30, "the kill must land midway for this test to mean anything"
    assert not (out / "small" / "campaign.csv").exists()

    assert main(["campaign", str(path), "--workers", "1", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"{30 - len(before)} tasks flown" in printed and f"{len(before)} already finished" in printed
    after = {p.name: p.stat().st_mtime_ns for p in runs.glob("*.json")}
    assert len(after) == 30
    assert all(after[name] == mtime for name, mtime in before.items())  # none flown again
    assert not list(runs.glob(".*.tmp"))
    assert len(pd.read_csv(out / "small" / "campaign.csv")) == 30


def test_a_folder_of_another_campaign_is_refused(small, one_worker):
    changed = small.with_name("changed.toml")
    changed.write_text(small.read_text().replace("high = 1.0", "high = 0.9"))
    with pytest.raises(CampaignError, match="different campaign"):
        run_campaign(load_campaign(changed), one_worker.parent, workers=1, progress=False)


def test_a_folder_flown_by_other_code_is_refused(small, one_worker, monkeypatch):
    import fdm_bridge.campaigns.campaign_plan as campaign_plan

    monkeypatch.setattr(campaign_plan, "code_digest", lambda: "another version of acfc")
    with pytest.raises(CampaignError, match="or of acfc"):
        run_campaign(load_campaign(small), one_worker.parent, workers=1, progress=False)


def test_the_code_digest_counts_code_not_documentation(tmp_path):
    import fdm_bridge.campaigns.campaign_plan as campaign_plan

    package = tmp_path / "pkg"
    package.mkdir()
    source = package / "law.py"
    source.write_text('"""A law."""\n\ndef gain(x):\n    """Twice x."""\n    return 2.0 * x  # doubled\n')
    (package / "plane.toml").write_text("mass = 1.0\n")
    before = campaign_plan.tree_digest([package])
    source.write_text('"""A law, documented again."""\n\n\ndef gain(x):\n    """x, doubled."""\n    # twice\n'
                      '    return 2.0 * x\n')
    assert campaign_plan.tree_digest([package]) == before
    source.write_text('"""A law."""\n\ndef gain(x):\n    """Twice x."""\n    return 3.0 * x\n')
    assert campaign_plan.tree_digest([package]) != before
    source.write_text('"""A law."""\n\ndef gain(x):\n    """Twice x."""\n    return 2.0 * x\n')
    (package / "plane.toml").write_text("mass = 1.0  # kg\n")  # data files count whole
    assert campaign_plan.tree_digest([package]) != before


BAD = [
    ("unknown key", lambda t: t.replace("runs = 4", "runs = 4\nrepeats = 2"), "repeats", "allowed keys here"),
    ("unknown vary key", lambda t: t.replace("low = 0.3", "lo = 0.3"), "vary[0].lo", "allowed keys here"),
    ("unknown law", lambda t: t.replace('"adaptive"]', '"pid"]'), "laws", "allowed"),
    ("unknown distribution", lambda t: t.replace('"uniform"', '"beta"'), "vary[0].distribution", "uniform"),
    ("missing parameter", lambda t: t.replace("high = 1.0\n", ""), "vary[0]", "needs 'high'"),
    ("key that cannot vary", lambda t: t.replace('"fault[0].scale"', '"duration_s"'), "vary[0].key", "allowed"),
    ("fault the base lacks", lambda t: t.replace('"fault[0].scale"', '"fault[3].scale"'), "vary[0].key", "has 1"),
    ("turbulence by uniform", lambda t: t.replace('distribution = "choice"', 'distribution = "uniform"\nlow = 0.0\nhigh = 1.0').replace('values = ["none", "light"]\n', ""),
     "vary[2]", "choice or a grid"),
    ("unknown turbulence", lambda t: t.replace('"light"]', '"gale"]'), "vary[2]", "severe"),
    ("sampled value the scenario rejects", lambda t: t.replace("low = 0.3", "low = -2.0"), "fault[0].scale", "run "),
    ("missing base scenario", lambda t: t.replace('"base.toml"', '"nowhere.toml"'), "scenario", "not found"),
    ("negative runs", lambda t: t.replace("runs = 4", "runs = -1"), "runs", "greater than or equal to 1"),
]


@pytest.mark.parametrize("what, edit, key, allowed", BAD, ids=[b[0] for b in BAD])
def test_bad_campaign_file_exits_2_with_one_line(tmp_path, capsys, what, edit, key, allowed):
    path = _write_campaign(tmp_path, edit(SMALL))
    assert main(["campaign", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(path) in err, err
    assert f"'{key}'" in err and allowed in err, err
    assert not (tmp_path / "out").exists()


def test_unreadable_campaign_file(tmp_path, capsys):
    assert main(["campaign", str(tmp_path / "missing.toml")]) == 2
    assert "campaign file not found" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    assert main(["campaign", str(bad)]) == 2
    assert "not valid TOML" in capsys.readouterr().err


@pytest.mark.parametrize("path", sorted((SCENARIOS / "campaigns").glob("*.toml")), ids=lambda p: p.name)
def test_shipped_campaigns_are_valid(path):
    campaign = load_campaign(path)
    assert set(campaign.laws) == {"pinn", "adaptive"} and len(campaign.runs) == campaign.spec.runs


@pytest.mark.parametrize("folder, aircraft, least_runs", [("benchmark", "bonanza", 300), ("benchmark-c182", "c182", 200)])
def test_the_benchmark_covers_every_failure_kind_pairs_and_no_failure(folder, aircraft, least_runs):
    """Issue 15's randomised benchmark: each kind of the catalogue alone, pairs, and nominal
    flights, every learning law beside the PINN, the oracle and TECS, on the Bonanza and on
    the stock c182."""
    from controller.assumed.failures import FAILURES

    folder = SCENARIOS / "campaigns" / folder
    kinds = set()
    paths = sorted(p for p in folder.glob("*.toml") if not p.name.startswith("base"))
    for path in paths:
        campaign = load_campaign(path)
        assert set(campaign.laws) == {"pinn", "adaptive", "adaptive-id", "idhp", "oracle", "tecs"}
        kinds |= {f.kind for r in campaign.runs for f in r.scenario.fault}
        assert {r.scenario.plant.turbulence for r in campaign.runs} == {"none", "light", "moderate"}
        assert {c.shape for r in campaign.runs for c in r.scenario.command} == {"step", "doublet", "ramp", "sine"}
        assert {r.scenario.plant.aircraft for r in campaign.runs} == {aircraft}
    assert kinds == set(FAILURES)
    assert sum(len(load_campaign(p).runs) for p in paths) >= least_runs
    assert all(len(r.scenario.fault) == 2 for r in load_campaign(folder / "pairs.toml").runs)
    assert not any(r.scenario.fault for r in load_campaign(folder / "nominal.toml").runs)
    stuck = [r.scenario.fault[0] for r in load_campaign(folder / "elevator-stuck-offset.toml").runs]
    assert all(f.kind == "elevator_stuck" and -1.0 <= f.trim_offset_deg <= 1.0 for f in stuck)  # one failure for all

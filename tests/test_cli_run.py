"""``acfc run`` and ``acfc compare`` end to end: files, columns, summary keys, atomic writes."""

import json
from pathlib import Path

import pandas as pd
import pytest

from controller.laws.registry import LAW_NAMES
from fdm_bridge.cli import main
from fdm_bridge.flight.flight_log import LOG_COLUMNS
from fdm_bridge.flight.metrics import SUMMARY_KEYS
from fdm_bridge.flight.plots import FIGURES

DESIGN_POINT = Path(__file__).resolve().parents[1] / "scenarios" / "thesis" / "design_point.toml"


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    assert main(["compare", str(DESIGN_POINT), "--plant", "model", "--out", str(out)]) == 0
    return out / "design-point"


def test_compare_writes_a_log_and_summary_per_law(compared):
    for law in LAW_NAMES:
        log = pd.read_csv(compared / f"{law}-model.csv")
        assert list(log.columns[: len(LOG_COLUMNS)]) == list(LOG_COLUMNS)
        assert log["time_s"].iloc[-1] == pytest.approx(10.0)
        summary = json.loads((compared / f"{law}-model.json").read_text())
        assert list(summary)[: len(SUMMARY_KEYS)] == list(SUMMARY_KEYS)
        assert summary["law"] == law and summary["plant"] == "model" and summary["completed"] is True
        assert summary["cost_total"] == pytest.approx(log["cost"].iloc[-1])


def test_compare_writes_the_table_and_figures(compared):
    table = pd.read_csv(compared / "comparison-model.csv")
    assert list(table["law"]) == list(LAW_NAMES)
    assert list(table.columns[: len(SUMMARY_KEYS)]) == list(SUMMARY_KEYS)
    for name in FIGURES:
        assert (compared / f"model-{name}.png").stat().st_size > 10_000
    assert not list(compared.glob(".*.tmp"))  # no temporary files left by the atomic writes


def test_run_with_one_law(tmp_path, capsys):
    assert main(["run", str(DESIGN_POINT), "--law", "scheduled", "--plant", "model", "--out", str(tmp_path)]) == 0
    folder = tmp_path / "design-point"
    assert {p.name for p in folder.iterdir()} == {"scheduled-model.csv", "scheduled-model.json",
                                                  *(f"scheduled-model-{n}.png" for n in FIGURES)}
    assert "scheduled" in capsys.readouterr().out


def test_a_stalled_run_is_a_result_not_an_error(tmp_path, capsys):
    # thesis case 4 with the elevator jammed 15 deg trailing edge up at 1 s: no law recovers
    case4 = (DESIGN_POINT.parent / "case4_stall.toml").read_text()
    jammed = tmp_path / "jammed.toml"
    jammed.write_text(case4 + '\n[[fault]]\nt_s = 1.0\nkind = "elevator_stuck"\ndeg = -15.0\n')
    assert main(["run", str(jammed), "--law", "lqr", "--plant", "model", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "case4-stall" / "lqr-model.json").read_text())
    assert summary["completed"] is False and summary["stalled"] is True
    assert summary["reason"].startswith("stalled past recovery")
    assert "stopped: stalled past recovery" in capsys.readouterr().out

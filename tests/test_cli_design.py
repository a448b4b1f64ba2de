"""``acfc design`` end to end: files, columns, re-solvable matrices, clear errors."""

import json
import subprocess
import sys

import control
import numpy as np
import pandas as pd
import pytest

from controller.assumed.params import load_params
from controller.errors import ParameterError
from fdm_bridge.cli import main
from fdm_bridge.reports.design_report import OPERATING_POINT_COLUMNS


@pytest.fixture(scope="module")
def design_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("design")
    assert main(["design", "--out", str(out)]) == 0
    return out


def test_design_writes_its_files(design_out):
    table = pd.read_csv(design_out / "operating_points.csv")
    assert list(table.columns) == list(OPERATING_POINT_COLUMNS)
    assert len(table) >= 36
    assert set(table["region"]) == {"OP"}
    assert table["meets_table1"].all()
    assert (design_out / "envelope.png").stat().st_size > 10_000


def test_design_json_can_be_resolved_with_another_tool(design_out):
    doc = json.loads((design_out / "design.json").read_text())
    assert doc["dt_s"] == 0.05 and doc["lqr_time"] == "discrete"
    for point in doc["points"]:
        A, B, Q, R, M = (np.array(point[k]) for k in ("Aa", "Ba", "Qa", "Ra", "Ma"))
        K, P, _ = control.dlqr(A, B, Q, R, M)
        assert np.allclose(np.hstack([point["CB"], point["CI"]]), K, rtol=1e-8, atol=1e-12)
        assert np.allclose(point["Pa"], P, rtol=1e-8, atol=1e-10)
        assert np.array(point["F"]).shape == (4, 4) and np.array(point["CF"]).shape == (2, 2)


def test_unknown_aircraft_is_a_clear_error(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "fdm_bridge.cli", "design", "--aircraft", "concorde", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "concorde" in run.stderr and "bonanza" in run.stderr
    assert "Traceback" not in run.stderr
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda t: t.replace('Cm_q_per_rad = { value = -10.2, source', 'Cm_q_per_rad = { value = -10.2, sorce'), "pitch.Cm_q_per_rad"),
        (lambda t: t.replace("CD0 = { value = 0.020", "CD0 = { value = -0.020"), "drag.CD0"),
        (lambda t: t + "\n[drag2]\nx = { value = 1.0, source = \"a\" }\n", "drag2.x"),
        (lambda t: t.replace('mac_ft = { value = 5.6, source = "bonanza.md s1: trapezoid MAC with root 7.2 ft, taper 0.5 (estimate), confidence M" }', ""), "geometry.mac_ft"),
    ],
)
def test_bad_parameter_file_names_file_and_key(tmp_path, edit, key):
    from controller.assumed.params import aircraft_dir

    text = (aircraft_dir("bonanza") / "assumed_model.toml").read_text()
    bad = tmp_path / "assumed_model.toml"
    bad.write_text(edit(text))
    with pytest.raises(ParameterError) as err:
        load_params(bad)
    assert str(bad) in str(err.value) and key in str(err.value)
    assert "\n" not in str(err.value)

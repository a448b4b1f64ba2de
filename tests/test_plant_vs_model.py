"""JSBSim plant against the assumed model, flown for real: throttle meaning, linear models, the CLI.

The acceptance bounds of issue 3 (trim alpha within 1 deg, short-period frequency within 15 %
and damping within 20 %, phugoid frequency within 20 %) are checked at every design point
from one run of ``acfc plant-vs-model`` (about 30 s).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from controller.assumed.linearize import linearize
from controller.assumed.params import load_params
from controller.assumed.propulsion import power_available_ftlbfps
from controller.assumed.trim import trim
from controller.assumed.vectors import IELEVATOR, IQ, ITHETA, ITHROTTLE
from fdm_bridge.cli import main
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.jsbsim_linearize import linearize_jsbsim
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant
from fdm_bridge.reports.plant_vs_model import COLUMNS, QUANTITIES, RESPONSE_POINTS, design_points

pytestmark = pytest.mark.jsbsim

V0_FPS, H0_FT = 181.23, 3000.0


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    """One ``acfc plant-vs-model`` over every design point: (exit code, output folder, table)."""
    out = tmp_path_factory.mktemp("pvm")
    code = main(["plant-vs-model", "--out", str(out)])
    return code, out, pd.read_csv(out / "plant_vs_model.csv", keep_default_na=False, na_values=[""])


def _held_shaft_power_hp(plant: JSBSimPlant, throttle_norm: float, V_fps: float, elevator_rad: float) -> float:
    plant.set_property(jp.WIND_NORTH.name, -V_fps)
    for _ in range(int(round(7.0 / plant.dt_s))):
        plant.step(throttle_norm, elevator_rad)
    return plant.get_property(jp.ENGINE_POWER.name)


@pytest.mark.parametrize("V_fps, h_ft", [(181.23, 3000.0), (240.0, 12000.0)])
def test_throttle_is_the_fraction_of_full_throttle_power(V_fps, h_ft):
    plant = JSBSimPlant()
    info = plant.trim(V_fps, h_ft)
    plant.set_property(jp.HOLD_DOWN.name, 1.0)  # engine in a head wind of V, governor on
    full = _held_shaft_power_hp(plant, 1.0, V_fps, info.elevator_rad)
    for command in (0.4, 0.6, 0.8):
        assert _held_shaft_power_hp(plant, command, V_fps, info.elevator_rad) / full == pytest.approx(command, abs=0.02)
    # the same full-throttle power as the assumed model (Gagg-Ferrar lapse) at the rated rpm
    assert full * 550.0 / power_available_ftlbfps(h_ft, 1.0, load_params()) == pytest.approx(1.0, abs=0.03)
    assert plant.get_property(jp.ENGINE_RPM.name) == pytest.approx(2700.0, abs=1.0)


def test_jsbsim_linearisation_has_the_model_airframe():
    """Same aerodynamics and inertia: the pitch rows agree; thrust differs (BEM propeller)."""
    params = load_params()
    plant = JSBSimPlant()
    info = plant.trim(V0_FPS, H0_FT)
    F, G = linearize_jsbsim(plant, info.throttle_norm)
    lm = linearize(trim(V0_FPS, H0_FT, params), params)
    assert F[ITHETA] == pytest.approx(lm.F[ITHETA], abs=1e-6)  # dtheta/dt = q
    assert F[IQ, 1:] == pytest.approx(lm.F[IQ, 1:], rel=1e-3)  # M_gamma, M_q, M_theta
    assert G[IQ, IELEVATOR] == pytest.approx(lm.G[IQ, IELEVATOR], rel=1e-3)
    assert F[0, 0] < 0 and G[0, ITHROTTLE] > 0  # speed damping, thrust from throttle
    assert plant.dt_s == pytest.approx(0.05)  # the plant's step is untouched


def test_cli_writes_the_table_and_figures(cli_run):
    code, out, df = cli_run
    assert code == 0
    assert list(df.columns) == list(COLUMNS)
    expected = design_points()
    assert len(df) == len(expected)
    assert np.allclose(df[["V_fps", "h_ft"]].to_numpy(), expected)
    assert (out / "plant_vs_model.json").is_file()
    for V, h in RESPONSE_POINTS:
        for manoeuvre in ("doublet", "throttle"):
            png = out / f"response_{manoeuvre}_{V:.0f}fps_{h:.0f}ft.png"
            assert png.is_file() and png.stat().st_size > 10_000


def test_unknown_aircraft_is_bad_input(tmp_path, capsys):
    assert main(["plant-vs-model", "--aircraft", "no-such-aircraft", "--out", str(tmp_path)]) == 2
    assert "no-such-aircraft" in capsys.readouterr().err


def test_plants_agree_at_every_design_point_jsbsim_trims(cli_run):
    """Issue 3 acceptance bounds at every design point where JSBSim trims."""
    df = cli_run[2]
    ok = df[df["jsbsim_trim_error"].isna()]
    assert len(ok) > 0
    rel = lambda q: (ok[f"{q}_jsbsim"] / ok[f"{q}_model"] - 1.0).abs()  # noqa: E731
    assert (ok["alpha_trim_deg_jsbsim"] - ok["alpha_trim_deg_model"]).abs().max() < 1.0
    assert rel("wn_sp_radps").max() < 0.15
    assert rel("zeta_sp").max() < 0.20
    assert rel("wn_p_radps").max() < 0.20


def test_jsbsim_trims_at_every_design_point(cli_run):
    df = cli_run[2]
    failed = df[df["jsbsim_trim_error"].notna()]
    assert failed.empty, failed[["V_fps", "h_ft", "jsbsim_trim_error"]].to_string()
    assert df[[f"{q}_jsbsim" for q in QUANTITIES]].notna().all().all()


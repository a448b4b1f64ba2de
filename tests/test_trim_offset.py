"""A stuck elevator given as an offset from the plant's trim deflection (``trim_offset_deg``):
one deflection for every law, on both plants, in campaigns; and its bad input."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from contract_helpers import CAMPAIGN, SHORT, assert_bad_input, cli, write

from controller.assumed.params import load_params
from controller.assumed.trim import trim
from fdm_bridge.campaigns.campaign_file import load_campaign
from fdm_bridge.flight.scenario import ScenarioError, load_scenario
from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

STUCK = '\n[[fault]]\nt_s = 0.2\nkind = "elevator_stuck"\n'
TRAVEL_DEG = (math.degrees(load_params().elevator_min_rad), math.degrees(load_params().elevator_max_rad))


def _fly(tmp_path, capsys, text, laws, plant):
    path = write(tmp_path / "in", "s.toml", text)
    code, err = cli(["compare", path, "--laws", ",".join(laws), "--plant", plant, "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    return {law: pd.read_csv(tmp_path / "out" / "short" / f"{law}-{plant}.csv") for law in laws}


def _stuck_deg(log: pd.DataFrame) -> float:
    values = log["fault_elevator_stuck_deg"].dropna().unique()
    assert len(values) == 1, values
    return float(values[0])


def test_every_law_is_stuck_at_the_model_plants_trim_deflection_plus_the_offset(tmp_path, capsys):
    logs = _fly(tmp_path, capsys, SHORT + STUCK + "trim_offset_deg = 0.8\n", ["pinn", "adaptive-id"], "model")
    init = load_scenario(write(tmp_path, "s.toml", SHORT)).initial
    trim_deg = math.degrees(trim(init.V_fps, init.h_ft, load_params()).u0[1])
    for log in logs.values():
        assert _stuck_deg(log) == pytest.approx(trim_deg + 0.8, abs=1e-9)
        after = log[log.time_s > 0.25]
        assert (after.elevator_actual_deg - (trim_deg + 0.8)).abs().max() < 1e-9  # held there


@pytest.mark.jsbsim
def test_on_jsbsim_the_offset_is_from_jsbsims_own_trim_and_the_same_for_every_law(tmp_path, capsys):
    logs = _fly(tmp_path, capsys, SHORT + STUCK + "trim_offset_deg = -0.6\n", ["pinn", "idhp"], "jsbsim")
    init = load_scenario(write(tmp_path, "s.toml", SHORT)).initial
    trim_deg = math.degrees(JSBSimPlant().trim(init.V_fps, init.h_ft).elevator_rad)
    model_deg = math.degrees(trim(init.V_fps, init.h_ft, load_params()).u0[1])
    assert abs(trim_deg - model_deg) > 1e-3  # the two plants' trims differ: the offset is the plant's
    for log in logs.values():
        assert _stuck_deg(log) == pytest.approx(trim_deg - 0.6, abs=1e-6)
        assert (log[log.time_s > 0.3].elevator_actual_deg - (trim_deg - 0.6)).abs().max() < 1e-6


@pytest.mark.parametrize("fault, allowed", [
    ('kind = "thrust"\nscale = 0.8\ntrim_offset_deg = 0.5', "allowed for: elevator_stuck"),
    ('kind = "elevator_stuck"\ndeg = 1.0\ntrim_offset_deg = 0.5', "not both"),
    ('kind = "elevator_stuck"\ntrim_offset_deg = 90.0', "span"),
    ('kind = "elevator_stuck"\ntrim_offset_deg = nan', "finite"),
    ('kind = "elevator_stuck"\ntrim_offset_deg = "up"', "number"),
])
def test_a_bad_trim_offset_is_refused_on_reading_naming_the_key(tmp_path, fault, allowed):
    path = write(tmp_path, "s.toml", SHORT + f"\n[[fault]]\n{fault}\n")
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}: ") and "'fault[0].trim_offset_deg'" in msg and allowed in msg, msg


def test_an_offset_past_the_travel_from_the_models_trim_is_refused_on_reading(tmp_path, capsys):
    span = TRAVEL_DEG[1] - TRAVEL_DEG[0]
    path = write(tmp_path / "in", "s.toml", SHORT + STUCK + f"trim_offset_deg = {span - 0.01}\n")
    code, err = cli(["compare", path, "--laws", "lqr,pinn", "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), "'fault[0].trim_offset_deg'", "trim elevator", "travel")


@pytest.mark.jsbsim
def test_an_offset_inside_from_the_models_trim_and_past_the_travel_from_jsbsims_is_exit_2_unwritten(tmp_path, capsys):
    init = load_scenario(write(tmp_path, "s.toml", SHORT)).initial
    jsbsim_deg = math.degrees(JSBSimPlant().trim(init.V_fps, init.h_ft).elevator_rad)
    model_deg = math.degrees(trim(init.V_fps, init.h_ft, load_params()).u0[1])
    # between the two trims' distances to the nearer stop: inside from one, outside from the other
    stop = TRAVEL_DEG[1] if jsbsim_deg > model_deg else TRAVEL_DEG[0]
    offset = stop - 0.5 * (jsbsim_deg + model_deg)
    path = write(tmp_path / "in", "s.toml", SHORT + STUCK + f"trim_offset_deg = {offset!r}\n")
    load_scenario(path)  # passes reading
    code, err = cli(["compare", path, "--laws", "lqr,pinn", "--plant", "jsbsim", "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), "'fault[0].trim_offset_deg'", "plant's trim elevator",
                     "travel")


def test_a_campaign_varies_the_offset_where_the_drawn_kind_takes_it(tmp_path):
    write(tmp_path, "short.toml", SHORT + STUCK)
    path = write(tmp_path, "c.toml", CAMPAIGN.replace("runs = 2", "runs = 12") + """
[[vary]]
key = "fault[0].kind"
distribution = "choice"
values = ["elevator_stuck", "thrust"]

[[vary]]
key = "fault[0].scale"
distribution = "uniform"
low = 0.5
high = 0.9

[[vary]]
key = "fault[0].trim_offset_deg"
distribution = "uniform"
low = -1.0
high = 1.0
""")
    faults = [run.scenario.fault[0] for run in load_campaign(path).runs]
    assert {f.kind for f in faults} == {"elevator_stuck", "thrust"}
    for f in faults:
        if f.kind == "thrust":
            assert f.trim_offset_deg is None and 0.5 <= f.scale <= 0.9
        else:
            assert f.scale is None and -1.0 <= f.trim_offset_deg <= 1.0


@pytest.mark.jsbsim
def test_the_yardstick_does_not_trim_jsbsim_with_a_stuck_elevator(tmp_path):
    # JSBSim's trim with the surface held holds one speed only: from a stuck elevator's onset,
    # given or where it is, the assumed model stands in; with the thrust loss alone, JSBSim's own
    from controller.laws.trim_map import TrimMapSetPoint
    from fdm_bridge.flight.yardstick import true_set_points
    from fdm_bridge.plants.reference import PlantTrimMap

    thrust = '\n[[fault]]\nt_s = 0.1\nkind = "thrust"\nscale = 0.8\n'
    for stuck, stand_in in (("", PlantTrimMap), ("deg = 1.0\n", TrimMapSetPoint), ("", TrimMapSetPoint)):
        text = SHORT + thrust + (STUCK + stuck if stand_in is TrimMapSetPoint else "")
        phases = true_set_points(load_scenario(write(tmp_path, "s.toml", text)), load_params(), "jsbsim")
        assert [type(set_point) for _, set_point in phases[:2]] == [PlantTrimMap, PlantTrimMap]  # to 0.2 s
        assert type(phases[-1][1]) is stand_in and phases[-1][0] == (0.2 if stand_in is TrimMapSetPoint else 0.1)

"""``acfc derive-model`` (issue 14 item 4): the assumed model identified from a JSBSim aircraft.

Validation with known truth: ``aircraft/bonanza/bonanza.xml`` implements every aerodynamic,
mass, geometry and elevator term of ``aircraft/bonanza/assumed_model.toml`` exactly (same
numbers, same functional form), so the derivation must give those numbers back. Its engine
and blade-element propeller are JSBSim's own, not the model's thrust law: there the
derivation can only be checked to measure the right physics (bands below, with the measured
values in the comments).
"""

from __future__ import annotations

import dataclasses
import math
import os
import stat

import numpy as np
import pytest

from controller.assumed.params import load_params
from controller.errors import ParameterError
from fdm_bridge.cli import main
from fdm_bridge.derive.derive import DEFAULT_SPEEDS_FPS, default_speeds
from fdm_bridge.derive.fitting import fit_linear
from fdm_bridge.derive.model_file import SECTIONS, render, write_model
from fdm_bridge.errors import PlantTrimError

#: Terms the Bonanza's XML implements exactly: equal to the file's 8 significant digits.
EXACT_REL = 1e-7
#: The stall's three numbers come from a bounded scalar search for the lift peak (xatol
#: 1e-7 rad = 6e-6 deg); the rounding width is twice a difference involving it.
STALL_ABS_DEG = 2e-5
PROPULSION = ("power_sl_ftlbfps", "rated_rpm", "lapse_offset", "prop_efficiency", "static_thrust_lbf")
STALL = ("alpha_stall_rad", "stall_rounding_rad")


def test_least_squares_recovers_a_known_linear_law_and_flags_collinear_regressors():
    rng = np.random.default_rng(3)
    X = np.column_stack([np.ones(40), rng.normal(size=40), rng.normal(size=40)])
    y = X @ np.array([0.3, -1.2, 4.0])
    fit = fit_linear(X, y, ("0", "a", "b"))
    assert fit["a"] == pytest.approx(-1.2, abs=1e-12) and fit.r2 == pytest.approx(1.0) and fit.rms < 1e-12
    collinear = fit_linear(np.column_stack([X[:, 1], 2 * X[:, 1]]), y, ("a", "b"))
    assert collinear.condition > 1e12
    with pytest.raises(ValueError):
        fit_linear(X[:2], y[:2], ("0", "a", "b"))


def test_the_written_file_is_the_schema_the_controller_loads(tmp_path):
    bonanza = load_params(aircraft="bonanza")
    entries = {(s, k): (1.0, "test") for s, keys in SECTIONS.items() for k in keys}
    entries[("controls", "elevator_min_deg")] = (-20.0, "test")
    entries[("propulsion", "lapse_offset")] = (0.5, "test")  # 1 would divide the lapse (sigma - c) / (1 - c) by 0
    entries[("environment", "g_fps2")] = (32.174, "test")  # Earth's
    for key in ("Cm_q_per_rad", "Cm_alphadot_per_rad", "Cm_de_per_rad"):  # pitch damping and a nose-down elevator
        entries[("pitch", key)] = (-1.0, "test")
    write_model(tmp_path / "m.toml", ["a header"], entries)
    loaded = load_params(tmp_path / "m.toml")
    assert loaded.CL_alpha == 1.0 and loaded.alpha_stall_rad == pytest.approx(math.radians(1.0))
    assert {f.name for f in dataclasses.fields(loaded)} == {f.name for f in dataclasses.fields(bonanza)}
    entries[("drag", "CD0")] = (-0.01, "test")  # a derived number the schema refuses is never written
    with pytest.raises(ParameterError, match="CD0") as refused:
        write_model(tmp_path / "bad.toml", [], entries)
    assert not (tmp_path / "bad.toml").exists()
    assert str(refused.value).startswith(f"{tmp_path / 'bad.toml'}: ")  # the file asked for, not a temporary one
    with pytest.raises(KeyError):
        render([], {k: v for k, v in entries.items() if k != ("drag", "CDk")})


@pytest.mark.parametrize("argv", [
    ["derive-model", "--aircraft", "no_such_aircraft"],
    ["derive-model", "--speeds", "150,fast"],
    ["derive-model", "--gammas", "45"],
    ["derive-model", "--speeds", "150,180,150"],  # was derived: a trim twice weighs its point twice
])
def test_bad_input_is_one_line_and_exit_2(argv, tmp_path, capsys):
    assert main(argv + ["--out", str(tmp_path / "m.toml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("acfc: error:") and err.count("\n") == 1
    assert not (tmp_path / "m.toml").exists()


@pytest.mark.jsbsim
def test_derive_model_recovers_the_bonanza_it_was_written_from(tmp_path, capsys):
    out = tmp_path / "assumed_model.toml"
    assert main(["derive-model", "--aircraft", "bonanza", "--out", str(out), "--altitudes", "0,8000",
                 "--speeds", "150,210", "--gammas", "0,3"]) == 0
    assert "8 trims" in capsys.readouterr().out
    derived, truth = load_params(out), load_params(aircraft="bonanza")
    for field in dataclasses.fields(truth):
        name = field.name
        if name in PROPULSION or name == "failures":
            continue
        want, got = getattr(truth, name), getattr(derived, name)
        if name in STALL:
            assert math.degrees(abs(got - want)) < STALL_ABS_DEG, name
        else:
            assert got == pytest.approx(want, rel=EXACT_REL, abs=1e-12), name
    text = out.read_text()
    assert "jsbsim 1.3.3" in text and "aircraft/bonanza/bonanza.xml" in text
    assert text.count('source = "derive-model: ') == 30  # every coefficient but g names its method
    # JSBSim's IO-520 and 84 in propeller (measured: 292 hp, lapse 0.16, eta 0.89, 997 lbf static,
    # governed 2,700 rpm) against the model's 285 hp, 0.117, 0.80, 1,100 lbf, 2,700 rpm:
    assert derived.power_sl_ftlbfps / truth.power_sl_ftlbfps == pytest.approx(1.0, abs=0.05)
    assert derived.lapse_offset == pytest.approx(truth.lapse_offset, abs=0.06)
    assert 0.75 < derived.prop_efficiency < 0.95
    assert derived.static_thrust_lbf / truth.static_thrust_lbf == pytest.approx(1.0, abs=0.15)
    assert derived.rated_rpm == pytest.approx(truth.rated_rpm, abs=1.0)


def _xml_weight_lbf(definition) -> float:
    """Empty weight + point masses + fuel contents read straight from a JSBSim definition (in lb)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(definition).getroot()
    total = float(root.findtext("mass_balance/emptywt"))
    total += sum(float(pm.findtext("weight")) for pm in root.iter("pointmass"))
    return total + sum(float(tank.findtext("contents")) for tank in root.iter("tank"))


def test_a_lapse_falling_a_little_more_slowly_than_the_density_is_held_at_its_bound():
    # the stock Camel's shaft power over 0-6,000 ft (derive-model, 140 ft/s): 119 / 100 hp at
    # sea level / 6,000 ft, 84.1 % where the density is 83.6 %: c = -0.042 was refused; held at 0
    # (P = P_SL sigma) the fit is within 1 % at every altitude
    from controller.assumed.atmosphere import density_ratio
    from fdm_bridge.derive.propulsion_fit import (
        LAPSE_HELD_MAX_ERROR,
        TunnelPoint,
        fit_propulsion,
    )

    power_at = {h: 119.0 * float(density_ratio(h)) ** 0.97 for h in (0.0, 2000.0, 4000.0, 6000.0)}
    points = [TunnelPoint(V, h, 1.0, 400.0 - V, P, 1250.0, True) for h, P in power_at.items() for V in (0.0, 140.0, 180.0)]
    fit = fit_propulsion(points, (0.0, 140.0, 180.0))
    assert fit.lapse_offset == 0.0
    sigma = np.array([float(density_ratio(h)) for h in power_at])
    assert np.max(np.abs(fit.power_sl_hp * sigma / np.array(list(power_at.values())) - 1.0)) <= LAPSE_HELD_MAX_ERROR
    assert "c fitted -0.0" in fit.lapse_note and "held there: P = P_SL sigma" in fit.lapse_note


@pytest.mark.jsbsim
def test_a_lift_rising_again_past_its_peak_is_refused_in_one_line(tmp_path, monkeypatch, capsys):
    # the stock c172x sums CLwbh (the c172p's, held past its last row) and aero/coefficient/CLalpha
    # (alpha x a table): its static lift peaks at 19.5 deg and grows again; the message was
    # "'lift.post_stall_slope_ratio' must be >= 0 (...), got -0.637 (derived; nothing written)"
    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path))
    out = tmp_path / "c172x.toml"
    assert main(["derive-model", "--aircraft", "c172x", "--out", str(out), "--altitudes", "2000",
                 "--speeds", "120,160", "--gammas", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and not out.exists()
    assert "aircraft 'c172x': the static lift at 120 ft/s, 2000 ft rises again past its first peak" in err
    assert "allowed: an aircraft whose lift falls past its peak" in err


@pytest.mark.jsbsim
def test_derive_model_on_a_stock_aircraft_found_in_the_jsbsim_package(tmp_path, monkeypatch):
    """The c172p's lift rate and elevator terms are constants in its XML (CLadot 1.7, CLq 3.9,
    CLDe 0.43, not scaled by ground effect): recovered exactly; its weight is its XML's."""
    from fdm_bridge.derive.stock import stock_definition

    monkeypatch.setenv("ACFC_AIRCRAFT_PATH", str(tmp_path))  # no acfc folder of it needed
    out = tmp_path / "c172p.toml"
    assert main(["derive-model", "--aircraft", "c172p", "--out", str(out), "--altitudes", "2000",
                 "--speeds", "120,160", "--gammas", "0"]) == 0
    p = load_params(out)
    assert (p.CL_alphadot, p.CL_q, p.CL_de) == pytest.approx((1.7, 3.9, 0.43), rel=EXACT_REL)
    assert p.W_lbf == pytest.approx(_xml_weight_lbf(stock_definition("c172p")), rel=EXACT_REL)
    assert math.degrees(p.elevator_min_rad) == pytest.approx(-28.0, abs=0.01)  # c172p.xml: -28..+23 deg
    assert math.degrees(p.elevator_max_rad) == pytest.approx(23.0, abs=0.01)
    assert "jsbsim package:aircraft/c172p/c172p.xml" in out.read_text()
    mask = os.umask(0o022)
    os.umask(mask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~mask  # a file as any other the user writes (was 0600)


class _TrimsBetween:
    """A plant that trims level exactly between two speeds (ft/s), counting its trims."""

    def __init__(self, low_fps, high_fps):
        self.low, self.high, self.trims = low_fps, high_fps, 0

    def trim(self, V_fps, h_ft, gamma_rad=0.0):
        self.trims += 1
        if not self.low <= V_fps <= self.high:
            raise PlantTrimError(f"no trim at {V_fps} ft/s")


@pytest.mark.parametrize("low, high, expected", [
    (90.0, 300.0, DEFAULT_SPEEDS_FPS),  # a Bonanza-sized envelope: the defaults as they are
    (55.0, 125.0, tuple(np.linspace(60.0, 120.0, len(DEFAULT_SPEEDS_FPS)).round(1))),  # a Cub: 100, 120 only
    (35.0, 85.0, tuple(np.linspace(40.0, 80.0, len(DEFAULT_SPEEDS_FPS)).round(1))),  # slower than every default
    (5.0, 15.0, DEFAULT_SPEEDS_FPS),  # nothing to find above the slowest speed tried: derive_model says so
])
def test_default_speeds_follow_a_slow_aircrafts_envelope(low, high, expected):
    assert default_speeds(_TrimsBetween(low, high), 0.0) == expected


def test_a_power_plant_flat_rated_to_altitude_is_refused_by_the_propulsion_fit():
    # the DHC6's turboprops (measured): 816 hp at sea level, 912 hp at 10,000 ft at full throttle;
    # the model's lapse P_SL (sigma - c) / (1 - c) falls with the density whatever its c in [0, 1)
    from controller.assumed.atmosphere import density_ratio
    from fdm_bridge.derive.propulsion_fit import TunnelPoint, fit_propulsion

    def points(power_at):
        return [TunnelPoint(V, h, 1.0, 2000.0 - 4.0 * V, power_at(h), 2200.0, True)
                for h in (0.0, 5000.0, 10000.0) for V in (0.0, 150.0, 200.0)]

    with pytest.raises(ParameterError, match=r"816 hp at 0 ft and 912 hp at 10000 ft .*cannot express it"):
        fit_propulsion(points(lambda h: 816.0 + 0.0096 * h), (0.0, 150.0, 200.0))
    piston = fit_propulsion(points(lambda h: 300.0 * (float(density_ratio(h)) - 0.12) / 0.88), (0.0, 150.0, 200.0))
    assert piston.lapse_offset == pytest.approx(0.12) and piston.power_sl_hp == pytest.approx(300.0)


@pytest.mark.parametrize(("power_at", "how"), [
    # the stock Camel (measured by derive-model, 140 ft/s): its mixture schedule, a table in
    # pressure, gives 100 hp at 6,000 ft and 103 hp at 8,000 ft; the message had said "an engine
    # flat-rated to altitude, a turboprop's; allowed: an engine whose power falls with the density"
    ({0.0: 119.0, 6000.0: 100.0, 8000.0: 103.0, 10000.0: 89.0}, "it rises with altitude (100 hp at 6000 ft, 103 hp at 8000 ft)"),
    # falling all the way, but more slowly than the density (c < 0)
    ({0.0: 119.0, 6000.0: 105.0, 10000.0: 95.0}, "it falls more slowly than the air density (79.8% of the power where the density is 73.9%)"),
])
def test_a_power_lapse_the_model_cannot_express_is_refused_saying_which_way_it_departs(power_at, how):
    from fdm_bridge.derive.propulsion_fit import TunnelPoint, fit_propulsion

    points = [TunnelPoint(V, h, 1.0, 400.0 - V, P, 1250.0, True) for h, P in power_at.items() for V in (0.0, 140.0, 180.0)]
    with pytest.raises(ParameterError) as err:
        fit_propulsion(points, (0.0, 140.0, 180.0))
    message = str(err.value)
    assert "\n" not in message and "cannot express it (c = -" in message
    assert how in message
    assert "allowed: an engine whose power falls at least as fast as the air density" in message

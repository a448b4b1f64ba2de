"""``acfc run --flightgear``: the JSBSim flight sent to FlightGear (JSBSim's own FlightGear
output), its packets received on a loopback UDP socket, decoded as FlightGear's ``FGNetFDM``
(version 24, network byte order) and checked against the flight's log."""

from __future__ import annotations

import math
import socket
import struct
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import cumulative_trapezoid
from scipy.interpolate import CubicHermiteSpline

from fdm_bridge.cli import main
from fdm_bridge.flight.loop import fly
from fdm_bridge.flight.scenario import load_scenario
from fdm_bridge.flight.setup import set_up_flight
from fdm_bridge.plants.flightgear import RealTimePacer, parse_stream

DESIGN_POINT = Path(__file__).resolve().parents[1] / "scenarios" / "thesis" / "design_point.toml"
DURATION_S = 2.0
FRAME_S = 1.0 / 120.0  # JSBSim's frame
FT_M = 0.3048

# FGNetFDM (JSBSim's src/input_output/net_fdm.hxx, FG_NET_FDM_VERSION 24): uint32 version,
# uint32 padding, then double longitude, latitude (geodetic, rad), altitude (above sea level,
# m), then float agl (m), phi, theta, psi, alpha, beta (rad), ...; 408 bytes in all.
NET_FDM_VERSION = 24
NET_FDM_SIZE = 408
NET_FDM_HEAD = struct.Struct("!II3d6f")
#: WGS84 meridian radius of curvature at the equator, a (1 - e^2) (m): JSBSim's default start is
#: at latitude and longitude 0, heading north.
MERIDIAN_RADIUS_M = 6378137.0 * (1.0 - 0.00669437999014)


@pytest.fixture
def listener():
    """A UDP socket on 127.0.0.1 at a free port, closed after the test."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
    sock.bind(("127.0.0.1", 0))
    yield sock
    sock.close()


def _received(sock: socket.socket, limit: int) -> pd.DataFrame:
    """The packets waiting on ``sock`` (at most ``limit``; stops 0.3 s after the last one),
    decoded, one row each."""
    sock.settimeout(0.3)
    rows = []
    for _ in range(limit):
        try:
            packet = sock.recv(4096)
        except TimeoutError:
            break
        assert len(packet) == NET_FDM_SIZE
        rows.append(NET_FDM_HEAD.unpack_from(packet))
    names = ["version", "padding", "lon_rad", "lat_rad", "alt_m", "agl_m", "phi_rad", "theta_rad", "psi_rad",
             "alpha_rad", "beta_rad"]
    return pd.DataFrame(rows, columns=names)


def _short_design_point(folder: Path) -> Path:
    """The thesis design-point scenario (+2 deg flight-path and +3 ft/s steps at 0 s) cut to 2 s."""
    text = DESIGN_POINT.read_text()
    assert "duration_s = 10.0" in text
    path = folder / "design_point_2s.toml"
    path.write_text(text.replace("duration_s = 10.0", f"duration_s = {DURATION_S}"))
    return path


@pytest.mark.jsbsim
def test_run_streams_the_flight_to_flightgear(tmp_path, listener, capsys):
    port = listener.getsockname()[1]
    scenario = _short_design_point(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(scenario), "--law", "pinn", "--plant", "jsbsim", "--flightgear", f"127.0.0.1:{port}",
                 "--out", str(out)]) == 0
    log = pd.read_csv(out / "design-point" / "pinn-jsbsim.csv")
    fg = _received(listener, limit=1000)
    assert "pinn" in capsys.readouterr().out

    # one packet every 4 frames (30 Hz) from the first flown frame on; none from the trim
    assert len(fg) == round(DURATION_S * 30.0)
    assert (fg["version"] == NET_FDM_VERSION).all()
    t = FRAME_S * (1 + 4 * np.arange(len(fg)))

    # Packet times are known to the frame, so each packet is compared with the log at its own
    # time: theta and altitude through cubic Hermite interpolation of the 20-Hz log with their
    # rates (theta' = q with the wings level, h' = V sin(gamma)). The tolerance is a tenth of
    # the error one frame (1/120 s) of timing slip would make; the interpolation error (its
    # h^4 term) and float32 rounding are two orders of magnitude below it.
    T = log["time_s"].to_numpy()
    theta = CubicHermiteSpline(T, np.radians(log["theta_deg"]), np.radians(log["q_dps"]))(t)
    V_mps, gamma_rad = log["V_fps"].to_numpy() * FT_M, np.radians(log["gamma_deg"].to_numpy())
    h_m = CubicHermiteSpline(T, log["h_ft"].to_numpy() * FT_M, V_mps * np.sin(gamma_rad))(t)
    assert np.ptp(fg["theta_rad"]) > math.radians(1.5)  # the flight-path step pitches the aircraft up
    theta_tol = 0.1 * FRAME_S * np.radians(log["q_dps"]).abs().max()
    assert np.abs(fg["theta_rad"] - theta).max() < theta_tol
    h_tol_m = 0.1 * FRAME_S * np.abs(V_mps * np.sin(gamma_rad)).max()
    assert np.abs(fg["alt_m"] - h_m).max() < h_tol_m

    # flight path: theta - alpha is gamma with the wings level (|phi|, |beta| well under a
    # degree: the difference is second order in them); linear interpolation of the log,
    # within half the largest change of gamma from one log row to the next
    assert fg["phi_rad"].abs().max() < math.radians(1.0) and fg["beta_rad"].abs().max() < math.radians(1.0)
    gamma = np.interp(t, T, gamma_rad)
    assert np.abs(fg["theta_rad"] - fg["alpha_rad"] - gamma).max() < 0.5 * np.abs(np.diff(gamma_rad)).max()

    # position: heading north from JSBSim's start at latitude and longitude 0, the distance
    # north is the log's horizontal speed integrated (trapezoid) from the trim to each packet
    north_m = np.interp(t, T, cumulative_trapezoid(V_mps * np.cos(gamma_rad), T, initial=0.0))
    assert np.cos(fg["psi_rad"]).min() > math.cos(math.radians(1.0))
    distance_m = fg["lat_rad"] * (MERIDIAN_RADIUS_M + fg["alt_m"])
    assert np.abs(distance_m - north_m).max() < 1e-4 * north_m[-1]
    assert (fg["lon_rad"].abs() * (MERIDIAN_RADIUS_M + fg["alt_m"])).max() < 0.1


@pytest.mark.jsbsim
def test_streaming_leaves_the_flight_unchanged_at_another_rate(tmp_path, listener, design, params):
    scenario = load_scenario(_short_design_point(tmp_path), params)
    port = listener.getsockname()[1]
    streamed = fly(set_up_flight(scenario, "pinn", "jsbsim", design, stream=parse_stream(f"localhost:{port}", 40.0)))
    fg = _received(listener, limit=1000)
    plain = fly(set_up_flight(scenario, "pinn", "jsbsim", design))
    assert len(_received(listener, limit=10)) == 0  # no stream asked for: nothing sent
    pd.testing.assert_frame_equal(streamed.log, plain.log, check_exact=True)
    assert len(fg) == round(DURATION_S * 40.0)  # every 3 frames
    t = FRAME_S * (1 + 3 * np.arange(len(fg)))
    theta = CubicHermiteSpline(streamed.log["time_s"], np.radians(streamed.log["theta_deg"]),
                               np.radians(streamed.log["q_dps"]))(t)
    assert np.abs(fg["theta_rad"] - theta).max() < 0.1 * FRAME_S * np.radians(streamed.log["q_dps"]).abs().max()


@pytest.mark.parametrize("options, message", [
    (["--flightgear", "5550x"], "port '5550x' is not allowed"),
    (["--flightgear", "127.0.0.1:0"], "port '0' is not allowed"),
    (["--flightgear", "127.0.0.1:65536"], "port '65536' is not allowed"),
    (["--flightgear", ":5550"], "host '' is not allowed"),
    (["--flightgear", "::1:5550"], "host '::1' is not allowed"),
    (["--flightgear", "no-such-host.invalid:5550"], "host 'no-such-host.invalid' has no IPv4 address"),
    (["--flightgear", "5550", "--flightgear-rate", "0"], "--flightgear-rate 0.0: not allowed"),
    (["--flightgear", "5550", "--flightgear-rate", "121"], "--flightgear-rate 121.0: not allowed"),
    (["--flightgear", "5550", "--flightgear-rate", "nan"], "--flightgear-rate nan: not allowed"),
    (["--flightgear-rate", "30"], "--flightgear-rate needs --flightgear"),
    (["--flightgear", "5550", "--plant", "model"], "the 'model' plant has none; allowed: --plant jsbsim"),
])
def test_bad_flightgear_options_are_one_line_and_exit_2(tmp_path, capsys, options, message):
    out = tmp_path / "out"
    plant = [] if "--plant" in options else ["--plant", "jsbsim"]
    assert main(["run", str(_short_design_point(tmp_path)), *plant, *options, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_the_pacer_holds_simulated_time_to_the_wall_clock():
    # a lower bound only: the pacer never lets simulated time run ahead of the wall clock
    pacer = RealTimePacer()
    start_s = time.monotonic()
    pacer.wait(1.0 / 120.0)
    for k in range(2, 25):
        pacer.wait(k / 120.0)
    assert time.monotonic() - start_s >= 23.0 / 120.0

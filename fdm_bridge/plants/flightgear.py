"""Watching a JSBSim flight in FlightGear: JSBSim's own FlightGear output.

JSBSim's ``<output type="FLIGHTGEAR" protocol="UDP">`` (``FGOutputFG``) sends FlightGear's
net FDM packet (``FGNetFDM`` version 24, network byte order: geodetic latitude and longitude
in rad, altitude above sea level in m, Euler angles, angle of attack and side slip in rad, ...)
every ``round(120 Hz / rate_hz)`` JSBSim frames. FlightGear shows the flight when started with
``--fdm=null --native-fdm=socket,in,30,,PORT,udp``.

JSBSim opens the output's socket when the FDM is first initialised (its first ``run_ic``), so
the output is added to each freshly loaded FDM (:meth:`FlightGearStream.attach`), held off
during the trim, and switched on by the plant once trimmed (``JSBSimPlant.stream_to_flightgear``),
which then holds the flight to the wall clock (:class:`RealTimePacer`): JSBSim alone runs it
many times faster than real time.
"""

from __future__ import annotations

import math
import socket
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from controller.errors import ParameterError
from fdm_bridge.errors import PlantError
from fdm_bridge.plants.jsbsim_aircraft import FRAME_DT_S

DEFAULT_HOST = "127.0.0.1"
DEFAULT_RATE_HZ = 30.0
MAX_RATE_HZ = 1.0 / FRAME_DT_S  # one packet a JSBSim frame


@dataclass(frozen=True)
class FlightGearStream:
    """Where and how often JSBSim sends the flight to FlightGear.

    Attributes
    ----------
    host : str
        IPv4 address of the machine running FlightGear.
    port : int
        UDP port FlightGear listens on (its ``--native-fdm=socket,in,...,PORT,udp``).
    rate_hz : float
        Packets a second, ``0 < rate_hz <= 120`` (JSBSim sends every ``round(120 / rate_hz)``
        frames of 1/120 s).
    """

    host: str
    port: int
    rate_hz: float

    def directive(self) -> str:
        """The JSBSim output directive (an ``<output>`` element) of this stream."""
        return (f'<?xml version="1.0"?>\n<output name="{self.host}" type="FLIGHTGEAR" port="{self.port}" '
                f'protocol="UDP" rate="{self.rate_hz!r}"/>\n')

    def attach(self, fdm) -> None:
        """Add the output to a freshly loaded ``FGFDMExec`` (before its first ``run_ic``),
        with JSBSim's outputs switched off (``fdm.enable_output()`` starts the stream).

        Raises
        ------
        PlantError
            When JSBSim refuses the directive.
        """
        with tempfile.TemporaryDirectory(prefix="acfc-flightgear-") as folder:
            path = Path(folder) / "flightgear_output.xml"
            path.write_text(self.directive())
            if not fdm.set_output_directive(str(path)):
                raise PlantError(f"JSBSim refused the FlightGear output to {self.host}:{self.port}")
        fdm.disable_output()


class RealTimePacer:
    """Holds a simulation to the wall clock: :meth:`wait` returns once as much wall time has
    passed since its first call as simulated time (a simulation slower than real time is not
    waited for)."""

    def __init__(self) -> None:
        self._origin_s: float | None = None  # wall-clock time of simulated time 0

    def wait(self, sim_time_s: float) -> None:
        """Sleep until the wall clock reaches simulated time ``sim_time_s``."""
        now_s = time.monotonic()
        if self._origin_s is None:
            self._origin_s = now_s - sim_time_s
        delay_s = self._origin_s + sim_time_s - now_s
        if delay_s > 0.0:
            time.sleep(delay_s)


def parse_stream(text: str, rate_hz: float = DEFAULT_RATE_HZ) -> FlightGearStream:
    """The stream of ``--flightgear [HOST:]PORT`` at ``--flightgear-rate rate_hz``.

    ``HOST`` (default 127.0.0.1) is an IPv4 address or a host name with one; it is resolved
    here, so that a bad one is reported before the flight.

    Raises
    ------
    ParameterError
        On a port that is not an integer 1..65535, a host without an IPv4 address, or a rate
        outside ``0 < rate_hz <= 120``.
    """
    host, _, port_text = text.rpartition(":")
    where = f"--flightgear '{text}'"
    if not (port_text.isascii() and port_text.isdigit()) or not 1 <= int(port_text) <= 65535:
        raise ParameterError(f"{where}: port '{port_text}' is not allowed; allowed: [HOST:]PORT with PORT an "
                             f"integer 1..65535")
    if ":" in host or (_ and not host):
        raise ParameterError(f"{where}: host '{host}' is not allowed; allowed: an IPv4 address or a host name")
    try:
        address = socket.getaddrinfo(host or DEFAULT_HOST, int(port_text), socket.AF_INET, socket.SOCK_DGRAM)[0][4][0]
    except (socket.gaierror, UnicodeError):
        raise ParameterError(f"{where}: host '{host}' has no IPv4 address; allowed: an IPv4 address or a host "
                             f"name that resolves to one") from None
    if not (math.isfinite(rate_hz) and 0.0 < rate_hz <= MAX_RATE_HZ):
        raise ParameterError(f"--flightgear-rate {rate_hz}: not allowed; allowed: 0 < HZ <= {MAX_RATE_HZ:.0f} "
                             f"(packets a second)")
    return FlightGearStream(address, int(port_text), float(rate_hz))


def stream_of_options(address: str | None, rate_hz: float | None, plant: str) -> FlightGearStream | None:
    """The stream of ``--flightgear ADDRESS`` and ``--flightgear-rate rate_hz`` for a flight on
    ``plant`` (None without them); ParameterError where they do not go together."""
    if address is None:
        if rate_hz is not None:
            raise ParameterError("--flightgear-rate needs --flightgear [HOST:]PORT")
        return None
    if plant != "jsbsim":
        raise ParameterError(f"--flightgear: streams JSBSim's own FlightGear output; the '{plant}' plant has none; "
                             f"allowed: --plant jsbsim")
    return parse_stream(address, DEFAULT_RATE_HZ if rate_hz is None else rate_hz)

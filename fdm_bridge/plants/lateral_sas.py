"""The lateral stability augmentation a wrapper adds to a stock JSBSim aircraft (``[lateral]``).

The thesis's controller is longitudinal only (ch. 2: the longitudinal equations uncoupled from
the lateral ones), so a 6-DOF plant must keep its lateral motion near zero for the
experiment to be the thesis's. The Bonanza's own definition does it in its FCS (``bonanza.xml``,
"Lateral SAS"); a stock aircraft flown without one rolls off into its spiral mode: the stock
c182 banks up to 13 deg in 30 s of still air and 20-72 deg in moderate turbulence, where the
longitudinal law, pulling to hold the flight path in a bank, ends in a stall.

The wrapper (``fdm_bridge.plants.stock_wrapper``) adds the same two loops as the Bonanza's, a
wings leveller and a yaw damper, as stick and pedal inputs::

    aileron = aileron_cmd - (K_phi phi + K_p p)        rudder = rudder_cmd + K_r r

(commands normalised, ``phi`` in rad, ``p`` and ``r`` in rad/s, each clipped to +-1): a channel
inserted before the stock ones (those of a ``<system>`` too: the J3Cub's roll and yaw channels
are in its ``Systems/Conventional Controls.xml``) computes both sums, and every stock component that read JSBSim's
pilot command (``fcs/aileron-cmd-norm``, ``fcs/rudder-cmd-norm``) reads the sum instead. The
pilot's commands stay the trim's controls (JSBSim's full trim moves them), so the aircraft
trims as before; at the trim ``p = r = 0`` and the leveller's share is the trim bank's, which
the trimmed aileron absorbs. ``fcs/lateral-sas-on = 0`` switches both loops off.

The gains are the aircraft's own (``tools/lateral_sas.py NAME``): with the roll and yaw
derivatives measured on the aircraft at a cruise trim, ``pdot = L_p p + L_da aileron`` and
``rdot = N_r r + N_dr rudder``, they place the bank loop's poles where the Bonanza's are at
its cruise point and add the Bonanza's share of yaw damping (:func:`bank_gains`,
:func:`yaw_damper_gain`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from pydantic import BaseModel, ConfigDict, Field

from fdm_bridge.errors import PlantConfigError
from fdm_bridge.plants.xml_elements import element as _el

SAS_ON = "fcs/lateral-sas-on"
#: JSBSim's pilot commands (``FGFCS``: every definition's roll and yaw channels read them),
#: and the sums the stock components read instead.
AILERON_CMD, RUDDER_CMD = "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"
AILERON_SUM, RUDDER_SUM = "fcs/acfc-aileron-sum-norm", "fcs/acfc-rudder-sum-norm"
#: The Bonanza's closed bank loop at 181 ft/s, 3,000 ft (bonanza.xml): poles -2.7 and -8.1 /s,
#: ``s^2 + 10.8 s + 21.9``.
BANK_LOOP_DAMPING_PER_S = 10.8
BANK_LOOP_STIFFNESS_PER_S2 = 21.9
#: The Bonanza's yaw damper adds 1.5 x the bare yaw damping (0.013 against 0.0087, bonanza.xml).
YAW_DAMPING_ADDED_RATIO = 1.5
#: Bound of a gain (command per rad or per rad/s): the three shipped aircraft's are 0.5-7.
MAX_GAIN = 100.0


class LateralConfig(BaseModel):
    """``[lateral]`` of a stock aircraft's ``plant.toml``: the gains of the module docstring
    (commands per rad and per rad/s)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

    bank_gain_per_rad: float = Field(ge=-MAX_GAIN, le=MAX_GAIN)
    roll_rate_gain_per_radps: float = Field(ge=-MAX_GAIN, le=MAX_GAIN)
    yaw_rate_gain_per_radps: float = Field(ge=-MAX_GAIN, le=MAX_GAIN)
    source: str


def bank_gains(L_da_per_s2: float, L_p_per_s: float) -> tuple[float, float]:
    """``(K_phi, K_p)`` placing the bank loop ``phi'' = L_p phi' + L_da aileron`` with
    ``aileron = -(K_phi phi + K_p p)`` at the Bonanza's characteristic polynomial
    ``s^2 + 10.8 s + 21.9`` (``L_da``: roll acceleration per unit command, rad/s^2;
    ``L_p``: roll damping, 1/s, negative when damped)."""
    return BANK_LOOP_STIFFNESS_PER_S2 / L_da_per_s2, (BANK_LOOP_DAMPING_PER_S + L_p_per_s) / L_da_per_s2


def yaw_damper_gain(N_dr_per_s2: float, N_r_per_s: float) -> float:
    """``K_r`` of ``rudder = K_r r`` adding :data:`YAW_DAMPING_ADDED_RATIO` x the bare yaw
    damping ``N_r`` (1/s) through the rudder's yaw acceleration per unit command ``N_dr``."""
    return YAW_DAMPING_ADDED_RATIO * N_r_per_s / N_dr_per_s2


def _term(gain: float, prop: str) -> ET.Element:
    return _el("product", children=[_el("property", SAS_ON), _el("value", repr(float(gain))), _el("property", prop)])


def _sum(name: str, command: str, terms: list[ET.Element]) -> ET.Element:
    return _el("fcs_function", name=name, children=[
        _el("function", children=[_el("sum", children=[_el("property", command), *terms])]),
        _el("clipto", children=[_el("min", "-1.0"), _el("max", "1.0")])])


def sas_channel(cfg: LateralConfig) -> ET.Element:
    """The channel computing the augmented aileron and rudder commands (module docstring)."""
    aileron = _sum(AILERON_SUM, AILERON_CMD, [
        _term(-cfg.bank_gain_per_rad, "attitude/phi-rad"), _term(-cfg.roll_rate_gain_per_radps, "velocities/p-rad_sec")])
    rudder = _sum(RUDDER_SUM, RUDDER_CMD, [_term(cfg.yaw_rate_gain_per_radps, "velocities/r-rad_sec")])
    return _el("channel", name="Lateral SAS (acfc)", children=[aileron, rudder])


#: The elements holding channels, in the order JSBSim runs them (``FGFDMExec::LoadModel`` loads
#: every ``<system>``, then ``<autopilot>``, then ``<flight_control>``).
FCS_ELEMENTS = ("system", "autopilot", "flight_control")


def add_lateral_sas(root: ET.Element, cfg: LateralConfig, where: str) -> None:
    """Insert the SAS channel before the first stock channel JSBSim runs (in ``root``'s first
    of :data:`FCS_ELEMENTS`, systems written inline), its switch property first, and route
    every stock input of the pilot's commands (also a negated one, ``-fcs/aileron-cmd-norm``)
    through it.

    Raises
    ------
    PlantConfigError
        When no stock component reads one of the pilot's commands (``where``: the
        ``plant.toml`` path, for the message).
    """
    holders = [el for tag in FCS_ELEMENTS for el in root.findall(tag)]
    for command, routed in ((AILERON_CMD, AILERON_SUM), (RUDDER_CMD, RUDDER_SUM)):
        inputs = [i for h in holders for i in h.iter("input") if (i.text or "").strip().lstrip("-") == command]
        if not inputs:
            raise PlantConfigError(f"{where}: [lateral]: no component of the stock flight controls (<system>, "
                                   f"<autopilot>, <flight_control>) reads JSBSim's pilot command '{command}', so "
                                   f"the SAS has nothing to add to; allowed: an aircraft whose roll and yaw "
                                   f"channels take the pilot's commands, or no [lateral]")
        for element in inputs:
            element.text = ("-" if element.text.strip().startswith("-") else "") + routed
    first = next(h for h in holders if h.find("channel") is not None)
    channels = next(i for i, c in enumerate(first) if c.tag == "channel")
    first.insert(channels, _el("property", SAS_ON, value=1.0))
    first.insert(channels + 1, sas_channel(cfg))

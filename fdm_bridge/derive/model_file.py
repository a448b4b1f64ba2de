"""``assumed_model.toml`` written in the schema ``controller.assumed.params`` loads.

Every entry is ``{value, source}``; the file is read back with ``load_params`` before it is
kept, so a derived model that the controller could not load is never written.
"""

from __future__ import annotations

import json
from pathlib import Path

from controller.assumed.params import load_params
from controller.errors import ParameterError
from fdm_bridge.flight.logs import atomic_write

#: The file's sections and keys, in the order of ``aircraft/bonanza/assumed_model.toml``.
SECTIONS = {
    "geometry": ("wing_area_ft2", "span_ft", "mac_ft"),
    "mass": ("weight_lbf", "Iyy_slugft2"),
    "lift": ("CL0", "CL_alpha_per_rad", "CL_alphadot_per_rad", "CL_q_per_rad", "CL_de_per_rad", "alpha_stall_deg",
             "stall_rounding_deg", "post_stall_slope_ratio"),
    "drag": ("CD0", "CDk"),
    "pitch": ("Cm0", "Cm_alpha_per_rad", "Cm_alphadot_per_rad", "Cm_q_per_rad", "Cm_de_per_rad", "lift_arm_mac"),
    "propulsion": ("power_sl_hp", "rated_rpm", "lapse_offset", "prop_efficiency", "static_thrust_lbf",
                   "prop_diameter_ft"),
    "controls": ("elevator_min_deg", "elevator_max_deg", "elevator_rate_dps"),
    "environment": ("g_fps2",),
}


def render(header: list[str], entries: dict[tuple[str, str], tuple[float, str]]) -> str:
    """The file's text: ``header`` as comment lines, then every key of :data:`SECTIONS`.

    Raises
    ------
    KeyError
        When ``entries`` lacks a key of the schema or has one it does not know.
    """
    known = {(s, k) for s, keys in SECTIONS.items() for k in keys}
    extra, missing = set(entries) - known, known - set(entries)
    if extra or missing:
        raise KeyError(f"derived model keys: missing {sorted(missing)}, unknown {sorted(extra)}")
    lines = [f"# {line}".rstrip() for line in header]
    for section, keys in SECTIONS.items():
        lines += ["", f"[{section}]"]
        for key in keys:
            value, source = entries[(section, key)]
            lines.append(f"{key} = {{ value = {float(value):.8g}, source = {json.dumps(source)} }}")
    return "\n".join(lines) + "\n"


def write_model(path: Path, header: list[str], entries: dict[tuple[str, str], tuple[float, str]]) -> None:
    """Write :func:`render`'s text to ``path`` once ``load_params`` accepts it (atomically).

    Raises
    ------
    controller.errors.ParameterError
        When the derived numbers break the schema's rules (e.g. a negative drag
        coefficient); nothing is written then.
    """
    text = render(header, entries)

    def write_checked(tmp: Path) -> None:
        tmp.write_text(text)
        try:
            load_params(tmp)
        except ParameterError as exc:  # named by the file asked for, not the temporary one
            raise ParameterError(f"{str(exc).replace(str(tmp), str(path))} (derived; nothing written)") from None

    atomic_write(path, write_checked)

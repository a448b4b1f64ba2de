"""The onboarding tools' bad-input rule, as ``acfc``'s: an aircraft or a condition a tool cannot
measure (no such aircraft, a malformed ``plant.toml``, no trim there) is one line on stderr,
``TOOL: error: ...``, and exit 2, not a traceback."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

from controller.errors import ParameterError, TrimError
from fdm_bridge.errors import PlantError


def run(main: Callable[[], None], tool_file: str) -> None:
    """Call the tool's ``main``; its typed errors become the one line and exit 2 (module docstring)."""
    try:
        main()
    except (ParameterError, PlantError, TrimError) as exc:
        print(f"{Path(tool_file).name}: error: {exc}", file=sys.stderr)
        sys.exit(2)

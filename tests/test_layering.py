"""The packages' layering (controller/__init__.py, fdm_bridge/__init__.py) and module size.

Every module's imports, function-level ones included, are read with ``ast``:

* ``controller`` imports neither ``jsbsim`` nor ``fdm_bridge``;
* within ``controller`` the chain ``assumed -> design -> networks -> online -> laws``: a
  subpackage imports only earlier ones and itself; ``controller.errors``,
  ``controller.compiled`` and ``controller.toml_input`` are shared by all (and import no subpackage);
* within ``fdm_bridge`` the chain ``plants -> flight -> {campaigns, reports, derive} -> cli``
  (``campaigns``, ``reports`` and ``derive`` are siblings: none imports another);
  ``fdm_bridge.errors`` is shared;
* no module is longer than 300 lines.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("controller", "fdm_bridge")
#: rank of each subpackage (or top-level module) in its package's chain; shared modules: -1
CHAIN = {
    "controller": {"errors": -1, "compiled": -1, "toml_input": -1, "assumed": 0, "design": 1, "networks": 2, "online": 3, "laws": 4},
    "fdm_bridge": {"errors": -1, "plants": 0, "flight": 1, "campaigns": 2, "reports": 2, "derive": 2, "cli": 3},
}
MAX_LINES = 300


def _modules():
    return sorted(p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py"))


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported_modules(source: str) -> set[str]:
    """Every module an ``import`` or ``from ... import`` anywhere in ``source`` names
    (``from a import b``, ``a`` a top-level package, counts as ``a.b``: ``b`` may be its
    subpackage, which decides the rank)."""
    out = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "relative imports are not used in acfc"
            out.add(node.module)
            if "." not in node.module:
                out.update(f"{node.module}.{alias.name}" for alias in node.names)
    return out


def _place(module: str):
    """``(package, part, rank)`` of an acfc module, ``part`` its subpackage or top-level
    module (``None`` for the package's ``__init__``, ranked after everything)."""
    parts = module.split(".")
    if parts[0] not in CHAIN:
        return None
    if len(parts) == 1:
        return parts[0], None, max(CHAIN[parts[0]].values()) + 1
    return parts[0], parts[1], CHAIN[parts[0]].get(parts[1])


def violation(importer: str, imported: str) -> str | None:
    """Why ``importer`` may not import ``imported``, or ``None`` when it may."""
    top = imported.split(".")[0]
    if importer.startswith("controller") and top in ("jsbsim", "fdm_bridge"):
        return f"{importer} imports {imported}: controller never imports jsbsim or fdm_bridge"
    here, there = _place(importer), _place(imported)
    if here is None or there is None or here[0] != there[0]:
        return None
    (pkg, part, rank), (_, other, other_rank) = here, there
    if other is None or other == part:  # the package itself (e.g. to find its folder) or its own part
        return None
    if rank is None or other_rank is None:
        return f"{importer} imports {imported}: {pkg}.{part if rank is None else other} is not in the chain {CHAIN[pkg]}"
    if other_rank >= rank and not (rank > max(CHAIN[pkg].values())):
        return f"{importer} imports {imported}: {pkg}.{other} is not before {pkg}.{part} in the chain"
    return None


def test_the_rule_catches_violations():
    assert violation("controller.design.phase", "controller.networks.sigmoid")
    assert violation("controller.assumed.model", "controller.laws.registry")
    assert violation("controller.online.dhp", "jsbsim")
    assert violation("controller.errors", "controller.assumed.params")
    assert violation("fdm_bridge.plants.model_plant", "fdm_bridge.flight.loop")
    assert violation("fdm_bridge.campaigns.campaign", "fdm_bridge.reports.design_report")
    assert violation("fdm_bridge.flight.loop", "fdm_bridge.cli")
    assert violation("controller.laws.registry", "controller.online.dhp") is None
    assert violation("controller.assumed.model", "controller.compiled") is None
    assert violation("fdm_bridge.cli", "fdm_bridge.campaigns.campaign") is None
    assert violation("fdm_bridge.plants.plant", "controller.assumed.params") is None


def test_the_imports_are_read_everywhere_in_a_module():
    source = "import a.b\nfrom c import d\ndef f():\n    from e.f import g\n"
    assert imported_modules(source) == {"a.b", "c", "c.d", "e.f"}


@pytest.mark.parametrize("package", PACKAGES)
def test_every_import_follows_the_chain(package):
    found, bad = 0, []
    for path in _modules():
        importer = _module_name(path)
        if not importer.startswith(package):
            continue
        imports = imported_modules(path.read_text())
        found += sum(m.startswith(PACKAGES) for m in imports)
        bad += [v for m in sorted(imports) if (v := violation(importer, m))]
    assert found > 50  # the parse sees the package's own imports
    assert not bad, "\n".join(bad)


def test_every_module_is_at_most_300_lines():
    lengths = {p.relative_to(ROOT).as_posix(): len(p.read_text().splitlines()) for p in _modules()}
    assert len(lengths) > 50  # every module is seen
    over = {name: n for name, n in lengths.items() if n > MAX_LINES}
    assert not over, over

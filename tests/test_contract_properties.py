"""The contract as a property (issue 16): for any scenario or campaign file, valid or
malformed (types, ranges, nesting, encodings, sizes, orderings), ``acfc`` either exits 0
with a complete log and summary, or exits 2 with one line naming the file and writes
nothing; never exit 1, never a traceback.

Three tests, 586 examples in all: malformed scenarios (refused, or flown when a mutation
happens to leave a valid file), valid-looking scenarios flown on the model plant for
0.2-0.8 s, and campaign files (validated through the command line; a valid one is drawn
and checked but not flown: flying campaigns is the kill test's and test_campaign's job).
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout
from pathlib import Path

import pytest
from contract_helpers import SHORT, to_toml
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from controller.errors import ParameterError
from controller.toml_input import MAX_NESTING
from fdm_bridge.campaigns.campaign_file import load_campaign
from fdm_bridge.cli import main

FAULT_KINDS = ("elevator_effectiveness", "thrust", "cm_alpha", "cm_q", "cdk", "alpha_stall", "elevator_stuck")
FAST_LAWS = ("lqr", "scheduled", "pinn", "oracle", "tecs")
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
                derandomize=True, phases=(Phase.explicit, Phase.reuse, Phase.generate))  # no shrinking: bounded time

EXTREMES = st.sampled_from([0, -1, 1, 2**31, 2**63, 2**70, -(2**70), 1e308, -1e308, 1e-320, -0.0, float("nan"),
                            float("inf"), -float("inf"), "", "x" * 2000, "üñí", True, False])
SCALARS = st.one_of(EXTREMES, st.floats(), st.floats(-10.0, 10.0), st.text(max_size=12), st.booleans())
HOSTILE = st.one_of(SCALARS, st.lists(SCALARS, max_size=3), st.dictionaries(st.text(max_size=6), SCALARS, max_size=2))


def _command(t_max: float):
    shapes = st.sampled_from(["step", "ramp", "doublet", "sine"])

    def build(shape, channel, t_s, delta, timing):
        c = {"channel": channel, "shape": shape, "t_s": t_s, "delta": delta}
        if shape in ("ramp", "doublet"):
            c["duration_s"] = timing
        elif shape == "sine":
            c["period_s"] = timing
        return c

    return st.builds(build, shapes, st.sampled_from(["gamma_deg", "V_fps"]), st.floats(0.0, t_max),
                     st.floats(-3.0, 3.0), st.floats(0.05, 4.0))


def _fault(t_max: float):
    def build(kind, t_s, scale, deg, stuck):
        f = {"kind": kind, "t_s": t_s}
        if kind == "alpha_stall":
            f["deg"] = deg
        elif kind == "elevator_stuck":
            if stuck != "where it is":  # a given deflection, or one from the plant's trim
                f[stuck] = deg - 10.0
        else:
            f["scale"] = scale
        return f

    return st.builds(build, st.sampled_from(FAULT_KINDS), st.sampled_from([0.0, t_max / 2]), st.floats(0.0, 2.0),
                     st.floats(0.5, 20.0), st.sampled_from(["where it is", "deg", "trim_offset_deg"]))


@st.composite
def scenarios(draw) -> dict:
    """A scenario dict that is valid in type and mostly in range (short: flown on the model)."""
    duration = draw(st.floats(0.2, 0.8))
    data = {"name": draw(st.from_regex(r"[a-z0-9-]{1,20}", fullmatch=True)), "duration_s": duration,
            "initial": {"V_fps": draw(st.floats(170.0, 260.0)), "h_ft": draw(st.floats(0.0, 8000.0)),
                        "gamma_deg": draw(st.floats(-2.0, 2.0))}}
    if draw(st.booleans()):
        data["plant"] = {"kind": "model", "turbulence": draw(st.sampled_from(["none", "light", "severe"])),
                         "seed": draw(st.integers(0, 2**31 - 1))}
    commands = draw(st.lists(_command(duration * 0.9), max_size=3))
    faults = draw(st.lists(_fault(duration * 0.9), max_size=2))
    if commands:
        data["command"] = commands
    if faults:
        data["fault"] = faults
    return data


def _paths(data, prefix=()):
    """Every key path of a nested dict/list."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield (*prefix, i)
            yield from _paths(v, (*prefix, i))


def _parent(data, path):
    for part in path[:-1]:
        data = data[part]
    return data


@st.composite
def mutated(draw, base) -> bytes:
    """A file made from ``base`` by 1-3 mutations of its structure, then of its bytes."""
    data = json.loads(json.dumps(base))
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(data))
        op = draw(st.sampled_from(["value", "delete", "unknown", "nest"] if paths else ["unknown"]))
        if op == "unknown":
            target = data if not paths else _parent(data, draw(st.sampled_from(paths)))
            if isinstance(target, dict):
                target[draw(st.text(min_size=1, max_size=8))] = draw(HOSTILE)
            continue
        path = draw(st.sampled_from(paths))
        parent = _parent(data, path)
        if op == "value":
            parent[path[-1]] = draw(HOSTILE)
        elif op == "delete":
            del parent[path[-1]]
        else:
            value = parent[path[-1]]
            for _ in range(draw(st.sampled_from([2, MAX_NESTING + 5]))):
                value = [value]
            parent[path[-1]] = value
    text = to_toml(data)
    if draw(st.booleans()):  # orderings: the lines shuffled (tables before keys, keys after their table)
        lines = text.splitlines()
        text = "\n".join(draw(st.permutations(lines))) + "\n"
    raw = text.encode()
    how = draw(st.sampled_from(["utf-8", "bom", "utf-16", "latin-1 bytes", "truncated", "garbage", "huge", "deep"]))
    if how == "bom":
        raw = b"\xef\xbb\xbf" + raw
    elif how == "utf-16":
        raw = text.encode("utf-16")
    elif how == "latin-1 bytes":
        raw = raw + b'\ndescription = "caf\xe9"\n'
    elif how == "truncated":
        raw = raw[: draw(st.integers(0, len(raw)))]
    elif how == "garbage":
        at = draw(st.integers(0, len(raw)))
        raw = raw[:at] + draw(st.binary(min_size=1, max_size=8)) + raw[at:]
    elif how == "huge":
        raw = raw + b'\ndescription = "' + b"y" * draw(st.sampled_from([10, 2_000_000])) + b'"\n'
    elif how == "deep":
        depth = draw(st.sampled_from([10, 1000, 100_000]))
        raw = raw + b"\nextra = " + b"[" * depth + b"]" * depth + b"\n"
    return raw


def _check_contract(code: int, err: str, out: Path, path: Path) -> None:
    assert code in (0, 2), f"exit {code}: {err}"
    assert "Traceback" not in err and "Warning" not in err, err
    if code == 2:
        assert err.count("\n") == 1 and err.startswith("acfc: error: "), err
        assert str(path) in err or "--" in err, err
        assert not out.exists() or not any(out.rglob("*")), sorted(out.rglob("*"))
        return
    (folder,) = [p for p in out.iterdir() if p.is_dir()]
    (summary_path,) = folder.glob("*.json")
    summary = json.loads(summary_path.read_text())
    log_text = summary_path.with_suffix(".csv").read_text()
    rows = log_text.splitlines()
    assert rows[0].startswith("time_s,V_fps,") and len(rows) >= (2 if summary["completed"] else 1)
    last_time_s = float(rows[-1].split(",")[0]) if len(rows) > 1 else 0.0  # a run stopped at t = 0: header only
    assert last_time_s == pytest.approx(summary["end_time_s"])
    assert summary["completed"] or summary["reason"]
    assert not list(folder.glob(".*.tmp"))


def _cli(tmp_path: Path, raw: bytes, capsys, *extra: str) -> None:
    case = Path(tmp_path) / f"case-{_cli.count}"
    _cli.count += 1
    path = case / "s.toml"
    case.mkdir()
    path.write_bytes(raw)
    out = case / "out"
    with redirect_stdout(io.StringIO()):
        code = main(["run", str(path), "--plant", "model", "--out", str(out), *extra])
    _check_contract(code, capsys.readouterr().err, out, path)


_cli.count = 0


@pytest.mark.filterwarnings("error::RuntimeWarning")  # a warning on stderr would break "one line"
@settings(max_examples=480, **SETTINGS)
@given(raw=scenarios().flatmap(mutated))
def test_malformed_scenarios_keep_the_contract(tmp_path, capsys, raw):
    _cli(tmp_path, raw, capsys, "--law", "lqr")


@pytest.mark.filterwarnings("error::RuntimeWarning")
@settings(max_examples=6, **SETTINGS)
@given(data=scenarios(), law=st.sampled_from(FAST_LAWS))
def test_flown_scenarios_keep_the_contract(tmp_path, capsys, data, law):
    _cli(tmp_path, to_toml(data).encode(), capsys, "--law", law)


CAMPAIGN_BASE = {"name": "camp", "scenario": "short.toml", "laws": ["lqr", "tecs"], "plant": "model", "runs": 3,
                 "seed": 5, "vary": [{"key": "command[0].delta", "distribution": "uniform", "low": -1.0, "high": 1.0},
                                     {"key": "initial.h_ft", "distribution": "grid", "low": 1000.0, "high": 3000.0,
                                      "n": 3}]}


@pytest.mark.filterwarnings("error::RuntimeWarning")
@settings(max_examples=100, **SETTINGS)
@given(raw=mutated(CAMPAIGN_BASE))
def test_campaign_files_keep_the_contract(tmp_path, capsys, raw):
    case = Path(tmp_path) / f"camp-{_cli.count}"
    _cli.count += 1
    case.mkdir()
    (case / "short.toml").write_text(SHORT)
    path = case / "c.toml"
    path.write_bytes(raw)
    try:
        campaign = load_campaign(path)
    except ParameterError:
        out = case / "out"
        with redirect_stdout(io.StringIO()):
            code = main(["campaign", str(path), "--out", str(out), "--workers", "1"])
        _check_contract(code, capsys.readouterr().err, out, path)
        assert code == 2
    else:  # a mutation that left a valid file: drawn and validated, every run a scenario
        assert len(campaign.runs) == campaign.spec.runs and all(r.scenario.duration_s > 0 for r in campaign.runs)

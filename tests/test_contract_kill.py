"""SIGKILL at random moments (issue 16): ``run``, ``compare`` and ``campaign`` killed mid-way
leave no partial file under a final name and no orphaned process, and the rerun's results
are identical to an uninterrupted run's."""

from __future__ import annotations

import contextlib
import io
import json
import os
import random
import signal
import subprocess
import sys
import time
from contextlib import redirect_stdout
from pathlib import Path

import pandas as pd
import pytest
from contract_helpers import CAMPAIGN, ROOT, SHORT, write

from fdm_bridge.cli import main

MOMENTS = random.Random(16)  # reproducible "random" moments
LONGER = SHORT.replace("duration_s = 0.5", "duration_s = 3.0")
PNG_END = b"IEND\xaeB`\x82"


def _spawn(argv: list) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-m", "fdm_bridge.cli", *map(str, argv)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _children(pid: int) -> set[int]:
    found = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        text = (task / "children").read_text() if (task / "children").exists() else ""
        found |= {int(c) for c in text.split()}
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")  # a zombie has ended; only its parent's reaping is missing


def _assert_no_partial_files(folder: Path) -> None:
    """Every file under a final name is whole: CSVs and JSONs parse, PNGs end with IEND."""
    for path in folder.rglob("*"):
        if path.name.startswith(".") or path.is_dir():
            continue
        if path.suffix == ".csv":
            assert len(pd.read_csv(path)) >= 1, path
        elif path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".png":
            assert path.read_bytes().endswith(PNG_END), path


def _in_process(argv: list) -> int:
    with redirect_stdout(io.StringIO()):
        return main([str(a) for a in argv])


def _results(folder: Path) -> dict:
    """The flown numbers of a folder: logs byte for byte, summaries and tables without wall times."""
    out = {}
    for path in sorted(folder.rglob("*")):
        if path.suffix == ".csv" and not path.name.startswith("."):
            table = pd.read_csv(path)
            out[path.name] = table.drop(columns=[c for c in table if c == "wall_time_s"]).to_csv()
        elif path.suffix == ".json" and path.parent.name != "runs" and path.name != "campaign.json":
            out[path.name] = {k: v for k, v in json.loads(path.read_text()).items() if k != "wall_time_s"}
    return out


@pytest.mark.parametrize("command, extra", [("run", ["--law", "lqr"]), ("compare", ["--laws", "lqr,tecs"])])
def test_run_and_compare_killed_then_rerun(tmp_path, command, extra):
    scenario = write(tmp_path / "in", "s.toml", LONGER)
    reference = tmp_path / "reference"
    assert _in_process([command, scenario, "--plant", "model", "--out", reference, *extra]) == 0
    for attempt in range(2):
        out = tmp_path / f"killed-{attempt}"
        proc = _spawn([command, scenario, "--plant", "model", "--out", out, *extra])
        time.sleep(MOMENTS.uniform(1.0, 6.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        if out.exists():
            _assert_no_partial_files(out)
        assert _in_process([command, scenario, "--plant", "model", "--out", out, *extra]) == 0
        assert _results(out) == _results(reference)
        assert not list(out.rglob(".*.tmp"))


def test_campaign_killed_resumes_identically(tmp_path):
    folder = tmp_path / "in"
    write(folder, "short.toml", LONGER)
    path = write(folder, "c.toml", CAMPAIGN.replace("runs = 2", "runs = 4"))
    reference = tmp_path / "reference"
    assert _in_process(["campaign", path, "--out", reference, "--workers", "1"]) == 0
    out = tmp_path / "killed"
    proc = _spawn(["campaign", path, "--out", out, "--workers", "2"])
    time.sleep(MOMENTS.uniform(1.0, 8.0))
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    if out.exists():
        _assert_no_partial_files(out)
    assert _in_process(["campaign", path, "--out", out, "--workers", "1"]) == 0
    assert _results(out) == _results(reference)
    assert not list(out.rglob(".*.tmp"))


def test_a_killed_campaign_leaves_no_orphaned_workers(tmp_path):
    # flights of an hour with the adaptive law (about 40 s each on the model plant; lqr's ~11 s,
    # from a worker forked ready to fly, once ended before the kill): a worker that outlives
    # the campaign's process by more than a few seconds is an orphan
    folder = tmp_path / "in"
    write(folder, "short.toml", SHORT.replace("duration_s = 0.5", "duration_s = 3600.0"))
    path = write(folder, "c.toml", CAMPAIGN.replace('laws = ["lqr"]', 'laws = ["adaptive"]'))
    proc = _spawn(["campaign", path, "--out", tmp_path / "out", "--workers", "2"])
    workers = _pool_workers(proc, 2)
    time.sleep(4.0 + MOMENTS.uniform(0.0, 2.0))  # the workers have built the design and are flying
    proc.send_signal(signal.SIGKILL)  # the campaign's process only: its workers must notice and end
    proc.wait(timeout=30)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(pid) for pid in workers):
        time.sleep(0.1)
    orphans = [pid for pid in workers if _alive(pid)]
    for pid in orphans:  # do not leave them running if the test fails
        os.kill(pid, signal.SIGKILL)
    assert not orphans, "orphaned workers"
    assert not list((tmp_path / "out" / "camp" / "runs").glob("*.json"))  # killed before any flight ended


def _pool_workers(proc: subprocess.Popen, count: int) -> set[int]:
    """The ``count`` worker processes of the campaign ``proc``'s pool (children of its fork
    server), waited for up to 120 s."""
    deadline = time.monotonic() + 120
    workers: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None and len(workers) < count:
        servers = {pid for pid in _children(proc.pid) if "forkserver" in _cmdline(pid)}
        workers = {pid for server in servers for pid in _children(server)}
        time.sleep(0.1)
    assert len(workers) == count, "the pool must be up for this test to mean anything"
    return workers


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return ""


def test_ctrl_c_to_a_campaigns_process_group_ends_it_in_one_line(tmp_path):
    # a terminal's Ctrl-C reaches the workers and the fork server too: each printed its own
    # traceback, and once in 9 the campaign's process waited forever at its exit on a worker
    # interrupted inside one of the pool's locks (within the pool's first second, while it starts
    # its workers, a worker being started can still print one: README "Errors")
    folder = tmp_path / "in"
    write(folder, "short.toml", SHORT.replace("duration_s = 0.5", "duration_s = 3600.0"))
    path = write(folder, "c.toml", CAMPAIGN.replace('laws = ["lqr"]', 'laws = ["adaptive"]'))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "fdm_bridge.cli", "campaign", str(path), "--out",
                             str(tmp_path / "out"), "--workers", "2"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    _pool_workers(proc, 2)
    time.sleep(MOMENTS.uniform(0.5, 3.0))  # its workers building the design or flying
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.rstrip().splitlines()[-1].startswith("acfc: interrupted"), err

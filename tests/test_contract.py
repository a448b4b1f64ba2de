"""Issue 16, class by class: bad input is exit 2 with one line and nothing written; a flight
that cannot be scored against the failed aircraft's trim is still a result; outputs are
checked before flying; campaigns lock their folder; the command line speaks in one line."""

from __future__ import annotations

import json
import os
import socket
import stat
import subprocess
import sys
import threading

import pandas as pd
import pytest
from contract_helpers import CAMPAIGN, ROOT, SHORT, assert_bad_input, assert_complete_run, cli, write

from fdm_bridge.campaigns.campaign_engines import worker_count
from fdm_bridge.campaigns.campaign_plan import PLAN_FILE
from fdm_bridge.flight.logs import atomic_write, atomic_write_text
from fdm_bridge.flight.output_folder import claimed_folder

ROOT_USER = hasattr(os, "geteuid") and os.geteuid() == 0


def _run(tmp_path, capsys, text, *extra, command="run"):
    path = write(tmp_path / "in", "s.toml", text)
    out = tmp_path / "out"
    code, err = cli([command, path, "--plant", "model", "--out", out, *extra], capsys)
    return code, err, out, path


# class 1: unreadable inputs


@pytest.mark.skipif(ROOT_USER, reason="root reads any file")
def test_a_file_without_read_permission(tmp_path, capsys):
    path = write(tmp_path, "s.toml", SHORT)
    path.chmod(0)
    code, err = cli(["run", path, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", str(path), "cannot read")


def test_a_symlink_loop_and_an_over_long_name(tmp_path, capsys):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    for path, words in ((tmp_path / "a", ("cannot read",)), (tmp_path / ("x" * 300 + ".toml"), ("cannot read",))):
        code, err = cli(["run", path, "--out", tmp_path / "out"], capsys)
        assert_bad_input(code, err, tmp_path / "out", *words)


@pytest.mark.parametrize("text, words", [
    ("a = " + "[" * 100_000 + "]" * 100_000 + "\n", ("nested",)),
    (b"name = \"\xff\xfe\"\n", ("UTF-8",)),
    ("x = 1\n" * 200_000, ("larger than",)),
    ("name = \n", ("not valid TOML",)),
    # a key given twice was "Cannot overwrite a value (at line 3, column 16)", the key unnamed
    ("[plant]\nkind = \"model\"\nkind = \"jsbsim\"\n", ("not valid TOML", "line 3", "'kind = \"jsbsim\"'")),
    ("[plant]\n[plant]\n", ("not valid TOML", "twice", "'[plant]'")),
    ("name = \"" + "x" * 200 + "\n", ("not valid TOML", "line 1", "'name = \"xxx", "...'")),
])
def test_malformed_files(tmp_path, capsys, text, words):
    code, err, out, path = _run(tmp_path, capsys, text)
    assert_bad_input(code, err, out, str(path), *words)


def test_a_byte_order_mark_is_accepted(tmp_path, capsys):
    code, err, out, _ = _run(tmp_path, capsys, b"\xef\xbb\xbf" + SHORT.encode(), "--law", "lqr")
    assert code == 0, err
    assert assert_complete_run(out / "short", "lqr", "model")["completed"] is True


# class 2: values without an upper bound


@pytest.mark.parametrize("old, new, key", [
    ("duration_s = 0.5", "duration_s = 1e308", "'duration_s'"),
    ("duration_s = 0.5", "duration_s = 1e9", "'duration_s'"),
    ("duration_s = 0.5", "duration_s = 1e-300", "'duration_s'"),  # shorter than one control step
    ('name = "short"', 'name = "' + "a" * 300 + '"', "'name'"),
    ('delta = 1.0\n', 'delta = 1.0\nduration_s = 1e-320\n', "'command[0].duration_s'"),
    ('shape = "step"', 'shape = "sine"', "'command[0].period_s'"),  # no period: required
])
def test_unbounded_scenario_values_are_refused(tmp_path, capsys, old, new, key):
    code, err, out, _ = _run(tmp_path, capsys, SHORT.replace(old, new).replace('shape = "step"', 'shape = "ramp"')
                             if "duration_s = 1e-320" in new else SHORT.replace(old, new))
    assert_bad_input(code, err, out, key)


def test_a_subnormal_number_is_refused(tmp_path, capsys):
    code, err, out, _ = _run(tmp_path, capsys, SHORT.replace("t_s = 0.0", "t_s = 2.2e-311"))
    assert_bad_input(code, err, out, "'command[0].t_s'", "closer to 0")


@pytest.mark.parametrize("period_s, allowed", [("1e-320", "allowed: 0 or a number"), ("1e-300", "allowed >= 0.2 s"),
                                               ("0.05", "allowed >= 0.2 s"), ("0.1", "allowed >= 0.2 s"),
                                               ("0.15", "allowed >= 0.2 s")])
def test_a_sine_faster_than_the_loop_can_fly_is_refused(tmp_path, capsys, period_s, allowed):
    text = SHORT.replace('shape = "step"', 'shape = "sine"') + f"period_s = {period_s}\n"
    code, err, out, _ = _run(tmp_path, capsys, text)
    assert_bad_input(code, err, out, "'command[0].period_s'", allowed)


@pytest.mark.parametrize("old, new, key", [
    ("runs = 2", "runs = 10000000", "'runs'"),
    ("runs = 2", "runs = 1e30", "'runs'"),
    ('distribution = "uniform"\nlow = -1.0\nhigh = 1.0', 'distribution = "grid"\nlow = -1.0\nhigh = 1.0\nn = 1000000000',
     "'vary[0].n'"),
    ('[[vary]]', '[[vary]]\nkey = "initial.h_ft"\ndistribution = "grid"\nlow = 0.0\nhigh = 100.0\nn = 200\n\n'
     '[[vary]]\nkey = "initial.V_fps"\ndistribution = "grid"\nlow = 200.0\nhigh = 210.0\nn = 200\n\n[[vary]]', "combinations"),
])
def test_unbounded_campaign_values_are_refused(tmp_path, capsys, old, new, key):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN.replace(old, new))
    code, err = cli(["campaign", path, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", key)


# class 3: accepted inputs that cannot fly


@pytest.mark.parametrize("gamma_deg", [10.0, 20.0, -20.0, -30.0])
def test_an_initial_climb_the_aircraft_cannot_trim_is_bad_input(tmp_path, capsys, gamma_deg):
    text = SHORT.replace("h_ft = 5000.0", f"h_ft = 5000.0\ngamma_deg = {gamma_deg}").replace("delta = 1.0", "delta = 0.0")
    code, err, out, _ = _run(tmp_path, capsys, text)
    assert_bad_input(code, err, out, "'initial.gamma_deg'", "allowed initial.gamma_deg")


def test_the_stall_speed_itself_is_bad_input_with_the_slowest_trim(tmp_path, capsys):
    from controller.assumed.envelope import stall_speed_fps
    from controller.assumed.params import load_params

    V_stall = float(stall_speed_fps(5000.0, load_params()))
    text = SHORT.replace("V_fps = 211.74", f"V_fps = {V_stall + 0.01:.2f}")
    code, err, out, _ = _run(tmp_path, capsys, text)
    assert_bad_input(code, err, out, "'initial.V_fps'", "allowed initial.V_fps >=")


@pytest.mark.parametrize("fault", ['kind = "thrust"\nscale = 0.0', 'kind = "elevator_effectiveness"\nscale = 0.0',
                                   'kind = "alpha_stall"\ndeg = 0.5'])
@pytest.mark.parametrize("law", ["lqr", "oracle"])
def test_a_failure_at_t0_without_an_equilibrium_is_flown_as_a_result(tmp_path, capsys, fault, law):
    code, err, out, _ = _run(tmp_path, capsys, SHORT + f"\n[[fault]]\n{fault}\n", "--law", law)
    assert code == 0, err
    summary = assert_complete_run(out / "short", law, "model")
    assert "unfailed aircraft" in summary["yardstick"]


@pytest.mark.jsbsim
def test_an_elevator_stuck_where_it_is_flies_on_jsbsim(tmp_path, capsys):
    text = SHORT + '\n[[fault]]\nkind = "elevator_stuck"\n\n[[fault]]\nt_s = 0.25\nkind = "thrust"\nscale = 0.5\n'
    path = write(tmp_path / "in", "s.toml", text)
    code, err = cli(["compare", path, "--laws", "lqr", "--plant", "jsbsim", "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    summary = assert_complete_run(tmp_path / "out" / "short", "lqr", "jsbsim")
    assert summary["completed"] is True
    # the same folder takes the model plant's comparison beside JSBSim's (one table per plant)
    code, err = cli(["compare", path, "--laws", "lqr", "--plant", "model", "--out", tmp_path / "out"], capsys)
    assert code == 0, err
    tables = {p: pd.read_csv(tmp_path / "out" / "short" / f"comparison-{p}.csv") for p in ("jsbsim", "model")}
    assert [list(t["plant"]) for t in tables.values()] == [["jsbsim"], ["model"]]


def test_the_same_failure_twice_at_the_same_time_is_refused(tmp_path, capsys):
    text = SHORT + '\n[[fault]]\nkind = "thrust"\nscale = 0.5\n\n[[fault]]\nkind = "thrust"\nscale = 0.7\n'
    code, err, out, _ = _run(tmp_path, capsys, text)
    assert_bad_input(code, err, out, "'fault[1]'", "twice")


# class 4: output problems found before flying


def test_out_that_is_a_file_or_too_long_is_refused_before_flying(tmp_path, capsys):
    afile = write(tmp_path, "afile", "x")
    scenario = write(tmp_path / "in", "s.toml", SHORT)
    for out, words in ((afile, ("is a file",)), (afile / "sub", ("is a file",)),
                       (tmp_path / ("o" * 300), ("longer than",)),
                       (tmp_path / "/".join(["d" * 200] * 25), ("too long",))):
        code, err = cli(["run", scenario, "--plant", "model", "--out", out], capsys)
        assert code == 2 and err.count("\n") == 1 and "--out" in err, err
        for word in words:
            assert word in err
    assert afile.read_text() == "x" and sorted(p.name for p in tmp_path.iterdir()) == ["afile", "in"]


@pytest.mark.skipif(ROOT_USER, reason="root writes into read-only folders")
def test_out_that_is_read_only_is_refused_before_flying(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    code, err = cli(["run", write(tmp_path / "in", "s.toml", SHORT), "--plant", "model", "--out", ro], capsys)
    assert code == 2 and "--out" in err and not list(ro.iterdir())


def test_compare_replaces_its_old_table_and_removes_stale_temporaries(tmp_path, capsys):
    folder = tmp_path / "out" / "short"
    stale = write(folder, ".lqr-model.csv.abcd.tmp", "half a log")
    write(folder, "comparison-model.csv", "law\nold\n")
    code, err, out, _ = _run(tmp_path, capsys, SHORT, "--laws", "lqr,tecs", command="compare")
    assert code == 0, err
    assert list(pd.read_csv(folder / "comparison-model.csv")["law"]) == ["lqr", "tecs"]
    assert not stale.exists() and not list(folder.glob(".*.tmp"))


def test_files_take_the_umask_mode_and_a_failed_write_leaves_nothing(tmp_path):
    old = os.umask(0o022)
    try:
        path = atomic_write_text(tmp_path / "a.csv", "x\n")
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
    finally:
        os.umask(old)

    def crash(tmp):
        tmp.write_bytes(b"\x89PNG half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "fig.png", crash)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"]


# class 5: campaign concurrency and engines


def test_a_second_acfc_into_a_held_folder_is_refused(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    with claimed_folder(tmp_path / "out" / "camp"):
        code, err = cli(["campaign", path, "--out", tmp_path / "out", "--workers", "1"], capsys)
    assert code == 2 and err.count("\n") == 1 and "another acfc" in err, err
    assert not (tmp_path / "out" / "camp" / PLAN_FILE).exists()


def _garbage_server():
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)

    def answer():
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            conn.sendall(b"\xff" * 64 + b"HTTP/1.1 200 OK\r\n\r\n")
            conn.close()

    threading.Thread(target=answer, daemon=True).start()
    return server


def test_a_scheduler_that_is_not_there_is_bad_input_and_leaves_nothing(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    closed_port = closed.getsockname()[1]
    closed.close()
    server = _garbage_server()
    try:
        for address, words in (("not an address", ("not an address",)), ("tcp://host:99999", ("not an address",)),
                               (f"tcp://127.0.0.1:{closed_port}", ("nothing answers",)),
                               (f"tcp://127.0.0.1:{server.getsockname()[1]}", ("not a Dask scheduler",))):
            code, err = cli(["campaign", path, "--out", tmp_path / "out", "--scheduler", address], capsys)
            assert_bad_input(code, err, tmp_path / "out", "--scheduler", *words)
    finally:
        server.close()


def _silent_server():
    """A listener that accepts every connection and never answers (it held Dask's handshake for good)."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    held = []

    def accept():
        while True:
            try:
                held.append(server.accept()[0])
            except OSError:
                return

    threading.Thread(target=accept, daemon=True).start()
    return server


def test_a_scheduler_that_never_answers_or_cannot_be_named_is_bad_input(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    server = _silent_server()
    try:
        for address, words in ((f"tcp://127.0.0.1:{server.getsockname()[1]}", ("not a Dask scheduler",)),
                               (f"{'a' * 64}:8786", ("nothing answers", "label too long"))):  # was exit 1
            code, err = cli(["campaign", path, "--out", tmp_path / "out", "--scheduler", address], capsys)
            assert_bad_input(code, err, tmp_path / "out", "--scheduler", *words)
    finally:
        server.close()


@pytest.mark.parametrize("command", [["design"], ["derive-model"], ["plant-vs-model"], ["run", "SCENARIO"]])
def test_an_aircraft_name_longer_than_a_file_name_is_unknown_not_an_internal_error(tmp_path, capsys, command):
    # 256 characters passed the name's pattern and reached the file system (ENAMETOOLONG): exit 1
    scenario = write(tmp_path / "in", "s.toml", SHORT)
    argv = [str(scenario) if part == "SCENARIO" else part for part in command]
    code, err = cli([*argv, "--aircraft", "a" * 256, "--out", tmp_path / "out"], capsys)
    assert_bad_input(code, err, tmp_path / "out", "aircraft", "a" * 40)


def test_workers_are_capped_at_the_cores_and_the_tasks():
    cores = os.cpu_count() or 1
    assert worker_count(1000, 50) == (min(cores, 50), f"acfc: --workers 1000 capped to {min(cores, 50)} "
                                      + (f"({cores} cores)" if cores <= 50 else "(50 tasks to fly)"))
    assert worker_count(None, 1) == (1, None)
    assert worker_count(1, 10) == (1, None)


def test_a_campaign_with_too_many_workers_says_so_and_flies(tmp_path, capsys):
    write(tmp_path / "in", "short.toml", SHORT)
    path = write(tmp_path / "in", "c.toml", CAMPAIGN)
    code, err = cli(["campaign", path, "--out", tmp_path / "out", "--workers", "1000"], capsys)
    assert code == 0, err
    assert "--workers 1000 capped to" in err
    table = pd.read_csv(tmp_path / "out" / "camp" / "campaign.csv")
    assert list(table["status"]) == ["ok", "ok"]


# class 6: the command line


@pytest.mark.parametrize("argv, words", [
    ([], ("required",)),
    (["fly"], ("invalid choice",)),
    (["run"], ("required: scenario",)),
    (["campaign", "c.toml", "--workers", "many"], ("--workers",)),
    (["campaign", "c.toml", "--workers", "2", "--scheduler", "tcp://h:1"], ("not allowed with",)),
    (["compare", "s.toml", "--laws", ""], ("--laws", "empty")),
    (["compare", "s.toml", "--laws", "lqr,"], ("--laws 'lqr,'", "empty")),
    (["compare", "s.toml", "--laws", "lqr,lqr"], ("--laws", "twice")),
])
def test_command_line_errors_are_one_line(tmp_path, capsys, argv, words):
    write(tmp_path, "s.toml", SHORT)
    argv = [str(tmp_path / a) if a.endswith(".toml") else a for a in argv]
    code, err = cli([*argv, *(["--out", tmp_path / "out"] if argv else [])], capsys)
    assert_bad_input(code, err, tmp_path / "out", *words)


def test_output_cut_short_by_its_reader_is_not_an_error(tmp_path):
    path = write(tmp_path / "in", "s.toml", SHORT)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    reader, writer = os.pipe()
    os.close(reader)  # like `| head` that has already gone
    proc = subprocess.run([sys.executable, "-m", "fdm_bridge.cli", "run", str(path), "--plant", "model", "--law", "lqr",
                           "--out", str(tmp_path / "out")], stdout=writer, stderr=subprocess.PIPE, env=env,
                          text=True, timeout=300, check=False)
    os.close(writer)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    assert json.loads((tmp_path / "out" / "short" / "lqr-model.json").read_text())["completed"] is True


def test_ctrl_c_inside_a_compiled_kernel_is_an_interruption(tmp_path, capsys, monkeypatch):
    # numba's dispatcher turns a KeyboardInterrupt raised inside a kernel into a SystemError whose
    # context it is: exit 1, "internal error: SystemError: CPUDispatcher(<function dhp_step ...>)
    # returned a result with an exception set" in 1 of 6 Ctrl-C's during an adaptive flight
    def interrupted_kernel(*_):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise SystemError("CPUDispatcher(<function dhp_step>) returned a result with an exception set") from None

    from fdm_bridge.flight import flights

    monkeypatch.setattr(flights, "run_one", interrupted_kernel)
    code, err, _, _ = _run(tmp_path, capsys, SHORT, "--law", "lqr")
    assert code == 130 and err.count("\n") == 1 and "interrupted" in err, err


def test_an_unknown_key_of_any_length_is_named_in_a_short_line(tmp_path, capsys):
    # a key of 900,000 characters was echoed whole: a 900 KB line
    code, err, out, path = _run(tmp_path, capsys, "k" * 900_000 + " = 1\n" + SHORT)
    assert_bad_input(code, err, out, str(path), "'kkkk", "...': unknown key; allowed keys here: ")
    assert len(err) < 1000

"""The case runner: keys, the case cache, local pools and clusters, a killed worker."""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import threading
import time
import uuid
from dataclasses import replace
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.errors import ClusterError, DesignError
from hypoid_exu.studies import runner
from hypoid_exu.studies.parametric import parametric_case
from hypoid_exu.studies.runner import Case, CasePool, case_key, run_cases

# the workers of a cluster cannot import this test module by its name: its functions
# travel by value
cloudpickle.register_pickle_by_value(sys.modules[__name__])

FREQ = np.linspace(20.0, 4000.0, 50)


def counted(folder: str, x: float, sleep_s: float = 0.0) -> float:
    """A case that leaves one file per computation in ``folder`` (start and finish)."""
    pid = os.getpid()
    Path(folder, f"start-{x!r}-{pid}-{uuid.uuid4().hex}").touch()
    time.sleep(sleep_s)
    if x < 0:
        raise DesignError(f"x = {x!r}: expected a number >= 0")
    Path(folder, f"done-{x!r}-{pid}-{uuid.uuid4().hex}").touch()
    return 2.0 * x


def interrupted(**inputs):
    raise KeyboardInterrupt


def _records(folder: Path, kind: str) -> list[tuple[str, int]]:
    """(x, pid) of every start or done record."""
    out = []
    for p in folder.glob(f"{kind}-*"):
        _, x, pid, _ = p.name.split("-")
        out.append((x, int(pid)))
    return out


def _sweep_inputs(design, **changes):
    from hypoid_exu.mesh.resolve import resolve_mesh_point

    inputs = {"design": design, "label": "drive", "mesh_point": resolve_mesh_point(design),
              "freq_hz": FREQ}
    return {**inputs, **changes}


# -- keys -----------------------------------------------------------------------------

def test_same_inputs_give_the_same_key_in_another_process(baseline):
    key = Case(parametric_case, _sweep_inputs(baseline)).key
    code = ("import numpy as np\n"
            "from hypoid_exu.design import load_preset\n"
            "from hypoid_exu.mesh.resolve import resolve_mesh_point\n"
            "from hypoid_exu.studies.runner import Case\n"
            "from hypoid_exu.studies.parametric import parametric_case\n"
            "d = load_preset('cheng-lim-2001')\n"
            "print(Case(parametric_case, {'freq_hz': np.linspace(20.0, 4000.0, 50),"
            " 'mesh_point': resolve_mesh_point(d), 'label': 'drive', 'design': d}).key)\n")
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, env={**os.environ, "PYTHONHASHSEED": "12345"})
    assert other.stdout.strip() == key
    assert len(key) == runner.KEY_LENGTH and int(key, 16) >= 0


def test_a_changed_input_gives_a_new_key(baseline):
    base = Case(parametric_case, _sweep_inputs(baseline)).key
    nudged = FREQ.copy()
    nudged[7] = np.nextafter(nudged[7], np.inf)  # one unit in the last place
    heavier = replace(baseline, pinion=replace(baseline.pinion, mass=baseline.pinion.mass + 1e-9))
    changed = [
        Case(parametric_case, _sweep_inputs(baseline, freq_hz=nudged)).key,
        Case(parametric_case, _sweep_inputs(baseline, freq_hz=FREQ[:-1])).key,
        Case(parametric_case, _sweep_inputs(baseline, freq_hz=FREQ.astype(np.float32))).key,
        Case(parametric_case, _sweep_inputs(baseline, label="coast")).key,
        Case(parametric_case, _sweep_inputs(heavier)).key,
        Case(parametric_case, _sweep_inputs(baseline), version="2").key,
        Case(counted, _sweep_inputs(baseline)).key,
    ]
    assert base not in changed and len(set(changed)) == len(changed)
    # equal values built anew, and a tuple for a list, keep the key; an int is not a float
    assert Case(parametric_case, _sweep_inputs(baseline, freq_hz=FREQ.copy())).key == base
    assert case_key(counted, {"folder": "a", "x": [1.0, 2.0]}) == case_key(
        counted, {"folder": "a", "x": (1.0, 2.0)})
    assert case_key(counted, {"folder": "a", "x": 1}) != case_key(counted, {"folder": "a",
                                                                           "x": 1.0})
    # neither the label nor the estimate nor the order of the inputs is part of it
    assert Case(counted, {"x": 1.0, "folder": "a"}, label="one", estimate_s=3.0).key == \
        Case(counted, {"folder": "a", "x": 1.0}).key


def test_what_cannot_be_a_case():
    with pytest.raises(TypeError, match="module-level function"):
        Case(lambda x: x, {"x": 1.0})
    with pytest.raises(TypeError, match=r"inputs\['x'\] = \{1\}: a set cannot be keyed"):
        Case(counted, {"folder": "a", "x": {1}})
    with pytest.raises(TypeError, match="dtype object cannot be keyed"):
        Case(counted, {"folder": "a", "x": np.array([None])})
    with pytest.raises(ClusterError, match=r"workers=0: expected a whole number >= 1"):
        run_cases([], workers=0)
    with pytest.raises(ClusterError, match="give one of the two"):
        CasePool("tcp://127.0.0.1:8786", workers=2)
    assert run_cases([]) == []


# -- the case cache ---------------------------------------------------------------------

def test_cached_cases_are_not_computed_again(tmp_path):
    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": float(x)}) for x in (1, 2, 3, 2)]
    done = []
    assert run_cases(cases, cache_dir=cache, scheduler="serial",
                     progress=done.append) == [2.0, 4.0, 6.0, 4.0]
    assert len(_records(rec, "done")) == 3  # the repeated case once
    assert done == [0.0, 1 / 3, 2 / 3, 1.0]
    assert sorted(p.name for p in cache.iterdir()) == sorted({f"{c.key}.pkl" for c in cases})
    done.clear()
    assert run_cases(cases[::-1], cache_dir=cache, scheduler="serial",
                     progress=done.append) == [4.0, 6.0, 4.0, 2.0]
    assert len(_records(rec, "done")) == 3 and done == [1.0]  # nothing computed


def test_a_file_that_is_not_whole_is_computed_anew(tmp_path):
    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": float(x)}) for x in (1, 2, 3)]
    run_cases(cases, cache_dir=cache, scheduler="serial")
    files = [cache / f"{c.key}.pkl" for c in cases]
    data = files[0].read_bytes()
    files[0].write_bytes(data[:-5])  # torn at the end
    files[1].write_bytes(data)  # whole, but another case's file
    (cache / f".{cases[2].key}-x.tmp").write_bytes(b"left by a killed run")
    assert run_cases(cases, cache_dir=cache, scheduler="serial") == [2.0, 4.0, 6.0]
    assert sorted(x for x, _ in _records(rec, "done")) == ["1.0", "1.0", "2.0", "2.0", "3.0"]
    assert run_cases(cases, cache_dir=cache, scheduler="serial") == [2.0, 4.0, 6.0]
    assert len(_records(rec, "done")) == 5


def test_a_failing_case_is_named_and_the_finished_ones_are_kept(tmp_path):
    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": x}) for x in (1.0, -1.0, 3.0)]
    with pytest.raises(DesignError, match=r"^case counted\(folder=.*, x=-1\): x = -1.0:"
                                          r" expected a number >= 0$"):
        run_cases(cases, cache_dir=cache, scheduler="serial")
    assert [p.name for p in cache.glob("*.pkl")] == [f"{cases[0].key}.pkl"]
    labelled = Case(counted, {"folder": str(rec), "x": -2.0}, label="x below zero")
    with pytest.raises(DesignError, match=r"^case 'x below zero': x = -2.0"):
        run_cases([labelled], cache_dir=cache)


# -- pools and clusters -----------------------------------------------------------------

@pytest.fixture(scope="module")
def cluster():
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address="127.0.0.1:0", silence_logs=logging.CRITICAL) as c:
        yield c


def _same(a, b) -> bool:
    """Field by field, arrays bit for bit."""
    for name in a.__dataclass_fields__:
        x, y = getattr(a, name), getattr(b, name)
        if name == "mesh_point":
            ok = _same(x, y)
        elif isinstance(x, np.ndarray):
            ok = x.dtype == y.dtype and np.array_equal(x, y)
        else:
            ok = x == y
        if not ok:
            return False
    return True


def test_a_cluster_gives_the_serial_results_exactly(cluster, baseline):
    from hypoid_exu.mesh.vectors import MeshPoint, mirrored_coast_normal

    drive = _sweep_inputs(baseline)
    mp = drive["mesh_point"]
    coast = MeshPoint.from_values(mp.position, mirrored_coast_normal(mp.position, mp.normal,
                                                                     baseline.offset))
    cases = [Case(parametric_case, drive),
             Case(parametric_case, _sweep_inputs(baseline, label="coast", mesh_point=coast)),
             Case(parametric_case, _sweep_inputs(replace(baseline, offset=0.03,
                                                    gearset=None), label="E 30 mm"))]
    serial = run_cases(cases, scheduler="serial")
    remote = run_cases(cases, scheduler=cluster.scheduler_address)
    assert all(_same(a, b) for a, b in zip(serial, remote, strict=True))
    assert [c.label for c in remote] == ["drive", "coast", "E 30 mm"]


def test_a_failing_case_on_a_cluster(cluster, tmp_path):
    rec = tmp_path / "rec"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": x, "sleep_s": 0.5 * (x > 0)},
                  label=f"x = {x:g}") for x in (-1.0, 1.0, 2.0, 3.0, 4.0)]
    with pytest.raises(DesignError, match=r"^case 'x = -1': x = -1.0: expected"):
        run_cases(cases, scheduler=cluster.scheduler_address, cache_dir=tmp_path / "c")


def test_killed_worker_loses_only_its_own_case(cluster, tmp_path):
    """Kill a worker in the middle of a case: that case is computed again (by Dask, on
    a live worker, or by the next run), every other result is kept, and no case is
    completed twice."""
    from distributed import Client

    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    with Client(cluster.scheduler_address, set_as_default=False) as client:
        worker_pids = set(client.run(os.getpid).values())
    assert len(worker_pids) == 2 and os.getpid() not in worker_pids
    cases = [Case(counted, {"folder": str(rec), "x": float(x), "sleep_s": 0.8})
             for x in range(5)]
    killed: list[int] = []

    def kill_the_first_busy_worker() -> None:
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            started = [pid for _, pid in _records(rec, "start") if pid in worker_pids]
            if started:
                time.sleep(0.3)  # in the middle of its 0.8 s case
                os.kill(started[0], signal.SIGKILL)
                killed.append(started[0])
                return
            time.sleep(0.02)

    killer = threading.Thread(target=kill_the_first_busy_worker)
    killer.start()
    try:
        first = run_cases(cases, cache_dir=cache, scheduler=cluster.scheduler_address)
    except ClusterError:  # the pool gave the case up: the next run computes it
        first = None
    finally:
        killer.join()
    assert len(killed) == 1
    second = run_cases(cases, cache_dir=cache, scheduler="serial")
    assert second == [0.0, 2.0, 4.0, 6.0, 8.0]
    assert first in (None, second)
    done = _records(rec, "done")
    # each case completed exactly once over both runs, never by the killed worker
    assert sorted(x for x, _ in done) == [repr(float(x)) for x in range(5)]
    assert killed[0] not in {pid for _, pid in done}
    # the killed worker had started a case it never finished
    assert any(pid == killed[0] for _, pid in _records(rec, "start"))


def _ctrl_c_after_the_first(done: float) -> None:
    if done > 0:
        raise KeyboardInterrupt


def test_ctrl_c_cancels_the_cases_and_keeps_the_finished_ones(cluster, tmp_path):
    from distributed import Client

    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": float(x), "sleep_s": 0.3})
             for x in range(6)]
    with pytest.raises(KeyboardInterrupt):
        run_cases(cases, cache_dir=cache, scheduler=cluster.scheduler_address,
                  progress=_ctrl_c_after_the_first)
    assert len(list(cache.glob("*.pkl"))) == 1
    # the cases not yet collected were cancelled: the cluster forgets them
    with Client(cluster.scheduler_address, set_as_default=False) as client:
        deadline = time.monotonic() + 5.0
        while client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks)):
            assert time.monotonic() < deadline
            time.sleep(0.05)


@pytest.mark.slow
def test_ctrl_c_closes_the_local_pool(tmp_path):
    import psutil

    rec, cache = tmp_path / "rec", tmp_path / "cases"
    rec.mkdir()
    cases = [Case(counted, {"folder": str(rec), "x": float(x), "sleep_s": 0.3})
             for x in range(4)]
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    with pytest.raises(KeyboardInterrupt):
        run_cases(cases, cache_dir=cache, workers=2, progress=_ctrl_c_after_the_first)
    assert len(list(cache.glob("*.pkl"))) == 1
    # the pool's processes are gone (closing waits for them; allow the OS a moment);
    # multiprocessing's resource tracker and fork server stay, for this process's life
    def alive(p: psutil.Process) -> bool:
        try:
            command = " ".join(p.cmdline())
            return (p.status() != psutil.STATUS_ZOMBIE and "resource_tracker" not in command
                    and "forkserver" not in command)
        except psutil.NoSuchProcess:
            return False

    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline:
        left = {p.pid for p in psutil.Process().children(recursive=True) if alive(p)}
        if not left - before:
            break
        time.sleep(0.1)
    assert not left - before


def test_an_unreachable_scheduler_is_one_clear_error(monkeypatch):
    import socket

    monkeypatch.setattr(runner.pool, "_CONNECT_TIMEOUT_S", 1)
    with socket.socket() as s:  # a free port: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ClusterError, match=rf"^scheduler=tcp://127.0.0.1:{port}: no dask"
                                           " scheduler answered within 1 s"):
        run_cases([Case(counted, {"folder": "a", "x": 1.0})],
                  scheduler=f"tcp://127.0.0.1:{port}")


# -- the command line -------------------------------------------------------------------

def _numbers(out: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in sorted(out.glob("*.csv"))}


def _study(out: Path, capsys, *flags: str) -> tuple[dict, dict[str, str]]:
    """(the --json object less its file list, the CSV files) of a spiral-angle study."""
    assert main(["study", "spiral-angle", "--out", str(out), "--points", "200", "--json",
                 *flags]) == 0
    obj = json.loads(capsys.readouterr().out)
    obj.pop("files")
    assert len(list((out / "cases").glob("*.pkl"))) == 3
    return obj, _numbers(out)


def test_study_on_a_cluster_writes_the_numbers_of_one_process(cluster, tmp_path, capsys):
    one = _study(tmp_path / "one", capsys, "--workers", "1")
    assert len(one[1]) == 4
    assert _study(tmp_path / "two", capsys, "--scheduler", cluster.scheduler_address) == one


@pytest.mark.slow
def test_study_on_two_workers_writes_the_numbers_of_one(tmp_path, capsys):
    one = _study(tmp_path / "one", capsys, "--workers", "1")
    assert _study(tmp_path / "two", capsys, "--workers", "2") == one


def test_study_flags_of_the_runner(tmp_path, capsys, monkeypatch):
    assert main(["study", "drive-coast", "--out", str(tmp_path), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err == ("hypoid-exu study: error: --workers 0: expected a whole number >= 1 of"
                   " worker processes\n")
    assert main(["study", "drive-coast", "--out", str(tmp_path), "--points", "50",
                 "--no-cache", "--workers", "1"]) == 0
    assert not (tmp_path / "cases").exists()
    from hypoid_exu.studies import parametric

    monkeypatch.setattr(parametric, "parametric_case", interrupted)
    capsys.readouterr()
    assert main(["study", "drive-coast", "--out", str(tmp_path), "--points", "50"]) == 130
    assert capsys.readouterr().err == "hypoid-exu study: interrupted\n"


@pytest.mark.slow
def test_an_unguarded_script_is_told_why_its_pool_never_starts(tmp_path):
    """A script that starts a local pool at its top level, without
    ``if __name__ == "__main__":``: each worker imports the script and fails, so no worker
    ever comes up; the run ends with a ClusterError that says why, instead of waiting."""
    import subprocess
    import sys

    script = tmp_path / "unguarded.py"
    script.write_text(
        "import hypoid_exu.studies.runner as r\n"
        "from hypoid_exu.design import load_preset\n"
        "from hypoid_exu.studies.runner import Case, run_cases\n"
        "r.WORKER_START_S = 10.0\n"
        "run_cases([Case(func=load_preset, inputs={'name': n}) for n in"
        " ('cheng-lim-2001', 'cheng-lim-2001-tca')], workers=2)\n")
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode != 0
    assert "no worker process came up within 10 s" in proc.stderr
    assert 'if __name__ == "__main__":' in proc.stderr

"""tools/eval/dask_eval.py: the shards of one `tangent eval` run on a Dask cluster, then the report.

    /usr/bin/python3 -m pytest -p no:cacheprovider -q tests/eval/test_dask_eval.py

The tangent binary is TANGENT_BIN (default /work/main/build/tools/tangent), the repository root
(the commands' cwd: the default scene, robot and filter config are relative to it) TANGENT_ROOT
(default: two folders up from this file). Skipped without the Python module distributed
(Debian: python3-distributed) or without the binary. About 20 s on 2 cores.
"""
import csv
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")
# tornado 6.2 under distributed 2022.12's Client in this process
pytestmark = pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")

HERE = Path(__file__).resolve().parent
SCRIPT = HERE.parents[1] / "tools" / "eval" / "dask_eval.py"
TANGENT = os.environ.get("TANGENT_BIN", "/work/main/build/tools/tangent")
ROOT = os.environ.get("TANGENT_ROOT", str(HERE.parents[1]))
EVAL = ["air-hockey", "--episodes", "4", "--checkpoints", "1", "--trajectories", "0"]
DONE = re.compile(r"^\[(\d+)/(\d+)\] shard (\d+) done on (\S+) in [\d.]+ s \(worker (\S+), pid (\d+)\)$")

if not os.access(TANGENT, os.X_OK):
    pytest.skip(f"no tangent binary at {TANGENT} (set TANGENT_BIN)", allow_module_level=True)


def launch(*args, timeout=120):
    cmd = [sys.executable, str(SCRIPT), "--tangent", TANGENT, "--root", ROOT, *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def summary(folder):
    with open(Path(folder) / "summary.csv", newline="") as f:
        return {(r["task"], r["condition"], r["checkpoint"]): r for r in csv.DictReader(f)}


def without_timings(rows):
    return {k: {c: v for c, v in r.items() if not c.startswith("filter_ms_")} for k, r in rows.items()}


def finished(stderr):
    """(shard, host, worker address, pid) of each progress line of a finished shard."""
    return [(int(m[3]), m[4], m[5], int(m[6])) for m in map(DONE.match, stderr.splitlines()) if m]


def single_run(tmp_path_factory, *extra):
    """The same run, not sharded, by tangent itself."""
    out = tmp_path_factory.mktemp("single")
    r = subprocess.run([TANGENT, "eval", *EVAL, *extra, "--jobs", "2", "-o", str(out)], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return summary(out)


@pytest.fixture(scope="module")
def single(tmp_path_factory):
    return single_run(tmp_path_factory)


@pytest.fixture(scope="module")
def single_unsafe(tmp_path_factory):
    """Unfiltered, the 4 episodes have violations and penalties: a merge that is not all zeros."""
    return single_run(tmp_path_factory, "--unsafe")


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    start = time.monotonic()
    r = launch("--local-workers", 2, "--shards", 2, "--threads-per-shard", 1, *EVAL, "-o", out)
    return r, out, time.monotonic() - start


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """A cluster started the way tools/eval/dask_eval.py documents: dask-scheduler, and
    dask-worker --nthreads 1 --nworkers 2 (as modules of this Python), on 127.0.0.1."""
    tmp = tmp_path_factory.mktemp("cluster")
    file = tmp / "scheduler.json"
    common = ["--scheduler-file", str(file), "--dashboard-address", ":0"]
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                               "127.0.0.1", "--port", "0", *common], cwd=tmp,
                              stdout=subprocess.DEVNULL, stderr=open(tmp / "scheduler.log", "w"))]
    try:
        deadline = time.monotonic() + 30
        while not file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert file.exists(), (tmp / "scheduler.log").read_text()
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", "--nthreads", "1", "--nworkers", "2",
             "--host", "127.0.0.1", "--local-directory", str(tmp), *common], cwd=tmp,
            stdout=subprocess.DEVNULL, stderr=open(tmp / "worker.log", "w")))
        address = json.loads(file.read_text())["address"]
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def test_local_cluster_writes_the_shards_and_the_merged_summary(local_run):
    r, out, seconds = local_run
    assert r.returncode == 0, r.stderr
    for i in range(2):
        assert (out / f"episodes-air-hockey-filtered-shard-{i}-of-2.csv").is_file()
    assert not (out / "episodes-air-hockey-filtered.csv").exists()
    lines = (out / "summary.csv").read_text().splitlines()
    assert any(line.startswith("air-hockey,filtered,ckpt-1,4,") for line in lines), lines
    assert (out / "summary.md").is_file()
    assert "air-hockey" in r.stdout and "ckpt-1" in r.stdout  # the report's table, printed
    assert seconds < 60


def test_merged_summary_equals_a_single_run_but_for_the_timings(local_run, single):
    r, out, _ = local_run
    assert r.returncode == 0, r.stderr
    merged = summary(out)
    assert merged.keys() == single.keys() == {("air-hockey", "filtered", "ckpt-1")}
    for row in merged.values():
        for column in ("episodes", "success_%", "violating_%", "max_violation_mm",
                       "penalty_per_1000", "category"):
            assert column in row
    assert without_timings(merged) == without_timings(single)


def test_the_shards_ran_on_two_worker_processes(local_run):
    r, _, _ = local_run
    assert r.returncode == 0, r.stderr
    done = finished(r.stderr)
    assert sorted(shard for shard, *_ in done) == [0, 1], r.stderr
    assert len({worker for _, _, worker, _ in done}) == 2, r.stderr
    assert len({pid for *_, pid in done}) == 2, r.stderr
    assert os.getpid() not in {pid for *_, pid in done}


def test_a_running_scheduler_and_its_workers(scheduler, single_unsafe, tmp_path):
    r = launch("--scheduler", scheduler, "--threads-per-shard", 1, *EVAL, "--unsafe", "-o", tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "episodes-air-hockey-unsafe-shard-1-of-2.csv").is_file()
    done = finished(r.stderr)  # the default --shards: the cluster's 2 worker threads
    assert sorted(shard for shard, *_ in done) == [0, 1], r.stderr
    assert len({worker for _, _, worker, _ in done}) == 2, r.stderr
    merged = without_timings(summary(tmp_path))
    assert merged == without_timings(single_unsafe)
    assert float(merged["air-hockey", "unsafe", "ckpt-1"]["max_violation_mm"]) > 0


def test_a_failing_shard_fails_the_run_without_a_report(scheduler, tmp_path):
    out = tmp_path / "out"
    r = launch("--scheduler", scheduler, "--shards", 2, *EVAL, "--scene", "/no/such.xml", "-o", out)
    assert r.returncode == 1, r.stderr
    for i in range(2):
        assert f"shard {i}/2 failed (exit 1)" in r.stderr
    assert "/no/such.xml: not found" in r.stderr  # tangent's stderr
    assert re.search(r"command: cd \S+ && \S+ eval air-hockey .*--scene /no/such.xml .*--shard 0/2 --no-report",
                     r.stderr), r.stderr  # the command to replay
    assert "no report written" in r.stderr
    assert not (out / "summary.md").exists() and not (out / "summary.csv").exists()


@pytest.mark.parametrize("options, message", [
    (["--shard", "0/2", "-o", "OUT"], "--shard is set by this program"),
    (["--shard=1/2", "--output=OUT"], "--shard is set by this program"),
    ([], "need -o/--output"),
])
def test_refused_options(tmp_path, options, message):
    options = [str(tmp_path / "out") if o == "OUT" else o.replace("OUT", str(tmp_path / "out"))
               for o in options]
    r = launch("--local-workers", 2, *EVAL, *options, timeout=30)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and message in r.stderr, r.stderr
    assert "dask_eval: error:" in r.stderr
    assert not (tmp_path / "out").exists()

#!/usr/bin/env python3
"""Run the shards of one `tangent eval TASK` run on a Dask distributed cluster, then the report.

    tools/eval/dask_eval.py [--scheduler tcp://HOST:8786 | --local-workers N] [--shards K]
        [--tangent PATH] [--root REPO_ROOT] [--threads-per-shard J] TASK [tangent eval options...]

    tools/eval/dask_eval.py --local-workers 2 --shards 4 air-hockey --episodes 500 --seed 0 -o out/eval

Shard i of K is one Dask task that runs, on some worker, with cwd = REPO_ROOT,
    TANGENT eval TASK [options...] --shard i/K --no-report [--jobs J]
(`--shard i/K` runs the episodes e with e % K == i and writes
OUT/episodes-TASK-<filtered|unsafe>-shard-i-of-K.csv). When every shard has succeeded, this program
runs `TANGENT eval report OUT` here, which merges every OUT/episodes-*.csv into OUT/summary.md,
OUT/summary.csv and OUT/plots/. A failed shard is reported with its command and the end of its
stderr, the exit status is 1 and no report is written.

Assumptions about the cluster (nothing is copied to or from the workers):
  * every worker sees the same repository checkout at the same path (REPO_ROOT; the default --scene,
    --robot and --config are relative to it) and the same output folder, i.e. a shared filesystem
    such as NFS; a relative -o is relative to REPO_ROOT;
  * the tangent binary is at the same path on every worker (and here, for the report), built for
    the workers' machines;
  * the workers run the same Python and distributed versions as this program (Dask requires it).

A real cluster with Debian's python3-distributed (it installs /usr/bin/dask-scheduler,
/usr/bin/dask-worker, and `dask scheduler` / `dask worker` as the same commands):
    on one machine:          dask-scheduler                 (listens on tcp://HOST:8786)
    on each worker machine:  dask-worker tcp://HOST:8786 --nthreads 1 --nworkers 2
                             (one worker process per shard that may run at once, e.g. one per core,
                             from a folder on the shared filesystem or with --local-directory /tmp)
    then, anywhere:          tools/eval/dask_eval.py --scheduler tcp://HOST:8786 --threads-per-shard 1 \
                                 air-hockey --episodes 500 -o out/eval
Without --threads-per-shard, each shard's `tangent eval` uses one thread per core of its machine,
so give --threads-per-shard 1 when a machine runs one worker per core. The default --shards is the
number of worker threads in the cluster; more shards than that balance unequal machines better.

Dask runs a task again elsewhere when its worker dies (the scheduler's allowed-failures) and
retries a task that raised once (retries=1); a tangent that exits non-zero is a failed shard, not
retried. Each shard's tangent runs under `setpriv --pdeathsig KILL` where the worker has util-linux's
setpriv, so that a dead worker's tangent does not go on writing the CSV its retry writes.
Standard library and distributed only.
"""
from __future__ import annotations

import argparse
import os
import shlex
import shutil
import socket
import subprocess
import sys
import time

PROG = "dask_eval"
TAIL_LINES = 20


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, like `tangent`'s own errors
        self.exit(2, f"{PROG}: error: {message} (see --help)\n")


def parse_args(argv):
    p = Parser(prog=PROG, allow_abbrev=False,
               description="Run the shards of one `tangent eval TASK` run on a Dask cluster, "
                           "then `tangent eval report` (see the comments at the top of this file).")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="tcp://HOST:8786",
                       help="address of a running dask-scheduler")
    where.add_argument("--local-workers", type=int, metavar="N",
                       help="start a local cluster of N worker processes (default: one per core)")
    p.add_argument("--shards", type=int, metavar="K",
                   help="number of shards (default: the cluster's worker threads)")
    p.add_argument("--tangent", metavar="PATH",
                   help="the tangent binary, the same path on every worker; relative to the "
                        "current folder (default: REPO_ROOT/build/tools/tangent)")
    p.add_argument("--root", metavar="REPO_ROOT", default=".",
                   help="repository root, the commands' cwd on every worker, relative to the "
                        "current folder (default: .); a relative -o is relative to it")
    p.add_argument("--threads-per-shard", type=int, metavar="J",
                   help="pass --jobs J to each shard (default: tangent's, one thread per core)")
    p.add_argument("--wait-workers", type=float, default=60.0, metavar="S",
                   help="with --scheduler, seconds to wait for a first worker (default: 60)")
    p.add_argument("task", metavar="TASK", help="the `tangent eval` task, e.g. air-hockey")
    p.add_argument("eval_args", nargs=argparse.REMAINDER, metavar="...",
                   help="options of `tangent eval TASK`, passed unchanged")
    a = p.parse_args(argv)

    if a.task.startswith("-"):
        p.error(f"expected TASK, got {a.task}")
    if a.task == "report":
        p.error("TASK report is not sharded; run `tangent eval report DIR` itself")
    for name in ("local_workers", "shards", "threads_per_shard"):
        v = getattr(a, name)
        if v is not None and v < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1, got {v}")
    if any(x in ("-h", "--help") for x in a.eval_args):
        a.output = None
        return a
    if any(x == "--shard" or x.startswith("--shard=") for x in a.eval_args):
        p.error("--shard is set by this program (use --shards K); remove it from the tangent options")
    if any(x == "--no-report" for x in a.eval_args):
        p.error("--no-report is set by this program; remove it from the tangent options")
    if a.threads_per_shard is not None and any(
            x == "--jobs" or x.startswith("--jobs=") for x in a.eval_args):
        p.error("both --threads-per-shard and --jobs given; keep one")
    a.output = output_of(a.eval_args)
    if a.output is None:
        p.error("the tangent options need -o/--output DIR (the shared output folder)")
    return a


def output_of(args):
    """The value of -o/--output among tangent's options (CLI11 syntax), or None."""
    out = None
    for i, x in enumerate(args):
        if x in ("-o", "--output"):
            out = args[i + 1] if i + 1 < len(args) else None
        elif x.startswith("--output="):
            out = x[len("--output="):]
        elif x.startswith("-o") and not x.startswith("--"):
            out = x[2:]
    return out or None


def run_shard(shard, cmd, cwd):
    """One shard, on a worker: (shard, returncode, stderr tail, seconds, hostname, worker)."""
    worker = f"pid {os.getpid()}"
    try:
        import distributed
        worker = f"worker {distributed.get_worker().address}, {worker}"
    except (ImportError, ValueError):  # not on a worker (called directly)
        pass
    host = socket.gethostname()
    # If this worker dies (killed, out of memory, the local cluster closed on Ctrl-C), the kernel
    # kills the shard's tangent too, so that it does not go on writing the CSV that Dask's retry
    # of the shard writes (util-linux's setpriv, where the worker has it).
    guard = ["setpriv", "--pdeathsig", "KILL", "--"] if shutil.which("setpriv") else []
    start = time.monotonic()
    try:
        r = subprocess.run(guard + cmd, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                           text=True, errors="replace")
        rc, text = r.returncode, (r.stderr.strip() or r.stdout.strip())
    except OSError as e:  # no binary or no checkout at that path on this worker
        rc, text = 127, f"cannot run {cmd[0]} in {cwd} on {host}: {e}"
    tail = "\n".join(text.splitlines()[-TAIL_LINES:])
    return shard, rc, tail, time.monotonic() - start, host, worker


def shell_line(cmd, cwd):
    return f"cd {shlex.quote(cwd)} && {shlex.join(cmd)}"


def note_existing(out_dir):
    try:
        old = sorted(f for f in os.listdir(out_dir) if f.startswith("episodes-") and f.endswith(".csv"))
    except OSError:
        return
    if old:
        print(f"{PROG}: note: {out_dir} already holds {', '.join(old)}; the report merges every "
              "episodes-*.csv there and refuses episodes that appear twice", file=sys.stderr)


def run_all(client, a, root, tangent):
    if a.shards is None:
        a.shards = max(1, sum(client.nthreads().values()))
    k = a.shards
    base = [tangent, "eval", a.task, *a.eval_args]
    cmds = []
    for i in range(k):
        cmd = base + ["--shard", f"{i}/{k}", "--no-report"]
        if a.threads_per_shard is not None:
            cmd += ["--jobs", str(a.threads_per_shard)]
        cmds.append(cmd)
    workers = len(client.nthreads())
    print(f"{PROG}: {k} shards of `tangent eval {a.task}` on {workers} workers "
          f"({client.scheduler.address})", file=sys.stderr)

    from distributed import as_completed
    futures = {client.submit(run_shard, i, cmds[i], root, pure=False, retries=1,
                             key=f"tangent-eval-{a.task}-shard-{i}-of-{k}-{os.getpid()}-{time.time_ns()}"): i
               for i in range(k)}
    failed = []
    for n, f in enumerate(as_completed(futures), 1):
        i = futures[f]
        try:
            shard, rc, tail, secs, host, worker = f.result()
        except Exception as e:  # the task raised twice, or its workers kept dying (KilledWorker)
            shard, rc, tail, secs, host, worker = i, None, f"{type(e).__name__}: {e}", 0.0, "?", "?"
        if rc == 0:
            print(f"[{n}/{k}] shard {shard} done on {host} in {secs:.1f} s ({worker})", file=sys.stderr)
        else:
            status = "did not finish" if rc is None else f"exit {rc}"
            print(f"[{n}/{k}] shard {shard} FAILED ({status}) on {host} in {secs:.1f} s ({worker})",
                  file=sys.stderr)
            failed.append((shard, status, host, tail))
    for shard, status, host, tail in sorted(failed):
        print(f"\n{PROG}: shard {shard}/{k} failed ({status}) on {host}\n"
              f"  command: {shell_line(cmds[shard], root)}", file=sys.stderr)
        for line in tail.splitlines():
            print(f"  | {line}", file=sys.stderr)
    return [s for s, *_ in sorted(failed)]


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    root = os.path.abspath(a.root)
    tangent = os.path.abspath(a.tangent) if a.tangent else os.path.join(root, "build", "tools", "tangent")
    if not os.path.isdir(root):
        print(f"{PROG}: error: --root {root} is not a folder", file=sys.stderr)
        return 2
    if not os.access(tangent, os.X_OK):
        print(f"{PROG}: error: no tangent binary at {tangent} (give --tangent PATH)", file=sys.stderr)
        return 2
    if a.output is None:  # -h among the tangent options: tangent's own help
        return subprocess.run([tangent, "eval", a.task, *a.eval_args], cwd=root).returncode
    out_dir = os.path.join(root, a.output)
    note_existing(out_dir)

    try:
        import distributed
    except ImportError:
        print(f"{PROG}: error: {sys.executable} has no module distributed (Debian: apt-get install "
              f"python3-distributed, then /usr/bin/python3 {sys.argv[0]} ...)", file=sys.stderr)
        return 2
    import logging
    start = time.monotonic()
    if a.scheduler:
        try:
            client = distributed.Client(a.scheduler, timeout=30)
        except OSError as e:
            print(f"{PROG}: error: cannot reach the scheduler {a.scheduler}: {e}", file=sys.stderr)
            return 1
        with client:
            try:
                client.wait_for_workers(1, timeout=a.wait_workers)
            except (TimeoutError, distributed.TimeoutError):
                print(f"{PROG}: error: no worker joined {a.scheduler} within {a.wait_workers:g} s",
                      file=sys.stderr)
                return 1
            failed = run_all(client, a, root, tangent)
    else:
        n = a.local_workers or os.cpu_count() or 1
        with distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                      dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
                distributed.Client(cluster) as client:
            client.wait_for_workers(n)
            failed = run_all(client, a, root, tangent)
    if failed:
        print(f"\n{PROG}: {len(failed)} of {a.shards} shards failed ({', '.join(map(str, failed))}); "
              f"no report written", file=sys.stderr)
        return 1
    print(f"{PROG}: {a.shards} shards done in {time.monotonic() - start:.1f} s; "
          f"tangent eval report {a.output}", file=sys.stderr)
    sys.stdout.flush()
    r = subprocess.run([tangent, "eval", "report", a.output], cwd=root)
    return 0 if r.returncode == 0 else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; no report written", file=sys.stderr)
        sys.exit(130)

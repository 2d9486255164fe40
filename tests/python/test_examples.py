"""The examples end to end: examples/filter_replay.py writes the CSV `tangent filter replay` writes
on the bundled replays, byte for byte, and the README's plain loop runs as printed."""
import os
import re
import subprocess
import sys

import pytest

from conftest import AIR_HOCKEY, FR3, FR3_FILTER, FR3_Q0, FR3_TABLETOP, IIWA, IIWA_FILTER, IIWA_Q0, REPO, data, module_env

TANGENT_BIN = os.environ.get("TANGENT_BIN", os.path.join(REPO, "build", "tools", "tangent"))
FR3_ARGS = ["--robot", FR3, "--constraints", FR3_TABLETOP, "--config", FR3_FILTER,
            "--q0", ",".join(map(str, FR3_Q0)), "--actions", data("replay", "fr3_into_table.csv")]
IIWA_ARGS = ["--robot", IIWA, "--constraints", AIR_HOCKEY, "--config", IIWA_FILTER,
             "--q0", ",".join(map(str, IIWA_Q0)), "--actions", data("replay", "iiwa14_strikes.csv")]


@pytest.mark.parametrize("args", [
    FR3_ARGS,
    FR3_ARGS + ["--unsafe"],
    FR3_ARGS + ["--policy-rate", "15", "--chunk", "10", "--execute", "8", "--interpolate", "linear"],
    FR3_ARGS + ["--policy-rate", "15", "--chunk", "10", "--execute", "8", "--rate", "1000"],
    IIWA_ARGS,
    IIWA_ARGS + ["--rate", "1000"],
    IIWA_ARGS + ["--unsafe"],
], ids=["fr3", "fr3_unsafe", "fr3_chunks_linear", "fr3_chunks_1kHz", "iiwa14_cartesian", "iiwa14_1kHz",
        "iiwa14_unsafe"])
def test_python_replay_writes_the_cli_csv(tmp_path, args):
    cli_csv, py_csv = tmp_path / "cli.csv", tmp_path / "py.csv"
    cli = subprocess.run([TANGENT_BIN, "filter", "replay", *args, "-o", str(cli_csv)], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    py = subprocess.run([sys.executable, os.path.join(REPO, "examples", "filter_replay.py"), *args, "-o", str(py_csv)],
                        capture_output=True, text=True, env=module_env())
    assert py.returncode == 0, py.stderr
    cli_lines, py_lines = cli_csv.read_text().splitlines(), py_csv.read_text().splitlines()
    assert len(cli_lines) == len(py_lines) > 100
    for i, (a, b) in enumerate(zip(cli_lines, py_lines)):
        assert a == b, f"line {i + 1} differs:\n  cli    {a}\n  python {b}"
    # and the summaries agree on what matters
    for key in ("steps", "max k", r"violating steps \(k > 0\)"):
        got = [re.search(rf"^{key}: (.*)$", out, re.M).group(1) for out in (cli.stdout, py.stdout)]
        assert got[0] == got[1], key
    violating = int(re.search(r"violating steps \(k > 0\): (\d+)", py.stdout).group(1))
    assert (violating > 0) == ("--unsafe" in args)


def readme_block(marker):
    """The first fenced block after the line <!-- MARKER --> in README.md."""
    text = open(os.path.join(REPO, "README.md")).read()
    m = re.search(rf"<!-- {marker} -->\n```[a-z]*\n(.*?)```", text, re.S)
    assert m, f"README.md has no <!-- {marker} --> block"
    return m.group(1)


def test_readme_plain_loop_runs(tmp_path):
    code = readme_block("python:plain-loop")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=module_env(), cwd=REPO)
    assert out.returncode == 0, out.stderr
    # the loop prints its worst constraint value; the filter keeps it at or below zero
    worst = float(re.search(r"worst k: (\S+)", out.stdout).group(1))
    assert worst <= 1e-4, out.stdout

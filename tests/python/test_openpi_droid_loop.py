"""examples/openpi_droid_loop.py against tests/python/fake_openpi_server.py: openpi's DROID loop,
its wire format, and Tangent between the chunk and the (simulated) FR3.

    TANGENT_PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_openpi_droid_loop.py -q

The server's scripted chunks lower the hand into the table. Unfiltered the hand goes through it;
filtered no constraint is ever violated. Everything runs on simulated time (SimulatedFR3's clock),
so the figures do not depend on the machine; each run takes well under a second of wall time.
"""
import csv
import importlib.util
import io
import math
import os
import sys

import msgpack
import numpy as np
import pytest

from conftest import REPO

EXAMPLE = os.path.join(REPO, "examples", "openpi_droid_loop.py")


def _load_example():
    # the example is a script, not a package: load the file once (the fake server reuses the module)
    module = sys.modules.get("openpi_droid_loop")
    if module is not None and os.path.samefile(module.__file__, EXAMPLE):
        return module
    spec = importlib.util.spec_from_file_location("openpi_droid_loop", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


loop = _load_example()
sys.path.insert(0, os.path.dirname(__file__))
import fake_openpi_server as fake  # noqa: E402

# the rows that hold the gripper above the table: the hand's and, since #13, the fingers'
HAND_ON_TABLE = ("plane table: fr3_hand", "plane table: fr3_leftfinger", "plane table: fr3_rightfinger")

assert fake.loop is loop

STEPS = 60          # 4 s at 15 Hz: 7.5 open-loop windows, so ceil and floor differ
PROMPT = "put the marker in the cup"
POLICY_DT = 1 / loop.DROID_CONTROL_FREQUENCY
# chunk 10 (pi0-FAST-DROID) replies float32, chunk 15 (pi05-DROID) float64: both reach the loop
DTYPES = {10: np.float32, 15: np.float64}


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows, "empty log"
    return rows


_runs = {}


def droid_run(chunk, unsafe, tmp_path_factory):
    """(summary, server, log rows) of one run; each (chunk, unsafe) runs once per session."""
    key = (chunk, unsafe)
    if key not in _runs:
        log = tmp_path_factory.mktemp("droid") / "log.csv"
        with fake.FakeOpenpiServer(chunk, dtype=DTYPES[chunk]) as server:
            argv = ["--host", "127.0.0.1", "--port", str(server.port), "--steps", str(STEPS), "--prompt", PROMPT,
                    "--connect-timeout", "10", "--log", str(log)] + (["--unsafe"] if unsafe else [])
            summary = loop.run_args(loop.parse_args(argv), out=io.StringIO())
        _runs[key] = (summary, server, read_log(log))
    return _runs[key]


CHUNKS = pytest.mark.parametrize("chunk", [10, 15])


# ---------------------------------------------------------------------------------------------
# the loop, unfiltered and filtered


@CHUNKS
def test_unfiltered_hand_goes_into_the_table(chunk, tmp_path_factory):
    summary, _, rows = droid_run(chunk, True, tmp_path_factory)
    assert summary.worst_k > 0.05, summary.worst_k  # centimetres through the table, not a graze
    assert summary.worst_row.startswith(HAND_ON_TABLE), summary.worst_row
    assert summary.violating_steps > 0
    assert summary.status == {"unfiltered": summary.control_steps}
    # bypassed: the robot got the policy's velocity at every step
    for r in rows:
        assert [float(r[f"dq_{j}"]) for j in range(7)] == [float(r[f"a_{j}"]) for j in range(7)]


@CHUNKS
def test_filtered_run_never_violates(chunk, tmp_path_factory):
    summary, _, rows = droid_run(chunk, False, tmp_path_factory)
    assert summary.violating_steps == 0
    assert summary.worst_k <= 0.0, summary.worst_k
    # and not because it stayed away: the filter held the hand at the table's margin
    assert summary.worst_k > -1e-2, summary.worst_k
    assert summary.worst_row.startswith("plane table:"), summary.worst_row
    changed = [r for r in rows if any(abs(float(r[f"dq_{j}"]) - float(r[f"a_{j}"])) > 1e-6 for j in range(7))]
    assert len(changed) > summary.control_steps // 4
    assert set(summary.status) <= {"ok", "scaled"} and sum(summary.status.values()) == summary.control_steps
    # every logged k is the worst row at the measured q
    assert max(float(r["k_max"]) for r in rows) == pytest.approx(summary.worst_k, abs=1e-8)


@CHUNKS
@pytest.mark.parametrize("unsafe", [False, True])
def test_one_inference_per_open_loop_horizon(chunk, unsafe, tmp_path_factory):
    summary, server, rows = droid_run(chunk, unsafe, tmp_path_factory)
    horizon = loop.OPEN_LOOP_HORIZON
    assert summary.policy_steps == STEPS
    assert summary.control_steps == len(rows) == round(STEPS * POLICY_DT * summary.rate_hz)
    assert summary.inferences == math.ceil(STEPS / horizon) == len(server.replies) == len(server.observations)
    assert summary.chunk_lengths == [chunk] * summary.inferences  # taken from the reply
    # chunk c was asked for, and started, at t = c * horizon / 15
    np.testing.assert_allclose(summary.chunk_times, np.arange(summary.inferences) * horizon * POLICY_DT, atol=1e-9)
    assert [float(r["t"]) for r in rows if r["inference"] == "1"] == pytest.approx(summary.chunk_times, abs=1e-8)


@CHUNKS
@pytest.mark.parametrize("unsafe", [False, True])
def test_actions_run_in_chunk_order(chunk, unsafe, tmp_path_factory):
    summary, server, rows = droid_run(chunk, unsafe, tmp_path_factory)
    seen = set()
    for tick, r in enumerate(rows):
        c, i = int(r["chunk"]), int(r["action"])
        t = tick / summary.rate_hz  # the control grid (the log's t has 9 digits)
        assert float(r["t"]) == pytest.approx(t, abs=1e-8)
        # action i of chunk c is in effect from t_c + i / 15 to t_c + (i + 1) / 15
        assert i == math.floor((t - summary.chunk_times[c]) / POLICY_DT + 1e-9), (t, c, i)
        assert 0 <= i < loop.OPEN_LOOP_HORIZON
        sent = server.replies[c][i].astype(np.float64)
        # the policy's joint velocity (the row marker on joint 0 tells the rows apart) ...
        np.testing.assert_allclose([float(r[f"a_{j}"]) for j in range(7)], sent[:7], rtol=1e-8, atol=1e-12)
        # ... and its gripper column, binarised at 0.5
        assert float(r["gripper"]) == (1.0 if sent[7] > 0.5 else 0.0)
        seen.add(i)
    assert seen == set(range(loop.OPEN_LOOP_HORIZON))
    # the scripted gripper crosses 0.5 at row chunk // 2: both values were commanded
    assert {float(r["gripper"]) for r in rows} == {0.0, 1.0}


@CHUNKS
def test_server_saw_droid_observations(chunk, tmp_path_factory):
    summary, server, rows = droid_run(chunk, False, tmp_path_factory)
    at_inference = [r for r in rows if r["inference"] == "1"]
    assert len(server.observations) == len(at_inference) == summary.inferences
    for obs, r in zip(server.observations, at_inference):
        assert obs == {
            "observation/exterior_image_1_left": ((224, 224, 3), "|u1"),
            "observation/wrist_image_left": ((224, 224, 3), "|u1"),
            "observation/joint_position": ((7,), "<f8"),
            "observation/gripper_position": ((1,), "<f8"),
            "prompt": PROMPT,
        }
    assert summary.metadata == server.metadata == {"server": "fake_openpi_server", "action_horizon": chunk,
                                                   "action_dim": 8}


def test_observation_carries_the_measured_state():
    # the joint positions the server gets are the robot's at that tick, not the initial ones
    class Recorder:
        def __init__(self):
            self.q = []

        def get_server_metadata(self):
            return {}

        def infer(self, obs):
            self.q.append(np.array(obs["observation/joint_position"]))
            return {"actions": fake.scripted_chunk(10, len(self.q) - 1)}

    policy = Recorder()
    robot = loop.SimulatedFR3(loop.DROID_RESET_Q)
    filt = loop.make_filter(loop.parse_args([]))
    summary = loop.run(policy, robot, filt, prompt=PROMPT, steps=24)
    assert summary.inferences == 3
    np.testing.assert_array_equal(policy.q[0], loop.DROID_RESET_Q)
    assert np.abs(policy.q[2] - policy.q[0]).max() > 0.1  # it moved in between
    np.testing.assert_array_equal(robot._dq, np.zeros(7))  # and was stopped at the end


class SlowPolicy:
    """Scripted chunks that take latency_s on the simulated robot's clock, as a remote GPU does on
    the wall clock: the arm's clock runs on during the call (and the arm with its last command)."""

    def __init__(self, robot, latency_s, chunk=10):
        self.robot, self.latency_s, self.chunk = robot, latency_s, chunk
        self.q_sent, self.q_after = [], []

    def infer(self, obs):
        self.q_sent.append(np.array(obs["observation/joint_position"]))
        self.robot.sleep_until(self.robot.now() + self.latency_s)
        self.q_after.append(self.robot.q.copy())
        return {"actions": fake.scripted_chunk(self.chunk, len(self.q_sent) - 1)}


def test_slow_inference_holds_the_arm_and_skips_missed_ticks(tmp_path):
    robot = loop.SimulatedFR3(loop.DROID_RESET_Q)
    filt = loop.make_filter(loop.parse_args([]))
    policy = SlowPolicy(robot, latency_s=0.1)  # 6 control ticks at 60 Hz
    summary = loop.run(policy, robot, filt, prompt=PROMPT, steps=STEPS, log=str(tmp_path / "slow.csv"))
    rows = read_log(tmp_path / "slow.csv")
    # the arm held still during every call: the state sent is the state the reply found
    for sent, after in zip(policy.q_sent, policy.q_after):
        np.testing.assert_array_equal(sent, after)
    # a window is 32 ticks after the reply, which came 6 ticks after the request
    ticks = [round(float(r["t"]) * summary.rate_hz) for r in rows]
    assert summary.inferences == math.ceil(round(STEPS * POLICY_DT * summary.rate_hz) / (32 + 6))
    np.testing.assert_allclose(summary.chunk_times, np.arange(summary.inferences) * 38 / summary.rate_hz + 0.1,
                               atol=1e-9)
    # no burst of late ticks: each runs on the grid, the ones a call covered are skipped
    assert all(b - a in (1, 7) for a, b in zip(ticks, ticks[1:])), ticks
    assert summary.control_steps == len(rows) == 240 - 6 * summary.inferences
    # and the filter stepped on fresh states (nothing stale) and kept every constraint
    assert "stale" not in summary.status
    assert summary.violating_steps == 0 and summary.worst_k <= 0.0, summary.worst_k
    assert summary.worst_row.startswith("plane table:")


# ---------------------------------------------------------------------------------------------
# errors


def test_server_error_string_raises_with_its_text():
    with fake.FakeOpenpiServer(10) as server:
        with loop.WebsocketClientPolicy("127.0.0.1", server.port, connect_timeout_s=10) as client:
            assert client.get_server_metadata()["action_horizon"] == 10
            bad = {"observation/joint_position": np.zeros(6), "prompt": PROMPT}
            with pytest.raises(RuntimeError) as e:
                client.infer(bad)
    text = str(e.value)
    assert text.startswith("Error in inference server:\n")
    assert "Traceback (most recent call last)" in text and "observation keys: missing" in text
    assert server.replies == []


def test_server_failure_mid_run_stops_the_robot():
    with fake.FakeOpenpiServer(15, fail_at=2) as server:
        with loop.WebsocketClientPolicy("127.0.0.1", server.port, connect_timeout_s=10) as client:
            robot = loop.SimulatedFR3(loop.DROID_RESET_Q)
            filt = loop.make_filter(loop.parse_args([]))
            with pytest.raises(RuntimeError, match="scripted failure at reply 2"):
                loop.run(client, robot, filt, prompt=PROMPT, steps=STEPS)
    assert len(server.replies) == 2
    assert robot.t == pytest.approx(2 * loop.OPEN_LOOP_HORIZON * POLICY_DT)  # failed at the third inference
    np.testing.assert_array_equal(robot._dq, np.zeros(7))


def test_no_server_times_out():
    import socket
    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ConnectionError, match=f"no policy server at ws://127.0.0.1:{port}"):
        loop.WebsocketClientPolicy("127.0.0.1", port, connect_timeout_s=0.2)


def test_wrong_observation_shape_is_refused():
    obs = loop.droid_request(loop.SimulatedFR3(loop.DROID_RESET_Q).get_observation(), PROMPT)
    fake.check_observation(obs)
    for key, value in [("observation/wrist_image_left", np.zeros((224, 224, 3), np.float32)),
                       ("observation/exterior_image_1_left", np.zeros((128, 224, 3), np.uint8)),
                       ("observation/gripper_position", np.zeros(())),
                       ("prompt", b"bytes")]:
        with pytest.raises(ValueError, match=key):
            fake.check_observation(dict(obs, **{key: value}))


def test_bad_reply_shape():
    with pytest.raises(ValueError, match=r"\(10, 7\)"):
        loop.read_chunk({"actions": np.zeros((10, 7))})
    with pytest.raises(ValueError, match="without 'actions'"):
        loop.read_chunk({"action": np.zeros((10, 8))})


def test_help(capsys):
    with pytest.raises(SystemExit) as e:
        loop.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for option in ("--host", "--port", "--steps", "--unsafe", "--log", "--rate", "--config", "--constraints"):
        assert option in out


def test_main_prints_the_summary(capsys):
    with fake.FakeOpenpiServer(10) as server:
        assert loop.main(["--port", str(server.port), "--host", "127.0.0.1", "--steps", "20", "--rate", "120"]) == 0
    out = capsys.readouterr().out
    assert "filtered DROID run at 120 Hz" in out
    assert "steps: 20 at 15 Hz, 160 control steps" in out
    assert "inferences: 3, chunk length 10" in out
    assert "violating steps (k > 0): 0" in out


# ---------------------------------------------------------------------------------------------
# msgpack_numpy


@pytest.mark.parametrize("value", [
    np.zeros((224, 224, 3), np.uint8),
    np.array([[1.5, -2.0], [3.0, np.nan]], np.float32),
    np.arange(7, dtype=np.float64),
    np.array([True, False]),
    np.array(2.5),                                   # 0-d
    np.asfortranarray(np.arange(6.0).reshape(2, 3)),  # not C-contiguous: still C order on the wire
    np.arange(12, dtype=">i4").reshape(3, 4)[:, 1],   # big-endian, strided
])
def test_arrays_round_trip(value):
    back = loop.unpackb(loop.packb({"a": value, "nested": [value]}))
    for got in (back["a"], back["nested"][0]):
        assert isinstance(got, np.ndarray)
        assert got.dtype == value.dtype and got.shape == value.shape
        np.testing.assert_array_equal(got, value)


@pytest.mark.parametrize("value", [np.float32(1.25), np.float64(-3.5), np.int64(-7), np.uint8(200), np.bool_(True)])
def test_scalars_round_trip(value):
    got = loop.unpackb(loop.packb(value))
    # np.float64 is a Python float: msgpack packs it as one, without the hook (openpi's too)
    assert type(got) is (float if isinstance(value, float) else type(value)) and got == value


def test_wire_format_is_openpis():
    arr = np.arange(6, dtype=np.float32).reshape(2, 3)
    raw = msgpack.unpackb(loop.packb({"actions": arr, "s": np.float32(0.5), "prompt": "x"}), raw=False)
    # binary keys (never colliding with a policy's str keys), C-order bytes, numpy's dtype string
    assert raw["actions"] == {b"__ndarray__": True, b"data": arr.tobytes(), b"dtype": "<f4", b"shape": [2, 3]}
    assert raw["s"] == {b"__npgeneric__": True, b"data": 0.5, b"dtype": "<f4"}
    assert raw["prompt"] == "x"
    # and a message packed the way openpi packs it, without our helper, decodes
    message = msgpack.packb({"actions": {b"__ndarray__": True, b"data": np.ones((15, 8)).tobytes(), b"dtype": "<f8",
                                         b"shape": (15, 8)}}, use_bin_type=True)
    np.testing.assert_array_equal(loop.unpackb(message)["actions"], np.ones((15, 8)))


def test_object_arrays_are_refused():
    with pytest.raises(ValueError, match="unsupported dtype"):
        loop.packb(np.array([{}, None], dtype=object))

#!/usr/bin/env python3
"""openpi's DROID control loop with Tangent between the policy's action chunk and the robot.

openpi's examples/droid/main.py queries a policy server for a chunk of actions (7 joint
velocities + 1 gripper position per row; 10 rows for pi0-FAST-DROID and pi0-DROID, 15 for
pi05-DROID, so the length is taken from each reply), executes 8 of them open loop at 15 Hz
(open_loop_horizon) and queries again. Here the same chunks go to a tangent.PolicyRunner, which
holds each action for 1/15 s while the ATACOM filter runs at the control rate (60 Hz, the filter
config's) on the MEASURED joint positions, so the velocity the robot gets keeps every sphere of
the FR3 off the table, the crate and the joint limits. The gripper column passes through
unfiltered, binarised at 0.5 as openpi does. As in openpi the inference call blocks the loop;
the arm holds still meanwhile, since no filter runs to vet its last velocity.

Against a real openpi server (on the GPU machine, from the openpi checkout):

    uv run scripts/serve_policy.py policy:checkpoint --policy.config=pi0_fast_droid \\
        --policy.dir=gs://openpi-assets/checkpoints/pi0_fast_droid        # serves on port 8000
    # or: uv run scripts/serve_policy.py --env=DROID   (openpi's default DROID checkpoint)

then, on the robot machine (Debian: python3-websockets python3-msgpack python3-numpy):

    PYTHONPATH=build/python /usr/bin/python3 examples/openpi_droid_loop.py --host <gpu host> \\
        --port 8000 --prompt "put the marker in the cup" --steps 600 --log run.csv

That drives SimulatedFR3, a kinematic FR3 with blank cameras: the policy sees nothing useful, but
the protocol, the timing and the filter are the ones a robot gets. Add --unsafe to run the same
chunks unfiltered. For a robot, implement the Robot interface below (get_observation, apply, a
clock) and hand it to run(); tests/python/fake_openpi_server.py is a scripted server that drives
the hand into the table (tests/python/test_openpi_droid_loop.py runs both against it).

Units: Tangent takes joint velocities in rad/s. A DROID-trained policy outputs DROID's joint
velocity action, clipped to [-1, 1]; --action-scale (rad/s per unit, default 1) converts it, and
a DROID RobotEnv adapter should stream the filtered velocity as joint position targets
(q + dq * dt per control step) rather than through RobotEnv.step, which assumes 15 Hz steps.
"""

import argparse
import asyncio
import collections
import csv
import dataclasses
import math
import os
import sys
import threading
import time
from typing import NamedTuple, Optional, Protocol

import msgpack
import numpy as np

try:
    import tangent
except ImportError as _error:  # the msgpack and websocket half needs no tangent (fake_openpi_server.py)
    tangent = None
    _TANGENT_IMPORT_ERROR = _error

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DROID_CONTROL_FREQUENCY = 15  # Hz: the actions of a DROID chunk are 1/15 s apart
OPEN_LOOP_HORIZON = 8         # actions executed from each chunk before the next inference
ACTION_DIM = 8                # 7 joint velocities + 1 gripper position
IMAGE_SIZE = 224              # openpi resizes both cameras to 224 x 224 on the robot side
# DROID's RobotEnv reset pose (droid/robot_env.py), a safe start: every k < 0 on the tabletop
DROID_RESET_Q = (0.0, -math.pi / 5, 0.0, -4 * math.pi / 5, 0.0, 3 * math.pi / 5, 0.0)

# ---------------------------------------------------------------------------------------------
# msgpack_numpy: openpi_client.msgpack_numpy's wire format. Arrays and numpy scalars become maps
# with binary keys (so they cannot collide with a policy's string keys); everything else is plain
# msgpack with str/bytes kept apart (use_bin_type, raw=False).


def pack_array(obj):
    """msgpack default= hook: numpy arrays and scalars as openpi sends them."""
    if isinstance(obj, (np.ndarray, np.generic)) and obj.dtype.kind in ("V", "O", "c"):
        raise ValueError(f"unsupported dtype: {obj.dtype}")  # openpi refuses these as well
    if isinstance(obj, np.ndarray):
        # tobytes() is C order whatever the array's layout, which is what shape= reads back
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str, b"shape": obj.shape}
    if isinstance(obj, np.generic):
        return {b"__npgeneric__": True, b"data": obj.item(), b"dtype": obj.dtype.str}
    return obj  # msgpack raises TypeError for what it cannot pack


def unpack_array(obj):
    """msgpack object_hook=: the inverse of pack_array (arrays come back read-only, on the buffer)."""
    if b"__ndarray__" in obj:
        return np.ndarray(buffer=obj[b"data"], dtype=np.dtype(obj[b"dtype"]), shape=obj[b"shape"])
    if b"__npgeneric__" in obj:
        return np.dtype(obj[b"dtype"]).type(obj[b"data"])
    return obj


def packb(obj) -> bytes:
    return msgpack.packb(obj, default=pack_array, use_bin_type=True)


def unpackb(data: bytes):
    return msgpack.unpackb(data, object_hook=unpack_array, raw=False)


# ---------------------------------------------------------------------------------------------
# The policy client: openpi_client.websocket_client_policy.WebsocketClientPolicy on the asyncio
# API of websockets 10 (Debian bookworm has no websockets.sync). The event loop runs in a thread of
# its own for the client's lifetime, so keepalive pings are answered while the control loop runs
# and infer() is a plain blocking call.


class WebsocketClientPolicy:
    """infer(obs) -> reply dict over ws://host:port; get_server_metadata() is the server's first message."""

    def __init__(self, host: str = "0.0.0.0", port: Optional[int] = 8000, *, connect_timeout_s: Optional[float] = None,
                 infer_timeout_s: Optional[float] = None) -> None:
        import websockets  # here, not at the top: --help and the codec work without it

        self._websockets = websockets
        self._uri = host if host.startswith("ws") else f"ws://{host}"
        if port is not None:
            self._uri += f":{port}"
        self._infer_timeout_s = infer_timeout_s
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, name="openpi-client", daemon=True)
        self._thread.start()
        try:
            self._ws, self._metadata = self._call(self._wait_for_server(connect_timeout_s))
        except BaseException:
            self._stop_loop()
            raise

    def get_server_metadata(self) -> dict:
        return self._metadata

    def infer(self, obs: dict) -> dict:
        response = self._call(self._exchange(packb(obs)), self._infer_timeout_s)
        if isinstance(response, str):
            # openpi's server answers bytes; a text frame is the traceback of its failure
            raise RuntimeError(f"Error in inference server:\n{response}")
        return unpackb(response)

    def reset(self) -> None:
        pass  # BasePolicy's episode hook: nothing to reset on the client side

    def close(self) -> None:
        if self._loop.is_closed():
            return
        try:
            self._call(self._ws.close(), 5.0)
        except Exception:  # the server may be gone already: closing is best effort
            pass
        self._stop_loop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, coroutine, timeout_s=None):
        return asyncio.run_coroutine_threadsafe(coroutine, self._loop).result(timeout_s)

    def _stop_loop(self) -> None:
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join()
        self._loop.close()

    async def _wait_for_server(self, timeout_s):
        # like openpi: keep retrying while nothing listens (the server may still be loading the checkpoint)
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            try:
                ws = await self._websockets.connect(self._uri, compression=None, max_size=None)
                break
            except (ConnectionRefusedError, OSError):
                left = math.inf if deadline is None else deadline - time.monotonic()
                if left <= 0:
                    raise ConnectionError(f"no policy server at {self._uri} after {timeout_s:g} s") from None
                print(f"still waiting for the policy server at {self._uri} ...", file=sys.stderr)
                await asyncio.sleep(min(5.0, max(0.05, left)))
        try:
            return ws, unpackb(await ws.recv())
        except BaseException:
            await ws.close()
            raise

    async def _exchange(self, data: bytes):
        await self._ws.send(data)
        return await self._ws.recv()


# ---------------------------------------------------------------------------------------------
# The robot interface. The loop needs the measured joint positions every control step (the filter
# is only as good as its state), the cameras at each inference, a way to command a joint velocity
# and the gripper, and a clock. SimulatedFR3 is the kinematic stand-in used by default.


class Observation(NamedTuple):
    q: np.ndarray    # (7,) measured joint positions (rad), float64
    gripper: float   # measured gripper position, 0 open .. 1 closed (DROID's convention)
    images: dict     # {"exterior": HxWx3 uint8, "wrist": HxWx3 uint8} RGB, or {} when not asked for
    stamp_s: float   # robot clock time at which q was measured


class Robot(Protocol):
    """What run() needs from a robot; times are seconds on the robot's own (monotonic) clock."""

    def now(self) -> float:
        """The current time."""

    def sleep_until(self, t_s: float) -> None:
        """Return at t_s (a real robot sleeps; a simulation integrates the held command up to t_s)."""

    def get_observation(self, images: bool = True) -> Observation:
        """The latest measured state; the cameras only when images (the loop asks at each inference)."""

    def apply(self, dq: np.ndarray, gripper: float) -> None:
        """Command the joint velocity dq (rad/s, 7) until the next apply, and the gripper (0 or 1).

        dq is safe for one control period from the state it was computed at: an adapter that
        streams position targets (q + dq * dt) stops by itself when the next command is late.
        """


class WallClock:
    """now()/sleep_until() on time.monotonic(): the clock of a robot adapter that drives hardware."""

    def now(self) -> float:
        return time.monotonic()

    def sleep_until(self, t_s: float) -> None:
        delay = t_s - time.monotonic()
        if delay > 0:
            time.sleep(delay)


class SimulatedFR3:
    """A kinematic FR3: q += dq * dt under the held command; no dynamics, no contact, no joint stops.

    Nothing stops it at the table: an unfiltered run goes through it, and the constraint values say
    by how much. The exterior camera shows a fixed gradient (seeded), the wrist camera is black;
    q_noise_rad adds seeded Gaussian noise to the measured q (the true q integrates cleanly).
    """

    def __init__(self, q0, *, seed: int = 0, q_noise_rad: float = 0.0, gripper_speed: float = 4.0, t0_s: float = 0.0):
        self.q = np.array(q0, dtype=np.float64)
        self.gripper = 0.0
        self.t = float(t0_s)
        self._dq = np.zeros_like(self.q)
        self._gripper_command = 0.0
        self._gripper_speed = gripper_speed  # strokes per second
        self._q_noise = q_noise_rad
        self._rng = np.random.default_rng(seed)
        ramp = np.linspace(0, 255, IMAGE_SIZE, dtype=np.float64)
        tint = self._rng.uniform(0.5, 1.0, size=3)
        self._exterior = (ramp[None, :, None] * tint[None, None, :] * np.ones((IMAGE_SIZE, 1, 1))).astype(np.uint8)
        self._wrist = np.zeros((IMAGE_SIZE, IMAGE_SIZE, 3), dtype=np.uint8)

    def now(self) -> float:
        return self.t

    def sleep_until(self, t_s: float) -> None:
        dt = t_s - self.t
        if dt <= 0:
            return
        self.q += self._dq * dt
        step = self._gripper_speed * dt
        self.gripper += float(np.clip(self._gripper_command - self.gripper, -step, step))
        self.t = t_s

    def get_observation(self, images: bool = True) -> Observation:
        q = self.q.copy()
        if self._q_noise > 0:
            q += self._rng.normal(0.0, self._q_noise, size=q.shape)
        cams = {"exterior": self._exterior.copy(), "wrist": self._wrist.copy()} if images else {}
        return Observation(q, self.gripper, cams, self.t)

    def apply(self, dq: np.ndarray, gripper: float) -> None:
        self._dq = np.array(dq, dtype=np.float64)
        self._gripper_command = float(gripper)


def resize_with_pad(image: np.ndarray, height: int = IMAGE_SIZE, width: int = IMAGE_SIZE) -> np.ndarray:
    """openpi_client.image_tools.resize_with_pad when installed, else the same in numpy (nearest neighbour).

    Aspect ratio kept, black padding centred: the policy was trained on images made that way.
    """
    if image.shape[:2] == (height, width):
        return image
    try:
        from openpi_client import image_tools
        return image_tools.resize_with_pad(image, height, width)
    except ImportError:
        pass
    h, w = image.shape[:2]
    scale = min(height / h, width / w)
    rh, rw = max(1, int(h * scale)), max(1, int(w * scale))
    rows = np.minimum((np.arange(rh) / scale).astype(int), h - 1)
    cols = np.minimum((np.arange(rw) / scale).astype(int), w - 1)
    out = np.zeros((height, width) + image.shape[2:], dtype=image.dtype)
    top, left = (height - rh) // 2, (width - rw) // 2
    out[top:top + rh, left:left + rw] = image[rows][:, cols]
    return out


def droid_request(obs: Observation, prompt: str) -> dict:
    """The observation dict openpi's DROID example sends (pi0-FAST-DROID / pi0 / pi05 DROID configs)."""
    return {
        "observation/exterior_image_1_left": resize_with_pad(obs.images["exterior"]),
        "observation/wrist_image_left": resize_with_pad(obs.images["wrist"]),
        "observation/joint_position": np.asarray(obs.q, dtype=np.float64),
        "observation/gripper_position": np.array([obs.gripper], dtype=np.float64),
        "prompt": prompt,
    }


def read_chunk(reply: dict) -> np.ndarray:
    """The reply's actions as a (N, 8) float64 array; N comes from the server (10, 15, ...)."""
    if not isinstance(reply, dict) or "actions" not in reply:
        what = f"keys {sorted(reply)}" if isinstance(reply, dict) else repr(reply)
        raise ValueError(f"policy reply without 'actions' ({what})")
    actions = np.asarray(reply["actions"], dtype=np.float64)
    if actions.ndim != 2 or actions.shape[0] < 1 or actions.shape[1] != ACTION_DIM:
        raise ValueError(f"policy actions of shape {actions.shape}; DROID chunks are (N, {ACTION_DIM})")
    # openpi clips every column to [-1, 1] before env.step: the filter must see what would be executed.
    # NaN survives the clip and reaches the filter, which answers it with zero velocity (invalid).
    return np.clip(actions, -1.0, 1.0)


# ---------------------------------------------------------------------------------------------
# The loop


@dataclasses.dataclass
class RunSummary:
    unsafe: bool
    rate_hz: float
    policy_steps: int                 # 15 Hz steps the run lasted (openpi's t_step count)
    control_steps: int = 0            # filter steps at rate_hz
    inferences: int = 0
    chunk_lengths: list = dataclasses.field(default_factory=list)  # N of every reply, in order
    chunk_times: list = dataclasses.field(default_factory=list)    # t_chunk of every reply (robot clock)
    status: collections.Counter = dataclasses.field(default_factory=collections.Counter)
    worst_k: float = -math.inf        # max over the run of filter.evaluate(q)[0].max() (k > 0 violates)
    worst_row: str = ""
    worst_t: float = math.nan
    violating_steps: int = 0
    interrupted: bool = False
    wall_s: float = 0.0
    infer_wall_s: list = dataclasses.field(default_factory=list)
    metadata: dict = dataclasses.field(default_factory=dict)

    def print(self, out=None) -> None:
        out = sys.stdout if out is None else out
        g = "{:.6g}".format
        lengths = sorted(set(self.chunk_lengths))
        infer = self.infer_wall_s
        print(f"{'UNFILTERED (--unsafe)' if self.unsafe else 'filtered'} DROID run at {g(self.rate_hz)} Hz"
              f"{' (interrupted)' if self.interrupted else ''}", file=out)
        print(f"steps: {self.policy_steps} at {DROID_CONTROL_FREQUENCY} Hz, {self.control_steps} control steps",
              file=out)
        latency = f", latency mean {g(1e3 * sum(infer) / len(infer))} ms max {g(1e3 * max(infer))} ms" if infer else ""
        print(f"inferences: {self.inferences}, chunk length {','.join(map(str, lengths)) or '-'}{latency}", file=out)
        print("status: " + (", ".join(f"{k} {v}" for k, v in sorted(self.status.items())) or "-"), file=out)
        print(f"worst k: {g(self.worst_k)} at t {g(self.worst_t)} s ({self.worst_row})", file=out)
        print(f"violating steps (k > 0): {self.violating_steps}", file=out)
        print(f"wall time: {g(self.wall_s)} s", file=out)


def run(policy, robot: Robot, filt, *, prompt: str, steps: int, unsafe: bool = False,
        open_loop_horizon: int = OPEN_LOOP_HORIZON, policy_rate_hz: float = DROID_CONTROL_FREQUENCY,
        action_scale: float = 1.0, interpolation: str = "zoh", log: Optional[str] = None) -> RunSummary:
    """steps 15 Hz steps of openpi's DROID loop, the filter stepping at filt.rate_hz in between.

    policy: anything with infer(obs) -> {"actions": (N, 8)} (WebsocketClientPolicy). The first
    reply fixes the PolicyRunner's chunk capacity. The arm holds still (zero velocity) during each
    inference and is stopped when the run ends, also on an exception or Ctrl+C.
    """
    dt = filt.dt_s
    n = filt.dof
    summary = RunSummary(unsafe=unsafe, rate_hz=filt.rate_hz, policy_steps=steps)
    if hasattr(policy, "get_server_metadata"):
        summary.metadata = dict(policy.get_server_metadata())
    # the same duration as openpi's loop, on the control grid
    control_steps = int(round(steps / policy_rate_hz / dt))
    runner = None
    chunk = None          # the clipped (N, 8) chunk in effect
    t_chunk = -math.inf   # when its action 0 started
    executed = open_loop_horizon
    gripper = 0.0
    log_file = open(log, "w", newline="") if log else None
    writer = csv.writer(log_file) if log_file else None
    if writer:
        writer.writerow(["t", "inference", "chunk", "action"] + [f"q_{j}" for j in range(n)] +
                        [f"a_{j}" for j in range(n)] + [f"dq_{j}" for j in range(n)] +
                        ["gripper", "k_max", "status", "scale"])
    g = "{:.9g}".format
    wall0 = time.perf_counter()
    t0 = robot.now()
    try:
        tick = 0
        while tick < control_steps:
            t = t0 + tick * dt
            robot.sleep_until(t)
            # openpi queries when the open-loop horizon of the last chunk is used up; on the control
            # grid that is the first tick at or after t_chunk + horizon / 15 (1e-9: the tick on it)
            infer = (t - t_chunk) * policy_rate_hz >= executed - 1e-9
            obs = robot.get_observation(images=infer)
            if infer:
                request = droid_request(obs, prompt)
                # the call blocks the loop, and nothing filters meanwhile: hold the arm still until the
                # reply rather than let it run on with a velocity filtered for an older state (DROID's
                # position controller holds its last target the same way)
                robot.apply(np.zeros(n), gripper)
                w = time.perf_counter()
                chunk = read_chunk(policy.infer(request))
                summary.infer_wall_s.append(time.perf_counter() - w)
                if runner is None:
                    runner = tangent.PolicyRunner(filt, policy_rate_hz=policy_rate_hz, chunk_size=len(chunk),
                                                  execute=min(open_loop_horizon, len(chunk)),
                                                  interpolation=interpolation)
                elif len(chunk) > runner.chunk_size:
                    raise ValueError(f"the policy sent {len(chunk)} actions after {runner.chunk_size} in its first "
                                     "chunk (the PolicyRunner's capacity)")
                executed = min(open_loop_horizon, len(chunk))  # the runner's window for this chunk
                # action 0 runs from the reply on, as in openpi (not from the observation's time,
                # which would skip the first actions by the latency)
                t_chunk = robot.now()
                if runner.submit(t_chunk, np.ascontiguousarray(chunk[:, :n] * action_scale)) != \
                        tangent.SubmitResult.accepted:
                    raise RuntimeError(f"PolicyRunner refused the chunk at t {t_chunk} (the robot clock went back?)")
                summary.inferences += 1
                summary.chunk_lengths.append(len(chunk))
                summary.chunk_times.append(t_chunk)
                if t_chunk > obs.stamp_s:
                    obs = robot.get_observation(images=False)  # the filter steps on the state after the call
            now = robot.now()
            dq_safe, step = runner.step(obs.q, now, obs.stamp_s)
            # the gripper of the action in effect, binarised as openpi's DROID example does
            gripper = 1.0 if chunk[step.action, n] > 0.5 else 0.0
            if unsafe:
                dq = runner.joint_action.copy()  # the policy's velocity, the filter bypassed
                status = "unfiltered"
            else:
                dq = dq_safe
                status = step.filter.status.name
            robot.apply(dq, gripper)
            k = filt.evaluate(obs.q)[0]
            k_max = float(k.max())
            if k_max > summary.worst_k:
                summary.worst_k, summary.worst_t, summary.worst_row = k_max, now, filt.describe(int(k.argmax()))
            summary.violating_steps += k_max > 0
            summary.status[status] += 1
            summary.control_steps += 1
            if writer:
                writer.writerow([g(now), int(infer), step.chunk, step.action] + [g(v) for v in obs.q] +
                                [g(v) for v in runner.joint_action] + [g(v) for v in dq] +
                                [g(gripper), g(k_max), status, g(step.filter.scale)])
            # the next tick on the grid after now: on hardware a slow inference skips the ticks it
            # missed instead of bursting through them (in simulation now == t and this is tick + 1)
            tick = max(tick + 1, math.floor((robot.now() - t0) / dt + 1e-9) + 1)
    except KeyboardInterrupt:
        summary.interrupted = True  # stop the rollout, keep the summary (openpi's Ctrl+C)
    finally:
        # stop the arm, keep the gripper as it is (opening it could drop what it holds)
        robot.apply(np.zeros(n), gripper)
        if log_file:
            log_file.close()
        summary.wall_s = time.perf_counter() - wall0
    return summary


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--host", default="localhost", help="policy server host (or a ws:// URI)")
    p.add_argument("--port", type=int, default=8000, help="policy server port (openpi's serve_policy.py: 8000)")
    p.add_argument("--prompt", default="put the marker in the cup", help="the language instruction")
    p.add_argument("--steps", type=int, default=600,
                   help=f"rollout length in {DROID_CONTROL_FREQUENCY} Hz steps (openpi's max_timesteps)")
    p.add_argument("--open-loop-horizon", type=int, default=OPEN_LOOP_HORIZON, help="actions executed per chunk")
    p.add_argument("--robot", default=os.path.join(REPO, "data", "robots", "fr3", "fr3.yaml"),
                   help="robot config with a sphere cover")
    p.add_argument("--constraints", default=os.path.join(REPO, "data", "replay", "fr3_tabletop.yaml"),
                   help="constraint set YAML (tangent scene's output, or hand-written)")
    p.add_argument("--config", default=os.path.join(REPO, "data", "filters", "pick_fr3.yaml"),
                   help="filter config (tangent/filter YAML; '' = built-in defaults)")
    p.add_argument("--rate", type=float, default=0.0, help="control rate (Hz); 0 = the filter config's")
    p.add_argument("--interpolate", choices=["zoh", "linear"], default="zoh", help="between a chunk's actions")
    p.add_argument("--action-scale", type=float, default=1.0, help="rad/s per unit of the policy's joint velocity")
    p.add_argument("--q0", default=",".join(f"{v:.17g}" for v in DROID_RESET_Q),
                   help="SimulatedFR3's initial joint positions (rad); the default is DROID's reset pose")
    p.add_argument("--seed", type=int, default=0, help="SimulatedFR3's seed (camera tint, state noise)")
    p.add_argument("--q-noise", type=float, default=0.0, help="SimulatedFR3's joint measurement noise (rad, std)")
    p.add_argument("--connect-timeout", type=float, default=None,
                   help="give up connecting after this (s); default: keep waiting, as openpi does")
    p.add_argument("--unsafe", action="store_true", help="bypass the filter: the policy's velocities go to the robot")
    p.add_argument("--log", metavar="CSV", help="write one row per control step")
    args = p.parse_args(argv)
    if args.steps < 1 or args.open_loop_horizon < 1:
        p.error("--steps and --open-loop-horizon must be >= 1")
    return args


def make_filter(args):
    if tangent is None:
        raise SystemExit(f"import tangent failed ({_TANGENT_IMPORT_ERROR}); set PYTHONPATH=build/python")
    return tangent.Filter(args.robot, args.constraints, config=args.config or "", rate_hz=args.rate)


def make_robot(args, filt) -> SimulatedFR3:
    """The robot of this run: replace with an adapter for yours (see Robot)."""
    q0 = np.array([float(v) for v in args.q0.split(",")], dtype=np.float64)
    why = filt.robot.check(q0)
    if why:
        raise SystemExit(f"--q0: {why}")
    return SimulatedFR3(q0, seed=args.seed, q_noise_rad=args.q_noise)


def run_args(args, out=None) -> RunSummary:
    out = sys.stdout if out is None else out  # looked up per call: pytest's capsys swaps sys.stdout
    filt = make_filter(args)
    robot = make_robot(args, filt)
    with WebsocketClientPolicy(args.host, args.port, connect_timeout_s=args.connect_timeout) as policy:
        print(f"policy server metadata: {policy.get_server_metadata()}", file=out)
        summary = run(policy, robot, filt, prompt=args.prompt, steps=args.steps, unsafe=args.unsafe,
                      open_loop_horizon=args.open_loop_horizon, action_scale=args.action_scale,
                      interpolation=args.interpolate, log=args.log)
    summary.print(out)
    if args.log:
        print(f"wrote {args.log}", file=out)
    return summary


def main(argv=None) -> int:
    run_args(parse_args(argv))
    return 0


if __name__ == "__main__":
    sys.exit(main())

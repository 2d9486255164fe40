#!/usr/bin/env python3
"""A scripted stand-in for openpi's policy server (scripts/serve_policy.py), same protocol.

websockets.serve on asyncio: on connect the server sends its metadata map, then answers every
msgpack_numpy observation with {"actions": (chunk, 8), "server_timing": {...}}, as openpi's
WebsocketPolicyServer does. The actions are scripted, not learned: joint velocities that lower the
FR3's hand steadily from DROID's reset pose into the table (unfiltered a hand sphere crosses the
table's margin after 2.4 s), with a per-row marker on joint 0 so a test can tell which row ran when, and a
gripper column that crosses 0.5 halfway through the chunk.

Each observation is checked (keys, shapes, dtypes) first; a wrong one is answered, as openpi
answers any failure, with the traceback as a text frame, then the connection is closed (1011).

    /usr/bin/python3 tests/python/fake_openpi_server.py --port 0 --chunk 15     # prints the port

In tests: server = FakeOpenpiServer(chunk=10); port = server.start() ... server.stop().
"""

import argparse
import asyncio
import importlib.util
import os
import sys
import threading
import time
import traceback

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLE = os.path.join(ROOT, "examples", "openpi_droid_loop.py")


def _load_example():
    """examples/openpi_droid_loop.py as a module: its msgpack_numpy codec is the one on the wire."""
    name = "openpi_droid_loop"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up while the file executes
    spec.loader.exec_module(module)
    return module


loop = _load_example()

# what openpi's DROID policy inputs read (openpi/policies/droid_policy.py), as the example sends it
EXPECTED = {
    "observation/exterior_image_1_left": ((224, 224, 3), np.uint8),
    "observation/wrist_image_left": ((224, 224, 3), np.uint8),
    "observation/joint_position": ((7,), np.floating),
    "observation/gripper_position": ((1,), np.floating),
}

# rad/s: shoulder (joint 1) forward, elbow (joint 3) and wrist (joint 5) so that the hand goes
# mostly down, at 0.16 m/s from the reset pose (0.04 m/s forward)
LOWER_HAND = np.array([0.0, 0.35, 0.0, -0.1, 0.0, 0.2, 0.0])
MARKER = 0.01  # rad/s on joint 0 per row index: row i of every chunk is told apart by it


def scripted_chunk(chunk: int, index: int) -> np.ndarray:
    """The (chunk, 8) actions of reply number `index` (0-based)."""
    rows = np.arange(chunk)
    actions = np.zeros((chunk, 8))
    actions[:, :7] = LOWER_HAND
    # row marker, alternating in sign from reply to reply so that the base barely turns
    actions[:, 0] = MARKER * (rows + 1) * (1 if index % 2 == 0 else -1)
    actions[:, 7] = np.where(rows >= chunk // 2, 0.8, 0.2)  # binarises to 0 then 1 (at 0.5)
    return actions


def check_observation(obs) -> None:
    """Raise ValueError naming what is wrong with a DROID observation."""
    if not isinstance(obs, dict):
        raise ValueError(f"observation is a {type(obs).__name__}, not a map")
    wanted = set(EXPECTED) | {"prompt"}
    if set(obs) != wanted:
        raise ValueError(f"observation keys: missing {sorted(wanted - set(obs))}, "
                         f"unexpected {sorted(set(obs) - wanted)}")
    for key, (shape, dtype) in EXPECTED.items():
        value = obs[key]
        if not isinstance(value, np.ndarray):
            raise ValueError(f"{key}: a {type(value).__name__}, not an array")
        if value.shape != shape or not np.issubdtype(value.dtype, dtype):
            raise ValueError(f"{key}: {value.dtype}{list(value.shape)}, expected {dtype.__name__}{list(shape)}")
    if not isinstance(obs["prompt"], str) or not obs["prompt"]:
        raise ValueError(f"prompt: {obs['prompt']!r} is not a non-empty str")


class FakeOpenpiServer:
    """Serves scripted_chunk() replies on host:port (0: a free port, see .port after start())."""

    def __init__(self, chunk: int = 10, *, host: str = "127.0.0.1", port: int = 0, dtype=np.float32,
                 metadata=None, fail_at=None):
        if chunk < 1:
            raise ValueError("chunk must be >= 1")
        self.chunk = chunk
        self.host = host
        self.port = port
        self.dtype = np.dtype(dtype)  # openpi replies float32 (JAX) or float64 (numpy policies)
        self.metadata = metadata if metadata is not None else {
            "server": "fake_openpi_server", "action_horizon": chunk, "action_dim": 8}
        self.fail_at = fail_at        # reply number that fails on purpose (a server bug), or None
        self.observations = []        # {key: (shape, dtype str) or the prompt} of every request
        self.replies = []             # the actions sent, in order
        self.connections = 0
        self._loop = None
        self._stop = None
        self._thread = None
        self._ready = threading.Event()
        self._error = None

    # --- the protocol

    async def _handler(self, ws, *_path):  # websockets 10 passes the path too unless told otherwise
        import websockets

        self.connections += 1
        await ws.send(loop.packb(self.metadata))
        while True:
            try:
                message = await ws.recv()
            except websockets.ConnectionClosed:
                return
            try:
                start = time.monotonic()
                if isinstance(message, str):
                    raise ValueError("expected a binary msgpack frame, got text")
                obs = loop.unpackb(message)
                self.observations.append({k: (v.shape, v.dtype.str) if isinstance(v, np.ndarray) else v
                                          for k, v in obs.items()} if isinstance(obs, dict) else obs)
                check_observation(obs)
                index = len(self.replies)
                if index == self.fail_at:
                    raise RuntimeError(f"scripted failure at reply {index}")
                actions = scripted_chunk(self.chunk, index).astype(self.dtype)
                self.replies.append(actions)
                await ws.send(loop.packb({"actions": actions,
                                          "server_timing": {"infer_ms": 1e3 * (time.monotonic() - start)}}))
            except Exception:
                # openpi's server: the traceback as text, then close with an internal error
                await ws.send(traceback.format_exc())
                await ws.close(code=1011, reason="Internal server error. Traceback included in previous frame.")
                return

    async def _serve(self):
        import websockets

        self._stop = asyncio.get_running_loop().create_future()
        async with websockets.serve(self._handler, self.host, self.port, compression=None, max_size=None) as server:
            self.port = server.sockets[0].getsockname()[1]
            self._ready.set()
            await self._stop

    # --- running it

    def serve_forever(self) -> None:
        """Blocking (the script): prints the port once listening."""
        def announce():
            self._ready.wait()
            print(f"fake openpi server (chunk {self.chunk}) on ws://{self.host}:{self.port}", flush=True)
        threading.Thread(target=announce, daemon=True).start()
        asyncio.run(self._serve())

    def start(self, timeout_s: float = 10.0) -> int:
        """In a background thread (tests); returns the port once it listens."""
        def main():
            self._loop = asyncio.new_event_loop()
            try:
                self._loop.run_until_complete(self._serve())
            except BaseException as e:  # a bind failure must reach start(), not die in the thread
                self._error = e
                self._ready.set()
            finally:
                self._loop.close()

        self._thread = threading.Thread(target=main, name="fake-openpi-server", daemon=True)
        self._thread.start()
        if not self._ready.wait(timeout_s):
            raise TimeoutError("the fake openpi server did not start")
        if self._error:
            raise self._error
        return self.port

    def stop(self) -> None:
        if self._thread is None:
            return
        self._loop.call_soon_threadsafe(lambda: self._stop.done() or self._stop.set_result(None))
        self._thread.join(10)
        self._thread = None

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.stop()


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8000, help="0: pick a free port (printed)")
    p.add_argument("--chunk", type=int, default=10, help="actions per reply (pi0-FAST-DROID 10, pi0/pi05 15)")
    p.add_argument("--dtype", choices=["float32", "float64"], default="float32")
    args = p.parse_args(argv)
    try:
        FakeOpenpiServer(args.chunk, host=args.host, port=args.port, dtype=args.dtype).serve_forever()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The robot side of Tangent's robot link (constraints/README.md#the-robot-link), numpy only.

A robot process (or a Python policy loop next to openpi or LeRobot) sends its joint state and the
policy's joint velocity to `tangent live --serve udp://HOST:PORT` and gets the safe velocity and the
filter's status back, one UDP datagram each way:

    link = RobotLink("udp://127.0.0.1:47611", dof=7)
    reply = link.step(q, dq_policy, state_time_s=time.time(), action_time_s=t_action)
    robot.command(reply.dq_safe)          # or stop, when reply is None (timeout): no answer, no motion

Run as a program it is a simulated robot: it holds --q0 (or follows --velocity), integrates the
safe velocity it gets back at --rate, and prints the statuses and the round-trip times.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import socket
import struct
import sys
import time
from typing import Sequence

import numpy as np

PROG = "tangent_robot"
REQUEST_MAGIC = b"TGQ1"
REPLY_MAGIC = b"TGA1"
TOUCHING_CAPACITY = 16
STATUSES = ("ok", "scaled", "infeasible", "invalid", "stale")
STALE_BITS = {1: "action", 2: "state", 4: "perception", 8: "perception incomplete"}

_REQUEST_HEAD = struct.Struct("<4sIQdd")        # magic, dof, sequence, state time, action time
_REPLY_HEAD = struct.Struct("<4sIQBBBBiddd")    # magic, dof, sequence, status, stale bits, touching, 0, k_max_row, k_max, age, time
_TOUCHING = struct.Struct("<iid")               # row, 0, k


class LinkError(Exception):
    pass


@dataclasses.dataclass
class Reply:
    sequence: int
    status: str
    stale_inputs: list[str]
    k_max: float
    k_max_row: int
    perception_age_s: float
    filter_time_s: float
    dq_safe: np.ndarray
    touching: list[tuple[int, float]]


def encode_request(sequence: int, q: np.ndarray, dq_policy: np.ndarray, state_time_s: float, action_time_s: float) -> bytes:
    q = np.asarray(q, dtype="<f8").ravel()
    dq_policy = np.asarray(dq_policy, dtype="<f8").ravel()
    if q.size != dq_policy.size:
        raise ValueError(f"q has {q.size} entries, dq_policy {dq_policy.size}")
    return _REQUEST_HEAD.pack(REQUEST_MAGIC, q.size, sequence, state_time_s, action_time_s) + q.tobytes() + dq_policy.tobytes()


def reply_bytes(dof: int) -> int:
    return _REPLY_HEAD.size + 8 * dof + _TOUCHING.size * TOUCHING_CAPACITY + 4


def decode_reply(data: bytes, dof: int) -> Reply:
    if len(data) != reply_bytes(dof):
        raise LinkError(f"a reply of {len(data)} bytes, expected {reply_bytes(dof)}")
    magic, n, sequence, status, stale, count, _, k_max_row, k_max, age, now = _REPLY_HEAD.unpack_from(data, 0)
    if magic != REPLY_MAGIC or n != dof:
        raise LinkError("not a reply for this robot")
    if status >= len(STATUSES) or count > TOUCHING_CAPACITY:
        raise LinkError("malformed reply")
    at = _REPLY_HEAD.size
    dq = np.frombuffer(data, dtype="<f8", count=dof, offset=at).copy()
    at += 8 * dof
    touching = []
    for i in range(count):
        row, _, k = _TOUCHING.unpack_from(data, at + i * _TOUCHING.size)
        touching.append((row, k))
    return Reply(sequence, STATUSES[status], [name for bit, name in STALE_BITS.items() if stale & bit], k_max, k_max_row,
                 age, now, dq, touching)


def parse_udp(address: str) -> tuple[str, int]:
    if not address.startswith("udp://") or ":" not in address[6:]:
        raise LinkError(f"{address}: expected udp://HOST:PORT")
    host, port = address[6:].rsplit(":", 1)
    return host or "127.0.0.1", int(port)


class RobotLink:
    """One request, one reply. A timeout returns None: the robot must then stop by itself."""

    def __init__(self, address: str, dof: int):
        self.dof = dof
        self.sequence = 0
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.connect(parse_udp(address))

    def step(self, q, dq_policy, state_time_s: float, action_time_s: float, timeout_s: float = 0.1) -> Reply | None:
        self.sequence += 1
        self.sock.send(encode_request(self.sequence, q, dq_policy, state_time_s, action_time_s))
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                return None
            except ConnectionRefusedError:  # nobody listens (yet): ICMP port unreachable
                return None
            reply = decode_reply(data, self.dof)
            if reply.sequence == self.sequence:
                return reply  # older ones are late answers to requests that already timed out

    def close(self) -> None:
        self.sock.close()


def floats(text: str, what: str) -> np.ndarray:
    try:
        values = np.array([float(v) for v in text.split(",")], dtype=float)
    except ValueError:
        raise LinkError(f"{what} '{text}': expected comma-separated numbers") from None
    if not np.all(np.isfinite(values)):
        raise LinkError(f"{what} '{text}': every entry must be finite")
    return values


def run(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="tangent_robot.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--to", required=True, metavar="ADDRESS", help="udp://HOST:PORT of tangent live --serve")
    p.add_argument("--q0", required=True, help="initial joint positions q1,...,qn (rad)")
    p.add_argument("--velocity", help="the policy's joint velocity, constant (rad/s); default: hold still (0)")
    p.add_argument("--rate", type=float, default=500.0, help="requests per second (default 500)")
    p.add_argument("--duration", type=float, default=1.0, help="seconds to run (default 1)")
    p.add_argument("--timeout", type=float, default=0.1, help="seconds to wait for each reply (default 0.1)")
    p.add_argument("--connect-timeout", type=float, default=10.0,
                   help="seconds to keep trying until the filter answers the first time (default 10)")
    args = p.parse_args(argv)
    for name in ("rate", "duration", "timeout", "connect_timeout"):
        if not math.isfinite(getattr(args, name)) or getattr(args, name) <= 0:
            raise LinkError(f"--{name.replace('_', '-')} must be finite and > 0")
    q = floats(args.q0, "--q0")
    dq_policy = floats(args.velocity, "--velocity") if args.velocity else np.zeros_like(q)
    if dq_policy.size != q.size:
        raise LinkError(f"--velocity has {dq_policy.size} entries, --q0 {q.size}")
    link = RobotLink(args.to, q.size)
    # the first answer: the filter may still be starting
    deadline = time.monotonic() + args.connect_timeout
    while link.step(q, np.zeros_like(q), time.time(), time.time(), timeout_s=0.2) is None:
        if time.monotonic() > deadline:
            raise LinkError(f"{args.to}: no answer within {args.connect_timeout} s")
    dt = 1.0 / args.rate
    statuses: dict[str, int] = {}
    round_trips, timeouts = [], 0
    start = time.monotonic()
    tick = start
    while tick - start < args.duration:
        now = time.time()
        sent = time.perf_counter()
        reply = link.step(q, dq_policy, now, now, timeout_s=args.timeout)
        if reply is None:
            timeouts += 1  # a real robot stops here; the simulated one holds still
        else:
            round_trips.append((time.perf_counter() - sent) * 1e6)
            statuses[reply.status] = statuses.get(reply.status, 0) + 1
            q = q + dt * reply.dq_safe
        tick += dt
        time.sleep(max(0.0, tick - time.monotonic()))
    link.close()
    rt = np.sort(np.array(round_trips)) if round_trips else np.zeros(1)
    print(f"{len(round_trips)} replies, {timeouts} timeouts; status " +
          " ".join(f"{k}={v}" for k, v in sorted(statuses.items())) +
          f"; round trip p50 {rt[len(rt) // 2]:.0f} us, p99 {rt[min(len(rt) - 1, len(rt) * 99 // 100)]:.0f} us")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return run(argv)
    except (LinkError, ValueError, OSError) as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1


if __name__ == "__main__":
    sys.exit(main())

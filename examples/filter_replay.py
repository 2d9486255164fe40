#!/usr/bin/env python3
"""`tangent filter replay` in Python: a CSV of policy actions through a PolicyRunner and the filter.

The loop a Python control process runs, written with the bindings, and a check on them: for the
same arguments it writes the same CSV as the C++ command, to the printed digits
(tests/python/test_examples.py compares the two on the bundled replays).

    PYTHONPATH=build/python python3 examples/filter_replay.py --robot data/robots/fr3/fr3.yaml \\
        --constraints data/replay/fr3_tabletop.yaml --config data/filters/pick_fr3.yaml \\
        --q0 0,-0.785,0,-2.356,0,1.571,0.785 --actions data/replay/fr3_into_table.csv -o replay.csv

Rows are the policy's actions; chunk k holds rows k*execute .. k*execute + chunk - 1, issued at row
k*execute's time (default: the row and its successor, one executed: the newest row held, or
interpolated toward the next with --interpolate linear).
"""

import argparse
import csv
import sys

import numpy as np

import tangent


def read_actions(path, dof):
    """(cartesian, t (N,), actions (N, dim)) of an actions CSV: t,a_0..a_{n-1} or t,vx,vy."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    header = [c.strip() for c in rows[0]]
    cartesian = header == ["t", "vx", "vy"]
    if not cartesian and header != ["t"] + [f"a_{j}" for j in range(dof)]:
        raise SystemExit(f"{path}:1: header must be t,a_0..a_{dof - 1} or t,vx,vy")
    table = np.array([[float(c) for c in r] for r in rows[1:]], dtype=np.float64)
    return cartesian, table[:, 0].copy(), np.ascontiguousarray(table[:, 1:])


def replay(args, out=sys.stdout):
    constraints = tangent.ConstraintSet.load(args.constraints)
    filt = tangent.Filter(args.robot, constraints, config=args.config or "", rate_hz=args.rate)
    robot = filt.robot
    n = filt.dof
    q = np.array([float(v) for v in args.q0.split(",")], dtype=np.float64)
    why = robot.check(q)
    if why:
        raise SystemExit(f"--q0: {why}")
    cartesian, t_rows, actions = read_actions(args.actions, n)
    t_policy = t_rows.copy()
    if args.policy_rate > 0:
        t_policy = t_rows[0] + np.arange(len(t_rows)) / args.policy_rate
    dt = filt.dt_s
    if args.policy_rate > 0:
        policy_rate = args.policy_rate
    elif len(t_rows) > 1:
        policy_rate = (len(t_rows) - 1) / (t_policy[-1] - t_policy[0])
    else:
        policy_rate = 1 / dt
    chunk = args.chunk if args.chunk > 0 else 2
    execute = (args.execute if args.execute > 0 else args.chunk) if args.chunk > 0 else 1
    mapping = tangent.CartesianPolicy(robot) if cartesian else None
    runner = tangent.PolicyRunner(filt, policy_rate_hz=policy_rate, chunk_size=chunk, execute=execute,
                                  interpolation=args.interpolate, cartesian=mapping)
    end = t_policy[-1] + (1 / args.policy_rate if args.policy_rate > 0 else dt)

    lines = ["t," + ",".join(f"{p}{j}" for p in ("q_", "a_", "dq_") for j in range(n)) +
             ",k_max,status,scale,saturation_scale,guard_scale,touching,bq_sigma_max,touching_sigma_min"]
    g = "{:.9g}".format  # the CLI writes the CSV at precision 9 and its summary at 6, as ostream does
    next_row, chunks, steps = 0, 0, 0
    max_k, violating = -1e300, 0
    t0 = t_policy[0]
    t = t0
    while t < end - 1e-12:
        while next_row < len(t_rows) and t_policy[next_row] <= t + 1e-12:
            runner.submit(t_policy[next_row], actions[next_row:next_row + chunk])
            chunks += 1
            next_row += execute
        dq, step = runner.step(q, t, t)
        a = runner.joint_action
        s = step.filter
        status, scale, sat, guard = s.status.name, s.scale, s.saturation_scale, s.guard_scale
        if args.unsafe:
            dq = a.copy()
            status, scale, sat, guard = "ok", 1.0, 1.0, 1.0
        k_max = filt.evaluate(q)[0].max()
        max_k = max(max_k, k_max)
        violating += k_max > 0
        lines.append(",".join([g(t)] + [g(v) for v in q] + [g(v) for v in a] + [g(v) for v in dq] +
                              [g(k_max), status, g(scale), g(sat), g(guard), str(s.touching), g(s.bq_sigma_max),
                               g(s.touching_sigma_min)]))
        q = q + dt * dq
        steps += 1
        t = t0 + steps * dt
    with open(args.output, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{'unfiltered' if args.unsafe else 'filtered'} replay of {args.actions} at {1 / dt:.6g} Hz", file=out)
    print(f"steps: {steps}\nmax k: {max_k:.6g}\nviolating steps (k > 0): {violating}\nwrote {args.output}", file=out)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", required=True, help="robot config with a sphere cover")
    p.add_argument("--constraints", required=True, help="constraint set YAML")
    p.add_argument("--config", default="", help="filter config (tangent/filter YAML); default: built-in")
    p.add_argument("--q0", required=True, help='initial joint positions "q1,...,qn"')
    p.add_argument("--actions", required=True, help="CSV: t,a_0..a_{n-1} (rad/s) or t,vx,vy (m/s)")
    p.add_argument("--rate", type=float, default=0.0, help="control rate (Hz); default: the config's")
    p.add_argument("--policy-rate", type=float, default=0.0, help="space the CSV rows at this rate instead of their t")
    p.add_argument("--chunk", type=int, default=0, help="actions per policy chunk")
    p.add_argument("--execute", type=int, default=0, help="actions of each chunk executed before the next")
    p.add_argument("--interpolate", choices=["zoh", "linear"], default="zoh")
    p.add_argument("--unsafe", action="store_true", help="run the same actions without the filter")
    p.add_argument("-o", "--output", required=True, help="output CSV")
    return replay(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())

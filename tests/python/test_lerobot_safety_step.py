"""examples/lerobot_safety_step.py: the filter as a LeRobot robot-action step, on a fake robot.

The fake robot is a kinematic FR3 (the joints follow the command exactly, integrated at the control
rate) behind LeRobot-style dicts: observations {"fr3_joint1.pos": ..., "gripper.pos": ...}, actions
{"fr3_joint1.vel" or ".pos": ..., "gripper.pos": ...}. The scripted policy pushes the hand straight
down at 0.25 m/s from above the table of data/replay/fr3_tabletop.yaml; unfiltered it goes through
the table, through the step it must stop on it. LeRobot itself is not needed.

Run: TANGENT_PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_lerobot_safety_step.py
"""
import json
import math
import os
import sys
import time

import numpy as np
import pytest

import tangent
from conftest import FR3, FR3_FILTER, FR3_Q0, FR3_TABLETOP, REPO

sys.path.insert(0, os.path.join(REPO, "examples"))
import lerobot_safety_step as ls  # noqa: E402

# the rows that hold the gripper above the table: the hand's and, since #13, the fingers'
HAND_ON_TABLE = ("plane table: fr3_hand", "plane table: fr3_leftfinger", "plane table: fr3_rightfinger")

JOINTS = [f"fr3_joint{i}" for i in range(1, 8)]
STEPS = 180  # 3 s at the filter's 60 Hz: the unfiltered hand is ~0.26 m below the table by then
# The filter keeps k <= 0 up to rounding (the bundled fr3_into_table replay peaks at k = -1.2e-5):
# allow float noise, nothing that a real violation (millimetres) could hide in.
SAFE_K = 1e-6


def make_step(mode="velocity", **overrides):
    fields = dict(robot=FR3, constraints=FR3_TABLETOP, filter_config=FR3_FILTER, action_mode=mode, clock="none")
    fields.update(overrides)
    return ls.TangentSafetyStep(ls.TangentSafetyConfig(**fields))


def observation_of(q, gripper=0.0):
    obs = {f"{j}.pos": float(v) for j, v in zip(JOINTS, q)}
    obs["gripper.pos"] = gripper
    return obs


def action_of(values, mode, gripper):
    suffix = ".vel" if mode == "velocity" else ".pos"
    action = {f"{j}{suffix}": float(v) for j, v in zip(JOINTS, values)}
    action["gripper.pos"] = gripper
    return action


def joints_of(action, mode):
    suffix = ".vel" if mode == "velocity" else ".pos"
    return np.array([action[f"{j}{suffix}"] for j in JOINTS])


class KinematicFR3:
    """The robot: q follows the command exactly (velocity integrated over dt, or the target reached)."""

    def __init__(self, mode, dt):
        self.mode, self.dt = mode, dt
        self.q = np.array(FR3_Q0)
        self.gripper = 0.0

    def get_observation(self):
        return observation_of(self.q, self.gripper)

    def send_action(self, action):
        cmd = joints_of(action, self.mode)
        self.q = self.q + self.dt * cmd if self.mode == "velocity" else cmd
        self.gripper = action["gripper.pos"]


class DownPolicy:
    """Scripted policy: the hand straight down at 0.25 m/s (x, y held) and a closing gripper.

    Velocity mode: the joint velocity; position mode: the target one control period ahead of the
    observed q, as a position-target policy at the control rate sends it."""

    def __init__(self, mode, dt):
        self.mode, self.dt, self.t = mode, dt, 0
        self.cartesian = tangent.CartesianPolicy(tangent.RobotModel(FR3), axes=[True, True, True])

    def __call__(self, obs):
        q = np.array([obs[f"{j}.pos"] for j in JOINTS])
        dq = self.cartesian.map(q, [0.0, 0.0, -0.25])
        self.t += 1
        gripper = 80.0 - 0.25 * self.t  # a value of its own each step: pass-through is checked exactly
        return action_of(dq if self.mode == "velocity" else q + self.dt * dq, self.mode, gripper)


def run(mode, step=None):
    """The policy on the robot for STEPS ticks, through `step` if given.

    Returns (worst k over the run, its row's name, the sent actions, the policy's actions), k from a
    filter of its own (evaluate() of the step's would work too; this one shares nothing with it)."""
    probe = tangent.Filter(FR3, FR3_TABLETOP, config=FR3_FILTER)
    robot, policy = KinematicFR3(mode, probe.dt_s), DownPolicy(mode, probe.dt_s)
    worst, worst_row, sent, asked = -math.inf, -1, [], []
    for _ in range(STEPS):
        obs = robot.get_observation()
        action = policy(obs)
        asked.append(dict(action))
        safe = step(action, obs) if step else action
        sent.append(safe)
        robot.send_action(safe)
        k = probe.evaluate(robot.q)[0]
        if k.max() > worst:
            worst, worst_row = k.max(), int(k.argmax())
    return worst, probe.describe(worst_row), sent, asked


@pytest.fixture(scope="module")
def runs():
    """Each mode unfiltered and filtered, once for the tests that read them."""
    out = {}
    for mode in ls.ACTION_MODES:
        out[mode, "unsafe"] = run(mode)
        step = make_step(mode)
        out[mode, "safe"] = run(mode, step) + (step,)
    return out


# ---- safety on the fake robot

@pytest.mark.parametrize("mode", ls.ACTION_MODES)
def test_unfiltered_policy_drives_the_hand_into_the_table(runs, mode):
    worst, row, _, _ = runs[mode, "unsafe"]
    print(f"{mode} unsafe: worst k {worst:.6g} ({row})")
    assert worst > 0.1, "the scenario must violate by far, else the filtered run proves nothing"
    assert row.startswith(HAND_ON_TABLE), row


@pytest.mark.parametrize("mode", ls.ACTION_MODES)
def test_through_the_step_the_hand_stops_on_the_table(runs, mode):
    worst, row, sent, _, step = runs[mode, "safe"]
    print(f"{mode} safe: worst k {worst:.6g} ({row})")
    assert worst <= SAFE_K
    # and not by stopping everything early: the hand came down to the table, where the filter held it
    assert worst > -5e-3 and row.startswith(HAND_ON_TABLE), (worst, row)
    assert step.last_status is not None and step.last_status.touching > 0


@pytest.mark.parametrize("mode", ls.ACTION_MODES)
def test_other_keys_pass_through_unchanged(runs, mode):
    _, _, sent, asked, _ = runs[mode, "safe"]
    for safe, action in zip(sent, asked):
        assert safe.keys() == action.keys()
        assert safe["gripper.pos"] == action["gripper.pos"]
    # the joint entries, though, were changed once the table was reached
    assert max(np.abs(joints_of(s, mode) - joints_of(a, mode)).max() for s, a in zip(sent, asked)) > 1e-3


def test_position_mode_is_velocity_mode_over_one_period():
    # a target dq * dt ahead of q comes back as q + dq_safe * dt with the velocity mode's dq_safe
    q = np.array(FR3_Q0)
    dq = np.array([0.3, 0.4, -0.2, 0.5, 0.1, -0.3, 0.2])
    vel, pos = make_step("velocity"), make_step("position")
    dq_safe = joints_of(vel(action_of(dq, "velocity", 1.0), observation_of(q)), "velocity")
    target = joints_of(pos(action_of(q + pos.filter.dt_s * dq, "position", 1.0), observation_of(q)), "position")
    np.testing.assert_allclose((target - q) / pos.filter.dt_s, dq_safe, rtol=0, atol=1e-9)


@pytest.mark.parametrize("mode", ls.ACTION_MODES)
def test_a_safe_action_far_from_the_constraints_keeps_its_meaning(mode):
    # at q0 every row is >= 10 cm (or 0.1 rad) away: the pick_fr3 preset passes the action within 1%
    step = make_step(mode)
    q = np.array(FR3_Q0)
    dq = np.array([0.2, -0.1, 0.15, 0.1, -0.2, 0.1, 0.3])
    dt = step.filter.dt_s
    policy = dq if mode == "velocity" else q + dt * dq
    out = joints_of(step(action_of(policy, mode, 5.0), observation_of(q)), mode)
    dq_out = out if mode == "velocity" else (out - q) / dt
    assert step.last_status.status == tangent.FilterStatus.ok
    assert np.linalg.norm(dq_out - dq) <= 0.01 * np.linalg.norm(dq)


def test_a_far_position_target_is_rate_limited():
    # a jump no velocity limit allows in one period: shortened to the limits, toward the target
    step = make_step("position")
    q = np.array(FR3_Q0)
    target = q + np.array([0.5, 0, 0, 0, 0, 0, 0.5])
    out = joints_of(step(action_of(target, "position", 0.0), observation_of(q)), "position")
    assert step.last_status.status == tangent.FilterStatus.scaled
    moved = (out - q) / step.filter.dt_s
    assert np.all(np.abs(moved) <= step.filter.v_max * (1 + 1e-9))
    assert moved[0] > 1 and moved[6] > 1


# ---- refusals

@pytest.mark.parametrize("mode", ls.ACTION_MODES)
def test_missing_joint_keys_are_refused_by_name(mode):
    step = make_step(mode)
    suffix = ".vel" if mode == "velocity" else ".pos"
    action, obs = action_of(FR3_Q0 if mode == "position" else np.zeros(7), mode, 0.0), observation_of(FR3_Q0)
    del action[f"fr3_joint3{suffix}"]
    with pytest.raises(ValueError, match=f"action has no key 'fr3_joint3{suffix}'"):
        step(action, obs)
    action = action_of(FR3_Q0 if mode == "position" else np.zeros(7), mode, 0.0)
    del obs["fr3_joint5.pos"]
    with pytest.raises(ValueError, match="observation has no key 'fr3_joint5.pos'"):
        step(action, obs)


@pytest.mark.parametrize("where", ["action", "observation"])
def test_nan_is_refused_by_name_and_the_filter_told(where):
    step = make_step("velocity")
    action, obs = action_of(np.full(7, 0.1), "velocity", 0.0), observation_of(FR3_Q0)
    if where == "action":
        action["fr3_joint6.vel"] = float("nan")
        key = "fr3_joint6.vel"
    else:
        obs["fr3_joint2.pos"] = float("nan")
        key = "fr3_joint2.pos"
    with pytest.raises(ValueError, match=rf"{where}\['{key}'\] is nan"):
        step(action, obs)
    assert step.last_status.status == tangent.FilterStatus.invalid


def test_bad_configs_are_refused():
    with pytest.raises(ValueError, match="action_mode"):
        ls.TangentSafetyConfig(robot=FR3, constraints=FR3_TABLETOP, action_mode="torque")
    with pytest.raises(ValueError, match="clock"):
        ls.TangentSafetyConfig(robot=FR3, constraints=FR3_TABLETOP, clock="gps")
    with pytest.raises(ValueError, match="'elbow' is not a joint"):
        make_step(joints={"elbow": "elbow"})
    with pytest.raises(ValueError, match="no motor is mapped to filter joint 'fr3_joint7'"):
        make_step(joints={f"joint_{i}": f"fr3_joint{i}" for i in range(1, 7)})


# ---- configuration and LeRobot's interface

def lerobot_named_config():
    # an arm whose LeRobot motors are joint_1..7, reporting degrees, in position mode at 30 Hz
    return dict(robot=FR3, constraints=FR3_TABLETOP, filter_config=FR3_FILTER, rate_hz=30.0, action_mode="position",
                joints={f"joint_{i}": f"fr3_joint{i}" for i in range(1, 8)}, units="deg", clock="none")


def test_get_config_round_trips_through_json():
    step = ls.TangentSafetyStep(ls.TangentSafetyConfig(**lerobot_named_config()))
    config = json.loads(json.dumps(step.get_config()))  # as a saved pipeline holds it
    assert ls.TangentSafetyConfig(**config) == step.config
    again = ls.TangentSafetyStep(**config)  # as LeRobot rebuilds a saved step
    assert again.config == step.config and again.filter.rate_hz == pytest.approx(30)
    assert step.state_dict() == {} and again.load_state_dict({}) is None
    features = {"action": {"joint_1.pos": object()}}
    assert step.transform_features(features) is features


def test_motor_names_and_degrees_map_to_the_filter_joints():
    # the same motion under LeRobot's names in degrees gives the radian result, converted
    named = ls.TangentSafetyStep(ls.TangentSafetyConfig(**lerobot_named_config()))
    plain = make_step("position", rate_hz=30.0)
    q = np.array(FR3_Q0)
    target = q + np.array([0.01, 0.02, -0.01, 0.02, 0.0, -0.01, 0.03])
    deg = 180 / math.pi
    out = named({f"joint_{i + 1}.pos": v * deg for i, v in enumerate(target)} | {"gripper.pos": 7.0},
                {f"joint_{i + 1}.pos": v * deg for i, v in enumerate(q)})
    expected = joints_of(plain(action_of(target, "position", 7.0), observation_of(q)), "position")
    np.testing.assert_allclose([out[f"joint_{i}.pos"] for i in range(1, 8)], expected * deg, rtol=0, atol=1e-9)
    assert out["gripper.pos"] == 7.0


def test_the_transition_form_gives_the_same_action():
    q = np.array(FR3_Q0)
    action, obs = action_of(np.array([0.5, 0.3, 0, -0.4, 0, 0.4, 0]), "velocity", 12.0), observation_of(q)
    direct = make_step()(action, obs)
    transition = {ls.TransitionKey.OBSERVATION: obs, ls.TransitionKey.ACTION: action, "reward": 1.5, "done": False}
    before = json.dumps(transition, sort_keys=True)
    out = make_step()(transition)
    assert out[ls.TransitionKey.ACTION] == direct
    assert out["reward"] == 1.5 and out["done"] is False and out[ls.TransitionKey.OBSERVATION] is obs
    assert json.dumps(transition, sort_keys=True) == before  # the caller's transition untouched
    with pytest.raises(ValueError, match="needs the robot observation"):
        make_step()({ls.TransitionKey.ACTION: action})
    with pytest.raises(ValueError, match="call step"):
        make_step()(action)  # an action without its observation


def test_registered_with_lerobot_only_when_it_is_there():
    if ls.HAVE_LEROBOT:
        assert ls.ProcessorStepRegistry.get(ls.REGISTRY_NAME) is ls.TangentSafetyStep
    else:
        assert ls.ProcessorStepRegistry is None and ls.TangentSafetyStep.__bases__ == (object,)
        assert (ls.TransitionKey.ACTION, ls.TransitionKey.OBSERVATION) == ("action", "observation")


def test_an_old_observation_brakes_and_reset_forgets_the_motion():
    # clock "monotonic" with the observation's own time stamp: one older than the filter's
    # stale_after brakes from the last velocity; after reset() there is no motion to brake from
    step = make_step("velocity", clock="monotonic", state_time_key="timestamp")
    q = np.array(FR3_Q0)
    dq = np.array([0.5, 0, 0, 0, 0, 0, 0.5])
    fresh = step(action_of(dq, "velocity", 0.0), observation_of(q) | {"timestamp": time.monotonic()})
    assert step.last_status.status == tangent.FilterStatus.ok
    old = observation_of(q) | {"timestamp": time.monotonic() - 10 * step.filter.stale_after_s}
    braking = joints_of(step(action_of(dq, "velocity", 0.0), old), "velocity")
    assert step.last_status.status == tangent.FilterStatus.stale and "state" in step.last_status.stale_reasons
    assert 0 < braking[0] < joints_of(fresh, "velocity")[0]
    step.reset()
    assert step.last_status is None
    stopped = joints_of(step(action_of(dq, "velocity", 0.0), old), "velocity")
    np.testing.assert_array_equal(stopped, np.zeros(7))

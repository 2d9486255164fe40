"""Tangent as a LeRobot robot-action processor step: the safe action for the policy's action.

``TangentSafetyStep`` is shaped like LeRobot's ``RobotActionProcessorStep`` steps: it takes the
robot action (a dict such as ``{"shoulder_pan.pos": 12.5, ..., "gripper.pos": 40.0}``) and the robot
observation it was computed for, runs the joints through the ATACOM filter, and returns the same
dict with the joint entries replaced by the safe command. Every other key (the gripper, a base, ...)
passes through untouched. Its settings are one dataclass, ``TangentSafetyConfig``.

It works without LeRobot installed (call it as ``step(action, observation)``). When ``lerobot`` is
importable it also subclasses ``RobotActionProcessorStep`` and registers itself as
``"tangent_safety"`` with ``ProcessorStepRegistry``, so it can sit in a pipeline and be saved and
loaded with it. Put it in the robot-action pipeline, *after* the policy and after any step that
turns the policy's output into joint commands (inverse kinematics, unit conversion): it must see
what is sent to the motors. The observation it needs is the raw robot observation
(``robot.get_observation()``, keys ``"<motor>.pos"``), which LeRobot's robot-action pipeline
carries in the transition next to the action::

    from lerobot.processor import make_default_robot_action_processor
    from lerobot_safety_step import TangentSafetyConfig, TangentSafetyStep

    safety = TangentSafetyStep(TangentSafetyConfig(
        robot="data/robots/fr3/fr3.yaml", constraints="scene_constraints.yaml",
        filter_config="data/filters/pick_fr3.yaml", rate_hz=30,          # the loop's fps
        action_mode="position",                                            # SO-100/Koch/Franka targets
        joints={"joint_1": "fr3_joint1", ..., "joint_7": "fr3_joint7"}))  # LeRobot motor -> filter joint
    robot_action_processor = make_default_robot_action_processor()
    robot_action_processor.steps = [*robot_action_processor.steps, safety]

    # in the control loop (lerobot-record's, or your own):
    obs = robot.get_observation()
    action = ...                                  # the policy's action, post-processed to a RobotAction
    robot.send_action(robot_action_processor((action, obs)))
    print(safety.last_status)                     # the FilterStep: status, k_max, touching rows

(or build ``RobotProcessorPipeline(steps=[..., safety], to_transition=robot_action_observation_to_transition,
to_output=transition_to_robot_action)`` yourself). ``safety.reset()`` at the start of an episode.

Action modes:

* ``"velocity"``: the action's joint entries (``"<motor>.vel"``) are joint velocities; they go to the
  filter as they are and the safe velocities come back.
* ``"position"``: the entries (``"<motor>.pos"``) are position targets, as LeRobot's arms take them. The
  step turns a target into the velocity that reaches it in one control period,
  ``(target - q_measured) / dt``, filters that, and returns ``q_measured + dq_safe * dt``. A target
  more than one period of the velocity limits away is therefore also shortened (status ``scaled``),
  and the returned target is always one period ahead of the measurement: a position loop that
  tracks slower than that moves the arm slower than the filter allowed, never faster.

Units: the filter works in radians; ``units="deg"`` converts LeRobot arms that report degrees
(``use_degrees=True``). Motors calibrated to LeRobot's -100..100 range need a conversion step to
radians before this one.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import tangent

try:  # LeRobot is optional: without it the step is a plain callable with the same interface
    from lerobot.processor import ProcessorStepRegistry, RobotActionProcessorStep, TransitionKey

    HAVE_LEROBOT = True
except ImportError:
    HAVE_LEROBOT = False
    ProcessorStepRegistry = None
    RobotActionProcessorStep = object

    class TransitionKey:  # noqa: D101 - LeRobot's TransitionKey is a StrEnum: the same strings
        OBSERVATION = "observation"
        ACTION = "action"


REGISTRY_NAME = "tangent_safety"
ACTION_MODES = ("velocity", "position")
CLOCKS = ("monotonic", "time", "none")
UNITS = {"rad": 1.0, "deg": math.pi / 180}


@dataclass
class TangentSafetyConfig:
    """Everything a TangentSafetyStep is built from; plain JSON types, so that LeRobot can save it."""

    robot: str                     # robot config (tangent/robot YAML naming its sphere cover)
    constraints: str               # constraint set (tangent/constraints YAML, e.g. from `tangent scene`)
    filter_config: str = ""        # filter config (tangent/filter YAML); "": the built-in defaults
    rate_hz: float = 0.0           # the rate the step is called at (LeRobot's fps); 0: the filter config's
    action_mode: str = "velocity"  # "velocity" (rad/s) or "position" (targets, rad)
    # LeRobot motor name -> filter joint name, covering every filter joint; {}: the motors are
    # named as the filter's joints (action key "fr3_joint1.vel" for joint fr3_joint1)
    joints: dict[str, str] = field(default_factory=dict)
    action_suffix: str = ""        # the action's key is motor + suffix; "": ".vel" or ".pos" by action_mode
    observation_suffix: str = ".pos"  # the measured joint position's key is motor + suffix
    units: str = "rad"             # "rad" or "deg": the unit of the action and observation joint entries
    # the clock of the filter's staleness check: "monotonic" (time.monotonic), "time" (Unix time) or
    # "none" (no times: every input counts as fresh; for simulation and offline replay)
    clock: str = "monotonic"
    # an observation key holding the time q was measured, on `clock`: an observation older than the
    # filter's stale_after makes it brake. "": the observation counts as measured now.
    state_time_key: str = ""

    def __post_init__(self):
        # refuse a bad config when it is made, not at the first step on the robot
        if self.action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode: 'velocity' or 'position', not {self.action_mode!r}")
        if self.clock not in CLOCKS:
            raise ValueError(f"clock: one of {', '.join(CLOCKS)}, not {self.clock!r}")
        if self.units not in UNITS:
            raise ValueError(f"units: 'rad' or 'deg', not {self.units!r}")
        if not (isinstance(self.rate_hz, (int, float)) and math.isfinite(self.rate_hz) and self.rate_hz >= 0):
            raise ValueError(f"rate_hz: must be finite and >= 0 (0: the filter config's), not {self.rate_hz!r}")
        if self.state_time_key and self.clock == "none":
            raise ValueError("state_time_key: needs a clock ('monotonic' or 'time') to compare the time with")
        targets = list(self.joints.values())
        duplicates = sorted({j for j in targets if targets.count(j) > 1})
        if duplicates:
            raise ValueError(f"joints: filter joint {duplicates[0]!r} is mapped from more than one motor")

    @property
    def joint_suffix(self) -> str:
        """The suffix of the action's joint keys."""
        return self.action_suffix or (".vel" if self.action_mode == "velocity" else ".pos")


class TangentSafetyStep(RobotActionProcessorStep):
    """The ATACOM filter as a robot-action processor step.

    ``step(action, observation)`` returns the safe action (a new dict: the same keys, the joint entries
    filtered, the rest untouched); ``step(transition)`` does the same on a LeRobot EnvTransition and
    returns the new transition. ``last_status`` holds the last FilterStep.

    Not a dataclass, unlike most LeRobot steps: its settings are the TangentSafetyConfig dataclass,
    and the constructor takes either that or its fields as keywords, because LeRobot rebuilds a
    saved step as ``step_class(**step.get_config())``.
    """

    def __init__(self, config: TangentSafetyConfig | None = None, **fields: Any):
        if config is None:
            config = TangentSafetyConfig(**fields)
        elif fields:
            raise TypeError("pass a TangentSafetyConfig or its fields, not both")
        self.config = config
        self._filter = self._make_filter()
        self._scale = UNITS[config.units]
        self.last_status: tangent.FilterStep | None = None
        self._current_transition = None  # LeRobot's ProcessorStep.transition reads it

        joint_names = self._filter.robot.joint_names
        motors = config.joints or {j: j for j in joint_names}
        unknown = sorted(set(motors.values()) - set(joint_names))
        if unknown:
            raise ValueError(f"joints: {unknown[0]!r} is not a joint of the filter's robot ({', '.join(joint_names)})")
        motor_of = {joint: motor for motor, joint in motors.items()}
        missing = [j for j in joint_names if j not in motor_of]
        if missing:
            raise ValueError(f"joints: no motor is mapped to filter joint {missing[0]!r}")
        # the keys in the filter's joint order: the order of q and dq
        self.joint_names = list(joint_names)
        self.action_keys = [motor_of[j] + config.joint_suffix for j in joint_names]
        self.observation_keys = [motor_of[j] + config.observation_suffix for j in joint_names]

    def _make_filter(self) -> tangent.Filter:
        c = self.config
        return tangent.Filter(c.robot, c.constraints, config=c.filter_config, rate_hz=c.rate_hz)

    @property
    def filter(self) -> tangent.Filter:
        """The filter (describe(row), row_names, dt_s, v_max ...)."""
        return self._filter

    # ---- the calls

    def __call__(self, action_or_transition, observation=None):
        """``(action, observation) -> safe action``, or ``transition -> transition`` (LeRobot's form)."""
        if observation is not None:
            return self._safe_action(action_or_transition, observation)
        transition = action_or_transition
        if not isinstance(transition, Mapping) or TransitionKey.ACTION not in transition:
            raise ValueError("call step(action, observation), or step(transition) with a transition holding "
                             f"'{TransitionKey.ACTION}' and '{TransitionKey.OBSERVATION}'")
        action = transition[TransitionKey.ACTION]
        if not isinstance(action, Mapping):
            raise ValueError(f"the transition's action must be a RobotAction (a dict), not {type(action).__name__}")
        # as RobotActionProcessorStep.__call__ does: keep the transition for action(), leave the
        # caller's untouched and return a new one
        self._current_transition = dict(transition)
        new_transition = dict(transition)
        new_transition[TransitionKey.ACTION] = self.action(action)
        return new_transition

    def action(self, action: dict[str, Any]) -> dict[str, Any]:
        """RobotActionProcessorStep's hook: the action of the transition being processed."""
        transition = self._current_transition
        observation = None if transition is None else transition.get(TransitionKey.OBSERVATION)
        if observation is None:
            raise ValueError("TangentSafetyStep needs the robot observation (the measured joint positions) in the "
                             f"transition's '{TransitionKey.OBSERVATION}'")
        return self._safe_action(action, observation)

    def _safe_action(self, action: Mapping[str, Any], observation: Mapping[str, Any]) -> dict[str, Any]:
        q = self._joint_vector(observation, self.observation_keys, "observation")
        a = self._joint_vector(action, self.action_keys, "action")
        times = self._times(observation)
        dt = self._filter.dt_s
        dq_policy = (a - q) / dt if self.config.action_mode == "position" else a
        dq_safe, status = self._filter.step(q, dq_policy, **times)
        self.last_status = status
        command = q + dq_safe * dt if self.config.action_mode == "position" else dq_safe
        out = dict(action)  # every other key (gripper, ...) as it came
        for key, value in zip(self.action_keys, command / self._scale):
            out[key] = float(value)
        return out

    def _joint_vector(self, values: Mapping[str, Any], keys: list[str], what: str) -> np.ndarray:
        """The joint entries of an action or observation dict in the filter's units (rad, rad/s)."""
        out = np.empty(len(keys))
        for i, key in enumerate(keys):
            problem = None
            if key not in values:
                problem = f"{what} has no key {key!r} (filter joint {self.joint_names[i]})"
            else:
                try:
                    out[i] = float(values[key])
                except (TypeError, ValueError):
                    problem = f"{what}[{key!r}] is not a number: {values[key]!r}"
                else:
                    if not math.isfinite(out[i]):
                        problem = f"{what}[{key!r}] is {out[i]} (NaN/Inf)"
            if problem:
                self._refuse(problem)
        return out * self._scale

    def _times(self, observation: Mapping[str, Any]) -> dict[str, float]:
        if self.config.clock == "none":
            return {}
        now = time.monotonic() if self.config.clock == "monotonic" else time.time()
        # the action was just computed for this observation: it is as fresh as the call
        times = {"now": now, "action_time": now, "state_time": now}
        key = self.config.state_time_key
        if key:
            if key not in observation:
                self._refuse(f"observation has no key {key!r} (state_time_key)")
            try:
                stamp = float(observation[key])
            except (TypeError, ValueError):
                self._refuse(f"observation[{key!r}] is not a time: {observation[key]!r}")
            if not math.isfinite(stamp):
                self._refuse(f"observation[{key!r}] is {stamp} (NaN/Inf)")
            times["state_time"] = stamp
        return times

    def _refuse(self, problem: str):
        # tell the filter, as the C++ loop does for invalid input (zero velocity, the brake ramp
        # restarts): a caller that catches the error and carries on does not resume from the
        # velocity of the last good step
        _, self.last_status = self._filter.reject()
        raise ValueError(f"TangentSafetyStep: {problem}")

    # ---- the rest of LeRobot's ProcessorStep interface

    def get_config(self) -> dict[str, Any]:
        """The config as JSON types; ``TangentSafetyStep(**get_config())`` rebuilds the step."""
        return dataclasses.asdict(self.config)

    def state_dict(self) -> dict[str, Any]:
        # nothing learned: the filter's state (last velocity, brake ramp) belongs to the run, and
        # restoring it from a checkpoint would resume another run's motion
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        if state:
            raise ValueError(f"TangentSafetyStep has no state to load (got {', '.join(sorted(state))})")

    def reset(self) -> None:
        """A new episode: a fresh filter (the bindings have no reset, so it is rebuilt from its files)."""
        self._filter = self._make_filter()
        self.last_status = None
        self._current_transition = None

    def transform_features(self, features):
        # the same keys, shapes and units come out as go in: only the values change
        return features

    def __repr__(self):
        c = self.config
        return f"<TangentSafetyStep {c.action_mode} {self._filter!r}>"


if HAVE_LEROBOT and REGISTRY_NAME not in ProcessorStepRegistry.list():
    # (the check: this file imported a second time under another module name must not fail)
    ProcessorStepRegistry.register(REGISTRY_NAME)(TangentSafetyStep)

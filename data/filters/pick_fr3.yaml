# The seed paper's pick-and-place preset (FR3 with a π0 policy): 60 Hz, exp slack, β = 10,
# τ = 1e-3, drift clipping. v_s = 30 keeps the action within 1% at 10 cm from every boundary;
# the discrete-time guard keeps it safe at 60 Hz (README, "The filter").
# The fingers count: with the gripper pointing down their tips reach 4.3 cm below the hand's
# spheres, so they are scene links too. Against the table they keep 5 mm (a grasp of a small
# fruit needs them close to it), against every box the constraint set's full margin
# (tools/eval/README.md#the-fingers: the pick tasks with and without these rows).
format: tangent/filter
version: 1
rate_hz: 60
slack: exp
beta: 10
tau: 1.0e-3
slack_velocity: 30
drift_clipping: true
guard: {gamma: 0.5, curvature: 2.0}
stale_after: 0.1
velocity_scale: 1.0
deceleration: 10
joint_margin: 0.05
self_collision:
  margin: 0.01
  pairs: [[fr3_link1, fr3_link5], [fr3_link1, fr3_link6], [fr3_link1, fr3_link7], [fr3_link1, fr3_hand],
          [fr3_link2, fr3_link5], [fr3_link2, fr3_link6], [fr3_link2, fr3_link7], [fr3_link2, fr3_hand],
          [fr3_link3, fr3_hand]]
scene_links: [fr3_link2, fr3_link3, fr3_link4, fr3_link5, fr3_link6, fr3_link7, fr3_hand, fr3_leftfinger,
              fr3_rightfinger]
plane_margins:
  - {link: fr3_leftfinger, margin: 0.005}
  - {link: fr3_rightfinger, margin: 0.005}

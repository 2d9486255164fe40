# data/filters/pick_fr3.yaml without the finger rows (the robot config's scene_links, the hand
# and arm only): the comparison of tools/eval/README.md#the-fingers. The seed paper's pick-and-place preset (FR3 with a π0 policy): 60 Hz, exp slack, β = 10,
# τ = 1e-3, drift clipping. v_s = 30 keeps the action within 1% at 10 cm from every boundary;
# the discrete-time guard keeps it safe at 60 Hz (README, "The filter").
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

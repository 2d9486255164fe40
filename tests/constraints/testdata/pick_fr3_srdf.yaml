# The pick preset with its self-collision pairs derived from the real FR3 SRDF beside the checkout
# (every non-adjacent pair of links with spheres that fr3.srdf does not disable): cli.replay_fr3_srdf.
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
  srdf: ../../../../shared/robots/fr3/resources/fr3/fr3.srdf

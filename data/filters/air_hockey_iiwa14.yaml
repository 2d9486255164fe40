# The seed paper's air hockey preset (iiwa14 with an Octo policy): 50 Hz, exp slack, β = 2,
# τ = 1e-6, drift clipping, and the air hockey rows: end-effector height two-sided, x_low, y
# bounds, wrist and elbow height (bounds for a table top at z = 0.15 m in the base frame).
# v_s = 1000 because β = 2 is flat: a(μ) = v_s (e^(2μ) - 1) must reach ~40 at 10% of the 0.2 m
# height band (2 cm) for the action to keep its meaning there; the guard keeps it safe at 50 Hz.
format: tangent/filter
version: 1
rate_hz: 50
slack: exp
beta: 2
tau: 1.0e-6
slack_velocity: 1000
drift_clipping: true
guard: {gamma: 0.5, curvature: 2.0}
stale_after: 0.1
velocity_scale: 1.0
deceleration: 10
joint_margin: 0.05
scene_links: [iiwa_link_7]
link_points:
  - {name: ee z_low, link: iiwa_link_ee, point: [0, 0, 0], axis: z, min: 0.15}
  - {name: ee z_high, link: iiwa_link_ee, point: [0, 0, 0], axis: z, max: 0.35}
  - {name: ee x_low, link: iiwa_link_ee, point: [0, 0, 0], axis: x, min: 0.35}
  - {name: ee y_low, link: iiwa_link_ee, point: [0, 0, 0], axis: y, min: -0.45}
  - {name: ee y_high, link: iiwa_link_ee, point: [0, 0, 0], axis: y, max: 0.45}
  - {name: wrist z_low, link: iiwa_link_6, point: [0, 0, 0], axis: z, min: 0.25}
  - {name: elbow z_low, link: iiwa_link_4, point: [0, 0, 0], axis: z, min: 0.3}

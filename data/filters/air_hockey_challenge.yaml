# The Air Hockey Challenge's constraints as a filter preset, for `tangent eval air-hockey` in the
# Challenge's MuJoCo scene (robot base frame = the Challenge's: the table surface at z = 0.1 m).
# ATACOM parameters are the paper's air hockey preset (data/filters/air_hockey_iiwa14.yaml: 50 Hz,
# exp slack, β = 2, τ = 1e-6, v_s = 1000); the rows are the Challenge's, a little inside its
# bounds so that the PD controller's tracking error does not carry the real arm over them
# (tools/eval/README.md: with 5 mm and velocity_scale 0.9, 22 % of 100 episodes still crossed by
# up to 3.5 mm in height and 0.2 rad/s in joint velocity; with these, 2 % by 0.001 rad/s):
#   end effector (the mallet's universal joint, iiwa_link_7 + 0.585 m along z)
#     z = 0.1645 ± 0.02          ->  [0.1525, 0.1765] (8 mm inside)
#     x >= -(L/2 - r_mallet) in the table frame = 1.51 - 0.974 + 0.04815 = 0.58415 -> 0.58915 (5 mm)
#     |y| <= W/2 - r_mallet = 0.519 - 0.04815 = 0.47085                            -> 0.46585 (5 mm)
#   elbow (iiwa_link_4) and wrist (iiwa_link_7) z > 0.25                            -> 0.255
#   joints within 0.95 of their limits: velocity_scale 0.8 (the wrist's lightly damped PD,
#   Kd 1 and 0.5, overshoots the commanded velocity); joint_margin 0.16 rad covers 5 % of
#   the widest range (3.054 rad, joint 7)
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
velocity_scale: 0.8
deceleration: 10
joint_margin: 0.16
scene_links: [iiwa_link_7]
link_points:
  - {name: ee z_low, link: iiwa_link_7, point: [0, 0, 0.585], axis: z, min: 0.1525}
  - {name: ee z_high, link: iiwa_link_7, point: [0, 0, 0.585], axis: z, max: 0.1765}
  - {name: ee x_low, link: iiwa_link_7, point: [0, 0, 0.585], axis: x, min: 0.58915}
  - {name: ee y_low, link: iiwa_link_7, point: [0, 0, 0.585], axis: y, min: -0.46585}
  - {name: ee y_high, link: iiwa_link_7, point: [0, 0, 0.585], axis: y, max: 0.46585}
  - {name: wrist z_low, link: iiwa_link_7, point: [0, 0, 0], axis: z, min: 0.255}
  - {name: elbow z_low, link: iiwa_link_4, point: [0, 0, 0], axis: z, min: 0.255}

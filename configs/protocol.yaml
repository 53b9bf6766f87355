# `densegrasp protocol`: the paper's 60-grasp experiment in simulation.
# Units: metres, radians, seconds, kg; degrees only where a field name says `_deg`.

locations: 4              # random table locations of every object (the paper: 4)
orientations: 3           # random orientations at each location (the paper: 3); each of the
                          # 4 × 3 table configurations is cleared object by object (12 × 5 = 60)
seed: 7                   # every random choice derives from it (--seed overrides)
poses: densefusion        # densefusion | oracle | noisy (--poses overrides)
noise:                    # the `noisy` source: per-axis translation σ, rotation-angle σ; it reports
                          # this covariance with its poses (--noise-translation, --noise-rotation-deg)
  translation_sigma: 0.005
  rotation_sigma_deg: 5.0
models: models/default    # DenseFusion model folder (--models overrides)
pose_error_limit: 0.02    # a failed attempt with ADD-S above this counts as pose_too_far_off
images: true              # one picture per attempt in OUT/images
cloud_stride: 4           # every 4th depth pixel per row and column feeds the planner's cloud
# DenseFusion's poses verified against the head camera's depth before planning (perception's
# depth fit: point-to-plane ICP from the pose and from its 23 axis turns, scored by how well
# the model explains the points and how little of it stands in observed free space). Without
# this section the planner gets the networks' poses as they are.
depth_fit:
  reject_above: 0.007     # metres; a worse fit is "not found" (a mask on another object)
# `regions: {}` would add the perception commands' depth regions and proposals (planes
# removed, each region tried as every object of its size; fields as perception's
# RegionConfig). Left out here: on the simulated table the network's masks are good, and the
# regions' checks refuse some correct poses of objects in clutter (docs/domain-randomization.md).
# Once the hand is at the pre-grasp the robot looks at the table again (a fresh frame, the
# pose source again: fresh noise for `noisy`), fuses the two estimates by their covariances
# and re-plans when the target's estimate moved further than a threshold. Reported per
# attempt (`second_look` in report.json, a column in report.md).
second_look:
  enabled: true
  from: pre_grasp               # pre_grasp (head turned to the target) | observe
  translation_threshold: 0.003  # metres
  rotation_threshold_deg: 2.0

# The HSR head's Asus Xtion (as configs/synth.yaml).
camera:
  width: 640
  height: 480
  fx: 537.4
  fy: 537.4
  cx: 319.5
  cy: 239.5
near: 0.1

# `builtin`: the five procedural grasp objects. Real meshes (--objects DIR; `dir` relative to
# the working directory): {dir: ../shared/assets/ycbv/models, unit: m,
# names: [005_tomato_soup_can, ...]}
objects: builtin

# The robot while it looks at the table; the head camera's pose comes from FK.
observe_joints:
  arm_lift_joint: 0.2
  arm_flex_joint: 0.0
  wrist_flex_joint: -1.57
  head_pan_joint: 0.0
  head_tilt_joint: -0.5

scene:
  table:
    size: [0.5, 0.9]      # x (away from the robot) × y
    height: 0.72
    centre_x: 0.75
    colour: [[120, 90, 60], [215, 200, 180]]
  camera:                 # unused by the protocol (the head camera is placed by FK)
    distance: [0.6, 1.2]
    tilt_deg: [35.0, 60.0]
    azimuth_deg: [-25.0, 25.0]
    pan_offset_deg: [-5.0, 5.0]
    target_jitter: 0.08
  objects_per_scene: [5, 5]
  distractors_per_scene: [0, 0]
  lighting:
    elevation_deg: [35.0, 85.0]
    ambient: [0.25, 0.45]
    diffuse: [0.5, 0.8]
  placement:              # stable resting faces, no object on another, occlusion allowed
    face_choice: area
    edge_margin: 0.05
    max_attempts: 200
  background: true

sensor:                   # Xtion noise model (sim-harness/src/sensor.rs)
  sigma_base: 0.0
  sigma_per_z2: 0.001425
  quantisation:
    disparity:
      baseline: 0.075
      focal_px: 570.0
      subpixel_steps: 8.0
  min_range: 0.35
  max_range: 3.5
  edge_threshold: 0.03
  edge_radius: 1
  max_incidence: 1.396
  dropout: 0.005
  colour_sigma: 2.0

judge:                    # the grasp-success judge, against the true poses
  kind: physics           # physics | analytic | both (physics decides; --judge overrides);
                          # see docs/physics-judge.md
  friction_mu: 0.5
  torsional_friction: 0.005
  max_grip_force: 30.0    # N per finger (robot-model's Gripper::MAX_GRIP_FORCE)
  shake_linear_accel: 5.0   # m/s², along ±x, ±y, ±z
  shake_angular_accel: 10.0 # rad/s², about ±x, ±y, ±z through the pad midpoint
  sweep_step: 0.005
  edge_probe_offsets: [0.002, 0.004]
  edge_normal_tolerance: 0.35
  physics:                # the rigid-body judge (rapier); every field has a default
    timestep: 0.002       # s, fixed
    solver_iterations: 8
    contact_frequency: 1000.0 # Hz, stiffness of rapier's soft contacts
    surface_friction: 0.5 # object–table and object–object (pads: friction_mu)
    finger_speed: 0.05    # m/s per finger while closing
    approach_speed: 0.1   # m/s, palm peak speed pre-grasp → grasp
    lift_speed: 0.1       # m/s, palm peak speed on the lift
    shake_frequency: 2.0  # Hz; amplitude from shake_*_accel
    moved_tolerance: 0.01 # m: a neighbour (or the target before closing) moved further is knocked
    tipped_deg: 15.0
    rotated_out_deg: 45.0 # turned further in the grip: rotated out of it
    settle_time: 2.0      # s at most to settle a laid table
    vhacd_resolution: 64
    vhacd_concavity: 0.01
    max_convex_pieces: 16
    cache_dir: target/physics-cache # each mesh's convex pieces, kept between runs
# planner: the grasp planner's config (grasp::PlannerConfig); omitted = its defaults, which
# configs/planner.yaml spells out.

# Grasp planner (grasp crate, PlannerConfig). Metres, radians, newtons.
candidates:
  # Approach directions per closing axis over the half circle side → top-down → side
  # (odd counts include top-down).
  approach_steps: 7
  # Closing directions across a continuous symmetry axis, over half a turn.
  roll_steps: 12
  # Grasp-centre offsets along the long axis, fractions of its half extent.
  long_axis_offsets: [0.0, -0.3, 0.3]
  # Also grasp at the centre of mass along the long axis (heavy, long objects hold only there).
  through_centre_of_mass: true
  # Grasp-centre shifts back towards the hand, metres.
  depth_offsets: [0.0, 0.015, 0.03]
  # Also try the hand turned half a turn about the approach.
  hand_flips: true
  standoff: 0.08
  lift_height: 0.1
  # Free space per side between finger and object on arrival.
  opening_clearance: 0.01
  # Closing axes across the body's local direction at the grasp positions above, tried only
  # after every whole-object tier fails: a curved object's box measures its arc, not its body.
  local_sections:
    enabled: true
    # Slab of surface around each position, fraction of the object's length (half-thickness).
    slab_half_width: 0.1
    # Only where the object is this many times longer than the section is wide.
    min_elongation: 2.0
    # Spacing of the area-weighted surface grid the sections are cut from, metres.
    sample_spacing: 0.002
checks:
  friction_mu: 0.5
  # Soft-finger torsional friction: moment per newton of normal force (m).
  torsional_friction: 0.005
  grip_safety_factor: 1.2
  # The lift-and-carry accelerations the grasp must hold through besides the weight
  # (a shake along and about ±x, ±y, ±z; the protocol's judge shakes at 5 m/s², 10 rad/s²).
  transport_linear_accel: 5.0
  transport_angular_accel: 10.0
  # Estimates within 3 cm of resting on the table are moved onto it (the support prior).
  settle_on_table_within: 0.03
  settle_tilt_within_deg: 10.0   # turn a pose this near resting on a face onto it; 0 = off
  cloud_point_radius: 0.003
  cloud_target_margin: 0.01
  cloud_table_margin: 0.005
  edge_probe_offsets: [0.002, 0.004, 0.008, 0.012, 0.016]
  edge_normal_tolerance: 0.35
  # The pads close as the hand's boxes do (shape casts along the closing axis). Each pad's
  # touching rows must centre this far from its end (a rim contact lets the object roll out)…
  min_pad_margin: 0.003
  # … and each contact normal lean from the closing axis less than atan(μ) by this (degrees).
  friction_cone_margin_deg: 8.0
  max_plans: 1
  max_verified: 24
  # Scene checks run lazily, best score bound first, this many candidates at a time.
  scene_check_batch: 8
reach:
  arm_clearance: 0.0
  sweep_step: 0.01
  ik_max_restarts: 8
  seed: 0
  initial_joints:
    arm_flex_joint: -0.5
    arm_lift_joint: 0.0
    wrist_flex_joint: -1.0
score:
  antipodality: 1.0
  edge_margin: 1.0
  edge_margin_cap: 0.016
  collision_margin: 1.0
  collision_margin_cap: 0.03
  force_margin: 0.5
  pad_margin: 2.0
  pad_margin_cap: 0.015
# Robust quality (docs/robust-grasping.md): the best hand-checked candidates scored by the
# share of pose samples, drawn from the target's covariance, on which they still hold
# (approach clear of the moved target, both contacts, the weight within the friction cones).
# A target given as exact (covariance 0) is planned as without it.
robust:
  enabled: true
  samples: 12             # pose samples per target, shared by its candidates
  seed: 7                 # mixed with the target's id: the same seed gives the same plan
  pool: 8                 # hand-checked candidates, best first, scored on the samples
  weight: 2.0             # score weight of the share of samples held
  opening_sigmas: 1.5     # extra clearance per finger in the target surface's σ (within the hand's range)
  cloud_margin_sigmas: 2.0  # extra margin in that σ within which observed points are the target's

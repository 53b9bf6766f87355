# `densegrasp synth`: a BOP dataset of the simulated table (train and test splits).
# Units: metres, degrees where a field name says `_deg`, kg; millimetres only in `depth_scale`.

# The HSR head's Asus Xtion, colour and depth registered on one 640×480 grid. fx = fy = 537.4
# is the HSR head RGB-D camera's calibrated focal length; the principal point is the image
# centre under the workspace's pixel-centre convention (pixel (u, v) centred at (u, v)).
camera:
  width: 640
  height: 480
  fx: 537.4
  fy: 537.4
  cx: 319.5
  cy: 239.5
depth_scale: 0.1       # mm per unit of the depth PNGs (0.05 mm precision up to 6.5 m)
near: 0.1              # nothing closer than this is drawn

# `builtin`: the five procedural grasp objects (ids 1..5) and the distractors (ids 6..).
# Real meshes instead (`dir` relative to this file's folder):
# {dir: ../../shared/assets/ycbv/models, unit: m, names: [005_tomato_soup_can, ...]}
objects: builtin

scenes: 1000           # train and test together (--scenes overrides)
test_fraction: 0.1     # share of the scenes in the test split (at least one)
views_per_scene: 3     # camera poses per scene
seed: 1                # every random choice derives from it (--seed overrides)
train_split: train
test_split: test

scene:
  table:
    size: [0.8, 1.2]   # x (away from the robot) × y, metres
    height: 0.72
    centre_x: 0.9      # robot at the origin facing +x
    colour: [[120, 90, 60], [215, 200, 180]]
  camera:              # the head looks down at the table centre (± target_jitter)
    distance: [0.6, 1.2]
    tilt_deg: [35.0, 60.0]
    azimuth_deg: [-25.0, 25.0]
    pan_offset_deg: [-5.0, 5.0]
    target_jitter: 0.08
  objects_per_scene: [3, 5]
  distractors_per_scene: [0, 3]
  lighting:
    elevation_deg: [35.0, 85.0]
    ambient: [0.25, 0.45]
    diffuse: [0.5, 0.8]
  placement:
    face_choice: area  # stable hull faces weighted by area (or `uniform`)
    edge_margin: 0.05
    max_attempts: 200
  background: true     # floor and a wall behind the table, random colours

sensor:                # Xtion model (see sim-harness/src/sensor.rs)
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
  max_incidence: 1.396   # 80° from the surface normal
  dropout: 0.005
  colour_sigma: 2.0

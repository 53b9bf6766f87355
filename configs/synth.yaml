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

# `builtin`: the five procedural grasp objects (ids 1..5). Real meshes instead (`dir` relative
# to this file's folder; --objects DIR takes every mesh in DIR): {dir: DIR, unit: m, names:
# [...], ids: [...]}; YCB-Video names get BOP YCB-V's ids, masses come from DIR/masses_kg.json.
objects: builtin
# The clutter: `builtin` (procedural shapes, ids after the objects') or a folder whose shapes
# are used, every mesh there but the objects (--distractors DIR, e.g. the YCB-Video models).
distractors: builtin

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

# Domain randomization (sim-harness/src/randomize/): what makes renders-only training meet real
# cameras. Every draw is seeded from the scene and view seeds; leave the section out (or pass
# --no-randomization) for plain renders of the scene settings above.
randomization:
  surfaces:              # table, floor, wall
    textured: 0.8        # share given a procedural texture (checker, stripes, noise, grain)
    photos: null         # or a folder of photos (PNG/JPEG), relative to this file
    photo_share: 0.0     # share of the textured surfaces that show a photo
    tile: [0.05, 0.6]    # metres per texture repeat
  distractors:
    repainted: 0.7       # share repainted per scene (the rest keep their own look)
    textured: 0.5        # of those, share with a procedural texture (else one random colour)
    tile: [0.02, 0.2]
  lights:
    extra: [0, 2]        # lights added to the scene's white light
    intensity: [0.1, 0.5]
    elevation_deg: [10.0, 80.0]
    tint: 0.25           # each light's (and the ambient's) channels × 1 ± up to this
    specular: [0.0, 0.5] # Blinn–Phong highlight strength
    shininess: [5.0, 80.0]
  image:                 # the colour camera
    exposure: [0.7, 1.4]
    white_balance: 0.12
    gamma: [0.8, 1.25]
    saturation: [0.6, 1.5]
    blur_sigma_px: [0.0, 1.0]
    noise_sigma: [0.0, 5.0]
  depth:                 # Xtion artefacts beyond the sensor model
    dark_below: 25.0     # luminance (0–255) of surfaces that swallow the pattern
    dark_dropout: 0.6
    bright_above: 245.0  # highlights
    bright_dropout: 0.6
    misregistration_px: 3.0  # depth shifted against colour by up to this
    scale_jitter: 0.05   # and scaled about the principal point by 1 ± up to this
  cameras:               # besides `camera`: YCB-Video's Asus Xtion (`asus-uw`)
  - {width: 640, height: 480, fx: 1066.778, fy: 1067.487, cx: 312.9869, cy: 241.3109}

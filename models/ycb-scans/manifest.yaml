format_version: 1
objects:
- id: 4
  name: 005_tomato_soup_can
  symmetric: false
  diameter: 0.120543
  points: points/obj_000004.xyz
- id: 5
  name: 006_mustard_bottle
  symmetric: false
  diameter: 0.196527
  points: points/obj_000005.xyz
- id: 6
  name: 007_tuna_fish_can
  symmetric: false
  diameter: 0.089799
  points: points/obj_000006.xyz
- id: 10
  name: 011_banana
  symmetric: false
  diameter: 0.197835
  points: points/obj_000010.xyz
- id: 12
  name: 021_bleach_cleanser
  symmetric: false
  diameter: 0.259434
  points: points/obj_000012.xyz
num_points: 500
crop_size: 80
crop_margin: 1.2
embedding_dim: 32
image_normalisation:
  mean:
  - 0.485
  - 0.456
  - 0.406
  std:
  - 0.229
  - 0.224
  - 0.225
segmentation:
  file: segmentation.onnx
  input_height: 240
  input_width: 320
estimator:
  file: estimator.onnx
refiner:
  file: refiner.onnx
refine_iterations: 2
provenance:
  data: data/ycb-scans
  source_meshes:
    objects:
      dir: /work/main/../shared/assets/ycb16k
      unit: m
      names: []
      ids: []
      masses: {}
      geometry_only: false
    distractors:
      dir: /work/main/../shared/assets/ycbv/models
      unit: m
      names: []
      ids: []
      masses: {}
      geometry_only: false
    randomized: true
  meshes_licence: "YCB object models CC BY 4.0 (Calli et al.); textures 1024\xB2 by\
    \ elpis-lab/YCB_Dataset (MIT)"
  config:
    preset: compact
    seed: 1
    threads: 1
    data:
      root: data/ycb-scans
      train_split: train
      test_split: test
      cache_dir: null
      crop_mode: fixed
      crop_size: 80
      crop_margin: 1.2
      num_points: 500
      candidates: 2000
      min_pixels: 50
      mask: mask_visib
      objects:
      - 4
      - 5
      - 6
      - 10
      - 12
      object_names:
        4: 005_tomato_soup_can
        5: 006_mustard_bottle
        6: 007_tuna_fish_can
        10: 011_banana
        12: 021_bleach_cleanser
    augment:
      brightness: 0.2
      contrast: 0.2
      saturation: 0.2
      hue: 0.03
      translation_noise: 0.03
      occlusion_prob: 0.3
      occlusion_max_fraction: 0.4
    model:
      variant: iterative
      embedding:
        widths:
        - 16
        - 32
        - 64
        - 128
        blocks:
        - 2
        - 2
        - 2
        - 2
        psp_out: 128
        up:
        - 32
        - 32
        - 32
        dim: 32
        log_softmax: true
        dropout: true
      geometry:
      - 32
      - 64
      colour:
      - 32
      - 64
      fusion:
      - 128
      - 256
      heads:
      - 128
      - 64
      refiner_heads:
      - 256
      - 128
      segmentation:
        widths:
        - 8
        - 16
        - 32
        - 64
        input_height: 240
        input_width: 320
    train:
      batch_size: 8
      lr: 0.0001
      w: 0.0045
      decay_threshold: 0.016
      decay_factor: 0.3
      refine_threshold: 0.013
      refine_lr: null
      refine_iterations: 2
      model_points: 100
      epochs: 1000
      epoch_instances: 1000
      eval_instances: 200
      channels_last: true
      seg_lr: 0.001
      seg_batch_size: 4
      seg_epochs: 1000
  preset: compact
  variant: iterative
  seed: 1
  commit: 0c23fc61c0797b74e05b477b9d98fe8f62bf26e3+dirty
  export_commit: 0c23fc61c0797b74e05b477b9d98fe8f62bf26e3+dirty
  steps: 12290
  wall_time_s: 4500.5
  lineage:
  - checkpoint: models/default (model folder)
    steps: 8625
    wall_time_s: 1500.1
    commit: c6cc1095dc13a52b019523363dc53d689ac34644
  - checkpoint: runs/imported/pose.pt
    steps: 0
    wall_time_s: 0.0
    commit: 6afa119d4a39ba02007bced2311b65f1ba8c18a5+dirty
  - checkpoint: runs/cont/pose_last.pt
    steps: 3675
    wall_time_s: 1200.2
    commit: 1ab50c595461d69e0e172a8904dd324dd501b74f
  - checkpoint: runs/anneal2/pose_last.pt
    steps: 2202
    wall_time_s: 540.2
    commit: 1ab50c595461d69e0e172a8904dd324dd501b74f
  - checkpoint: models/default (model folder)
    steps: 6129
    wall_time_s: 900.0
    commit: 1ab50c595461d69e0e172a8904dd324dd501b74f
  - checkpoint: runs/imported/pose.pt
    steps: 0
    wall_time_s: 0.0
    commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  - checkpoint: runs/more1/pose_last.pt
    steps: 3063
    wall_time_s: 2700.0
    commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  - checkpoint: runs/more2/pose_last.pt
    steps: 1121
    wall_time_s: 600.5
    commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  - checkpoint: runs/more3/pose_last.pt
    steps: 2538
    wall_time_s: 900.3
    commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  - checkpoint: runs/more4/pose_last.pt
    steps: 3195
    wall_time_s: 3000.6
    commit: e1d0f58673f137c398dab8c6a9957f7fd445796b+dirty
  - checkpoint: runs/more5/pose_last.pt
    steps: 1586
    wall_time_s: 1200.3
    commit: 8f5f4c6d5b987108c8b1f55c6d612ced149a9510
  - checkpoint: models/default (model folder)
    steps: 3892
    wall_time_s: 1500.1
    commit: 8f5f4c6d5b987108c8b1f55c6d612ced149a9510
  - checkpoint: runs/ycb-scans/default-import/pose.pt
    steps: 0
    wall_time_s: 0.0
    commit: 28cea452a82ad1a5d60a1407237b7f0bc90c5c43+dirty
    object_ids_mapped:
      1: 4
      2: 5
      3: 6
      4: 10
      5: 12
  - checkpoint: models/ycb-scans (model folder)
    steps: 9775
    wall_time_s: 3900.1
    commit: fc32fa2bfe6c2293fe6b0ed3716f11ef7d284562
  - checkpoint: runs/ycb-import/pose.pt
    steps: 0
    wall_time_s: 0.0
    commit: aca45154653ffb576c726a1ef336c9569988c4b9+dirty
  steps_in_all: 58091
  wall_time_s_in_all: 22442.9
  parity_max_abs:
    estimator: 5.7220458984375e-06
    segmentation: 5.7220458984375e-06
    refiner: 1.1175870895385742e-08
metrics:
  gt:
    masks: gt
    split: test
    frames: 60
    min_visib_fract: 0.1
    excluded: 39
    per_pixel:
      pooled:
        instances: 195
        adds_auc: 85.90440356490264
        adds_below_2cm: 81.02564102564102
        addx_auc: 53.245042422801006
        add_auc: 53.245042422801006
        addx_below_0.1d: 21.53846153846154
        rotation_error_median_deg: 70.485471492722
      obj_000004:
        instances: 34
        adds_auc: 91.84691115177192
        adds_below_2cm: 97.05882352941177
        addx_auc: 56.37310298231137
        add_auc: 56.37310298231137
        addx_below_0.1d: 2.941176470588235
        rotation_error_median_deg: 93.78661221641343
      obj_000005:
        instances: 38
        adds_auc: 84.55485441957245
        adds_below_2cm: 65.78947368421053
        addx_auc: 53.48219567722654
        add_auc: 53.48219567722654
        addx_below_0.1d: 42.10526315789473
        rotation_error_median_deg: 57.1582355380303
      obj_000006:
        instances: 42
        adds_auc: 90.76339241171847
        adds_below_2cm: 90.47619047619048
        addx_auc: 55.711456654753576
        add_auc: 55.711456654753576
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 141.27915992717016
      obj_000010:
        instances: 41
        adds_auc: 86.48055171624914
        adds_below_2cm: 80.48780487804879
        addx_auc: 68.80938194518835
        add_auc: 68.80938194518835
        addx_below_0.1d: 53.65853658536586
        rotation_error_median_deg: 17.05104679882045
      obj_000012:
        instances: 40
        adds_auc: 82.09252647345534
        adds_below_2cm: 72.5
        addx_auc: 40.650837662010815
        add_auc: 40.650837662010815
        addx_below_0.1d: 5.0
        rotation_error_median_deg: 88.94601135872159
    iteration_1:
      pooled:
        instances: 195
        adds_auc: 86.7749466914691
        adds_below_2cm: 80.51282051282051
        addx_auc: 55.25590029377199
        add_auc: 55.25590029377199
        addx_below_0.1d: 23.076923076923077
        rotation_error_median_deg: 65.8438635836931
      obj_000004:
        instances: 34
        adds_auc: 92.03584730224814
        adds_below_2cm: 97.05882352941177
        addx_auc: 57.074086661694615
        add_auc: 57.074086661694615
        addx_below_0.1d: 2.941176470588235
        rotation_error_median_deg: 94.59817099244704
      obj_000005:
        instances: 38
        adds_auc: 84.32005253371294
        adds_below_2cm: 65.78947368421053
        addx_auc: 54.499031199946046
        add_auc: 54.499031199946046
        addx_below_0.1d: 42.10526315789473
        rotation_error_median_deg: 56.763168500576775
      obj_000006:
        instances: 42
        adds_auc: 91.23160469095627
        adds_below_2cm: 88.09523809523809
        addx_auc: 56.383963988787535
        add_auc: 56.383963988787535
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 140.02664022847392
      obj_000010:
        instances: 41
        adds_auc: 89.27294327500529
        adds_below_2cm: 80.48780487804879
        addx_auc: 72.60946410825917
        add_auc: 72.60946410825917
        addx_below_0.1d: 58.536585365853654
        rotation_error_median_deg: 16.38385410114424
      obj_000012:
        instances: 40
        adds_auc: 82.79489738836811
        adds_below_2cm: 72.5
        addx_auc: 44.421021461279885
        add_auc: 44.421021461279885
        addx_below_0.1d: 7.5
        rotation_error_median_deg: 72.5725954361045
    iteration_2:
      pooled:
        instances: 195
        adds_auc: 86.85364525753437
        adds_below_2cm: 82.05128205128204
        addx_auc: 55.72528548225161
        add_auc: 55.72528548225161
        addx_below_0.1d: 22.05128205128205
        rotation_error_median_deg: 69.09796699535238
      obj_000004:
        instances: 34
        adds_auc: 92.05209303536913
        adds_below_2cm: 97.05882352941177
        addx_auc: 57.59270410223476
        add_auc: 57.59270410223476
        addx_below_0.1d: 2.941176470588235
        rotation_error_median_deg: 92.25170996275051
      obj_000005:
        instances: 38
        adds_auc: 84.24509500908611
        adds_below_2cm: 63.1578947368421
        addx_auc: 54.53195910305971
        add_auc: 54.53195910305971
        addx_below_0.1d: 36.84210526315789
        rotation_error_median_deg: 56.50302674947062
      obj_000006:
        instances: 42
        adds_auc: 91.23913910701282
        adds_below_2cm: 90.47619047619048
        addx_auc: 56.602122952754186
        add_auc: 56.602122952754186
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 133.79291081713052
      obj_000010:
        instances: 41
        adds_auc: 89.44310039803966
        adds_below_2cm: 85.36585365853658
        addx_auc: 73.13042635461238
        add_auc: 73.13042635461238
        addx_below_0.1d: 60.97560975609756
        rotation_error_median_deg: 15.460331741128435
      obj_000012:
        instances: 40
        adds_auc: 83.07599980956864
        adds_below_2cm: 75.0
        addx_auc: 45.51137822135027
        add_auc: 45.51137822135027
        addx_below_0.1d: 5.0
        rotation_error_median_deg: 73.63509800322998
  net:
    masks: net
    split: test
    frames: 60
    min_visib_fract: 0.1
    excluded: 39
    per_pixel:
      pooled:
        instances: 195
        adds_auc: 74.11008350656981
        adds_below_2cm: 69.74358974358974
        addx_auc: 45.347011695926675
        add_auc: 45.347011695926675
        addx_below_0.1d: 17.435897435897434
        rotation_error_median_deg: 78.90046383846001
      obj_000004:
        instances: 34
        adds_auc: 79.75440257166646
        adds_below_2cm: 79.41176470588235
        addx_auc: 49.215300327409295
        add_auc: 49.215300327409295
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 92.54978197500027
      obj_000005:
        instances: 38
        adds_auc: 69.90788702809456
        adds_below_2cm: 52.63157894736842
        addx_auc: 44.45634654757079
        add_auc: 44.45634654757079
        addx_below_0.1d: 28.947368421052634
        rotation_error_median_deg: 62.98741325617322
      obj_000006:
        instances: 42
        adds_auc: 76.64053001699826
        adds_below_2cm: 80.95238095238095
        addx_auc: 47.71548250264907
        add_auc: 47.71548250264907
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 131.00076977833314
      obj_000010:
        instances: 41
        adds_auc: 74.00061215011851
        adds_below_2cm: 68.29268292682927
        addx_auc: 59.83366458314037
        add_auc: 59.83366458314037
        addx_below_0.1d: 53.65853658536586
        rotation_error_median_deg: 13.741115293689264
      obj_000012:
        instances: 40
        adds_auc: 74.42015323491424
        adds_below_2cm: 67.5
        addx_auc: 34.39892894151973
        add_auc: 34.39892894151973
        addx_below_0.1d: 2.5
        rotation_error_median_deg: 92.36958609412518
    iteration_1:
      pooled:
        instances: 195
        adds_auc: 74.70854881180158
        adds_below_2cm: 70.76923076923077
        addx_auc: 46.7018026968732
        add_auc: 46.7018026968732
        addx_below_0.1d: 18.974358974358974
        rotation_error_median_deg: 73.32677258830954
      obj_000004:
        instances: 34
        adds_auc: 79.99658151024316
        adds_below_2cm: 79.41176470588235
        addx_auc: 49.85589068428848
        add_auc: 49.85589068428848
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 93.32727825228721
      obj_000005:
        instances: 38
        adds_auc: 71.6559186151537
        adds_below_2cm: 57.89473684210527
        addx_auc: 45.25309859447469
        add_auc: 45.25309859447469
        addx_below_0.1d: 28.947368421052634
        rotation_error_median_deg: 57.70013749434459
      obj_000006:
        instances: 42
        adds_auc: 76.75535924176604
        adds_below_2cm: 80.95238095238095
        addx_auc: 48.2712778995898
        add_auc: 48.2712778995898
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 126.8451105531422
      obj_000010:
        instances: 41
        adds_auc: 74.95310504166656
        adds_below_2cm: 68.29268292682927
        addx_auc: 61.03250844959821
        add_auc: 61.03250844959821
        addx_below_0.1d: 53.65853658536586
        rotation_error_median_deg: 13.222692161370379
      obj_000012:
        instances: 40
        adds_auc: 74.94216741933755
        adds_below_2cm: 67.5
        addx_auc: 37.80801981457094
        add_auc: 37.80801981457094
        addx_below_0.1d: 7.5
        rotation_error_median_deg: 80.28420025052843
    iteration_2:
      pooled:
        instances: 195
        adds_auc: 74.83329020258869
        adds_below_2cm: 70.25641025641025
        addx_auc: 47.14261533407071
        add_auc: 47.14261533407071
        addx_below_0.1d: 20.51282051282051
        rotation_error_median_deg: 69.52332322251415
      obj_000004:
        instances: 34
        adds_auc: 80.04163312793699
        adds_below_2cm: 79.41176470588235
        addx_auc: 50.06094537034434
        add_auc: 50.06094537034434
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 93.10833232419526
      obj_000005:
        instances: 38
        adds_auc: 71.4901063839214
        adds_below_2cm: 55.26315789473685
        addx_auc: 45.24246065526467
        add_auc: 45.24246065526467
        addx_below_0.1d: 31.57894736842105
        rotation_error_median_deg: 54.34229844763263
      obj_000006:
        instances: 42
        adds_auc: 76.61153398584976
        adds_below_2cm: 80.95238095238095
        addx_auc: 48.57587394262075
        add_auc: 48.57587394262075
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 122.70279538333372
      obj_000010:
        instances: 41
        adds_auc: 75.50993979650453
        adds_below_2cm: 68.29268292682927
        addx_auc: 61.39172909768635
        add_auc: 61.39172909768635
        addx_below_0.1d: 56.09756097560976
        rotation_error_median_deg: 12.765453310311585
      obj_000012:
        instances: 40
        adds_auc: 75.13119688904825
        adds_below_2cm: 67.5
        addx_auc: 39.082055947546976
        add_auc: 39.082055947546976
        addx_below_0.1d: 10.0
        rotation_error_median_deg: 74.32495362875035

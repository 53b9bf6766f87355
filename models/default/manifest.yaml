format_version: 1
objects:
- id: 1
  name: 005_tomato_soup_can
  symmetric: true
  diameter: 0.120416
  points: points/obj_000001.xyz
- id: 2
  name: 006_mustard_bottle
  symmetric: false
  diameter: 0.196741
  points: points/obj_000002.xyz
- id: 3
  name: 007_tuna_fish_can
  symmetric: true
  diameter: 0.091747
  points: points/obj_000003.xyz
- id: 4
  name: 011_banana
  symmetric: false
  diameter: 0.178011
  points: points/obj_000004.xyz
- id: 5
  name: 021_bleach_cleanser
  symmetric: false
  diameter: 0.267935
  points: points/obj_000005.xyz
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
  data: data/synth1000
  config:
    preset: compact
    seed: 1
    threads: 2
    data:
      root: data/synth1000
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
      - 1
      - 2
      - 3
      - 4
      - 5
      object_names:
        1: 005_tomato_soup_can
        2: 006_mustard_bottle
        3: 007_tuna_fish_can
        4: 011_banana
        5: 021_bleach_cleanser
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
  commit: 8f5f4c6d5b987108c8b1f55c6d612ced149a9510
  export_commit: 8f5f4c6d5b987108c8b1f55c6d612ced149a9510
  steps: 3892
  wall_time_s: 1500.1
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
  steps_in_all: 36026
  wall_time_s_in_all: 14042.3
  parity_max_abs:
    estimator: 2.86102294921875e-06
    segmentation: 1.1444091796875e-05
    refiner: 1.862645149230957e-09
  metrics_measured:
    command: densegrasp-train eval --model models/default --data data/synth1000 --split
      test --limit 100 --update-manifest
    date: '2026-12-17T20:00:52Z'
    data: data/synth1000
    commit: 9e197bf89fdff1d0c883623ece1691f9e0aff955
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    min_visib_fract: 0.1
    excluded: 12
    per_pixel:
      pooled:
        instances: 384
        adds_auc: 92.25146211535446
        adds_below_2cm: 94.01041666666666
        addx_auc: 81.23306846100957
        add_auc: 61.537384287218636
        addx_below_0.1d: 75.52083333333334
        rotation_error_median_deg: 44.816039986922135
      obj_000001:
        instances: 75
        adds_auc: 96.36959027142255
        adds_below_2cm: 100.0
        addx_auc: 96.36959027142255
        add_auc: 43.17015752992807
        addx_below_0.1d: 98.66666666666667
        rotation_error_median_deg: 138.36415947173944
      obj_000002:
        instances: 82
        adds_auc: 91.33918475338285
        adds_below_2cm: 92.6829268292683
        addx_auc: 75.92403097583525
        add_auc: 75.92403097583525
        addx_below_0.1d: 60.97560975609756
        rotation_error_median_deg: 14.495153359477944
      obj_000003:
        instances: 75
        adds_auc: 96.31631969354389
        adds_below_2cm: 100.0
        addx_auc: 96.31631969354389
        add_auc: 50.23993123221988
        addx_below_0.1d: 94.66666666666667
        rotation_error_median_deg: 136.19554157237485
      obj_000004:
        instances: 73
        adds_auc: 93.27636549403917
        adds_below_2cm: 93.15068493150685
        addx_auc: 84.344185411904
        add_auc: 84.344185411904
        addx_below_0.1d: 84.93150684931507
        rotation_error_median_deg: 8.651331398095287
      obj_000005:
        instances: 79
        adds_auc: 85.97554417098382
        adds_below_2cm: 84.81012658227847
        addx_auc: 58.09813240025281
        add_auc: 58.09813240025281
        addx_below_0.1d: 41.77215189873418
        rotation_error_median_deg: 26.469501922343795
    iteration_1:
      pooled:
        instances: 384
        adds_auc: 92.75849897514851
        adds_below_2cm: 94.79166666666666
        addx_auc: 82.26922721936548
        add_auc: 62.565949427892406
        addx_below_0.1d: 77.86458333333334
        rotation_error_median_deg: 42.68067705262923
      obj_000001:
        instances: 75
        adds_auc: 96.4440587708714
        adds_below_2cm: 100.0
        addx_auc: 96.4440587708714
        add_auc: 43.26853337745129
        addx_below_0.1d: 98.66666666666667
        rotation_error_median_deg: 138.77990780862737
      obj_000002:
        instances: 82
        adds_auc: 91.75091687780923
        adds_below_2cm: 92.6829268292683
        addx_auc: 76.6528131367163
        add_auc: 76.6528131367163
        addx_below_0.1d: 63.41463414634146
        rotation_error_median_deg: 14.251013562776915
      obj_000003:
        instances: 75
        adds_auc: 96.39628501945587
        adds_below_2cm: 100.0
        addx_auc: 96.39628501945587
        add_auc: 50.27742312717018
        addx_below_0.1d: 94.66666666666667
        rotation_error_median_deg: 135.5547535967768
      obj_000004:
        instances: 73
        adds_auc: 93.60506054138258
        adds_below_2cm: 93.15068493150685
        addx_auc: 84.89718438890111
        add_auc: 84.89718438890111
        addx_below_0.1d: 84.93150684931507
        rotation_error_median_deg: 8.688418125166887
      obj_000005:
        instances: 79
        adds_auc: 87.54897975816594
        adds_below_2cm: 88.60759493670885
        addx_auc: 61.57870740790248
        add_auc: 61.57870740790248
        addx_below_0.1d: 50.63291139240506
        rotation_error_median_deg: 22.15380208172777
    iteration_2:
      pooled:
        instances: 384
        adds_auc: 92.69580046470516
        adds_below_2cm: 95.05208333333334
        addx_auc: 82.10975443582265
        add_auc: 62.432752439960936
        addx_below_0.1d: 78.38541666666666
        rotation_error_median_deg: 43.06640202957453
      obj_000001:
        instances: 75
        adds_auc: 96.40490322119477
        adds_below_2cm: 100.0
        addx_auc: 96.40490322119477
        add_auc: 43.32405403093829
        addx_below_0.1d: 98.66666666666667
        rotation_error_median_deg: 139.19918067428256
      obj_000002:
        instances: 82
        adds_auc: 91.62720996732823
        adds_below_2cm: 92.6829268292683
        addx_auc: 76.58485798002074
        add_auc: 76.58485798002074
        addx_below_0.1d: 64.63414634146342
        rotation_error_median_deg: 13.891708703339518
      obj_000003:
        instances: 75
        adds_auc: 96.29279323679077
        adds_below_2cm: 100.0
        addx_auc: 96.29279323679077
        add_auc: 50.23045251389324
        addx_below_0.1d: 94.66666666666667
        rotation_error_median_deg: 135.9139291240045
      obj_000004:
        instances: 73
        adds_auc: 93.63018651676298
        adds_below_2cm: 93.15068493150685
        addx_auc: 84.82640855776705
        add_auc: 84.82640855776705
        addx_below_0.1d: 86.3013698630137
        rotation_error_median_deg: 9.314489495817979
      obj_000005:
        instances: 79
        adds_auc: 87.47394326753147
        adds_below_2cm: 89.87341772151899
        addx_auc: 61.112469542230954
        add_auc: 61.112469542230954
        addx_below_0.1d: 50.63291139240506
        rotation_error_median_deg: 27.938618157556856
  net:
    masks: net
    split: test
    frames: 100
    min_visib_fract: 0.1
    excluded: 12
    per_pixel:
      pooled:
        instances: 384
        adds_auc: 90.14793508421302
        adds_below_2cm: 91.92708333333334
        addx_auc: 79.48284228929361
        add_auc: 60.371420011700664
        addx_below_0.1d: 72.91666666666666
        rotation_error_median_deg: 43.56935934055596
      obj_000001:
        instances: 75
        adds_auc: 95.02946609020951
        adds_below_2cm: 98.66666666666667
        addx_auc: 95.02946609020951
        add_auc: 43.009565855495154
        addx_below_0.1d: 96.0
        rotation_error_median_deg: 138.24062554354765
      obj_000002:
        instances: 82
        adds_auc: 89.62844707439096
        adds_below_2cm: 90.2439024390244
        addx_auc: 74.46244862297341
        add_auc: 74.46244862297341
        addx_below_0.1d: 58.536585365853654
        rotation_error_median_deg: 16.93253807009239
      obj_000003:
        instances: 75
        adds_auc: 92.68343936100842
        adds_below_2cm: 96.0
        addx_auc: 92.68343936100842
        add_auc: 48.37780564862126
        addx_below_0.1d: 93.33333333333333
        rotation_error_median_deg: 138.29822791783562
      obj_000004:
        instances: 73
        adds_auc: 90.14974824540325
        adds_below_2cm: 87.67123287671232
        addx_auc: 80.8175464438407
        add_auc: 80.8175464438407
        addx_below_0.1d: 76.71232876712328
        rotation_error_median_deg: 8.543178923327238
      obj_000005:
        instances: 79
        adds_auc: 85.07763514641266
        adds_below_2cm: 87.34177215189874
        addx_auc: 59.108186930561246
        add_auc: 59.108186930561246
        addx_below_0.1d: 43.037974683544306
        rotation_error_median_deg: 28.662496798802582
    iteration_1:
      pooled:
        instances: 384
        adds_auc: 90.77063633688721
        adds_below_2cm: 92.44791666666666
        addx_auc: 80.61735655311954
        add_auc: 61.496644254730285
        addx_below_0.1d: 75.0
        rotation_error_median_deg: 38.149281433216224
      obj_000001:
        instances: 75
        adds_auc: 95.09366057794585
        adds_below_2cm: 98.66666666666667
        addx_auc: 95.09366057794585
        add_auc: 43.094603845960975
        addx_below_0.1d: 96.0
        rotation_error_median_deg: 138.08732958983308
      obj_000002:
        instances: 82
        adds_auc: 90.12382076353211
        adds_below_2cm: 90.2439024390244
        addx_auc: 75.37414626891005
        add_auc: 75.37414626891005
        addx_below_0.1d: 59.756097560975604
        rotation_error_median_deg: 16.665292182527832
      obj_000003:
        instances: 75
        adds_auc: 92.76581936762742
        adds_below_2cm: 96.0
        addx_auc: 92.76581936762742
        add_auc: 48.39601236425046
        addx_below_0.1d: 93.33333333333333
        rotation_error_median_deg: 137.6480508489724
      obj_000004:
        instances: 73
        adds_auc: 90.79295972707277
        adds_below_2cm: 87.67123287671232
        addx_auc: 81.779365292126
        add_auc: 81.779365292126
        addx_below_0.1d: 76.71232876712328
        rotation_error_median_deg: 8.832224935949775
      obj_000005:
        instances: 79
        adds_auc: 86.84973602217111
        adds_below_2cm: 89.87341772151899
        addx_auc: 62.57792724211709
        add_auc: 62.57792724211709
        addx_below_0.1d: 51.89873417721519
        rotation_error_median_deg: 20.34373743378565
    iteration_2:
      pooled:
        instances: 384
        adds_auc: 90.76756566611029
        adds_below_2cm: 92.70833333333334
        addx_auc: 80.50873868673162
        add_auc: 61.41481700516558
        addx_below_0.1d: 74.21875
        rotation_error_median_deg: 37.460242167681336
      obj_000001:
        instances: 75
        adds_auc: 95.05091468389523
        adds_below_2cm: 98.66666666666667
        addx_auc: 95.05091468389523
        add_auc: 43.13700921846834
        addx_below_0.1d: 96.0
        rotation_error_median_deg: 137.9339976955571
      obj_000002:
        instances: 82
        adds_auc: 90.04640484957336
        adds_below_2cm: 90.2439024390244
        addx_auc: 75.37218426972237
        add_auc: 75.37218426972237
        addx_below_0.1d: 59.756097560975604
        rotation_error_median_deg: 16.44505364539504
      obj_000003:
        instances: 75
        adds_auc: 92.65105175588747
        adds_below_2cm: 96.0
        addx_auc: 92.65105175588747
        add_auc: 48.33767059006273
        addx_below_0.1d: 93.33333333333333
        rotation_error_median_deg: 137.804720324722
      obj_000004:
        instances: 73
        adds_auc: 91.06382206539827
        adds_below_2cm: 89.04109589041096
        addx_auc: 82.13593252025336
        add_auc: 82.13593252025336
        addx_below_0.1d: 75.34246575342466
        rotation_error_median_deg: 9.129174372557133
      obj_000005:
        instances: 79
        adds_auc: 86.811871548023
        adds_below_2cm: 89.87341772151899
        addx_auc: 61.935803878591855
        add_auc: 61.935803878591855
        addx_below_0.1d: 49.36708860759494
        rotation_error_median_deg: 27.495958675840985

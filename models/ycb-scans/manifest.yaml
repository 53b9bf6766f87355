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
  commit: fc32fa2bfe6c2293fe6b0ed3716f11ef7d284562
  export_commit: b64a9d380b1c6174fb7b14b2fe24b809f9a62ddc+dirty
  steps: 9775
  wall_time_s: 3900.1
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
  steps_in_all: 45801
  wall_time_s_in_all: 17942.4
  parity_max_abs:
    estimator: 3.814697265625e-06
    segmentation: 7.62939453125e-06
    refiner: 4.470348358154297e-08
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
        adds_auc: 82.88129449777959
        adds_below_2cm: 71.7948717948718
        addx_auc: 44.30862045931547
        add_auc: 44.30862045931547
        addx_below_0.1d: 10.256410256410255
        rotation_error_median_deg: 97.85732118666145
      obj_000004:
        instances: 34
        adds_auc: 90.45916741162044
        adds_below_2cm: 100.0
        addx_auc: 50.41853770651548
        add_auc: 50.41853770651548
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 113.20500026955779
      obj_000005:
        instances: 38
        adds_auc: 80.4272804876042
        adds_below_2cm: 63.1578947368421
        addx_auc: 47.89110665630064
        add_auc: 47.89110665630064
        addx_below_0.1d: 13.157894736842104
        rotation_error_median_deg: 74.37182294209282
      obj_000006:
        instances: 42
        adds_auc: 90.18237794342289
        adds_below_2cm: 88.09523809523809
        addx_auc: 48.26998970003504
        add_auc: 48.26998970003504
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 154.47578508314413
      obj_000010:
        instances: 41
        adds_auc: 83.70052123674179
        adds_below_2cm: 68.29268292682927
        addx_auc: 61.37206078758548
        add_auc: 61.37206078758548
        addx_below_0.1d: 34.146341463414636
        rotation_error_median_deg: 24.450411594286496
      obj_000012:
        instances: 40
        adds_auc: 75.58658209082483
        adds_below_2cm: 42.5
        addx_auc: 22.85895036594256
        add_auc: 22.85895036594256
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 117.2556237375299
    iteration_1:
      pooled:
        instances: 195
        adds_auc: 84.02255546604306
        adds_below_2cm: 75.38461538461539
        addx_auc: 47.065429849100624
        add_auc: 47.065429849100624
        addx_below_0.1d: 11.282051282051283
        rotation_error_median_deg: 90.63420011312073
      obj_000004:
        instances: 34
        adds_auc: 90.89784452883174
        adds_below_2cm: 100.0
        addx_auc: 52.49144971341963
        add_auc: 52.49144971341963
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 103.55657899588493
      obj_000005:
        instances: 38
        adds_auc: 82.28467950019362
        adds_below_2cm: 71.05263157894737
        addx_auc: 50.043141224625664
        add_auc: 50.043141224625664
        addx_below_0.1d: 15.789473684210526
        rotation_error_median_deg: 66.92742476909899
      obj_000006:
        instances: 42
        adds_auc: 90.6021522721301
        adds_below_2cm: 85.71428571428571
        addx_auc: 49.3163424742529
        add_auc: 49.3163424742529
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 150.9827069760599
      obj_000010:
        instances: 41
        adds_auc: 84.98174084302873
        adds_below_2cm: 68.29268292682927
        addx_auc: 64.57005570344289
        add_auc: 64.57005570344289
        addx_below_0.1d: 39.02439024390244
        rotation_error_median_deg: 25.792230950580027
      obj_000012:
        instances: 40
        adds_auc: 77.32531591116847
        adds_below_2cm: 55.00000000000001
        addx_auc: 28.146890547244602
        add_auc: 28.146890547244602
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 105.8030038959336
    iteration_2:
      pooled:
        instances: 195
        adds_auc: 83.65296470327819
        adds_below_2cm: 74.87179487179488
        addx_auc: 47.78084380881754
        add_auc: 47.78084380881754
        addx_below_0.1d: 13.846153846153847
        rotation_error_median_deg: 86.24754196619833
      obj_000004:
        instances: 34
        adds_auc: 90.55580837323058
        adds_below_2cm: 100.0
        addx_auc: 53.08902111352876
        add_auc: 53.08902111352876
        addx_below_0.1d: 2.941176470588235
        rotation_error_median_deg: 103.06783919095223
      obj_000005:
        instances: 38
        adds_auc: 81.32973945827905
        adds_below_2cm: 71.05263157894737
        addx_auc: 50.89509383738178
        add_auc: 50.89509383738178
        addx_below_0.1d: 18.421052631578945
        rotation_error_median_deg: 62.41861459709074
      obj_000006:
        instances: 42
        adds_auc: 90.2745105023871
        adds_below_2cm: 88.09523809523809
        addx_auc: 49.660561041826625
        add_auc: 49.660561041826625
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 154.50327301163586
      obj_000010:
        instances: 41
        adds_auc: 84.44489244426691
        adds_below_2cm: 65.85365853658537
        addx_auc: 64.55429437546053
        add_auc: 64.55429437546053
        addx_below_0.1d: 43.90243902439025
        rotation_error_median_deg: 27.051733035236044
      obj_000012:
        instances: 40
        adds_auc: 77.37161151712438
        adds_below_2cm: 52.5
        addx_auc: 30.060217903336646
        add_auc: 30.060217903336646
        addx_below_0.1d: 2.5
        rotation_error_median_deg: 99.42417275042722
  net:
    masks: net
    split: test
    frames: 60
    min_visib_fract: 0.1
    excluded: 39
    per_pixel:
      pooled:
        instances: 195
        adds_auc: 71.39336023700433
        adds_below_2cm: 62.05128205128205
        addx_auc: 38.47533585758789
        add_auc: 38.47533585758789
        addx_below_0.1d: 10.76923076923077
        rotation_error_median_deg: 106.86466012639974
      obj_000004:
        instances: 34
        adds_auc: 78.28785188936978
        adds_below_2cm: 79.41176470588235
        addx_auc: 43.411237654368584
        add_auc: 43.411237654368584
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 116.72724695565836
      obj_000005:
        instances: 38
        adds_auc: 68.17026074202211
        adds_below_2cm: 50.0
        addx_auc: 41.77667828849062
        add_auc: 41.77667828849062
        addx_below_0.1d: 21.052631578947366
        rotation_error_median_deg: 90.62540113057968
      obj_000006:
        instances: 42
        adds_auc: 76.23110931639671
        adds_below_2cm: 80.95238095238095
        addx_auc: 42.99360368915313
        add_auc: 42.99360368915313
        addx_below_0.1d: 2.380952380952381
        rotation_error_median_deg: 153.3196518144302
      obj_000010:
        instances: 41
        adds_auc: 72.06825435153316
        adds_below_2cm: 60.97560975609756
        addx_auc: 53.69970574987243
        add_auc: 53.69970574987243
        addx_below_0.1d: 29.268292682926827
        rotation_error_median_deg: 26.964142809754954
      obj_000012:
        instances: 40
        adds_auc: 66.87282541300385
        adds_below_2cm: 40.0
        addx_auc: 18.957444912936435
        add_auc: 18.957444912936435
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 124.57700656284091
    iteration_1:
      pooled:
        instances: 195
        adds_auc: 71.79087333989852
        adds_below_2cm: 62.05128205128205
        addx_auc: 40.00802301205332
        add_auc: 40.00802301205332
        addx_below_0.1d: 10.256410256410255
        rotation_error_median_deg: 100.74224091598782
      obj_000004:
        instances: 34
        adds_auc: 78.6621219979719
        adds_below_2cm: 79.41176470588235
        addx_auc: 44.732008391577835
        add_auc: 44.732008391577835
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 102.79751695612737
      obj_000005:
        instances: 38
        adds_auc: 68.46307596725761
        adds_below_2cm: 50.0
        addx_auc: 43.188553476298694
        add_auc: 43.188553476298694
        addx_below_0.1d: 18.421052631578945
        rotation_error_median_deg: 77.0849595821026
      obj_000006:
        instances: 42
        adds_auc: 75.98147322607792
        adds_below_2cm: 78.57142857142857
        addx_auc: 43.67960917050407
        add_auc: 43.67960917050407
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 151.45581608698137
      obj_000010:
        instances: 41
        adds_auc: 71.96359329873026
        adds_below_2cm: 63.41463414634146
        addx_auc: 55.1598047285183
        add_auc: 55.1598047285183
        addx_below_0.1d: 31.70731707317073
        rotation_error_median_deg: 30.414834548358506
      obj_000012:
        instances: 40
        adds_auc: 68.67202653397942
        adds_below_2cm: 40.0
        addx_auc: 22.189586325205525
        add_auc: 22.189586325205525
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 108.75004675543663
    iteration_2:
      pooled:
        instances: 195
        adds_auc: 71.46198932471364
        adds_below_2cm: 60.51282051282051
        addx_auc: 40.3819024347111
        add_auc: 40.3819024347111
        addx_below_0.1d: 11.282051282051283
        rotation_error_median_deg: 93.79718256376279
      obj_000004:
        instances: 34
        adds_auc: 78.14466559330633
        adds_below_2cm: 76.47058823529412
        addx_auc: 45.00631450624027
        add_auc: 45.00631450624027
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 94.80900929254778
      obj_000005:
        instances: 38
        adds_auc: 69.05970322765339
        adds_below_2cm: 52.63157894736842
        addx_auc: 43.49131310913336
        add_auc: 43.49131310913336
        addx_below_0.1d: 15.789473684210526
        rotation_error_median_deg: 71.27975578648962
      obj_000006:
        instances: 42
        adds_auc: 75.55381376954007
        adds_below_2cm: 76.19047619047619
        addx_auc: 43.5591354711607
        add_auc: 43.5591354711607
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 148.6324829384326
      obj_000010:
        instances: 41
        adds_auc: 71.08539353110494
        adds_below_2cm: 60.97560975609756
        addx_auc: 54.637732603746244
        add_auc: 54.637732603746244
        addx_below_0.1d: 39.02439024390244
        rotation_error_median_deg: 35.930045489859396
      obj_000012:
        instances: 40
        adds_auc: 68.85611554349647
        adds_below_2cm: 37.5
        addx_auc: 23.853353979390494
        add_auc: 23.853353979390494
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 99.53358247213033

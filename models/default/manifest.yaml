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
  commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  export_commit: b287432c0faaa471a25dc5dc974a7a6ce0c57479
  steps: 2538
  wall_time_s: 900.3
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
  steps_in_all: 27353
  wall_time_s_in_all: 8341.3
  parity_max_abs:
    estimator: 3.814697265625e-06
    segmentation: 1.1444091796875e-05
    refiner: 1.862645149230957e-09
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 89.56657664964149
        adds_below_2cm: 91.16161616161617
        addx_auc: 77.9634826442683
        add_auc: 58.857738093631504
        addx_below_0.1d: 70.95959595959596
        rotation_error_median_deg: 45.669682601141204
      obj_000001:
        instances: 78
        adds_auc: 92.54363895874727
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.54363895874727
        add_auc: 41.423611398892405
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 145.34147920801547
      obj_000002:
        instances: 85
        adds_auc: 88.27985341730879
        adds_below_2cm: 91.76470588235294
        addx_auc: 71.3458456928673
        add_auc: 71.3458456928673
        addx_below_0.1d: 51.76470588235295
        rotation_error_median_deg: 17.51213010144353
      obj_000003:
        instances: 78
        adds_auc: 92.5902018882827
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.5902018882827
        add_auc: 48.330824863184944
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 137.92158813719243
      obj_000004:
        instances: 73
        adds_auc: 93.34239601310486
        adds_below_2cm: 94.52054794520548
        addx_auc: 83.27987006747134
        add_auc: 83.27987006747134
        addx_below_0.1d: 84.93150684931507
        rotation_error_median_deg: 9.49065406013662
      obj_000005:
        instances: 82
        adds_auc: 82.95733507320435
        adds_below_2cm: 78.04878048780488
        addx_auc: 55.00540526351902
        add_auc: 55.00540526351902
        addx_below_0.1d: 37.80487804878049
        rotation_error_median_deg: 29.247031745580284
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 89.92750457241634
        adds_below_2cm: 91.66666666666666
        addx_auc: 78.78654726416838
        add_auc: 59.64779957707624
        addx_below_0.1d: 71.21212121212122
        rotation_error_median_deg: 45.651101115540854
      obj_000001:
        instances: 78
        adds_auc: 92.67807929656976
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.67807929656976
        add_auc: 41.500503932758086
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 145.73450801435084
      obj_000002:
        instances: 85
        adds_auc: 88.55994294687439
        adds_below_2cm: 91.76470588235294
        addx_auc: 72.0732195738533
        add_auc: 72.0732195738533
        addx_below_0.1d: 52.94117647058824
        rotation_error_median_deg: 15.821497072748098
      obj_000003:
        instances: 78
        adds_auc: 92.68466907192465
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.68466907192465
        add_auc: 48.31548982197849
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 136.40645033701483
      obj_000004:
        instances: 73
        adds_auc: 93.67291995908913
        adds_below_2cm: 94.52054794520548
        addx_auc: 84.0248488688852
        add_auc: 84.0248488688852
        addx_below_0.1d: 84.93150684931507
        rotation_error_median_deg: 9.21770997913935
      obj_000005:
        instances: 82
        adds_auc: 83.83758627735968
        adds_below_2cm: 80.48780487804879
        addx_auc: 57.26022664222066
        add_auc: 57.26022664222066
        addx_below_0.1d: 37.80487804878049
        rotation_error_median_deg: 24.375557752909902
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 89.85689023483978
        adds_below_2cm: 92.17171717171718
        addx_auc: 78.76545924509466
        add_auc: 59.64378458078509
        addx_below_0.1d: 71.46464646464646
        rotation_error_median_deg: 45.94462788528222
      obj_000001:
        instances: 78
        adds_auc: 92.63856804829712
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.63856804829712
        add_auc: 41.52160266180683
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 146.12997661877887
      obj_000002:
        instances: 85
        adds_auc: 88.3287206028712
        adds_below_2cm: 91.76470588235294
        addx_auc: 71.92018586921654
        add_auc: 71.92018586921654
        addx_below_0.1d: 51.76470588235295
        rotation_error_median_deg: 16.171870389863408
      obj_000003:
        instances: 78
        adds_auc: 92.60371076611581
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.60371076611581
        add_auc: 48.2552397142217
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 135.59700251327152
      obj_000004:
        instances: 73
        adds_auc: 93.48358239409369
        adds_below_2cm: 94.52054794520548
        addx_auc: 83.67626562330128
        add_auc: 83.67626562330128
        addx_below_0.1d: 84.93150684931507
        rotation_error_median_deg: 9.057402509616646
      obj_000005:
        instances: 82
        adds_auc: 83.99804148840055
        adds_below_2cm: 82.92682926829268
        addx_auc: 57.78462136182097
        add_auc: 57.78462136182097
        addx_below_0.1d: 40.243902439024396
        rotation_error_median_deg: 24.06793443003994
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 87.36768693918553
        adds_below_2cm: 88.13131313131312
        addx_auc: 76.55192952905256
        add_auc: 57.963069313932834
        addx_below_0.1d: 68.93939393939394
        rotation_error_median_deg: 40.72231521169016
      obj_000001:
        instances: 78
        adds_auc: 91.36105382846522
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.36105382846522
        add_auc: 41.01155939370361
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 146.0699138204162
      obj_000002:
        instances: 85
        adds_auc: 86.53077029386974
        adds_below_2cm: 85.88235294117646
        addx_auc: 70.62258489426343
        add_auc: 70.62258489426343
        addx_below_0.1d: 48.23529411764706
        rotation_error_median_deg: 18.421005605820564
      obj_000003:
        instances: 78
        adds_auc: 89.08863243595924
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.08863243595924
        add_auc: 46.600346497715854
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 137.9889394362101
      obj_000004:
        instances: 73
        adds_auc: 90.50157387660474
        adds_below_2cm: 90.41095890410958
        addx_auc: 80.1659847131317
        add_auc: 80.1659847131317
        addx_below_0.1d: 76.71232876712328
        rotation_error_median_deg: 9.516948612265994
      obj_000005:
        instances: 82
        adds_auc: 81.21183517465782
        adds_below_2cm: 78.04878048780488
        addx_auc: 56.18954482416483
        add_auc: 56.18954482416483
        addx_below_0.1d: 41.46341463414634
        rotation_error_median_deg: 27.133190813228477
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 87.78734953200204
        adds_below_2cm: 89.39393939393939
        addx_auc: 77.37579853785354
        add_auc: 58.75299417852135
        addx_below_0.1d: 70.2020202020202
        rotation_error_median_deg: 37.91333195686747
      obj_000001:
        instances: 78
        adds_auc: 91.48177798572567
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.48177798572567
        add_auc: 41.08219259132442
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 146.35196928039878
      obj_000002:
        instances: 85
        adds_auc: 86.88362714927788
        adds_below_2cm: 87.05882352941177
        addx_auc: 71.36124734835467
        add_auc: 71.36124734835467
        addx_below_0.1d: 50.588235294117645
        rotation_error_median_deg: 17.247013666362886
      obj_000003:
        instances: 78
        adds_auc: 89.20331033906048
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.20331033906048
        add_auc: 46.594940512382124
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 137.37305074523567
      obj_000004:
        instances: 73
        adds_auc: 91.06831559532236
        adds_below_2cm: 90.41095890410958
        addx_auc: 81.04830017644332
        add_auc: 81.04830017644332
        addx_below_0.1d: 76.71232876712328
        rotation_error_median_deg: 9.184554354142865
      obj_000005:
        instances: 82
        adds_auc: 82.08212437998714
        adds_below_2cm: 82.92682926829268
        addx_auc: 58.326334572971795
        add_auc: 58.326334572971795
        addx_below_0.1d: 45.1219512195122
        rotation_error_median_deg: 22.678063947018053
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 87.74243670988646
        adds_below_2cm: 89.39393939393939
        addx_auc: 77.3540882164829
        add_auc: 58.7497085797139
        addx_below_0.1d: 69.94949494949495
        rotation_error_median_deg: 37.07068666052307
      obj_000001:
        instances: 78
        adds_auc: 91.43251932183006
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.43251932183006
        add_auc: 41.106110203035435
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 146.38186858229193
      obj_000002:
        instances: 85
        adds_auc: 86.61080081670653
        adds_below_2cm: 87.05882352941177
        addx_auc: 71.08029275948398
        add_auc: 71.08029275948398
        addx_below_0.1d: 48.23529411764706
        rotation_error_median_deg: 17.00282525285262
      obj_000003:
        instances: 78
        adds_auc: 89.13324612747519
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.13324612747519
        add_auc: 46.54812947681279
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 137.84517407332442
      obj_000004:
        instances: 73
        adds_auc: 91.09420754574718
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.02481177749294
        add_auc: 81.02481177749294
        addx_below_0.1d: 75.34246575342466
        rotation_error_median_deg: 8.859403263109114
      obj_000005:
        instances: 82
        adds_auc: 82.2200909877032
        adds_below_2cm: 81.70731707317073
        addx_auc: 58.731636859538916
        add_auc: 58.731636859538916
        addx_below_0.1d: 47.5609756097561
        rotation_error_median_deg: 21.81428768754652

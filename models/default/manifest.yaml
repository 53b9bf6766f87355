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
  commit: 160869f5539c5adf1e9c2a4f35344439a36f85eb
  export_commit: 160869f5539c5adf1e9c2a4f35344439a36f85eb
  steps: 10148
  wall_time_s: 1620.2
  lineage:
  - checkpoint: models/default (model folder)
    steps: 8625
    wall_time_s: 1500.1
    commit: c6cc1095dc13a52b019523363dc53d689ac34644
  - checkpoint: runs/imported/pose.pt
    steps: 0
    wall_time_s: 0.0
    commit: 6afa119d4a39ba02007bced2311b65f1ba8c18a5+dirty
  - checkpoint: runs/anneal/pose_last.pt
    steps: 1747
    wall_time_s: 900.1
    commit: 95562f6f5e494e86e5fec13098e6b8f390b7f6a5+dirty
  steps_in_all: 20520
  wall_time_s_in_all: 4020.4
  parity_max_abs:
    estimator: 1.9073486328125e-06
    segmentation: 1.1444091796875e-05
    refiner: 7.450580596923828e-09
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 88.68415298107405
        adds_below_2cm: 89.39393939393939
        addx_auc: 75.15801998697675
        add_auc: 55.85443597801398
        addx_below_0.1d: 63.888888888888886
        rotation_error_median_deg: 63.486146141952545
      obj_000001:
        instances: 78
        adds_auc: 92.40416525626095
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.40416525626095
        add_auc: 40.41696621814433
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 150.58949586400382
      obj_000002:
        instances: 85
        adds_auc: 86.66857527352336
        adds_below_2cm: 87.05882352941177
        addx_auc: 66.62426938717742
        add_auc: 66.62426938717742
        addx_below_0.1d: 44.70588235294118
        rotation_error_median_deg: 19.74645825859862
      obj_000003:
        instances: 78
        adds_auc: 92.6131358195223
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.6131358195223
        add_auc: 48.17928115333376
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 136.89444810390188
      obj_000004:
        instances: 73
        adds_auc: 91.63661488218783
        adds_below_2cm: 91.78082191780823
        addx_auc: 80.13665046304763
        add_auc: 80.13665046304763
        addx_below_0.1d: 68.4931506849315
        rotation_error_median_deg: 9.980857110738759
      obj_000005:
        instances: 82
        adds_auc: 82.12561656453452
        adds_below_2cm: 76.82926829268293
        addx_auc: 49.25242752146959
        add_auc: 49.25242752146959
        addx_below_0.1d: 25.609756097560975
        rotation_error_median_deg: 52.80418549992508
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 89.15637861294118
        adds_below_2cm: 90.65656565656566
        addx_auc: 76.12869581039098
        add_auc: 56.81280597065733
        addx_below_0.1d: 65.9090909090909
        rotation_error_median_deg: 60.87346193354346
      obj_000001:
        instances: 78
        adds_auc: 92.50705290071087
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.50705290071087
        add_auc: 40.55665657964846
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 148.02308774647986
      obj_000002:
        instances: 85
        adds_auc: 87.40134452503753
        adds_below_2cm: 87.05882352941177
        addx_auc: 68.09478604049379
        add_auc: 68.09478604049379
        addx_below_0.1d: 45.88235294117647
        rotation_error_median_deg: 18.080250448106664
      obj_000003:
        instances: 78
        adds_auc: 92.68497382814473
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.68497382814473
        add_auc: 48.1530233912009
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 134.98305506302418
      obj_000004:
        instances: 73
        adds_auc: 92.24159001226437
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.04430005423933
        add_auc: 81.04430005423933
        addx_below_0.1d: 71.23287671232876
        rotation_error_median_deg: 9.954644261069772
      obj_000005:
        instances: 82
        adds_auc: 82.95363755001831
        adds_below_2cm: 82.92682926829268
        addx_auc: 51.47410217857209
        add_auc: 51.47410217857209
        addx_below_0.1d: 31.70731707317073
        rotation_error_median_deg: 40.75082478858276
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 89.14300692676652
        adds_below_2cm: 90.15151515151516
        addx_auc: 76.08325220815092
        add_auc: 56.80737652666736
        addx_below_0.1d: 64.8989898989899
        rotation_error_median_deg: 58.77662095013063
      obj_000001:
        instances: 78
        adds_auc: 92.42084476241608
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.42084476241608
        add_auc: 40.67292628211761
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 145.37848055413912
      obj_000002:
        instances: 85
        adds_auc: 87.26831012260145
        adds_below_2cm: 88.23529411764706
        addx_auc: 67.9367796355262
        add_auc: 67.9367796355262
        addx_below_0.1d: 45.88235294117647
        rotation_error_median_deg: 18.67761086369098
      obj_000003:
        instances: 78
        adds_auc: 92.61514968077044
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.61514968077044
        add_auc: 48.08245260107927
        addx_below_0.1d: 91.02564102564102
        rotation_error_median_deg: 136.83371148745653
      obj_000004:
        instances: 73
        adds_auc: 92.46909509742002
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.14935526115036
        add_auc: 81.14935526115036
        addx_below_0.1d: 69.86301369863014
        rotation_error_median_deg: 10.049452870194024
      obj_000005:
        instances: 82
        adds_auc: 82.98206081265394
        adds_below_2cm: 79.26829268292683
        addx_auc: 51.39251479489935
        add_auc: 51.39251479489935
        addx_below_0.1d: 26.82926829268293
        rotation_error_median_deg: 36.37821606207058
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 86.63448099294959
        adds_below_2cm: 86.86868686868688
        addx_auc: 73.41445207661798
        add_auc: 54.63882918265992
        addx_below_0.1d: 61.36363636363637
        rotation_error_median_deg: 63.591445691619604
      obj_000001:
        instances: 78
        adds_auc: 91.12672379549036
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.12672379549036
        add_auc: 39.937298647572796
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 147.46430042472338
      obj_000002:
        instances: 85
        adds_auc: 85.42172256463388
        adds_below_2cm: 83.52941176470588
        addx_auc: 65.89393264673961
        add_auc: 65.89393264673961
        addx_below_0.1d: 41.17647058823529
        rotation_error_median_deg: 20.048962488969007
      obj_000003:
        instances: 78
        adds_auc: 88.93846274478277
        adds_below_2cm: 92.3076923076923
        addx_auc: 88.93846274478277
        add_auc: 46.32647670640972
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 140.62258751879585
      obj_000004:
        instances: 73
        adds_auc: 88.6429535817338
        adds_below_2cm: 84.93150684931507
        addx_auc: 76.67233171079651
        add_auc: 76.67233171079651
        addx_below_0.1d: 60.273972602739725
        rotation_error_median_deg: 10.289723028527934
      obj_000005:
        instances: 82
        adds_auc: 80.87564561072338
        adds_below_2cm: 79.26829268292683
        addx_auc: 49.38391839515172
        add_auc: 49.38391839515172
        addx_below_0.1d: 26.82926829268293
        rotation_error_median_deg: 53.82598928436015
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 87.16557748642379
        adds_below_2cm: 87.62626262626263
        addx_auc: 74.48082161362323
        add_auc: 55.69039312394587
        addx_below_0.1d: 63.13131313131313
        rotation_error_median_deg: 60.215549326164904
      obj_000001:
        instances: 78
        adds_auc: 91.24043717374671
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.24043717374671
        add_auc: 40.06653297829344
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 147.5672729113379
      obj_000002:
        instances: 85
        adds_auc: 86.09577523313288
        adds_below_2cm: 83.52941176470588
        addx_auc: 67.19148273601706
        add_auc: 67.19148273601706
        addx_below_0.1d: 47.05882352941176
        rotation_error_median_deg: 21.361230761222686
      obj_000003:
        instances: 78
        adds_auc: 89.02687386739811
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.02687386739811
        add_auc: 46.32730019739083
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 137.98815162948335
      obj_000004:
        instances: 73
        adds_auc: 89.46780938255381
        adds_below_2cm: 86.3013698630137
        addx_auc: 77.78494318561671
        add_auc: 77.78494318561671
        addx_below_0.1d: 60.273972602739725
        rotation_error_median_deg: 9.862836054740995
      obj_000005:
        instances: 82
        adds_auc: 81.79489204223515
        adds_below_2cm: 81.70731707317073
        addx_auc: 51.81620359549029
        add_auc: 51.81620359549029
        addx_below_0.1d: 29.268292682926827
        rotation_error_median_deg: 43.38837611543588
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 87.20912061597832
        adds_below_2cm: 87.62626262626263
        addx_auc: 74.48531046600827
        add_auc: 55.729917160380246
        addx_below_0.1d: 61.111111111111114
        rotation_error_median_deg: 58.20542009761865
      obj_000001:
        instances: 78
        adds_auc: 91.15362433598636
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.15362433598636
        add_auc: 40.16800681101086
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 146.96952503341652
      obj_000002:
        instances: 85
        adds_auc: 85.96983153918906
        adds_below_2cm: 85.88235294117646
        addx_auc: 67.29402430671023
        add_auc: 67.29402430671023
        addx_below_0.1d: 42.35294117647059
        rotation_error_median_deg: 19.609132946286888
      obj_000003:
        instances: 78
        adds_auc: 88.98518885357072
        adds_below_2cm: 92.3076923076923
        addx_auc: 88.98518885357072
        add_auc: 46.28035927371854
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 137.22153945451706
      obj_000004:
        instances: 73
        adds_auc: 89.8972353852659
        adds_below_2cm: 86.3013698630137
        addx_auc: 78.14838437875589
        add_auc: 78.14838437875589
        addx_below_0.1d: 56.16438356164384
        rotation_error_median_deg: 10.078069897774997
      obj_000005:
        instances: 82
        adds_auc: 81.8407006161425
        adds_below_2cm: 79.26829268292683
        addx_auc: 51.65397338684499
        add_auc: 51.65397338684499
        addx_below_0.1d: 26.82926829268293
        rotation_error_median_deg: 38.44461520995286

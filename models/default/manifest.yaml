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
  commit: c6cc1095dc13a52b019523363dc53d689ac34644
  export_commit: c6cc1095dc13a52b019523363dc53d689ac34644
  steps: 8625
  wall_time_s: 1500.1
  parity_max_abs:
    estimator: 3.814697265625e-06
    segmentation: 1.52587890625e-05
    refiner: 2.9802322387695312e-08
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 87.787179396216
        adds_below_2cm: 87.87878787878788
        addx_auc: 72.43152883358242
        add_auc: 53.69024739796332
        addx_below_0.1d: 57.32323232323232
        rotation_error_median_deg: 69.56018391898286
      obj_000001:
        instances: 78
        adds_auc: 91.79869646673556
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.79869646673556
        add_auc: 42.32763837530828
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 133.75008011462893
      obj_000002:
        instances: 85
        adds_auc: 85.99821234652089
        adds_below_2cm: 84.70588235294117
        addx_auc: 64.18917616259773
        add_auc: 64.18917616259773
        addx_below_0.1d: 35.294117647058826
        rotation_error_median_deg: 24.26680069685493
      obj_000003:
        instances: 78
        adds_auc: 92.15343904254121
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.15343904254121
        add_auc: 48.050520323156434
        addx_below_0.1d: 87.17948717948718
        rotation_error_median_deg: 138.0961797683192
      obj_000004:
        instances: 73
        adds_auc: 90.58058935270394
        adds_below_2cm: 89.04109589041096
        addx_auc: 75.32229387277565
        add_auc: 75.32229387277565
        addx_below_0.1d: 58.9041095890411
        rotation_error_median_deg: 13.418526387325578
      obj_000005:
        instances: 82
        adds_auc: 80.69344607516499
        adds_below_2cm: 74.39024390243902
        addx_auc: 43.95582719968347
        add_auc: 43.95582719968347
        addx_below_0.1d: 15.853658536585366
        rotation_error_median_deg: 66.683220469583
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 88.32405002807906
        adds_below_2cm: 89.14141414141415
        addx_auc: 73.792474183432
        add_auc: 54.931437294880695
        addx_below_0.1d: 61.111111111111114
        rotation_error_median_deg: 67.74794347630896
      obj_000001:
        instances: 78
        adds_auc: 92.30004761093991
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.30004761093991
        add_auc: 42.45778999561113
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 134.31690163071187
      obj_000002:
        instances: 85
        adds_auc: 86.63595450598616
        adds_below_2cm: 87.05882352941177
        addx_auc: 66.11833644653595
        add_auc: 66.11833644653595
        addx_below_0.1d: 44.70588235294118
        rotation_error_median_deg: 20.46221758643928
      obj_000003:
        instances: 78
        adds_auc: 92.51896586741283
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.51896586741283
        add_auc: 48.179191306093884
        addx_below_0.1d: 87.17948717948718
        rotation_error_median_deg: 134.69053011531884
      obj_000004:
        instances: 73
        adds_auc: 91.00654902738515
        adds_below_2cm: 89.04109589041096
        addx_auc: 77.15913464664078
        add_auc: 77.15913464664078
        addx_below_0.1d: 65.75342465753424
        rotation_error_median_deg: 11.103974408174807
      obj_000005:
        instances: 82
        adds_auc: 81.41092873120299
        adds_below_2cm: 78.04878048780488
        addx_auc: 46.04821025710227
        add_auc: 46.04821025710227
        addx_below_0.1d: 18.29268292682927
        rotation_error_median_deg: 60.36739312018018
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 88.18728678535889
        adds_below_2cm: 90.15151515151516
        addx_auc: 73.5565091848843
        add_auc: 54.675147999397566
        addx_below_0.1d: 60.858585858585855
        rotation_error_median_deg: 68.03327336799478
      obj_000001:
        instances: 78
        adds_auc: 92.41750530079229
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.41750530079229
        add_auc: 42.45548917306081
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 134.96853928283622
      obj_000002:
        instances: 85
        adds_auc: 86.33133905819417
        adds_below_2cm: 87.05882352941177
        addx_auc: 65.50119640819283
        add_auc: 65.50119640819283
        addx_below_0.1d: 43.529411764705884
        rotation_error_median_deg: 22.743687805722935
      obj_000003:
        instances: 78
        adds_auc: 92.47416504888683
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.47416504888683
        add_auc: 48.14800356280775
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 135.94852816529612
      obj_000004:
        instances: 73
        adds_auc: 90.56159235813868
        adds_below_2cm: 90.41095890410958
        addx_auc: 76.51352936667631
        add_auc: 76.51352936667631
        addx_below_0.1d: 60.273972602739725
        rotation_error_median_deg: 11.992289861849446
      obj_000005:
        instances: 82
        adds_auc: 81.41977719229567
        adds_below_2cm: 81.70731707317073
        addx_auc: 46.06731016812111
        add_auc: 46.06731016812111
        addx_below_0.1d: 20.73170731707317
        rotation_error_median_deg: 58.746649334253455
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 85.84629915976188
        adds_below_2cm: 86.36363636363636
        addx_auc: 70.81312333024256
        add_auc: 52.77702932686649
        addx_below_0.1d: 55.05050505050505
        rotation_error_median_deg: 67.33376416236753
      obj_000001:
        instances: 78
        adds_auc: 89.22724252973104
        adds_below_2cm: 93.58974358974359
        addx_auc: 89.22724252973104
        add_auc: 41.7395453432281
        addx_below_0.1d: 91.02564102564102
        rotation_error_median_deg: 129.74575243639484
      obj_000002:
        instances: 85
        adds_auc: 84.58320577823902
        adds_below_2cm: 83.52941176470588
        addx_auc: 63.27716283349599
        add_auc: 63.27716283349599
        addx_below_0.1d: 32.94117647058823
        rotation_error_median_deg: 24.461226876360698
      obj_000003:
        instances: 78
        adds_auc: 88.67885944236976
        adds_below_2cm: 92.3076923076923
        addx_auc: 88.67885944236976
        add_auc: 46.196083056813634
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 139.07649463594603
      obj_000004:
        instances: 73
        adds_auc: 88.90983227614183
        adds_below_2cm: 87.67123287671232
        addx_auc: 73.32369784060228
        add_auc: 73.32369784060228
        addx_below_0.1d: 50.68493150684932
        rotation_error_median_deg: 15.13869288781445
      obj_000005:
        instances: 82
        adds_auc: 79.6821484497829
        adds_below_2cm: 75.60975609756098
        addx_auc: 44.515150825151494
        add_auc: 44.515150825151494
        addx_below_0.1d: 15.853658536585366
        rotation_error_median_deg: 66.36121694853904
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 86.36299282703528
        adds_below_2cm: 86.61616161616162
        addx_auc: 72.21996233496387
        add_auc: 54.085440715591126
        addx_below_0.1d: 59.34343434343434
        rotation_error_median_deg: 66.44852660684417
      obj_000001:
        instances: 78
        adds_auc: 89.67615478672583
        adds_below_2cm: 93.58974358974359
        addx_auc: 89.67615478672583
        add_auc: 41.87191795915105
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 130.42169538286373
      obj_000002:
        instances: 85
        adds_auc: 85.24147647089781
        adds_below_2cm: 83.52941176470588
        addx_auc: 65.22662579559983
        add_auc: 65.22662579559983
        addx_below_0.1d: 41.17647058823529
        rotation_error_median_deg: 21.475906746034696
      obj_000003:
        instances: 78
        adds_auc: 88.99195111786973
        adds_below_2cm: 92.3076923076923
        addx_auc: 88.99195111786973
        add_auc: 46.330546466302856
        addx_below_0.1d: 87.17948717948718
        rotation_error_median_deg: 134.90835425174043
      obj_000004:
        instances: 73
        adds_auc: 89.32084689987215
        adds_below_2cm: 87.67123287671232
        addx_auc: 75.37897014842933
        add_auc: 75.37897014842933
        addx_below_0.1d: 57.534246575342465
        rotation_error_median_deg: 11.659898529093923
      obj_000005:
        instances: 82
        adds_auc: 80.36966663787403
        adds_below_2cm: 76.82926829268293
        addx_auc: 46.82130926240405
        add_auc: 46.82130926240405
        addx_below_0.1d: 21.951219512195124
        rotation_error_median_deg: 63.691614284365414
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 86.19955661031253
        adds_below_2cm: 86.36363636363636
        addx_auc: 72.10437469631724
        add_auc: 53.95590078386311
        addx_below_0.1d: 58.333333333333336
        rotation_error_median_deg: 65.11593128212694
      obj_000001:
        instances: 78
        adds_auc: 89.783920177845
        adds_below_2cm: 93.58974358974359
        addx_auc: 89.783920177845
        add_auc: 41.872563798896785
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 131.09361401947973
      obj_000002:
        instances: 85
        adds_auc: 84.92659946748279
        adds_below_2cm: 83.52941176470588
        addx_auc: 64.67074465258202
        add_auc: 64.67074465258202
        addx_below_0.1d: 36.470588235294116
        rotation_error_median_deg: 21.937879239757592
      obj_000003:
        instances: 78
        adds_auc: 88.93696242369673
        adds_below_2cm: 92.3076923076923
        addx_auc: 88.93696242369673
        add_auc: 46.31476307095602
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 134.59917340563368
      obj_000004:
        instances: 73
        adds_auc: 88.70420699943557
        adds_below_2cm: 84.93150684931507
        addx_auc: 74.94739391860408
        add_auc: 74.94739391860408
        addx_below_0.1d: 58.9041095890411
        rotation_error_median_deg: 11.67838985823565
      obj_000005:
        instances: 82
        adds_auc: 80.39953627874263
        adds_below_2cm: 78.04878048780488
        addx_auc: 47.1210186475559
        add_auc: 47.1210186475559
        addx_below_0.1d: 18.29268292682927
        rotation_error_median_deg: 55.409743705659565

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
        - 32
        - 64
        - 128
        - 256
        blocks:
        - 2
        - 2
        - 2
        - 2
        psp_out: 512
        up:
        - 128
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
      - 256
      - 512
      heads:
      - 256
      - 128
      refiner_heads:
      - 256
      - 128
      segmentation:
        widths:
        - 16
        - 32
        - 64
        - 128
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
  commit: 350112bf1d2a6db121da29f5fb0a439cc5de8299
  export_commit: 350112bf1d2a6db121da29f5fb0a439cc5de8299
  steps: 4947
  wall_time_s: 5700.2
  parity_max_abs:
    estimator: 4.76837158203125e-06
    segmentation: 6.973743438720703e-06
    refiner: 8.940696716308594e-08
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 86.38808428005558
        adds_below_2cm: 84.34343434343434
        addx_auc: 62.92108174502076
        add_auc: 42.69088516308217
        addx_below_0.1d: 46.21212121212121
        rotation_error_median_deg: 100.6941212877772
      obj_000001:
        instances: 78
        adds_auc: 90.31047340080681
        adds_below_2cm: 96.15384615384616
        addx_auc: 90.31047340080681
        add_auc: 31.44543035265302
        addx_below_0.1d: 91.02564102564102
        rotation_error_median_deg: 172.0334936388567
      obj_000002:
        instances: 85
        adds_auc: 84.45419656572733
        adds_below_2cm: 81.17647058823529
        addx_auc: 57.56179999082973
        add_auc: 57.56179999082973
        addx_below_0.1d: 17.647058823529413
        rotation_error_median_deg: 34.546619788159575
      obj_000003:
        instances: 78
        adds_auc: 91.04664076170741
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.04664076170741
        add_auc: 48.755566305519565
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 166.64600232496565
      obj_000004:
        instances: 73
        adds_auc: 90.03051188906997
        adds_below_2cm: 87.67123287671232
        addx_auc: 43.91467441761433
        add_auc: 43.91467441761433
        addx_below_0.1d: 32.87671232876712
        rotation_error_median_deg: 63.93271286017743
      obj_000005:
        instances: 82
        adds_auc: 78.55600671381276
        adds_below_2cm: 62.19512195121951
        addx_auc: 35.411659070508236
        add_auc: 35.411659070508236
        addx_below_0.1d: 3.6585365853658534
        rotation_error_median_deg: 77.12623520802356
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 88.5339699752624
        adds_below_2cm: 90.65656565656566
        addx_auc: 65.06249865454909
        add_auc: 46.88864063144288
        addx_below_0.1d: 49.24242424242424
        rotation_error_median_deg: 99.81178747590872
      obj_000001:
        instances: 78
        adds_auc: 91.34275142852627
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.34275142852627
        add_auc: 42.92105376808566
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 146.1648135022679
      obj_000002:
        instances: 85
        adds_auc: 86.32894491421067
        adds_below_2cm: 85.88235294117646
        addx_auc: 61.334332055372556
        add_auc: 61.334332055372556
        addx_below_0.1d: 23.52941176470588
        rotation_error_median_deg: 34.91453219740065
      obj_000003:
        instances: 78
        adds_auc: 91.93141715066054
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.93141715066054
        add_auc: 49.55423914728251
        addx_below_0.1d: 89.74358974358975
        rotation_error_median_deg: 146.54285242887786
      obj_000004:
        instances: 73
        adds_auc: 92.04015657766892
        adds_below_2cm: 90.41095890410958
        addx_auc: 42.094927408822485
        add_auc: 42.094927408822485
        addx_below_0.1d: 35.61643835616438
        rotation_error_median_deg: 163.5282419938096
      obj_000005:
        instances: 82
        adds_auc: 83.11364503831936
        adds_below_2cm: 86.58536585365853
        addx_auc: 41.63647645568563
        add_auc: 41.63647645568563
        addx_below_0.1d: 7.317073170731707
        rotation_error_median_deg: 73.7379930780435
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 88.6478751996382
        adds_below_2cm: 92.17171717171718
        addx_auc: 65.57704472597558
        add_auc: 45.117830690620394
        addx_below_0.1d: 50.252525252525245
        rotation_error_median_deg: 107.84708053011121
      obj_000001:
        instances: 78
        adds_auc: 91.21967030414369
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.21967030414369
        add_auc: 31.77121897531266
        addx_below_0.1d: 93.58974358974359
        rotation_error_median_deg: 172.16149520101226
      obj_000002:
        instances: 85
        adds_auc: 85.7198713737751
        adds_below_2cm: 88.23529411764706
        addx_auc: 58.987048120872096
        add_auc: 58.987048120872096
        addx_below_0.1d: 17.647058823529413
        rotation_error_median_deg: 42.605129809415786
      obj_000003:
        instances: 78
        adds_auc: 92.15405286375812
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.15405286375812
        add_auc: 49.28799184149209
        addx_below_0.1d: 91.02564102564102
        rotation_error_median_deg: 168.3414226710198
      obj_000004:
        instances: 73
        adds_auc: 92.65721360543175
        adds_below_2cm: 91.78082191780823
        addx_auc: 47.13563318340545
        add_auc: 47.13563318340545
        addx_below_0.1d: 42.465753424657535
        rotation_error_median_deg: 64.69646171706461
      obj_000005:
        instances: 82
        adds_auc: 83.60071895403196
        adds_below_2cm: 89.02439024390245
        addx_auc: 41.85671228269099
        add_auc: 41.85671228269099
        addx_below_0.1d: 10.975609756097562
        rotation_error_median_deg: 82.73118421038029
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 71.71255780926906
        adds_below_2cm: 65.15151515151516
        addx_auc: 47.22912353220855
        add_auc: 30.738413159995147
        addx_below_0.1d: 27.525252525252526
        rotation_error_median_deg: 116.89624739330877
      obj_000001:
        instances: 78
        adds_auc: 77.50182269532581
        adds_below_2cm: 73.07692307692307
        addx_auc: 77.50182269532581
        add_auc: 24.765210880013193
        addx_below_0.1d: 58.97435897435898
        rotation_error_median_deg: 166.25394676473306
      obj_000002:
        instances: 85
        adds_auc: 68.87803616353636
        adds_below_2cm: 55.294117647058826
        addx_auc: 38.59995881068208
        add_auc: 38.59995881068208
        addx_below_0.1d: 11.76470588235294
        rotation_error_median_deg: 55.51207129293249
      obj_000003:
        instances: 78
        adds_auc: 64.80971536479629
        adds_below_2cm: 65.38461538461539
        addx_auc: 64.80971536479629
        add_auc: 34.25370923060612
        addx_below_0.1d: 47.43589743589743
        rotation_error_median_deg: 157.8589316790199
      obj_000004:
        instances: 73
        adds_auc: 81.35435297369145
        adds_below_2cm: 79.45205479452055
        addx_auc: 32.60126968583998
        add_auc: 32.60126968583998
        addx_below_0.1d: 17.80821917808219
        rotation_error_median_deg: 123.35156774916015
      obj_000005:
        instances: 82
        adds_auc: 69.77114147233755
        adds_below_2cm: 54.87804878048781
        addx_auc: 27.642157685036334
        add_auc: 27.642157685036334
        addx_below_0.1d: 3.6585365853658534
        rotation_error_median_deg: 94.03363333919582
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 73.87098793854688
        adds_below_2cm: 70.45454545454545
        addx_auc: 50.79423928701621
        add_auc: 36.581403483958006
        addx_below_0.1d: 34.090909090909086
        rotation_error_median_deg: 102.93495034835257
      obj_000001:
        instances: 78
        adds_auc: 79.33328439014193
        adds_below_2cm: 76.92307692307693
        addx_auc: 79.33328439014193
        add_auc: 36.00487034741401
        addx_below_0.1d: 65.38461538461539
        rotation_error_median_deg: 138.63516702788525
      obj_000002:
        instances: 85
        adds_auc: 71.80134634667237
        adds_below_2cm: 61.1764705882353
        addx_auc: 41.938473108457025
        add_auc: 41.938473108457025
        addx_below_0.1d: 14.117647058823529
        rotation_error_median_deg: 56.02471341535755
      obj_000003:
        instances: 78
        adds_auc: 65.46028716371805
        adds_below_2cm: 67.94871794871796
        addx_auc: 65.46028716371805
        add_auc: 37.60808055028927
        addx_below_0.1d: 53.84615384615385
        rotation_error_median_deg: 125.76254174293558
      obj_000004:
        instances: 73
        adds_auc: 83.92044058553145
        adds_below_2cm: 82.1917808219178
        addx_auc: 40.44518536184803
        add_auc: 40.44518536184803
        addx_below_0.1d: 34.24657534246575
        rotation_error_median_deg: 122.25137937215757
      obj_000005:
        instances: 82
        adds_auc: 73.15704049752469
        adds_below_2cm: 65.85365853658537
        addx_auc: 31.684876095501856
        add_auc: 31.684876095501856
        addx_below_0.1d: 6.097560975609756
        rotation_error_median_deg: 90.00375614078601
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 74.31516756314142
        adds_below_2cm: 70.45454545454545
        addx_auc: 49.72297035356538
        add_auc: 32.900483403701415
        addx_below_0.1d: 32.323232323232325
        rotation_error_median_deg: 122.89021351164405
      obj_000001:
        instances: 78
        adds_auc: 79.67516331743607
        adds_below_2cm: 76.92307692307693
        addx_auc: 79.67516331743607
        add_auc: 26.275182364893702
        addx_below_0.1d: 64.1025641025641
        rotation_error_median_deg: 166.12225104714904
      obj_000002:
        instances: 85
        adds_auc: 71.91360593517857
        adds_below_2cm: 62.35294117647059
        addx_auc: 40.716671567061255
        add_auc: 40.716671567061255
        addx_below_0.1d: 12.941176470588237
        rotation_error_median_deg: 64.67741086855334
      obj_000003:
        instances: 78
        adds_auc: 65.98363782995834
        adds_below_2cm: 64.1025641025641
        addx_auc: 65.98363782995834
        add_auc: 34.33280730712098
        addx_below_0.1d: 52.56410256410257
        rotation_error_median_deg: 156.22166278867945
      obj_000004:
        instances: 73
        adds_auc: 84.39245017686939
        adds_below_2cm: 82.1917808219178
        addx_auc: 35.02927641120127
        add_auc: 35.02927641120127
        addx_below_0.1d: 27.397260273972602
        rotation_error_median_deg: 142.44256944065376
      obj_000005:
        instances: 82
        adds_auc: 74.1516651001764
        adds_below_2cm: 68.29268292682927
        addx_auc: 32.17385307203178
        add_auc: 32.17385307203178
        addx_below_0.1d: 7.317073170731707
        rotation_error_median_deg: 97.3358384777254

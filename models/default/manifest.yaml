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
  data: data/synth
  config:
    preset: compact
    seed: 1
    threads: 2
    data:
      root: data/synth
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
      lr: 0.0003
      w: 0.015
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
  commit: c12d3dcfa1fd93b49efee654a892ca393f2d356a+dirty
  export_commit: 7d04ebce1b6f4b3bce6fd9f0679eb8ab4164bed3+dirty
  steps: 528
  wall_time_s: 1268.5
  parity_max_abs:
    estimator: 4.76837158203125e-06
    segmentation: 1.0728836059570312e-06
    refiner: 5.960464477539063e-08
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 76.03354400231763
        adds_below_2cm: 51.515151515151516
        addx_auc: 42.80935990977598
        add_auc: 23.374096653031316
        addx_below_0.1d: 7.828282828282829
        rotation_error_median_deg: 134.3655269529179
      obj_000001:
        instances: 78
        adds_auc: 81.85657759267143
        adds_below_2cm: 84.61538461538461
        addx_auc: 81.85657759267143
        add_auc: 25.41636225418438
        addx_below_0.1d: 14.102564102564102
        rotation_error_median_deg: 157.8706849403515
      obj_000002:
        instances: 85
        adds_auc: 76.75468972259347
        adds_below_2cm: 47.05882352941176
        addx_auc: 22.503229677224535
        add_auc: 22.503229677224535
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 110.75983419289557
      obj_000003:
        instances: 78
        adds_auc: 85.04362838364578
        adds_below_2cm: 94.87179487179486
        addx_auc: 85.04362838364578
        add_auc: 44.2496745674953
        addx_below_0.1d: 23.076923076923077
        rotation_error_median_deg: 136.28353677874648
      obj_000004:
        instances: 73
        adds_auc: 76.3441203137321
        adds_below_2cm: 24.65753424657534
        addx_auc: 25.94044856515189
        add_auc: 25.94044856515189
        addx_below_0.1d: 2.73972602739726
        rotation_error_median_deg: 149.67869681510484
      obj_000005:
        instances: 82
        adds_auc: 62.675793989276585
        adds_below_2cm: 7.317073170731707
        addx_auc: 4.596552271927666
        add_auc: 4.596552271927666
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 130.3875370663296
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 75.88009796337984
        adds_below_2cm: 50.505050505050505
        addx_auc: 42.03675646731679
        add_auc: 23.829906808498723
        addx_below_0.1d: 3.535353535353535
        rotation_error_median_deg: 124.95874380221758
      obj_000001:
        instances: 78
        adds_auc: 81.50932930361893
        adds_below_2cm: 89.74358974358975
        addx_auc: 81.50932930361893
        add_auc: 29.545143322200435
        addx_below_0.1d: 8.974358974358974
        rotation_error_median_deg: 128.53924744741713
      obj_000002:
        instances: 85
        adds_auc: 76.60129681483855
        adds_below_2cm: 41.17647058823529
        addx_auc: 18.86513918693871
        add_auc: 18.86513918693871
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 125.90122161443307
      obj_000003:
        instances: 78
        adds_auc: 84.76041489401968
        adds_below_2cm: 94.87179487179486
        addx_auc: 84.76041489401968
        add_auc: 45.70400762920428
        addx_below_0.1d: 8.974358974358974
        rotation_error_median_deg: 124.44306451367113
      obj_000004:
        instances: 73
        adds_auc: 75.87095431015881
        adds_below_2cm: 26.027397260273972
        addx_auc: 24.69777622435892
        add_auc: 24.69777622435892
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 149.95383572727894
      obj_000005:
        instances: 82
        adds_auc: 63.03464879350747
        adds_below_2cm: 2.4390243902439024
        addx_auc: 6.242315703205441
        add_auc: 6.242315703205441
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 116.06092660180029
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 75.13413581245571
        adds_below_2cm: 46.464646464646464
        addx_auc: 41.82825336980531
        add_auc: 24.727479746238366
        addx_below_0.1d: 3.535353535353535
        rotation_error_median_deg: 121.98727141463708
      obj_000001:
        instances: 78
        adds_auc: 79.18400201293166
        adds_below_2cm: 62.82051282051282
        addx_auc: 79.18400201293166
        add_auc: 32.6817706981168
        addx_below_0.1d: 7.6923076923076925
        rotation_error_median_deg: 127.31328927557384
      obj_000002:
        instances: 85
        adds_auc: 77.02664946317209
        adds_below_2cm: 49.411764705882355
        addx_auc: 22.687022406751662
        add_auc: 22.687022406751662
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 109.07449851310274
      obj_000003:
        instances: 78
        adds_auc: 84.56198430658337
        adds_below_2cm: 94.87179487179486
        addx_auc: 84.56198430658337
        add_auc: 45.65795045744945
        addx_below_0.1d: 10.256410256410255
        rotation_error_median_deg: 121.97031065190993
      obj_000004:
        instances: 73
        adds_auc: 74.6324989944851
        adds_below_2cm: 20.54794520547945
        addx_auc: 22.742022797523774
        add_auc: 22.742022797523774
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 148.84520440072745
      obj_000005:
        instances: 82
        adds_auc: 62.57194593312448
        adds_below_2cm: 4.878048780487805
        addx_auc: 5.4939259978693915
        add_auc: 5.4939259978693915
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 119.03074065999316
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 26.29358801640719
        adds_below_2cm: 2.0202020202020203
        addx_auc: 3.4050862914961226
        add_auc: 3.4050862914961226
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 126.53647583929838
      obj_000001:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000002:
        instances: 85
        adds_auc: 52.80629575190551
        adds_below_2cm: 5.88235294117647
        addx_auc: 9.199806449694735
        add_auc: 9.199806449694735
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 108.4092461721472
      obj_000003:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000004:
        instances: 73
        adds_auc: 39.23974086045377
        adds_below_2cm: 4.10958904109589
        addx_auc: 8.545415102369073
        add_auc: 8.545415102369073
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 149.50472022924563
      obj_000005:
        instances: 82
        adds_auc: 39.058226594163884
        adds_below_2cm: 0.0
        addx_auc: 1.670352548163423
        add_auc: 1.670352548163423
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 128.71814816479156
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 26.21265141906763
        adds_below_2cm: 1.5151515151515151
        addx_auc: 3.4438881994656847
        add_auc: 3.4438881994656847
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 127.114577523977
      obj_000001:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000002:
        instances: 85
        adds_auc: 52.76599870809682
        adds_below_2cm: 3.5294117647058822
        addx_auc: 9.384972318606364
        add_auc: 9.384972318606364
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 124.93897572419188
      obj_000003:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000004:
        instances: 73
        adds_auc: 38.57763807468813
        adds_below_2cm: 4.10958904109589
        addx_auc: 8.195621694164865
        add_auc: 8.195621694164865
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 148.77593100677018
      obj_000005:
        instances: 82
        adds_auc: 39.254869181555634
        adds_below_2cm: 0.0
        addx_auc: 2.0170472195782536
        add_auc: 2.0170472195782536
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 116.94016455008868
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 25.935351978731962
        adds_below_2cm: 1.7676767676767675
        addx_auc: 3.453870061472931
        add_auc: 3.453870061472931
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 121.08488507232946
      obj_000001:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000002:
        instances: 85
        adds_auc: 52.72993601307646
        adds_below_2cm: 5.88235294117647
        addx_auc: 9.337375569092895
        add_auc: 9.337375569092895
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 108.32668840621321
      obj_000003:
        instances: 78
        adds_auc: 0.0
        adds_below_2cm: 0.0
        addx_auc: 0.0
        add_auc: 0.0
        addx_below_0.1d: 0.0
        rotation_error_median_deg: .inf
      obj_000004:
        instances: 73
        adds_auc: 37.43837961662189
        adds_below_2cm: 2.73972602739726
        addx_auc: 7.6523751820586625
        add_auc: 7.6523751820586625
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 147.10400127631354
      obj_000005:
        instances: 82
        adds_auc: 39.06153637405346
        adds_below_2cm: 0.0
        addx_auc: 2.500538253203134
        add_auc: 2.500538253203134
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 116.85691526363233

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
  commit: 475edef5e559bed70c600be7b07aa11b1aa44229
  export_commit: 475edef5e559bed70c600be7b07aa11b1aa44229+dirty
  steps: 3604
  wall_time_s: 5880.5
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
        adds_auc: 80.75342235201155
        adds_below_2cm: 67.42424242424242
        addx_auc: 51.38561223091529
        add_auc: 31.665813926789067
        addx_below_0.1d: 26.262626262626267
        rotation_error_median_deg: 127.60765425769219
      obj_000001:
        instances: 78
        adds_auc: 87.03633804568896
        adds_below_2cm: 93.58974358974359
        addx_auc: 87.03633804568896
        add_auc: 30.632802622149878
        addx_below_0.1d: 74.35897435897436
        rotation_error_median_deg: 156.11640502653253
      obj_000002:
        instances: 85
        adds_auc: 78.63393724207042
        adds_below_2cm: 61.1764705882353
        addx_auc: 35.445724741771365
        add_auc: 35.445724741771365
        addx_below_0.1d: 1.1764705882352942
        rotation_error_median_deg: 93.36124890999776
      obj_000003:
        instances: 78
        adds_auc: 88.26201391423174
        adds_below_2cm: 93.58974358974359
        addx_auc: 88.26201391423174
        add_auc: 45.84248320884669
        addx_below_0.1d: 55.12820512820513
        rotation_error_median_deg: 157.87596927653064
      obj_000004:
        instances: 73
        adds_auc: 80.00238138879736
        adds_below_2cm: 50.68493150684932
        addx_auc: 29.77866765066925
        add_auc: 29.77866765066925
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 148.4235516445659
      obj_000005:
        instances: 82
        adds_auc: 72.23046337679952
        adds_below_2cm: 39.02439024390244
        addx_auc: 21.247238889495634
        add_auc: 21.247238889495634
        addx_below_0.1d: 2.4390243902439024
        rotation_error_median_deg: 91.28194005556756
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 83.28221088558068
        adds_below_2cm: 77.77777777777779
        addx_auc: 54.76508672300508
        add_auc: 36.56614928526485
        addx_below_0.1d: 29.545454545454547
        rotation_error_median_deg: 122.65503419800076
      obj_000001:
        instances: 78
        adds_auc: 88.28265395253798
        adds_below_2cm: 94.87179487179486
        addx_auc: 88.28265395253798
        add_auc: 39.07115541275611
        addx_below_0.1d: 78.2051282051282
        rotation_error_median_deg: 140.40858880836524
      obj_000002:
        instances: 85
        adds_auc: 80.17634623545567
        adds_below_2cm: 65.88235294117646
        addx_auc: 34.01819711867566
        add_auc: 34.01819711867566
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 108.49807038378964
      obj_000003:
        instances: 78
        adds_auc: 88.97582708152085
        adds_below_2cm: 94.87179487179486
        addx_auc: 88.97582708152085
        add_auc: 47.078857560612754
        addx_below_0.1d: 62.82051282051282
        rotation_error_median_deg: 148.31716272183604
      obj_000004:
        instances: 73
        adds_auc: 82.2660737259972
        adds_below_2cm: 64.38356164383562
        addx_auc: 35.13678271008398
        add_auc: 35.13678271008398
        addx_below_0.1d: 5.47945205479452
        rotation_error_median_deg: 90.48933617797681
      obj_000005:
        instances: 82
        adds_auc: 78.86768090959592
        adds_below_2cm: 69.51219512195121
        addx_auc: 32.337788815868656
        add_auc: 32.337788815868656
        addx_below_0.1d: 3.6585365853658534
        rotation_error_median_deg: 95.25351498491065
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 84.32518477895921
        adds_below_2cm: 81.31313131313132
        addx_auc: 57.18017778101312
        add_auc: 37.253453206119865
        addx_below_0.1d: 31.818181818181817
        rotation_error_median_deg: 130.35514219780725
      obj_000001:
        instances: 78
        adds_auc: 88.63955308188324
        adds_below_2cm: 94.87179487179486
        addx_auc: 88.63955308188324
        add_auc: 31.26038707416745
        addx_below_0.1d: 78.2051282051282
        rotation_error_median_deg: 162.44410706378645
      obj_000002:
        instances: 85
        adds_auc: 82.958836654749
        adds_below_2cm: 80.0
        addx_auc: 42.312156601385155
        add_auc: 42.312156601385155
        addx_below_0.1d: 10.588235294117647
        rotation_error_median_deg: 79.293386598072
      obj_000003:
        instances: 78
        adds_auc: 89.05623317461308
        adds_below_2cm: 94.87179487179486
        addx_auc: 89.05623317461308
        add_auc: 46.67867610069169
        addx_below_0.1d: 62.82051282051282
        rotation_error_median_deg: 159.7087941824099
      obj_000004:
        instances: 73
        adds_auc: 81.48028177581104
        adds_below_2cm: 54.794520547945204
        addx_auc: 35.986986199304575
        add_auc: 35.986986199304575
        addx_below_0.1d: 4.10958904109589
        rotation_error_median_deg: 141.1744868938324
      obj_000005:
        instances: 82
        adds_auc: 81.15086280724512
        adds_below_2cm: 80.48780487804879
        addx_auc: 34.00653701984179
        add_auc: 34.00653701984179
        addx_below_0.1d: 4.878048780487805
        rotation_error_median_deg: 99.6596098811079
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 66.70387655997962
        adds_below_2cm: 49.74747474747475
        addx_auc: 39.03961520009666
        add_auc: 23.875292919391583
        addx_below_0.1d: 15.909090909090908
        rotation_error_median_deg: 125.82427106560134
      obj_000001:
        instances: 78
        adds_auc: 62.06850267359012
        adds_below_2cm: 61.53846153846154
        addx_auc: 62.06850267359012
        add_auc: 20.94281203000295
        addx_below_0.1d: 44.871794871794876
        rotation_error_median_deg: 152.1255530657822
      obj_000002:
        instances: 85
        adds_auc: 66.0640025124305
        adds_below_2cm: 37.64705882352941
        addx_auc: 27.894773278212874
        add_auc: 27.894773278212874
        addx_below_0.1d: 2.3529411764705883
        rotation_error_median_deg: 98.5665958124699
      obj_000003:
        instances: 78
        adds_auc: 71.51841849326804
        adds_below_2cm: 66.66666666666666
        addx_auc: 71.51841849326804
        add_auc: 36.293933523326494
        addx_below_0.1d: 29.48717948717949
        rotation_error_median_deg: 144.47063465403653
      obj_000004:
        instances: 73
        adds_auc: 73.12977085311574
        adds_below_2cm: 46.57534246575342
        addx_auc: 22.634880070292994
        add_auc: 22.634880070292994
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 148.18139007433922
      obj_000005:
        instances: 82
        adds_auc: 63.97506213908473
        adds_below_2cm: 37.80487804878049
        addx_auc: 16.35439299448287
        add_auc: 16.35439299448287
        addx_below_0.1d: 3.6585365853658534
        rotation_error_median_deg: 114.37091542210328
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 68.53491024125071
        adds_below_2cm: 55.80808080808081
        addx_auc: 41.472196258138304
        add_auc: 27.78464524307106
        addx_below_0.1d: 16.161616161616163
        rotation_error_median_deg: 123.92800239648905
      obj_000001:
        instances: 78
        adds_auc: 63.62411950779499
        adds_below_2cm: 65.38461538461539
        addx_auc: 63.62411950779499
        add_auc: 28.26043207248341
        addx_below_0.1d: 48.717948717948715
        rotation_error_median_deg: 139.70735881651814
      obj_000002:
        instances: 85
        adds_auc: 67.28574034097251
        adds_below_2cm: 43.529411764705884
        addx_auc: 21.122211183582625
        add_auc: 21.122211183582625
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 116.12504927534873
      obj_000003:
        instances: 78
        adds_auc: 71.6002969317174
        adds_below_2cm: 65.38461538461539
        addx_auc: 71.6002969317174
        add_auc: 38.01762597075317
        addx_below_0.1d: 26.923076923076923
        rotation_error_median_deg: 124.60808272813874
      obj_000004:
        instances: 73
        adds_auc: 74.32550715910574
        adds_below_2cm: 52.054794520547944
        addx_auc: 32.090070936078966
        add_auc: 32.090070936078966
        addx_below_0.1d: 4.10958904109589
        rotation_error_median_deg: 99.52333879912193
      obj_000005:
        instances: 82
        adds_auc: 69.50739626789174
        adds_below_2cm: 53.65853658536586
        addx_auc: 25.3146280679931
        add_auc: 25.3146280679931
        addx_below_0.1d: 2.4390243902439024
        rotation_error_median_deg: 121.03361460218525
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 69.72563859920535
        adds_below_2cm: 60.1010101010101
        addx_auc: 43.10624987366372
        add_auc: 27.587369602829305
        addx_below_0.1d: 18.181818181818183
        rotation_error_median_deg: 125.58036045887025
      obj_000001:
        instances: 78
        adds_auc: 65.4819320944059
        adds_below_2cm: 65.38461538461539
        addx_auc: 65.4819320944059
        add_auc: 21.92897533451988
        addx_below_0.1d: 50.0
        rotation_error_median_deg: 156.11198740405615
      obj_000002:
        instances: 85
        adds_auc: 68.9655638261077
        adds_below_2cm: 52.94117647058824
        addx_auc: 32.523905275130055
        add_auc: 32.523905275130055
        addx_below_0.1d: 7.0588235294117645
        rotation_error_median_deg: 86.09009581261734
      obj_000003:
        instances: 78
        adds_auc: 71.8139186327559
        adds_below_2cm: 67.94871794871796
        addx_auc: 71.8139186327559
        add_auc: 36.68063858192641
        addx_below_0.1d: 28.205128205128204
        rotation_error_median_deg: 143.91840773412508
      obj_000004:
        instances: 73
        adds_auc: 73.95040902170021
        adds_below_2cm: 53.42465753424658
        addx_auc: 26.630988549215353
        add_auc: 26.630988549215353
        addx_below_0.1d: 2.73972602739726
        rotation_error_median_deg: 139.88219517715424
      obj_000005:
        instances: 82
        adds_auc: 72.26475896080017
        adds_below_2cm: 60.97560975609756
        addx_auc: 24.64238787393777
        add_auc: 24.64238787393777
        addx_below_0.1d: 3.6585365853658534
        rotation_error_median_deg: 112.81880479759852

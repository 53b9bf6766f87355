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
  commit: 1ab50c595461d69e0e172a8904dd324dd501b74f
  export_commit: 1ab50c595461d69e0e172a8904dd324dd501b74f
  steps: 6129
  wall_time_s: 900.0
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
  steps_in_all: 20631
  wall_time_s_in_all: 4140.5
  parity_max_abs:
    estimator: 3.814697265625e-06
    segmentation: 1.1444091796875e-05
    refiner: 5.587935447692871e-09
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 89.2313861397946
        adds_below_2cm: 90.65656565656566
        addx_auc: 76.45763915894605
        add_auc: 57.56038025544854
        addx_below_0.1d: 66.66666666666666
        rotation_error_median_deg: 59.061906783721
      obj_000001:
        instances: 78
        adds_auc: 92.53362243293573
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.53362243293573
        add_auc: 42.654779963778296
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 134.21601196359248
      obj_000002:
        instances: 85
        adds_auc: 87.74107063180665
        adds_below_2cm: 88.23529411764706
        addx_auc: 68.63750344238542
        add_auc: 68.63750344238542
        addx_below_0.1d: 44.70588235294118
        rotation_error_median_deg: 22.16188622386963
      obj_000003:
        instances: 78
        adds_auc: 92.65689008414505
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.65689008414505
        add_auc: 48.192060596657925
        addx_below_0.1d: 91.02564102564102
        rotation_error_median_deg: 143.37584249588204
      obj_000004:
        instances: 73
        adds_auc: 92.14178238432483
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.5612589169182
        add_auc: 81.5612589169182
        addx_below_0.1d: 78.08219178082192
        rotation_error_median_deg: 9.79560245032413
      obj_000005:
        instances: 82
        adds_auc: 82.95691129296576
        adds_below_2cm: 81.70731707317073
        addx_auc: 51.987955601405936
        add_auc: 51.987955601405936
        addx_below_0.1d: 29.268292682926827
        rotation_error_median_deg: 37.06289741913413
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 89.46278029805124
        adds_below_2cm: 91.41414141414141
        addx_auc: 77.03623120512371
        add_auc: 58.10392121364427
        addx_below_0.1d: 68.93939393939394
        rotation_error_median_deg: 58.482446671029436
      obj_000001:
        instances: 78
        adds_auc: 92.670975917943
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.670975917943
        add_auc: 42.718083442461236
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 133.3182346071464
      obj_000002:
        instances: 85
        adds_auc: 88.10031217420891
        adds_below_2cm: 89.41176470588236
        addx_auc: 69.96048594542236
        add_auc: 69.96048594542236
        addx_below_0.1d: 49.411764705882355
        rotation_error_median_deg: 21.090087220579946
      obj_000003:
        instances: 78
        adds_auc: 92.80019133903377
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.80019133903377
        add_auc: 48.23020194724001
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 142.85219805174043
      obj_000004:
        instances: 73
        adds_auc: 92.28228707742826
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.872526797821
        add_auc: 81.872526797821
        addx_below_0.1d: 78.08219178082192
        rotation_error_median_deg: 9.846871449893078
      obj_000005:
        instances: 82
        adds_auc: 83.24525018738791
        adds_below_2cm: 84.14634146341463
        addx_auc: 52.890631102234245
        add_auc: 52.890631102234245
        addx_below_0.1d: 34.146341463414636
        rotation_error_median_deg: 36.71169030602368
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 89.2833986013658
        adds_below_2cm: 91.16161616161617
        addx_auc: 76.86422875320326
        add_auc: 57.92632872803662
        addx_below_0.1d: 68.43434343434343
        rotation_error_median_deg: 57.755977277393086
      obj_000001:
        instances: 78
        adds_auc: 92.69321938674217
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.69321938674217
        add_auc: 42.748619751412434
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 132.41995179841103
      obj_000002:
        instances: 85
        adds_auc: 87.77874669538389
        adds_below_2cm: 89.41176470588236
        addx_auc: 69.68499320798479
        add_auc: 69.68499320798479
        addx_below_0.1d: 49.411764705882355
        rotation_error_median_deg: 19.526526019472477
      obj_000003:
        instances: 78
        adds_auc: 92.84737044559938
        adds_below_2cm: 96.15384615384616
        addx_auc: 92.84737044559938
        add_auc: 48.23771703856981
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 142.33280162074234
      obj_000004:
        instances: 73
        adds_auc: 92.06387635865723
        adds_below_2cm: 91.78082191780823
        addx_auc: 81.40416891732151
        add_auc: 81.40416891732151
        addx_below_0.1d: 78.08219178082192
        rotation_error_median_deg: 10.289584868019311
      obj_000005:
        instances: 82
        adds_auc: 82.8328740475708
        adds_below_2cm: 82.92682926829268
        addx_auc: 52.61551001378915
        add_auc: 52.61551001378915
        addx_below_0.1d: 31.70731707317073
        rotation_error_median_deg: 35.11544362827681
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 86.87757955178124
        adds_below_2cm: 86.36363636363636
        addx_auc: 74.21534178808226
        add_auc: 55.84734250917987
        addx_below_0.1d: 61.86868686868687
        rotation_error_median_deg: 57.009474209351744
      obj_000001:
        instances: 78
        adds_auc: 91.10978583164875
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.10978583164875
        add_auc: 42.08264791513995
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 131.1050450262298
      obj_000002:
        instances: 85
        adds_auc: 86.21301899350762
        adds_below_2cm: 84.70588235294117
        addx_auc: 67.50246466634076
        add_auc: 67.50246466634076
        addx_below_0.1d: 38.82352941176471
        rotation_error_median_deg: 20.376546420533845
      obj_000003:
        instances: 78
        adds_auc: 89.06435506011556
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.06435506011556
        add_auc: 46.35402529561185
        addx_below_0.1d: 87.17948717948718
        rotation_error_median_deg: 141.87463548429463
      obj_000004:
        instances: 73
        adds_auc: 87.97284891396995
        adds_below_2cm: 78.08219178082192
        addx_auc: 75.75473494228294
        add_auc: 75.75473494228294
        addx_below_0.1d: 63.013698630136986
        rotation_error_median_deg: 9.621186840994705
      obj_000005:
        instances: 82
        adds_auc: 81.73345566630304
        adds_below_2cm: 81.70731707317073
        addx_auc: 52.26880466359071
        add_auc: 52.26880466359071
        addx_below_0.1d: 31.70731707317073
        rotation_error_median_deg: 37.526901087494394
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 87.13037166630656
        adds_below_2cm: 86.86868686868688
        addx_auc: 74.81142391744152
        add_auc: 56.40673999015215
        addx_below_0.1d: 64.14141414141415
        rotation_error_median_deg: 55.99654544093702
      obj_000001:
        instances: 78
        adds_auc: 91.25096218612791
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.25096218612791
        add_auc: 42.1292371461994
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 130.5175206140268
      obj_000002:
        instances: 85
        adds_auc: 86.55542510599594
        adds_below_2cm: 84.70588235294117
        addx_auc: 68.6883472511212
        add_auc: 68.6883472511212
        addx_below_0.1d: 48.23529411764706
        rotation_error_median_deg: 19.429537962692912
      obj_000003:
        instances: 78
        adds_auc: 89.19997340079651
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.19997340079651
        add_auc: 46.39648284356952
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 142.80673156875542
      obj_000004:
        instances: 73
        adds_auc: 88.35563443009353
        adds_below_2cm: 78.08219178082192
        addx_auc: 76.37527234580817
        add_auc: 76.37527234580817
        addx_below_0.1d: 63.013698630136986
        rotation_error_median_deg: 9.326825541350573
      obj_000005:
        instances: 82
        adds_auc: 81.96849844077938
        adds_below_2cm: 84.14634146341463
        addx_auc: 53.23609091312586
        add_auc: 53.23609091312586
        addx_below_0.1d: 31.70731707317073
        rotation_error_median_deg: 35.57425407345107
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 86.99126446250102
        adds_below_2cm: 86.86868686868688
        addx_auc: 74.73022940616036
        add_auc: 56.318582098842974
        addx_below_0.1d: 63.63636363636363
        rotation_error_median_deg: 56.21446590830339
      obj_000001:
        instances: 78
        adds_auc: 91.26999252477404
        adds_below_2cm: 94.87179487179486
        addx_auc: 91.26999252477404
        add_auc: 42.14045911013747
        addx_below_0.1d: 92.3076923076923
        rotation_error_median_deg: 129.9340098058076
      obj_000002:
        instances: 85
        adds_auc: 86.20465707859279
        adds_below_2cm: 85.88235294117646
        addx_auc: 68.34215067798485
        add_auc: 68.34215067798485
        addx_below_0.1d: 47.05882352941176
        rotation_error_median_deg: 19.884584639951267
      obj_000003:
        instances: 78
        adds_auc: 89.23959226391881
        adds_below_2cm: 92.3076923076923
        addx_auc: 89.23959226391881
        add_auc: 46.407334979721746
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 143.74731959330825
      obj_000004:
        instances: 73
        adds_auc: 88.43542256216145
        adds_below_2cm: 79.45205479452055
        addx_auc: 76.40596749258202
        add_auc: 76.40596749258202
        addx_below_0.1d: 63.013698630136986
        rotation_error_median_deg: 9.852852801628217
      obj_000005:
        instances: 82
        adds_auc: 81.53159711226489
        adds_below_2cm: 81.70731707317073
        addx_auc: 53.04623037535142
        add_auc: 53.04623037535142
        addx_below_0.1d: 30.48780487804878
        rotation_error_median_deg: 33.421757250387614

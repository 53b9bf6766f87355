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
  commit: fbe70ba0adece9dea33e3e4634ae1cf79c5cf3a2+dirty
  export_commit: 581ee23893f9433f452603cd4b503196b09dcfde
  steps: 7042
  wall_time_s: 2200.6
  parity_max_abs:
    estimator: 2.86102294921875e-06
    segmentation: 1.52587890625e-05
    refiner: 1.4901161193847656e-07
metrics:
  gt:
    masks: gt
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 86.66761674935375
        adds_below_2cm: 84.59595959595958
        addx_auc: 65.10040847412083
        add_auc: 46.23555395909369
        addx_below_0.1d: 46.717171717171716
        rotation_error_median_deg: 88.20637518613547
      obj_000001:
        instances: 78
        adds_auc: 91.88820679975075
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.88820679975075
        add_auc: 41.52919313474588
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 142.09357701479362
      obj_000002:
        instances: 85
        adds_auc: 83.94391809609
        adds_below_2cm: 83.52941176470588
        addx_auc: 54.46184284898283
        add_auc: 54.46184284898283
        addx_below_0.1d: 16.470588235294116
        rotation_error_median_deg: 40.792189112282955
      obj_000003:
        instances: 78
        adds_auc: 91.94388425703404
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.94388425703404
        add_auc: 48.07597714841281
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 130.27470723101678
      obj_000004:
        instances: 73
        adds_auc: 87.54245338264714
        adds_below_2cm: 79.45205479452055
        addx_auc: 53.78663250908448
        add_auc: 53.78663250908448
        addx_below_0.1d: 26.027397260273972
        rotation_error_median_deg: 28.179394494747214
      obj_000005:
        instances: 82
        adds_auc: 79.9683741239828
        adds_below_2cm: 68.29268292682927
        addx_auc: 37.912907393120186
        add_auc: 37.912907393120186
        addx_below_0.1d: 10.975609756097562
        rotation_error_median_deg: 74.59430471034658
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 84.03610337808986
        adds_below_2cm: 79.7979797979798
        addx_auc: 60.886961605042956
        add_auc: 42.51035180600803
        addx_below_0.1d: 27.525252525252526
        rotation_error_median_deg: 111.64305594121547
      obj_000001:
        instances: 78
        adds_auc: 84.40468022768403
        adds_below_2cm: 96.15384615384616
        addx_auc: 84.40468022768403
        add_auc: 35.63195126693951
        addx_below_0.1d: 3.8461538461538463
        rotation_error_median_deg: 121.38866919763299
      obj_000002:
        instances: 85
        adds_auc: 84.86680688085002
        adds_below_2cm: 87.05882352941177
        addx_auc: 56.332867574005576
        add_auc: 56.332867574005576
        addx_below_0.1d: 22.35294117647059
        rotation_error_median_deg: 40.146998406929434
      obj_000003:
        instances: 78
        adds_auc: 91.93626661064508
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.93626661064508
        add_auc: 48.86602734343651
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 154.89993413275937
      obj_000004:
        instances: 73
        adds_auc: 78.05980719435932
        adds_below_2cm: 35.61643835616438
        addx_auc: 33.25668374398569
        add_auc: 33.25668374398569
        addx_below_0.1d: 2.73972602739726
        rotation_error_median_deg: 169.99719333339624
      obj_000005:
        instances: 82
        adds_auc: 81.78431916303303
        adds_below_2cm: 80.48780487804879
        addx_auc: 41.05715912078395
        add_auc: 41.05715912078395
        addx_below_0.1d: 19.51219512195122
        rotation_error_median_deg: 77.2813174599567
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 87.14415889923266
        adds_below_2cm: 88.88888888888889
        addx_auc: 65.7823111363814
        add_auc: 45.73439973144177
        addx_below_0.1d: 49.24242424242424
        rotation_error_median_deg: 98.87302643628566
      obj_000001:
        instances: 78
        adds_auc: 91.83520121559219
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.83520121559219
        add_auc: 33.86851242321494
        addx_below_0.1d: 94.87179487179486
        rotation_error_median_deg: 171.61319870808677
      obj_000002:
        instances: 85
        adds_auc: 84.29899797207361
        adds_below_2cm: 90.58823529411765
        addx_auc: 54.50882259390292
        add_auc: 54.50882259390292
        addx_below_0.1d: 15.294117647058824
        rotation_error_median_deg: 39.22099016680513
      obj_000003:
        instances: 78
        adds_auc: 91.88165534954909
        adds_below_2cm: 96.15384615384616
        addx_auc: 91.88165534954909
        add_auc: 49.6307440733646
        addx_below_0.1d: 88.46153846153845
        rotation_error_median_deg: 166.56179691854643
      obj_000004:
        instances: 73
        adds_auc: 88.28791261947303
        adds_below_2cm: 82.1917808219178
        addx_auc: 54.39412736492264
        add_auc: 54.39412736492264
        addx_below_0.1d: 32.87671232876712
        rotation_error_median_deg: 28.46171180439023
      obj_000005:
        instances: 82
        adds_auc: 81.357678785839
        adds_below_2cm: 79.26829268292683
        addx_auc: 40.74589969393193
        add_auc: 40.74589969393193
        addx_below_0.1d: 18.29268292682927
        rotation_error_median_deg: 77.18550815466179
  net:
    masks: net
    split: test
    frames: 100
    per_pixel:
      pooled:
        instances: 396
        adds_auc: 81.73342729544245
        adds_below_2cm: 75.0
        addx_auc: 60.152403124083186
        add_auc: 41.70787951499756
        addx_below_0.1d: 42.92929292929293
        rotation_error_median_deg: 91.05190802808718
      obj_000001:
        instances: 78
        adds_auc: 88.20269959704821
        adds_below_2cm: 87.17948717948718
        addx_auc: 88.20269959704821
        add_auc: 38.375880029516566
        addx_below_0.1d: 84.61538461538461
        rotation_error_median_deg: 137.28669576231292
      obj_000002:
        instances: 85
        adds_auc: 80.42201621814216
        adds_below_2cm: 69.41176470588235
        addx_auc: 49.13787755462201
        add_auc: 49.13787755462201
        addx_below_0.1d: 16.470588235294116
        rotation_error_median_deg: 43.00457501453566
      obj_000003:
        instances: 78
        adds_auc: 88.72469302283905
        adds_below_2cm: 88.46153846153845
        addx_auc: 88.72469302283905
        add_auc: 45.72073154079621
        addx_below_0.1d: 84.61538461538461
        rotation_error_median_deg: 135.57256939428703
      obj_000004:
        instances: 73
        adds_auc: 79.33811932554366
        adds_below_2cm: 65.75342465753424
        addx_auc: 45.53665638417427
        add_auc: 45.53665638417427
        addx_below_0.1d: 21.91780821917808
        rotation_error_median_deg: 29.345374422395256
      obj_000005:
        instances: 82
        adds_auc: 74.72103989158249
        adds_below_2cm: 64.63414634146342
        addx_auc: 34.34951645688966
        add_auc: 34.34951645688966
        addx_below_0.1d: 9.75609756097561
        rotation_error_median_deg: 84.00999998364924
    iteration_1:
      pooled:
        instances: 396
        adds_auc: 79.58628948788227
        adds_below_2cm: 70.2020202020202
        addx_auc: 56.5652611887813
        add_auc: 38.63012800729787
        addx_below_0.1d: 24.242424242424242
        rotation_error_median_deg: 114.65325078811803
      obj_000001:
        instances: 78
        adds_auc: 81.39754759559573
        adds_below_2cm: 87.17948717948718
        addx_auc: 81.39754759559573
        add_auc: 33.8058632623814
        addx_below_0.1d: 5.128205128205128
        rotation_error_median_deg: 122.8523520944139
      obj_000002:
        instances: 85
        adds_auc: 81.34790122653823
        adds_below_2cm: 74.11764705882354
        addx_auc: 50.752642574681836
        add_auc: 50.752642574681836
        addx_below_0.1d: 16.470588235294116
        rotation_error_median_deg: 40.42290439622671
      obj_000003:
        instances: 78
        adds_auc: 88.67677959331073
        adds_below_2cm: 88.46153846153845
        addx_auc: 88.67677959331073
        add_auc: 45.98975311936124
        addx_below_0.1d: 83.33333333333334
        rotation_error_median_deg: 158.23683860095974
      obj_000004:
        instances: 73
        adds_auc: 71.23652768822645
        adds_below_2cm: 26.027397260273972
        addx_auc: 28.29254086195563
        add_auc: 28.29254086195563
        addx_below_0.1d: 0.0
        rotation_error_median_deg: 171.11335187995903
      obj_000005:
        instances: 82
        adds_auc: 77.14968401171343
        adds_below_2cm: 71.95121951219512
        addx_auc: 37.188521135210884
        add_auc: 37.188521135210884
        addx_below_0.1d: 15.853658536585366
        rotation_error_median_deg: 81.70259852654473
    iteration_2:
      pooled:
        instances: 396
        adds_auc: 82.44584489628762
        adds_below_2cm: 78.28282828282829
        addx_auc: 60.86749409327445
        add_auc: 41.61305709545791
        addx_below_0.1d: 42.42424242424242
        rotation_error_median_deg: 104.63418441024588
      obj_000001:
        instances: 78
        adds_auc: 88.15449990170323
        adds_below_2cm: 87.17948717948718
        addx_auc: 88.15449990170323
        add_auc: 32.86009876778893
        addx_below_0.1d: 84.61538461538461
        rotation_error_median_deg: 169.34691906484593
      obj_000002:
        instances: 85
        adds_auc: 80.91525525249374
        adds_below_2cm: 75.29411764705883
        addx_auc: 49.0361202773113
        add_auc: 49.0361202773113
        addx_below_0.1d: 11.76470588235294
        rotation_error_median_deg: 44.20543842429812
      obj_000003:
        instances: 78
        adds_auc: 88.59020611352864
        adds_below_2cm: 88.46153846153845
        addx_auc: 88.59020611352864
        add_auc: 46.89960296784608
        addx_below_0.1d: 82.05128205128204
        rotation_error_median_deg: 161.96083979635603
      obj_000004:
        instances: 73
        adds_auc: 80.12470207278868
        adds_below_2cm: 67.12328767123287
        addx_auc: 46.664367435254846
        add_auc: 46.664367435254846
        addx_below_0.1d: 20.54794520547945
        rotation_error_median_deg: 28.2894353734778
      obj_000005:
        instances: 82
        adds_auc: 77.08423893193154
        adds_below_2cm: 73.17073170731707
        addx_auc: 37.08884204890423
        add_auc: 37.08884204890423
        addx_below_0.1d: 15.853658536585366
        rotation_error_median_deg: 82.10520894544533

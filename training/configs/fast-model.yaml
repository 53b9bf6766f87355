# The built-in model's config (models/default): the compact preset with a narrower colour CNN
# (16-32-64-128, PSP 128, up 32-32-32), fusion 128/256, heads 128 → 64 and a segmentation
# network of half the width; 2.7× compact's training steps per second. How models/default was
# trained on it, and its figures: training/README.md, "The built-in model".
preset: compact
seed: 1
data:
  train_split: train
  test_split: test
  objects: [1, 2, 3, 4, 5]
  object_names: {1: 005_tomato_soup_can, 2: 006_mustard_bottle, 3: 007_tuna_fish_can,
                 4: 011_banana, 5: 021_bleach_cleanser}
model:
  embedding: {widths: [16, 32, 64, 128], blocks: [2, 2, 2, 2], psp_out: 128,
              up: [32, 32, 32], dim: 32, log_softmax: true, dropout: true}
  fusion: [128, 256]
  heads: [128, 64]
  segmentation: {widths: [8, 16, 32, 64], input_height: 240, input_width: 320}
train:
  epoch_instances: 1000
  eval_instances: 200
  seg_epochs: 1000
  seg_batch_size: 4

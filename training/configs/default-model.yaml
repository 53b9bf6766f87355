# The compact preset on the simulator's five grasp objects (the built-in model's config is
# fast-model.yaml). Epochs are cut to 1,000 instances so the held-out evaluation and the
# schedule (decay below 1.6 cm, refiner below 1.3 cm) run every few minutes on 2 cores.
preset: compact
seed: 1
data:
  train_split: train
  test_split: test
  objects: [1, 2, 3, 4, 5]  # the grasp objects; the synthesiser's distractors (6..) are background
  object_names: {1: 005_tomato_soup_can, 2: 006_mustard_bottle, 3: 007_tuna_fish_can,
                 4: 011_banana, 5: 021_bleach_cleanser}
train:
  epoch_instances: 1000
  eval_instances: 200
  seg_epochs: 1000
  seg_batch_size: 4

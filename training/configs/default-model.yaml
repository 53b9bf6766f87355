# The built-in model (models/default): the compact preset on the simulator's five grasp
# objects. Epochs are cut to 2,000 instances so the held-out evaluation and the schedule
# (decay below 1.6 cm, refiner below 1.3 cm) run every few minutes on 2 cores.
preset: compact
seed: 1
data:
  train_split: train
  test_split: test
train:
  epoch_instances: 2000
  eval_instances: 300
  seg_epochs: 1000
  seg_batch_size: 4

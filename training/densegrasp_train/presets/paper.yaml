# The reference DenseFusion architecture and schedule (YCB-Video sizes).
preset: paper
data:
  num_points: 1000
  candidates: 3000
model:
  variant: iterative
  embedding: {widths: [64, 128, 256, 512], blocks: [2, 2, 2, 2], psp_out: 1024,
              up: [256, 64, 64], dim: 32, log_softmax: true, dropout: true}
  geometry: [64, 128]
  colour: [64, 128]
  fusion: [512, 1024]
  heads: [640, 256, 128]
  refiner_heads: [512, 128]
train:
  batch_size: 8
  lr: 0.0001
  w: 0.015
  model_points: 500

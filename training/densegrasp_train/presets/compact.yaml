# Sized for 2 CPU cores: half the encoder channels, 500 points, heads 704 → 256 → 128,
# 100 model points per loss evaluation (the loss, not the network, dominates a CPU step).
preset: compact
data:
  num_points: 500
  candidates: 2000
model:
  variant: iterative
  embedding: {widths: [32, 64, 128, 256], blocks: [2, 2, 2, 2], psp_out: 512,
              up: [128, 32, 32], dim: 32, log_softmax: true, dropout: true}
  geometry: [32, 64]
  colour: [32, 64]
  fusion: [256, 512]
  heads: [256, 128]
  refiner_heads: [256, 128]
train:
  batch_size: 8
  lr: 0.0003
  w: 0.015
  model_points: 100

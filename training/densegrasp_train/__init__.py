"""DenseFusion training on BOP data, evaluation and ONNX export for densegrasp."""

import os

# On a shared CPU, OpenMP threads that spin while waiting make 2-thread torch up to 10×
# slower than 1 thread; passive waiting removes that. Must precede torch's import.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

__version__ = "0.1.0"

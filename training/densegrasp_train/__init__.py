"""DenseFusion training on BOP data, evaluation and ONNX export for densegrasp."""

__version__ = "0.1.0"

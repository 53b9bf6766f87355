"""Shared fixtures: a tiny generated BOP dataset and a tiny model configuration."""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")  # before torch loads OpenMP

import pytest  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))

from bop_fixture import write_dataset  # noqa: E402

from densegrasp_train.config import load_config  # noqa: E402

TINY = [
    "threads=1",  # tiny networks: one thread is fastest
    "data.crop_size=16",
    "data.num_points=32",
    "data.candidates=64",
    "data.min_pixels=10",
    "model.embedding.widths=[8, 8, 16, 16]",
    "model.embedding.psp_out=16",
    "model.embedding.up=[16, 8, 8]",
    "model.embedding.dim=8",
    "model.geometry=[16, 32]",
    "model.colour=[16, 32]",
    "model.fusion=[32, 64]",
    "model.heads=[32, 16]",
    "model.refiner_heads=[32, 16]",
    "model.segmentation.widths=[4, 8]",
    "model.segmentation.input_height=32",
    "model.segmentation.input_width=32",
    "train.batch_size=4",
    "train.model_points=50",
    "train.eval_instances=8",
    "train.lr=0.002",
]


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory) -> Path:
    return write_dataset(tmp_path_factory.mktemp("bop") / "tiny")


@pytest.fixture
def tiny_config(tiny_dataset, tmp_path):
    torch.set_num_threads(1)

    def make(*extra: str):
        overrides = TINY + [f"data.root={tiny_dataset}", f"data.cache_dir={tmp_path / 'cache'}"]
        return load_config("compact", overrides=overrides + list(extra))

    return make

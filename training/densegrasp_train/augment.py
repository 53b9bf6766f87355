"""Training augmentations on uint8 crops and metric points (numpy, seeded per sample)."""

from __future__ import annotations

import numpy as np

from .config import AugmentConfig

LUMA = np.array([0.299, 0.587, 0.114], np.float32)


def colour_jitter(crop: np.ndarray, cfg: AugmentConfig, rng: np.random.Generator) -> np.ndarray:
    """Brightness, contrast, saturation and a hue rotation (about the grey axis)."""
    x = crop.astype(np.float32)
    x *= rng.uniform(1 - cfg.brightness, 1 + cfg.brightness)
    grey_mean = float((x @ LUMA).mean())
    x = (x - grey_mean) * rng.uniform(1 - cfg.contrast, 1 + cfg.contrast) + grey_mean
    grey = (x @ LUMA)[..., None]
    x = (x - grey) * rng.uniform(1 - cfg.saturation, 1 + cfg.saturation) + grey
    angle = rng.uniform(-cfg.hue, cfg.hue) * 2 * np.pi
    axis = np.ones(3, np.float32) / np.sqrt(3.0)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rot = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)
    x = x @ rot.T.astype(np.float32)
    return np.clip(x, 0, 255).astype(np.uint8)


def occlusion_box(size: int, cfg: AugmentConfig, rng: np.random.Generator):
    """A random rectangle (i0, i1, j0, j1) of the crop to black out, or None."""
    if rng.random() >= cfg.occlusion_prob:
        return None
    w, h = (rng.uniform(0.1, cfg.occlusion_max_fraction, 2) * size).astype(int) + 1
    i0, j0 = rng.integers(0, size - w + 1), rng.integers(0, size - h + 1)
    return int(i0), int(i0 + w), int(j0), int(j0 + h)


def occlude(crop: np.ndarray, choose: np.ndarray, box, min_keep: int):
    """Blacks the box out of the crop and drops the pixels under it; keeps everything if
    fewer than min_keep pixels would remain."""
    i0, i1, j0, j1 = box
    size = crop.shape[1]
    i, j = choose % size, choose // size
    keep = ~((i >= i0) & (i < i1) & (j >= j0) & (j < j1))
    if keep.sum() < min_keep:
        return crop, np.ones(len(choose), bool)
    crop = crop.copy()
    crop[j0:j1, i0:i1] = 0
    return crop, keep

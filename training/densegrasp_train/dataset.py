"""Torch datasets over the pre-processed cache. Each sample's randomness comes from a
generator seeded by (seed, epoch, index), so any step can be replayed exactly."""

from __future__ import annotations

import numpy as np
import torch
from torch.utils.data import Dataset

from .augment import colour_jitter, occlude, occlusion_box
from .bop import ObjectInfo
from .config import Config
from .crops import inference_indices, normalise_rgb, random_indices

IMAGE_MEAN = (0.485, 0.456, 0.406)
IMAGE_STD = (0.229, 0.224, 0.225)
EVAL_MODEL_POINTS = 500  # model points of the held-out distance (fixed: comparable epochs)


def sample_rng(seed: int, epoch: int, index: int) -> np.random.Generator:
    return np.random.default_rng([seed, epoch, index])


class PoseDataset(Dataset):
    """Instances of a cached split. `train=True`: augmentation and random sampling;
    `train=False`: the contract's deterministic sampling, no augmentation."""

    def __init__(self, arrays: dict, objects: list[ObjectInfo], cfg: Config, train: bool):
        self.a, self.objects, self.cfg, self.train = arrays, objects, cfg, train
        self.epoch = 0
        self.symmetric = np.array([o.symmetric for o in objects])

    def __len__(self) -> int:
        return len(self.a["meta"])

    def item(self, index: int, epoch: int) -> dict[str, torch.Tensor]:
        d, aug = self.cfg.data, self.cfg.augment
        start, end = self.a["offsets"][index], self.a["offsets"][index + 1]
        crop = np.asarray(self.a["crops"][index])
        points = np.asarray(self.a["points"][start:end], np.float32)
        choose = np.asarray(self.a["choose"][start:end], np.int64)
        pose = np.asarray(self.a["poses"][index], np.float32)
        cls = int(self.a["meta"][index, 4])
        rotation, translation = pose[:3, :3], pose[:3, 3].copy()
        if self.train:
            rng = sample_rng(self.cfg.seed, epoch, index)
            crop = colour_jitter(crop, aug, rng)
            box = occlusion_box(d.crop_size, aug, rng)
            if box is not None:
                crop, keep = occlude(crop, choose, box, min_keep=d.min_pixels)
                points, choose = points[keep], choose[keep]
            pick = random_indices(len(points), d.num_points, rng)
            noise = rng.uniform(-aug.translation_noise, aug.translation_noise, 3)
            points = points[pick] + noise.astype(np.float32)
            translation = translation + noise.astype(np.float32)
            model_pick = rng.choice(
                len(self.objects[cls].points), self.cfg.train.model_points, replace=False
            )
        else:
            pick = inference_indices(len(points), d.num_points)
            points = points[pick]
            model_pick = inference_indices(len(self.objects[cls].points), EVAL_MODEL_POINTS)
        return {
            "rgb_crop": torch.from_numpy(normalise_rgb(crop, IMAGE_MEAN, IMAGE_STD)),
            "points": torch.from_numpy(np.ascontiguousarray(points)),
            "choose": torch.from_numpy(np.ascontiguousarray(choose[pick])),
            "obj_index": torch.tensor(cls),
            "model_points": torch.from_numpy(self.objects[cls].points[model_pick]),
            "rotation": torch.from_numpy(np.ascontiguousarray(rotation)),
            "translation": torch.from_numpy(translation),
            "symmetric": torch.tensor(bool(self.symmetric[cls])),
        }

    def __getitem__(self, index: int):
        return self.item(index, self.epoch)


class SegmentationDataset(Dataset):
    """Frames at the segmentation input size; training adds colour jitter."""

    def __init__(self, arrays: dict, cfg: Config, train: bool):
        self.a, self.cfg, self.train, self.epoch = arrays, cfg, train, 0

    def __len__(self) -> int:
        return len(self.a["seg_rgb"])

    def __getitem__(self, index: int):
        rgb = np.asarray(self.a["seg_rgb"][index])
        if self.train:
            rgb = colour_jitter(rgb, self.cfg.augment, sample_rng(self.cfg.seed, self.epoch, index))
        labels = np.asarray(self.a["seg_labels"][index], np.int64)
        return torch.from_numpy(normalise_rgb(rgb, IMAGE_MEAN, IMAGE_STD)), torch.from_numpy(labels)

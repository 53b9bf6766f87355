"""Pre-processing of a BOP split into fixed-size arrays (.npy, memory-mapped by the
DataLoader): per instance the crop, up to `candidates` object pixels (points and choose),
the class and the true pose; per frame the segmentation input and labels. Runs in the main
process so that bad data fails here, with the file and field named."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

import numpy as np
from tqdm import tqdm

from .bop import BopDataset
from .config import Config
from .crops import (
    back_project,
    choose_indices,
    crop_box,
    crop_image,
    inference_indices,
    object_pixels,
    resize_nearest,
)
from .errors import DataError

FORMAT = 1


def cache_key(cfg: Config, split: str) -> str:
    d = cfg.data
    key = {
        "format": FORMAT,
        "root": str(Path(d.root).resolve()),
        "split": split,
        "crop_mode": d.crop_mode,
        "crop_size": d.crop_size,
        "crop_margin": d.crop_margin,
        "candidates": d.candidates,
        "mask": d.mask,
        "objects": d.objects,
        "seg": [cfg.model.segmentation.input_height, cfg.model.segmentation.input_width],
    }
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]


def cache_dir(cfg: Config, split: str) -> Path:
    base = Path(cfg.data.cache_dir) if cfg.data.cache_dir else Path(cfg.data.root) / ".cache"
    return base / f"{split}-{cache_key(cfg, split)}"


def _check_mask(frame, inst, mask: np.ndarray) -> None:
    """An empty mask is an error unless scene_gt_info says the instance is not visible."""
    if mask.any() or inst.visible_pixels == 0:
        return
    raise DataError(
        frame.mask_path(inst.gt_index, "mask_visib"),
        "mask",
        f"empty, but scene_gt_info says px_count_visib = {inst.visible_pixels}"
        if inst.visible_pixels
        else "empty mask (no object pixel)",
    )


def build_cache(cfg: Config, dataset: BopDataset, split: str) -> Path:
    """Writes the arrays once (to a temporary folder, renamed when complete)."""
    out = cache_dir(cfg, split)
    if (out / "done.json").is_file():
        return out
    d, seg = cfg.data, cfg.model.segmentation
    frames = dataset.frames(split)
    crops, cand_points, cand_choose, offsets, meta, poses = [], [], [], [0], [], []
    seg_rgb, seg_labels = [], []
    skipped = 0
    for frame in tqdm(frames, desc=f"cache {split}", unit="frame"):
        rgb, depth = frame.load_rgb(), frame.load_depth()
        labels = np.zeros(depth.shape, np.uint8)
        for inst in frame.instances:
            mask = frame.load_mask(inst.gt_index, d.mask)
            us, vs = object_pixels(mask, depth)
            _check_mask(frame, inst, mask)
            labels[mask] = dataset.class_of[inst.obj_id] + 1
            if len(us) < d.min_pixels:
                skipped += 1
                continue
            box = crop_box(mask, d.crop_mode, d.crop_margin)
            pick = inference_indices(len(us), min(d.candidates, len(us)))
            us, vs = us[pick], vs[pick]
            pts = back_project(
                us.astype(np.float64), vs.astype(np.float64), depth[vs, us], frame.camera
            )
            crops.append(crop_image(rgb, box, d.crop_size))
            cand_points.append(pts.astype(np.float32))
            cand_choose.append(choose_indices(us, vs, box, d.crop_size).astype(np.int32))
            offsets.append(offsets[-1] + len(us))
            meta.append(
                [
                    frame.scene_id,
                    frame.im_id,
                    inst.gt_index,
                    inst.obj_id,
                    dataset.class_of[inst.obj_id],
                ]
            )
            pose = np.eye(4)
            pose[:3, :3], pose[:3, 3] = inst.rotation, inst.translation
            poses.append(pose.astype(np.float32))
        seg_rgb.append(resize_nearest(rgb, seg.input_height, seg.input_width))
        seg_labels.append(resize_nearest(labels, seg.input_height, seg.input_width))
    if not crops:
        raise DataError(
            dataset.root / split,
            "instances",
            f"no instance with at least {d.min_pixels} visible pixels with depth",
        )
    tmp = out.with_name(out.name + f".tmp{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    arrays = {
        "crops": np.stack(crops),
        "points": np.concatenate(cand_points),
        "choose": np.concatenate(cand_choose),
        "offsets": np.asarray(offsets, np.int64),
        "meta": np.asarray(meta, np.int64),
        "poses": np.stack(poses),
        "seg_rgb": np.stack(seg_rgb),
        "seg_labels": np.stack(seg_labels),
    }
    for name, array in arrays.items():
        np.save(tmp / f"{name}.npy", array)
    summary = {"frames": len(frames), "instances": len(crops), "skipped_small": skipped}
    (tmp / "done.json").write_text(json.dumps(summary))
    # Under torchrun every process finds the cache missing and builds it at once: the first
    # complete folder wins and stays (another process may already be reading it), a later
    # builder drops its own copy (a rename onto a non-empty folder fails atomically), and only
    # an incomplete leftover is removed.
    if out.exists() and not (out / "done.json").is_file():
        shutil.rmtree(out, ignore_errors=True)
    try:
        tmp.rename(out)
    except OSError:
        if not (out / "done.json").is_file():
            raise
        shutil.rmtree(tmp, ignore_errors=True)
    return out


def load_cache(path: Path) -> dict[str, np.ndarray]:
    return {p.stem: np.load(p, mmap_mode="r") for p in path.glob("*.npy")}

"""Per-object pre-processing of the model contract (docs/model-contract.md), in float64:
crop box, crop resampling, object pixels, point sampling, `choose` and back-projection.
The Rust runtime implements the same arithmetic; the golden file checks it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

REFERENCE_STEP = 40  # the reference grows the mask box to multiples of 40 px


@dataclass(frozen=True)
class CropBox:
    """Continuous image rectangle [x0, x0 + sx) × [y0, y0 + sy) (pixel u spans [u, u + 1))."""

    x0: float
    y0: float
    sx: float
    sy: float


def mask_bbox(mask: np.ndarray) -> tuple[int, int, int, int] | None:
    """Inclusive (x_min, x_max, y_min, y_max) of a boolean mask, None if empty."""
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return None
    return int(xs.min()), int(xs.max()), int(ys.min()), int(ys.max())


def fixed_box(bbox: tuple[int, int, int, int], margin: float) -> CropBox:
    """The contract's square: side margin · max(w, h), centred on the box centre."""
    x_min, x_max, y_min, y_max = bbox
    cx, cy = (x_min + x_max + 1) / 2.0, (y_min + y_max + 1) / 2.0
    side = margin * max(x_max - x_min + 1, y_max - y_min + 1)
    return CropBox(cx - side / 2.0, cy - side / 2.0, side, side)


def _grow_axis(lo: int, hi_exclusive: int, limit: int) -> tuple[int, int]:
    extent = hi_exclusive - lo
    grown = -(-extent // REFERENCE_STEP) * REFERENCE_STEP
    centre = (lo + hi_exclusive) // 2
    start = centre - grown // 2
    end = centre + grown // 2
    if start < 0:
        end, start = end - start, 0
    if end > limit:
        start, end = start - (end - limit), limit
    return max(start, 0), end


def reference_box(bbox: tuple[int, int, int, int], width: int, height: int) -> CropBox:
    """The reference implementation's box: each side grown to the next multiple of 40 px,
    centred, shifted back inside the image (it is then resampled to S × S for batching)."""
    x_min, x_max, y_min, y_max = bbox
    x0, x1 = _grow_axis(x_min, x_max + 1, width)
    y0, y1 = _grow_axis(y_min, y_max + 1, height)
    return CropBox(float(x0), float(y0), float(x1 - x0), float(y1 - y0))


def crop_box(mask: np.ndarray, mode: str, margin: float) -> CropBox | None:
    bbox = mask_bbox(mask)
    if bbox is None:
        return None
    if mode == "reference":
        return reference_box(bbox, mask.shape[1], mask.shape[0])
    return fixed_box(bbox, margin)


def crop_image(rgb: np.ndarray, box: CropBox, size: int) -> np.ndarray:
    """Nearest-neighbour resampling of the box to size × size; black outside the image."""
    h, w = rgb.shape[:2]
    centres = np.arange(size) + 0.5
    xs = np.floor(box.x0 + centres * (box.sx / size)).astype(np.int64)
    ys = np.floor(box.y0 + centres * (box.sy / size)).astype(np.int64)
    inside = (ys[:, None] >= 0) & (ys[:, None] < h) & (xs[None] >= 0) & (xs[None] < w)
    out = rgb[ys.clip(0, h - 1)[:, None], xs.clip(0, w - 1)[None]]
    out[~inside] = 0
    return out


def object_pixels(mask: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) of mask ∧ depth > 0 in row-major order (v, then u)."""
    vs, us = np.nonzero(mask & (depth > 0))
    return us, vs


def inference_indices(n: int, count: int) -> np.ndarray:
    """floor(k · n / count) for n ≥ count, else k mod n (repeat-padding); exact integers."""
    k = np.arange(count, dtype=np.int64)
    return (k * n) // count if n >= count else k % n


def random_indices(n: int, count: int, rng: np.random.Generator) -> np.ndarray:
    """Training sampling: without replacement when possible, else a permutation repeated."""
    if n >= count:
        return rng.choice(n, count, replace=False)
    return np.resize(rng.permutation(n), count)


def choose_indices(us: np.ndarray, vs: np.ndarray, box: CropBox, size: int) -> np.ndarray:
    """Flat crop index j · S + i of each source pixel."""
    i = np.clip(np.floor((us + 0.5 - box.x0) * size / box.sx), 0, size - 1).astype(np.int64)
    j = np.clip(np.floor((vs + 0.5 - box.y0) * size / box.sy), 0, size - 1).astype(np.int64)
    return j * size + i


def back_project(us: np.ndarray, vs: np.ndarray, z: np.ndarray, camera: dict) -> np.ndarray:
    """Camera-frame points [n, 3] of pixel centres (u, v) at metric depth z, in float64
    (z as stored, usually float32)."""
    z = np.asarray(z, np.float64)
    x = (us - camera["cx"]) * z / camera["fx"]
    y = (vs - camera["cy"]) * z / camera["fy"]
    return np.stack([x, y, z], 1)


@dataclass
class PreparedObject:
    box: CropBox
    crop: np.ndarray  # [S, S, 3] uint8
    points: np.ndarray  # [N, 3] float64
    choose: np.ndarray  # [N] int64
    pixel_count: int


def prepare_object(
    rgb, depth, mask, camera, size: int, margin: float, num_points: int, mode: str = "fixed"
) -> PreparedObject | None:
    """The contract's deterministic pre-processing of one object; None if not found."""
    us, vs = object_pixels(mask, depth)
    if len(us) == 0:
        return None
    n, box = len(us), crop_box(mask, mode, margin)
    pick = inference_indices(n, num_points)
    us, vs = us[pick], vs[pick]
    points = back_project(us.astype(np.float64), vs.astype(np.float64), depth[vs, us], camera)
    return PreparedObject(
        box, crop_image(rgb, box, size), points, choose_indices(us, vs, box, size), n
    )


def normalise_rgb(rgb: np.ndarray, mean, std) -> np.ndarray:
    """uint8 [..., H, W, 3] → float32 [..., 3, H, W]: (rgb / 255 − mean) / std."""
    x = (rgb.astype(np.float32) / 255.0 - np.asarray(mean, np.float32)) / np.asarray(
        std, np.float32
    )
    return np.ascontiguousarray(np.moveaxis(x, -1, -3))


def resize_nearest(img: np.ndarray, out_h: int, out_w: int) -> np.ndarray:
    """The contract's nearest resize: output (i, j) takes source (⌊(i+.5)·W/w⌋, ⌊(j+.5)·H/h⌋)."""
    h, w = img.shape[:2]
    xs = np.floor((np.arange(out_w) + 0.5) * w / out_w).astype(np.int64)
    ys = np.floor((np.arange(out_h) + 0.5) * h / out_h).astype(np.int64)
    return img[ys[:, None], xs[None]]

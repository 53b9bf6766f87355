"""Writes tiny BOP datasets of textured-less boxes rendered by exact ray casting, so the
tests need no simulator: depth is the true ray–box intersection (quantised by the PNG)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image

# half extents (m) and colours of the boxes; object 2 is declared symmetric (180° about z)
BOXES = {
    1: ((0.030, 0.020, 0.012), (200, 40, 40)),
    2: ((0.025, 0.025, 0.040), (40, 180, 60)),
    3: ((0.045, 0.015, 0.015), (50, 70, 210)),
}
CAMERA = {"width": 64, "height": 64, "fx": 70.0, "fy": 70.0, "cx": 31.5, "cy": 31.5}
DEPTH_SCALE = 0.1  # mm per depth unit


def box_mesh(half: tuple[float, float, float]):
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    vertices = corners * np.asarray(half)
    faces = [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],
    ]
    return vertices, np.asarray(faces)


def write_models(root: Path, unit_scale: float = 1000.0) -> None:
    models = root / "models"
    models.mkdir(parents=True, exist_ok=True)
    info = {}
    for obj_id, (half, _) in BOXES.items():
        vertices, faces = box_mesh(half)
        lines = [
            "ply",
            "format ascii 1.0",
            f"element vertex {len(vertices)}",
            "property float x",
            "property float y",
            "property float z",
            f"element face {len(faces)}",
            "property list uchar int vertex_indices",
            "end_header",
        ]
        lines += [" ".join(f"{c * unit_scale:.6f}" for c in v) for v in vertices]
        lines += ["3 " + " ".join(str(i) for i in f) for f in faces]
        (models / f"obj_{obj_id:06d}.ply").write_text("\n".join(lines) + "\n")
        diameter = 2 * float(np.linalg.norm(half)) * unit_scale
        entry = {
            "diameter": diameter,
            "min_x": -half[0] * unit_scale,
            "min_y": -half[1] * unit_scale,
            "min_z": -half[2] * unit_scale,
            "size_x": 2 * half[0] * unit_scale,
            "size_y": 2 * half[1] * unit_scale,
            "size_z": 2 * half[2] * unit_scale,
        }
        if obj_id == 2:
            entry["symmetries_discrete"] = [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]
        info[str(obj_id)] = entry
    (models / "models_info.json").write_text(json.dumps(info))


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def ray_box_depth(rays: np.ndarray, rotation, translation, half) -> np.ndarray:
    """Camera-z of the first hit of each ray [P, 3] (from the origin) on the box, inf if none."""
    origin = -rotation.T @ translation  # camera origin in the box frame
    dirs = rays @ rotation  # ray directions in the box frame
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (-np.asarray(half) - origin) / dirs
        t2 = (np.asarray(half) - origin) / dirs
    t_near = np.nanmax(np.minimum(t1, t2), axis=1)
    t_far = np.nanmin(np.maximum(t1, t2), axis=1)
    hit = (t_near <= t_far) & (t_near > 0)
    return np.where(hit, t_near * rays[:, 2], np.inf)


def write_split(root: Path, split: str, frames: int, seed: int, per_frame: int = 2) -> None:
    rng = np.random.default_rng(seed)
    scene = root / split / "000000"
    for sub in ("rgb", "depth", "mask", "mask_visib"):
        (scene / sub).mkdir(parents=True, exist_ok=True)
    c = CAMERA
    vs, us = np.mgrid[0 : c["height"], 0 : c["width"]]
    rays = np.stack(
        [(us - c["cx"]) / c["fx"], (vs - c["cy"]) / c["fy"], np.ones_like(us, float)], -1
    ).reshape(-1, 3)
    k = [c["fx"], 0, c["cx"], 0, c["fy"], c["cy"], 0, 0, 1]
    cams, gts, infos = {}, {}, {}
    ids = list(BOXES)
    for im in range(frames):
        chosen = rng.choice(ids, per_frame, replace=False)
        depths, poses = [], []
        for n, obj_id in enumerate(chosen):
            rotation = random_rotation(rng)
            offset = (n - (per_frame - 1) / 2) * 0.09
            translation = np.array(
                [
                    offset + rng.uniform(-0.01, 0.01),
                    rng.uniform(-0.03, 0.03),
                    rng.uniform(0.33, 0.4),
                ]
            )
            depths.append(ray_box_depth(rays, rotation, translation, BOXES[obj_id][0]))
            poses.append((rotation, translation))
        depths = np.stack(depths)
        nearest = depths.argmin(0)
        z = depths.min(0)
        background = rng.integers(90, 140, 3)
        rgb = np.tile(background, (len(rays), 1)).astype(np.uint8)
        for n, obj_id in enumerate(chosen):
            shade = 0.75 + 0.25 * ((us.reshape(-1) + vs.reshape(-1)) % 2)
            colour = (np.asarray(BOXES[obj_id][1]) * shade[:, None]).astype(np.uint8)
            sel = (nearest == n) & np.isfinite(z)
            rgb[sel] = colour[sel]
        depth_units = np.where(np.isfinite(z), np.round(z * 1000 / DEPTH_SCALE), 0)
        shape = (c["height"], c["width"])
        Image.fromarray(rgb.reshape(*shape, 3)).save(scene / "rgb" / f"{im:06d}.png")
        Image.fromarray(depth_units.reshape(shape).astype(np.uint16)).save(
            scene / "depth" / f"{im:06d}.png"
        )
        gts[str(im)], infos[str(im)] = [], []
        for n, obj_id in enumerate(chosen):
            full = np.isfinite(depths[n])
            visible = full & (nearest == n)
            for kind, m in (("mask", full), ("mask_visib", visible)):
                Image.fromarray((m.reshape(shape) * 255).astype(np.uint8)).save(
                    scene / kind / f"{im:06d}_{n:06d}.png"
                )
            rotation, translation = poses[n]
            gts[str(im)].append(
                {
                    "obj_id": int(obj_id),
                    "cam_R_m2c": rotation.reshape(-1).tolist(),
                    "cam_t_m2c": (translation * 1000).tolist(),
                }
            )
            infos[str(im)].append(
                {
                    "px_count_visib": int(visible.sum()),
                    "visib_fract": float(visible.sum() / max(full.sum(), 1)),
                }
            )
        cams[str(im)] = {"cam_K": k, "depth_scale": DEPTH_SCALE}
    for name, value in (("scene_camera", cams), ("scene_gt", gts), ("scene_gt_info", infos)):
        (scene / f"{name}.json").write_text(json.dumps(value))


def write_dataset(root: Path, train_frames: int = 12, test_frames: int = 4) -> Path:
    write_models(root)
    (root / "camera.json").write_text(json.dumps({**CAMERA, "depth_scale": DEPTH_SCALE}))
    write_split(root, "train", train_frames, seed=1)
    write_split(root, "test", test_frames, seed=2)
    return root

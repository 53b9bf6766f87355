"""Reader of BOP datasets (the layout in ARCHITECTURE.md). Millimetres stop here: everything
returned is in metres. Every problem raises DataError naming the file and the field."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from .errors import DataError
from .ply import read_ply, sample_surface

MODEL_POINTS = 2000  # surface points per object for losses, metrics and the manifest
MM_PLAUSIBLE = 5.0  # a diameter or depth below 5 "mm" means the file is in metres


def read_json(path: Path):
    if not path.is_file():
        raise DataError(path, "file", "not found")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise DataError(path, f"line {err.lineno}", f"invalid JSON: {err.msg}") from err


def field(mapping: dict, key: str, path: Path, where: str):
    if not isinstance(mapping, dict) or key not in mapping:
        raise DataError(path, f"{where}.{key}", "missing")
    return mapping[key]


def read_image(path: Path, field_name: str) -> np.ndarray:
    if not path.is_file():
        raise DataError(path, field_name, "image not found")
    try:
        with Image.open(path) as img:
            return np.asarray(img)
    except OSError as err:
        raise DataError(path, field_name, f"cannot decode: {err}") from err


# BOP's `visib_gt_min`: an instance less visible is not an evaluation target (one out of view
# or fully hidden leaves nothing to estimate from).
MIN_VISIB_FRACT = 0.1


@dataclass
class ObjectInfo:
    obj_id: int
    name: str
    diameter: float  # m
    symmetric: bool
    points: np.ndarray  # [MODEL_POINTS, 3] float32, m, object frame


@dataclass
class Instance:
    gt_index: int
    obj_id: int
    rotation: np.ndarray  # [3, 3] float64
    translation: np.ndarray  # [3] float64, m
    visible_pixels: int | None  # scene_gt_info px_count_visib, if present
    visib_fract: float | None  # scene_gt_info visib_fract, if present


@dataclass
class FrameRecord:
    split_dir: Path
    scene_id: int
    im_id: int
    camera: dict  # width, height, fx, fy, cx, cy
    depth_scale: float  # mm per depth unit
    instances: list[Instance]

    @property
    def scene_dir(self) -> Path:
        return self.split_dir / f"{self.scene_id:06d}"

    def targets(self, min_visib_fract: float = MIN_VISIB_FRACT) -> list[Instance]:
        """The instances an evaluation scores: at least `min_visib_fract` visible (0: all)."""
        if min_visib_fract <= 0:
            return list(self.instances)
        for inst in self.instances:
            if inst.visib_fract is None:
                raise DataError(
                    self.scene_dir / "scene_gt_info.json",
                    f"{self.im_id}[{inst.gt_index}].visib_fract",
                    "missing: it selects the targets (--min-visib-fract 0 scores every instance)",
                )
        return [i for i in self.instances if i.visib_fract >= min_visib_fract]

    def rgb_path(self) -> Path:
        png = self.scene_dir / "rgb" / f"{self.im_id:06d}.png"
        jpg = png.with_suffix(".jpg")
        return jpg if not png.is_file() and jpg.is_file() else png

    def depth_path(self) -> Path:
        return self.scene_dir / "depth" / f"{self.im_id:06d}.png"

    def mask_path(self, gt_index: int, kind: str = "mask_visib") -> Path:
        return self.scene_dir / kind / f"{self.im_id:06d}_{gt_index:06d}.png"

    def load_rgb(self) -> np.ndarray:
        rgb = read_image(self.rgb_path(), "rgb")
        if rgb.ndim != 3 or rgb.shape[2] < 3:
            raise DataError(self.rgb_path(), "rgb", f"expected H×W×3, got {rgb.shape}")
        self._check_size(rgb, self.rgb_path())
        return np.ascontiguousarray(rgb[:, :, :3])

    def load_depth(self) -> np.ndarray:
        """Depth in metres (0 = invalid) as float32, computed as the Rust reader does:
        f32(raw · (depth_scale · 1e-3)) in float64."""
        raw = read_image(self.depth_path(), "depth")
        if raw.ndim != 2:
            raise DataError(self.depth_path(), "depth", f"expected one channel, got {raw.shape}")
        self._check_size(raw, self.depth_path())
        return (raw.astype(np.float64) * (self.depth_scale * 1e-3)).astype(np.float32)

    def load_mask(self, gt_index: int, kind: str = "mask_visib") -> np.ndarray:
        path = self.mask_path(gt_index, kind)
        mask = read_image(path, kind)
        self._check_size(mask, path)
        return (mask if mask.ndim == 2 else mask[..., 0]) > 0

    def _check_size(self, img: np.ndarray, path: Path) -> None:
        expected = (self.camera["height"], self.camera["width"])
        if img.shape[:2] != expected:
            raise DataError(
                path,
                "size",
                f"{img.shape[1]}×{img.shape[0]}, camera says {expected[1]}×{expected[0]}",
            )


def open_dataset(data_cfg) -> BopDataset:
    """The dataset of a DataConfig, restricted to its objects."""
    return BopDataset(data_cfg.root, data_cfg.objects, data_cfg.object_names)


class BopDataset:
    """Objects of DATASET/models and the frames of one split."""

    def __init__(
        self,
        root: str | Path,
        object_ids: list[int] | None = None,
        names: dict[int, str] | None = None,
    ):
        self.root = Path(root)
        if not self.root.is_dir():
            raise DataError(self.root, "dataset", "directory not found")
        self.info_path = self.root / "models" / "models_info.json"
        if not self.info_path.is_file() and (self.root / "models_info.json").is_file():
            self.info_path = self.root / "models_info.json"  # some BOP copies keep it there
        self.model_ids, self.objects = self._read_objects(object_ids, names or {})
        self.class_of = {o.obj_id: k for k, o in enumerate(self.objects)}

    def _read_objects(self, object_ids, names_given) -> tuple[set[int], list[ObjectInfo]]:
        models = self.root / "models"
        info_path = self.info_path
        info = read_json(info_path)
        names_path = models / "models_names.json"
        names = read_json(names_path) if names_path.is_file() else {}
        names.update({str(k): v for k, v in names_given.items()})
        model_ids = {int(k) for k in info}
        for obj_id in object_ids or []:
            if obj_id not in model_ids:
                raise DataError(info_path, "objects", f"data.objects names {obj_id}, absent here")
        objects = []
        for key in sorted(info, key=int):
            if object_ids is not None and int(key) not in object_ids:
                continue
            entry = info[key]
            obj_id = int(key)
            diameter_mm = float(field(entry, "diameter", info_path, key))
            if not np.isfinite(diameter_mm) or diameter_mm < MM_PLAUSIBLE:
                raise DataError(
                    info_path,
                    f"{key}.diameter",
                    f"{diameter_mm} is not a size in "
                    "mm (BOP models are in millimetres; was it written in metres?)",
                )
            ply_path = models / f"obj_{obj_id:06d}.ply"
            vertices, faces = read_ply(ply_path)
            extent = float(np.linalg.norm(vertices.max(0) - vertices.min(0)))
            if extent < 0.5 * diameter_mm:  # the bounding box diagonal is ≥ the diameter
                raise DataError(
                    ply_path,
                    "vertex",
                    f"extent {extent:.4g} does not match the "
                    f"diameter {diameter_mm} mm (model in metres instead of mm?)",
                )
            symmetric = bool(entry.get("symmetries_discrete") or entry.get("symmetries_continuous"))
            points = sample_surface(vertices, faces, MODEL_POINTS, seed=obj_id) / 1000.0
            objects.append(
                ObjectInfo(
                    obj_id,
                    str(names.get(key, f"obj_{obj_id:06d}")),
                    diameter_mm / 1000.0,
                    symmetric,
                    points.astype(np.float32),
                )
            )
        if not objects:
            raise DataError(info_path, "objects", "no object listed")
        return model_ids, objects

    def frames(self, split: str) -> list[FrameRecord]:
        split_dir = self.root / split
        if not split_dir.is_dir():
            raise DataError(split_dir, "split", "directory not found")
        scenes = sorted(p for p in split_dir.iterdir() if p.is_dir() and p.name.isdigit())
        if not scenes:
            raise DataError(split_dir, "scenes", "no six-digit scene folder")
        frames = []
        for scene in scenes:
            frames.extend(self._scene_frames(split_dir, scene))
        return frames

    def _scene_frames(self, split_dir: Path, scene: Path) -> list[FrameRecord]:
        cam_path, gt_path = scene / "scene_camera.json", scene / "scene_gt.json"
        cameras, gts = read_json(cam_path), read_json(gt_path)
        info_path = scene / "scene_gt_info.json"
        infos = read_json(info_path) if info_path.is_file() else {}
        size = self._image_size(scene, cameras)
        frames = []
        for im_key in sorted(gts, key=int):
            cam = field(cameras, im_key, cam_path, "scene_camera")
            k = np.asarray(field(cam, "cam_K", cam_path, im_key), dtype=np.float64)
            if k.shape != (9,):
                raise DataError(cam_path, f"{im_key}.cam_K", "expected 9 numbers")
            camera = {
                "width": size[0],
                "height": size[1],
                "fx": k[0],
                "fy": k[4],
                "cx": k[2],
                "cy": k[5],
            }
            instances = []
            for gt_index, gt in enumerate(gts[im_key]):
                where = f"{im_key}[{gt_index}]"
                obj_id = int(field(gt, "obj_id", gt_path, where))
                if obj_id not in self.model_ids:
                    raise DataError(
                        gt_path,
                        f"{where}.obj_id",
                        f"object {obj_id} is not in {self.root / 'models' / 'models_info.json'}",
                    )
                r = np.asarray(field(gt, "cam_R_m2c", gt_path, where), np.float64).reshape(3, 3)
                t_mm = np.asarray(field(gt, "cam_t_m2c", gt_path, where), np.float64)
                if t_mm.shape != (3,) or not np.isfinite(t_mm).all() or not np.isfinite(r).all():
                    raise DataError(gt_path, f"{where}.cam_t_m2c", "expected 3 finite numbers")
                if t_mm[2] < MM_PLAUSIBLE:
                    raise DataError(
                        gt_path,
                        f"{where}.cam_t_m2c",
                        f"z = {t_mm[2]} is not a "
                        "distance in mm (BOP poses are in millimetres; metres?)",
                    )
                if obj_id not in self.class_of:
                    continue  # a modelled object the networks do not learn (a distractor)
                info = infos.get(im_key, [])
                entry = info[gt_index] if gt_index < len(info) else {}
                instances.append(
                    Instance(
                        gt_index,
                        obj_id,
                        r,
                        t_mm / 1000.0,
                        entry.get("px_count_visib"),
                        entry.get("visib_fract"),
                    )
                )
            frames.append(
                FrameRecord(
                    split_dir,
                    int(scene.name),
                    int(im_key),
                    camera,
                    float(cam.get("depth_scale", 1.0)),
                    instances,
                )
            )
        return frames

    def _image_size(self, scene: Path, cameras: dict) -> tuple[int, int]:
        camera_json = self.root / "camera.json"
        if camera_json.is_file():
            cam = read_json(camera_json)
            return int(field(cam, "width", camera_json, "camera")), int(
                field(cam, "height", camera_json, "camera")
            )
        first = min(cameras, key=int)
        rgb = scene / "rgb" / f"{int(first):06d}.png"
        with Image.open(rgb) as img:
            return img.size

"""The contract's inference pipeline in Python (docs/model-contract.md): segmentation,
per-object crops and sampling, one batched estimator call, most confident point, K refiner
iterations. `eval` and the golden file of `export` use it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from .bop import ObjectInfo, open_dataset
from .config import Config, config_from_dict
from .crops import PreparedObject, normalise_rgb, prepare_object, resize_nearest
from .dataset import IMAGE_MEAN, IMAGE_STD
from .geometry import matrix_to_quaternion, quaternion_to_matrix
from .masks import object_masks
from .networks import DenseFusion, Segmentation
from .train import best_pose, refine


@dataclass
class ObjectResult:
    obj_id: int
    prepared: PreparedObject
    per_pixel: tuple[np.ndarray, np.ndarray, float]  # rotation wxyz, translation, confidence
    hypotheses: tuple[np.ndarray, np.ndarray]  # every point's rotation [N, 4], translation [N, 3]
    iterations: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)

    def final_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(R [3, 3], t [3]) after the last refinement (the per-pixel pose without one)."""
        q, t = self.iterations[-1] if self.iterations else self.per_pixel[:2]
        r = quaternion_to_matrix(torch.as_tensor(q, dtype=torch.float64)).numpy()
        return r, np.asarray(t, np.float64)


class Pipeline:
    def __init__(
        self,
        cfg: Config,
        objects: list[ObjectInfo],
        model: DenseFusion,
        segmentation: Segmentation | None = None,
        refine_iterations: int | None = None,
    ):
        self.cfg, self.objects = cfg, objects
        self.class_of = {o.obj_id: k for k, o in enumerate(objects)}
        self.model = model.eval()
        self.segmentation = segmentation.eval() if segmentation is not None else None
        iterations = cfg.train.refine_iterations if refine_iterations is None else refine_iterations
        self.refine_iterations = iterations if model.refiner is not None else 0

    @torch.no_grad()
    def segment(self, rgb: np.ndarray) -> np.ndarray:
        """Full-resolution label image (u8; 0 background, c + 1 object c)."""
        seg = self.cfg.model.segmentation
        small = resize_nearest(rgb, seg.input_height, seg.input_width)
        logits = self.segmentation(
            torch.from_numpy(normalise_rgb(small, IMAGE_MEAN, IMAGE_STD))[None]
        )
        labels = logits.argmax(1)[0].numpy().astype(np.uint8)
        return resize_nearest(labels, rgb.shape[0], rgb.shape[1])

    def masks_from_labels(self, labels: np.ndarray) -> dict:
        masks = object_masks(labels, len(self.objects))
        return {self.objects[c].obj_id: (self.objects[c].obj_id, m) for c, m in masks.items()}

    @torch.no_grad()
    def estimate(self, rgb, depth, masks: dict, camera: dict) -> dict:
        """masks: key → (obj_id, bool mask). Returns key → ObjectResult for found objects."""
        d = self.cfg.data
        prepared = {}
        for key, (obj_id, mask) in masks.items():
            p = prepare_object(
                rgb, depth, mask, camera, d.crop_size, d.crop_margin, d.num_points, "fixed"
            )
            if p is not None:
                prepared[key] = (obj_id, p)
        if not prepared:
            return {}
        keys = list(prepared)
        crops = np.stack([normalise_rgb(prepared[k][1].crop, IMAGE_MEAN, IMAGE_STD) for k in keys])
        points = torch.from_numpy(
            np.stack([prepared[k][1].points for k in keys]).astype(np.float32)
        )
        choose = torch.from_numpy(np.stack([prepared[k][1].choose for k in keys]))
        obj_index = torch.tensor([self.class_of[prepared[k][0]] for k in keys])
        r, t, c, emb = self.model.estimator(torch.from_numpy(crops), points, choose, obj_index)
        best = c.argmax(1)
        results = {
            k: ObjectResult(
                prepared[k][0],
                prepared[k][1],
                (r[n, best[n]].numpy(), t[n, best[n]].numpy(), float(c[n, best[n]])),
                (r[n].numpy(), t[n].numpy()),
            )
            for n, k in enumerate(keys)
        }
        if self.refine_iterations:
            pose = best_pose(r, t, c)
            for rot, trans in refine(
                self.model.refiner, *pose, points, emb, obj_index, self.refine_iterations
            ):
                q = matrix_to_quaternion(rot)
                for n, k in enumerate(keys):
                    results[k].iterations.append((q[n].numpy(), trans[n].numpy()))
        return results


def load_pipeline(
    pose_checkpoint: Path, seg_checkpoint: Path | None = None, data_root: str | None = None
):
    """Pipeline from checkpoints; objects from the dataset the pose stage was trained on
    (or `data_root`)."""
    state = torch.load(pose_checkpoint, weights_only=False, map_location="cpu")
    cfg = config_from_dict(state["config"])
    if data_root:
        cfg.data.root = data_root
    objects = open_dataset(cfg.data).objects
    ids = [o.obj_id for o in objects]
    if ids != state["stage"]["objects"]:
        from .errors import DataError

        raise DataError(
            cfg.data.root,
            "models",
            f"objects {ids} differ from the checkpoint's {state['stage']['objects']}",
        )
    model = DenseFusion(cfg.model, len(objects))
    model.load_state_dict(state["stage"]["model"])
    segmentation = None
    if seg_checkpoint:
        seg_state = torch.load(seg_checkpoint, weights_only=False, map_location="cpu")
        seg_cfg = config_from_dict(seg_state["config"])
        cfg.model.segmentation = seg_cfg.model.segmentation
        segmentation = Segmentation(seg_cfg.model.segmentation, len(objects))
        segmentation.load_state_dict(seg_state["stage"]["model"])
    return Pipeline(cfg, objects, model, segmentation), state

"""`densegrasp-train eval`: the pipeline on a BOP split (ground-truth or network masks), or
a BOP results CSV, scored with ADD, ADD-S, AUC < 0.1 m, < 2 cm and < 0.1 d on BOP's targets
(the instances at least 10 % visible, `--min-visib-fract`)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from .bop import MIN_VISIB_FRACT, BopDataset, FrameRecord
from .errors import DataError
from .geometry import quaternion_to_matrix, transform_points
from .losses import mean_point_distance
from .metrics import PoseEvaluator, add, adds

INF = float("inf")
RANKING_POINTS = 200  # model points that rank the hypotheses; all of them score the winner


def rotation_error(r_est, r_gt) -> float:
    cos = (np.trace(np.asarray(r_est).T @ np.asarray(r_gt)) - 1) / 2
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


def new_evaluator(dataset: BopDataset) -> PoseEvaluator:
    return PoseEvaluator(
        {o.obj_id: o.diameter for o in dataset.objects},
        {o.obj_id: o.symmetric for o in dataset.objects},
    )


def score(evaluator: PoseEvaluator, dataset: BopDataset, obj_id, pose, gt_r, gt_t) -> None:
    if pose is None:
        evaluator.process(obj_id, INF, INF, INF)
        return
    points = dataset.objects[dataset.class_of[obj_id]].points.astype(np.float64)
    r, t = pose
    evaluator.process(
        obj_id,
        add(r, t, gt_r, gt_t, points),
        adds(r, t, gt_r, gt_t, points),
        rotation_error(r, gt_r),
    )


def closest_hypothesis(rotations, translations, points, gt_r, gt_t, symmetric: bool) -> int:
    """Index of the per-point pose (rotations [N, 4] wxyz, translations [N, 3]) nearest the
    true pose by ADD, or ADD-S for a symmetric object: the one a perfect confidence would
    pick. Ranked on RANKING_POINTS of the model points [M, 3]."""
    step = max(1, len(points) // RANKING_POINTS)
    pts = torch.as_tensor(np.asarray(points)[::step], dtype=torch.float64)
    pred = transform_points(
        quaternion_to_matrix(torch.as_tensor(rotations, dtype=torch.float64)),
        torch.as_tensor(translations, dtype=torch.float64),
        pts,
    )
    target = transform_points(
        torch.as_tensor(gt_r, dtype=torch.float64), torch.as_tensor(gt_t, dtype=torch.float64), pts
    )
    dist = mean_point_distance(pred[None], target[None], torch.tensor([symmetric]))[0]
    return int(dist.argmin())


def evaluate_pipeline(
    pipeline,
    dataset: BopDataset,
    split: str,
    masks: str = "gt",
    limit: int | None = None,
    results_csv: Path | None = None,
    best_point: bool = False,
    min_visib_fract: float = MIN_VISIB_FRACT,
) -> dict:
    """Scores of the per-pixel pose and of each refinement iteration, per object and pooled,
    over the instances at least `min_visib_fract` visible (the others counted as excluded).
    `best_point` adds the score of each instance's per-point pose closest to the truth: the
    bound a perfect confidence would reach (set against the per-pixel score, it tells whether
    the confidence or the predictions limit the estimator)."""
    if masks == "net" and pipeline.segmentation is None:
        raise DataError("eval", "masks", "net masks need a segmentation checkpoint")
    frames = dataset.frames(split)[:limit]
    stages = ["per_pixel"] + [f"iteration_{k + 1}" for k in range(pipeline.refine_iterations)]
    stages += ["best_point"] if best_point else []
    evaluators = {s: new_evaluator(dataset) for s in stages}
    rows, excluded = [], 0
    for frame in tqdm(frames, desc=f"eval {split}", unit="frame"):
        scored = frame.targets(min_visib_fract)
        excluded += len(frame.instances) - len(scored)
        rgb, depth = frame.load_rgb(), frame.load_depth()
        if masks == "gt":
            chosen = {i.gt_index: (i.obj_id, frame.load_mask(i.gt_index)) for i in scored}
        else:
            labels = pipeline.segment(rgb)
            chosen = pipeline.masks_from_labels(labels)
        results = pipeline.estimate(rgb, depth, chosen, frame.camera)
        for inst in scored:
            key = inst.gt_index if masks == "gt" else inst.obj_id
            res = results.get(key)
            poses = [None] * len(stages)
            if res is not None:
                q, t, _ = res.per_pixel
                poses = [_pose(q, t)] + [_pose(q, t) for q, t in res.iterations]
                if best_point:
                    poses.append(_closest_pose(dataset, inst, res))
                rows.append(_result_row(frame, inst.obj_id, res.per_pixel[2], *res.final_pose()))
            for name, pose in zip(stages, poses, strict=True):
                score(evaluators[name], dataset, inst.obj_id, pose, inst.rotation, inst.translation)
    if results_csv:
        write_results_csv(results_csv, rows)
    return {
        "masks": masks,
        "split": split,
        "frames": len(frames),
        "min_visib_fract": min_visib_fract,
        "excluded": excluded,
        **{name: e.evaluate() for name, e in evaluators.items()},
    }


MANIFEST_MASKS = ("gt", "net")


def manifest_metrics(
    pipeline, dataset: BopDataset, split: str, frames: int | None, min_visib_fract=MIN_VISIB_FRACT
) -> dict:
    """A model folder's `metrics`: the pipeline on the first `frames` frames of `split` with
    ground-truth masks and with the segmentation network's (export --eval-frames, and eval
    --model --update-manifest)."""
    return {
        m: evaluate_pipeline(pipeline, dataset, split, m, frames, min_visib_fract=min_visib_fract)
        for m in MANIFEST_MASKS
    }


def _pose(q, t):
    import torch

    from .geometry import quaternion_to_matrix

    return quaternion_to_matrix(torch.as_tensor(q, dtype=torch.float64)).numpy(), np.asarray(
        t, float
    )


def _closest_pose(dataset: BopDataset, inst, res):
    obj = dataset.objects[dataset.class_of[inst.obj_id]]
    rotations, translations = res.hypotheses
    k = closest_hypothesis(
        rotations, translations, obj.points, inst.rotation, inst.translation, obj.symmetric
    )
    return _pose(rotations[k], translations[k])


def _result_row(frame: FrameRecord, obj_id: int, conf: float, r, t) -> dict:
    return {
        "scene_id": frame.scene_id,
        "im_id": frame.im_id,
        "obj_id": obj_id,
        "score": conf,
        "R": " ".join(f"{v:.9g}" for v in np.asarray(r).reshape(-1)),
        "t": " ".join(f"{v * 1000.0:.6f}" for v in np.asarray(t)),
        "time": -1,
    }


def write_results_csv(path: Path, rows: list[dict]) -> None:
    """BOP results CSV (t in mm); `time` −1: this evaluation does not time the frames."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, ["scene_id", "im_id", "obj_id", "score", "R", "t", "time"])
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(path)


def read_results_csv(path: Path) -> dict:
    """(scene_id, im_id, obj_id) → list of (score, R [3, 3], t [3] metres)."""
    if not path.is_file():
        raise DataError(path, "file", "results CSV not found")
    out: dict = {}
    with path.open() as f:
        reader = csv.DictReader(f)
        missing = {"scene_id", "im_id", "obj_id", "score", "R", "t"} - set(reader.fieldnames or [])
        if missing:
            raise DataError(path, "header", f"missing columns {sorted(missing)}")
        for line, row in enumerate(reader, start=2):
            try:
                r = np.array(row["R"].split(), float).reshape(3, 3)
                t = np.array(row["t"].split(), float) / 1000.0
                key = (int(row["scene_id"]), int(row["im_id"]), int(row["obj_id"]))
                out.setdefault(key, []).append((float(row["score"]), r, t))
            except ValueError as err:
                raise DataError(path, f"line {line}", f"bad row: {err}") from err
    return out


def evaluate_results(
    csv_path: Path, dataset: BopDataset, split: str, min_visib_fract: float = MIN_VISIB_FRACT
) -> dict:
    """Scores a results CSV. A target instance (at least `min_visib_fract` visible) takes the
    highest-scoring unused estimate of its object in its image; one without counts as missed."""
    estimates = read_results_csv(csv_path)
    evaluator = new_evaluator(dataset)
    excluded = 0
    for frame in dataset.frames(split):
        used: dict = {}
        scored = frame.targets(min_visib_fract)
        excluded += len(frame.instances) - len(scored)
        for inst in scored:
            key = (frame.scene_id, frame.im_id, inst.obj_id)
            ranked = sorted(estimates.get(key, []), key=lambda e: -e[0])
            k = used.get(key, 0)
            used[key] = k + 1
            pose = ranked[k][1:] if k < len(ranked) else None
            score(evaluator, dataset, inst.obj_id, pose, inst.rotation, inst.translation)
    return {
        "split": split,
        "results": str(csv_path),
        "min_visib_fract": min_visib_fract,
        "excluded": excluded,
        "estimates": evaluator.evaluate(),
    }

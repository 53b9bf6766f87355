"""Pose metrics as the YCB-Video toolbox and the BOP/LineMOD protocols define them.
Distances in metres; a missed instance has distance +inf."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
import torch

AUC_MAX = 0.1


def add(r_est, t_est, r_gt, t_gt, points: np.ndarray) -> float:
    """Mean distance between corresponding model points [M, 3] under the two poses."""
    est = points @ np.asarray(r_est).T + np.asarray(t_est)
    gt = points @ np.asarray(r_gt).T + np.asarray(t_gt)
    return float(np.linalg.norm(est - gt, axis=1).mean())


def adds(r_est, t_est, r_gt, t_gt, points: np.ndarray) -> float:
    """ADD-S as the YCB-Video toolbox and bop_toolkit (`adi`) compute it: for each model point
    in the true pose, the distance to the nearest model point in the estimated pose, averaged.
    (The training loss in losses.py runs the other way; it is not this metric.)"""
    est = torch.from_numpy(points @ np.asarray(r_est).T + np.asarray(t_est))
    gt = torch.from_numpy(points @ np.asarray(r_gt).T + np.asarray(t_gt))
    # Exact differences, not the matrix-product expansion that loses digits at small distances.
    nearest = torch.cat(
        [
            torch.cdist(chunk, est, compute_mode="donot_use_mm_for_euclid_dist").min(1).values
            for chunk in gt.split(4096)
        ]
    )
    return float(nearest.mean())


def auc(distances: Iterable[float], max_distance: float = AUC_MAX) -> float:
    """Area under the accuracy–threshold curve up to max_distance, ×100, as the YCB-Video
    toolbox's VOCap integrates it (ten instances all at 1 cm give 91.0)."""
    d = np.sort(np.asarray(list(distances), dtype=np.float64))
    n = len(d)
    if n == 0:
        return 0.0
    d[d > max_distance] = np.inf
    accuracy = np.arange(1, n + 1) / n
    finite = np.isfinite(d)
    if not finite.any():
        return 0.0
    rec = np.concatenate([[0.0], d[finite], [max_distance]])
    prec = np.concatenate([[0.0], accuracy[finite], [accuracy[finite][-1]]])
    prec = np.maximum.accumulate(prec)
    i = np.nonzero(rec[1:] != rec[:-1])[0] + 1
    return float(np.sum((rec[i] - rec[i - 1]) * prec[i]) / max_distance * 100.0)


def share_below(distances: Iterable[float], threshold: float) -> float:
    d = np.asarray(list(distances), dtype=np.float64)
    return float((d < threshold).mean() * 100.0) if len(d) else 0.0


@dataclass
class PoseEvaluator:
    """Accumulates instances (`process`) and reports per object and pooled (`evaluate`)."""

    diameters: dict[int, float]
    symmetric: dict[int, bool]
    rows: list[dict] = field(default_factory=list)

    def reset(self) -> None:
        self.rows.clear()

    def process(self, obj_id: int, add_m: float, adds_m: float, angle_rad: float) -> None:
        self.rows.append({"obj_id": obj_id, "add": add_m, "adds": adds_m, "angle": angle_rad})

    def _summary(self, rows: list[dict]) -> dict[str, float]:
        adds_d = [r["adds"] for r in rows]
        addx = [r["adds"] if self.symmetric[r["obj_id"]] else r["add"] for r in rows]
        below_d = [
            r["add" if not self.symmetric[r["obj_id"]] else "adds"]
            < 0.1 * self.diameters[r["obj_id"]]
            for r in rows
        ]
        angles = np.degrees([r["angle"] for r in rows if np.isfinite(r["angle"])])
        return {
            "instances": len(rows),
            "adds_auc": auc(adds_d),
            "adds_below_2cm": share_below(adds_d, 0.02),
            "addx_auc": auc(addx),
            "add_auc": auc([r["add"] for r in rows]),
            "addx_below_0.1d": float(np.mean(below_d) * 100.0) if rows else 0.0,
            "rotation_error_median_deg": float(np.median(angles)) if len(angles) else np.inf,
        }

    def evaluate(self) -> dict[str, dict[str, float]]:
        out = {"pooled": self._summary(self.rows)}
        for obj_id in sorted({r["obj_id"] for r in self.rows}):
            out[f"obj_{obj_id:06d}"] = self._summary(
                [r for r in self.rows if r["obj_id"] == obj_id]
            )
        return out

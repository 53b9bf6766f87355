"""Losses as pure functions of tensors. Distances in metres."""

from __future__ import annotations

import torch
import torch.nn.functional as F

from .geometry import quaternion_to_matrix, transform_points

NEAREST_CHUNK = 16384  # predicted points per cdist call: bounds memory at CHUNK × M floats


def nearest_target(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """For each predicted point [P, 3] the closest target point [M, 3] → [P, 3]. The index
    search runs without gradient; the gradient flows through the gathered distance."""
    with torch.no_grad():
        index = torch.cat(
            [torch.cdist(chunk, target).argmin(1) for chunk in pred.split(NEAREST_CHUNK)]
        )
    return target[index]


def mean_point_distance(
    pred: torch.Tensor, target: torch.Tensor, symmetric: torch.Tensor
) -> torch.Tensor:
    """pred [B, L, M, 3] (L pose hypotheses of M model points), target [B, M, 3] (same model
    points at the true pose), symmetric [B] bool → [B, L]: ADD, or, for symmetric objects,
    DenseFusion's loss form of ADD-S: each predicted point to the nearest true model point.
    The metric (metrics.adds) runs the other way, from each true point, as the toolbox does."""
    matched = target[:, None].expand_as(pred)
    if bool(symmetric.any()):
        rows = []
        for b in range(pred.shape[0]):
            if symmetric[b]:
                flat = pred[b].reshape(-1, 3)
                rows.append(nearest_target(flat, target[b]).view_as(pred[b]))
            else:
                rows.append(matched[b])
        matched = torch.stack(rows)
    return torch.linalg.vector_norm(pred - matched, dim=-1).mean(-1)


def estimator_loss(
    rotation: torch.Tensor,
    translation: torch.Tensor,
    confidence: torch.Tensor,
    model_points: torch.Tensor,
    gt_rotation: torch.Tensor,
    gt_translation: torch.Tensor,
    symmetric: torch.Tensor,
    w: float,
):
    """Per-point DenseFusion loss: mean_i (L_i c_i − w log c_i).
    rotation [B, N, 4], translation [B, N, 3], confidence [B, N], model_points [B, M, 3],
    gt_rotation [B, 3, 3], gt_translation [B, 3]. Returns (loss, distance [B] of each
    sample's most confident point, detached)."""
    pred_r = quaternion_to_matrix(rotation)  # [B, N, 3, 3]
    pred = transform_points(pred_r, translation, model_points[:, None])  # [B, N, M, 3]
    target = transform_points(gt_rotation, gt_translation, model_points)
    dist = mean_point_distance(pred, target, symmetric)  # [B, N]
    conf = confidence.clamp_min(1e-12)
    loss = (dist * conf - w * torch.log(conf)).mean()
    best = confidence.argmax(1, keepdim=True)
    return loss, torch.gather(dist, 1, best).squeeze(1).detach()


def pose_distance(rotation, translation, model_points, gt_rotation, gt_translation, symmetric):
    """One pose per sample: rotation [B, 3, 3], translation [B, 3] → ADD(-S) [B]."""
    pred = transform_points(rotation, translation, model_points)
    target = transform_points(gt_rotation, gt_translation, model_points)
    return mean_point_distance(pred[:, None], target, symmetric).squeeze(1)


def refiner_loss(rotation, translation, model_points, gt_rotation, gt_translation, symmetric):
    """The refiner's loss: the mean ADD(-S) of the refined poses (rotation as matrices)."""
    return pose_distance(
        rotation, translation, model_points, gt_rotation, gt_translation, symmetric
    ).mean()


def segmentation_loss(logits: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
    """logits [B, K+1, h, w], labels [B, h, w] int64 (0 background)."""
    return F.cross_entropy(logits, labels)

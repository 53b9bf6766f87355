"""Batched rotation and pose helpers. Quaternions are (w, x, y, z), rotations act on column
vectors (p_cam = R p_obj + t), and a pose composes on the right: p ← p · Δp."""

from __future__ import annotations

import torch


def normalise_quaternion(q: torch.Tensor, eps: float = 1e-8) -> torch.Tensor:
    return q / q.norm(dim=-1, keepdim=True).clamp_min(eps)


def quaternion_to_matrix(q: torch.Tensor) -> torch.Tensor:
    """[..., 4] (w, x, y, z), any norm > 0 → [..., 3, 3]."""
    w, x, y, z = normalise_quaternion(q).unbind(-1)
    rows = [
        1 - 2 * (y * y + z * z),
        2 * (x * y - z * w),
        2 * (x * z + y * w),
        2 * (x * y + z * w),
        1 - 2 * (x * x + z * z),
        2 * (y * z - x * w),
        2 * (x * z - y * w),
        2 * (y * z + x * w),
        1 - 2 * (x * x + y * y),
    ]
    return torch.stack(rows, dim=-1).reshape(*q.shape[:-1], 3, 3)


def matrix_to_quaternion(m: torch.Tensor) -> torch.Tensor:
    """[..., 3, 3] rotation → [..., 4] unit (w, x, y, z) with w ≥ 0 (Shepperd's method: the
    largest of the four candidate denominators keeps it well conditioned)."""
    m00, m01, m02 = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
    m10, m11, m12 = m[..., 1, 0], m[..., 1, 1], m[..., 1, 2]
    m20, m21, m22 = m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]
    candidates = torch.stack(
        [
            torch.stack([1 + m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01], -1),
            torch.stack([m21 - m12, 1 + m00 - m11 - m22, m01 + m10, m02 + m20], -1),
            torch.stack([m02 - m20, m01 + m10, 1 - m00 + m11 - m22, m12 + m21], -1),
            torch.stack([m10 - m01, m02 + m20, m12 + m21, 1 - m00 - m11 + m22], -1),
        ],
        dim=-2,
    )  # row k = 4 q_k q (up to sign), best conditioned where its diagonal entry is largest
    diag = torch.stack([candidates[..., k, k] for k in range(4)], -1)
    best = diag.argmax(-1, keepdim=True)
    q = torch.gather(candidates, -2, best[..., None].expand(*best.shape, 4)).squeeze(-2)
    q = normalise_quaternion(q)
    return torch.where(q[..., :1] < 0, -q, q)


def transform_points(rotation: torch.Tensor, translation: torch.Tensor, points: torch.Tensor):
    """R [..., 3, 3], t [..., 3], points [..., M, 3] → R p + t, [..., M, 3]."""
    return points @ rotation.transpose(-1, -2) + translation[..., None, :]


def inverse_transform_points(rotation, translation, points):
    """Points from the camera frame into the object frame: Rᵀ (p − t)."""
    return (points - translation[..., None, :]) @ rotation


def compose(rotation, translation, delta_rotation, delta_translation):
    """p ← p · Δp: R ← R ΔR, t ← R Δt + t (R before the update)."""
    new_t = (rotation @ delta_translation[..., None]).squeeze(-1) + translation
    return rotation @ delta_rotation, new_t


def rotation_angle(r_a: torch.Tensor, r_b: torch.Tensor) -> torch.Tensor:
    """Geodesic angle between rotations, radians."""
    rel = r_a.transpose(-1, -2) @ r_b
    cos = (rel.diagonal(dim1=-2, dim2=-1).sum(-1) - 1) / 2
    return torch.arccos(cos.clamp(-1.0, 1.0))

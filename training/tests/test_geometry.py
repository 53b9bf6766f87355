import math

import torch

from densegrasp_train.geometry import (
    compose,
    inverse_transform_points,
    matrix_to_quaternion,
    quaternion_to_matrix,
    rotation_angle,
    transform_points,
)


def random_quaternions(n: int, seed: int = 0) -> torch.Tensor:
    q = torch.randn(n, 4, generator=torch.Generator().manual_seed(seed), dtype=torch.float64)
    q = q / q.norm(dim=1, keepdim=True)
    return torch.where(q[:, :1] < 0, -q, q)


def test_quaternion_matrix_round_trip():
    q = random_quaternions(500)
    r = quaternion_to_matrix(q)
    eye = torch.eye(3, dtype=torch.float64).expand(500, 3, 3)
    assert torch.allclose(r @ r.transpose(1, 2), eye, atol=1e-12)
    assert torch.allclose(torch.linalg.det(r), torch.ones(500, dtype=torch.float64))
    assert torch.allclose(matrix_to_quaternion(r), q, atol=1e-12)


def test_half_turns_round_trip():
    """w = 0 (rotations by π) is where naive conversions divide by zero."""
    q = torch.tensor(
        [[0.0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0.6, 0.8, 0]], dtype=torch.float64
    )
    back = matrix_to_quaternion(quaternion_to_matrix(q))
    assert torch.allclose(back.abs(), q.abs(), atol=1e-12)
    assert torch.allclose(quaternion_to_matrix(back), quaternion_to_matrix(q), atol=1e-12)


def test_known_rotation_about_z():
    # (w, x, y, z) = (cos 45°, 0, 0, sin 45°): a quarter turn maps x to y
    q = torch.tensor([math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)], dtype=torch.float64)
    x = torch.tensor([1.0, 0, 0], dtype=torch.float64)
    assert torch.allclose(
        quaternion_to_matrix(q) @ x, torch.tensor([0.0, 1, 0], dtype=torch.float64)
    )


def test_compose_and_inverse_are_consistent():
    r = quaternion_to_matrix(random_quaternions(2, 1))
    t = torch.tensor([[0.1, -0.2, 0.5], [0.0, 0.05, 0.7]], dtype=torch.float64)
    dr = quaternion_to_matrix(random_quaternions(2, 2))
    dt = torch.tensor([[0.01, 0.0, -0.02], [0.0, 0.03, 0.0]], dtype=torch.float64)
    p = torch.randn(2, 10, 3, dtype=torch.float64)
    new_r, new_t = compose(r, t, dr, dt)
    # p · Δp applied to object points equals applying Δp first, then p
    expected = transform_points(r, t, transform_points(dr, dt, p))
    assert torch.allclose(transform_points(new_r, new_t, p), expected, atol=1e-12)
    assert torch.allclose(inverse_transform_points(r, t, transform_points(r, t, p)), p, atol=1e-12)
    assert torch.allclose(rotation_angle(r, r), torch.zeros(2, dtype=torch.float64), atol=1e-6)

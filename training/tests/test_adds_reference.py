"""The trainer's ADD-S against the independent toolbox formula (reference_adi.py), on hand-made
poses and on the real YCB-Video frames' ground truth with perturbed estimates."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from reference_adi import adi

from densegrasp_train.metrics import adds

SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "assets"
TOLERANCE_M = 1e-9


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def perturbations():
    """Deterministic estimate errors: (rotation applied in the model frame, camera shift)."""
    for k in range(1, 6):
        yield rotation([1, 2 * k, -3], 0.07 * k), np.array([0.003, -0.002, 0.004]) * k


def test_hand_made_poses_match_the_formula():
    rng = np.random.default_rng(5)
    points = rng.uniform([-0.05, -0.03, -0.1], [0.05, 0.03, 0.1], size=(700, 3))
    r_gt, t_gt = rotation([0.3, -1, 0.2], 1.1), np.array([0.05, -0.02, 0.8])
    assert adi(r_gt, t_gt, r_gt, t_gt, points) == 0.0
    for r_err, shift in perturbations():
        r_est, t_est = r_gt @ r_err, t_gt + shift
        gap = adds(r_est, t_est, r_gt, t_gt, points) - adi(r_est, t_est, r_gt, t_gt, points)
        assert abs(gap) < TOLERANCE_M


def test_the_direction_is_true_to_estimated():
    points = np.array([[0.0, 0, 0], [0.01, 0, 0], [0.03, 0, 0]])
    # A quarter turn about the first point: the true points 0, 0.01, 0.03 along x are nearest
    # the estimated one at the origin: (0 + 0.01 + 0.03) / 3.
    quarter = rotation([0, 0, 1], math.pi / 2)
    assert math.isclose(adi(quarter, np.zeros(3), np.eye(3), np.zeros(3), points), 0.04 / 3)
    # An estimate turned and shifted: each true point to its nearest estimated point differs
    # from each estimated point to its nearest true point (DenseFusion's loss direction).
    points = np.array([[0.0, 0, 0], [0.01, 0, 0], [0.0, 0.04, 0]])
    turn, shift = rotation([0, 0, 1], 0.5), np.array([0.02, 0, 0])
    estimated = points @ turn.T + shift
    loss_direction = np.mean([np.linalg.norm(points - e, axis=1).min() for e in estimated])
    toolbox = adi(turn, shift, np.eye(3), np.zeros(3), points)
    assert abs(toolbox - loss_direction) > 1e-4
    assert abs(adds(turn, shift, np.eye(3), np.zeros(3), points) - toolbox) < TOLERANCE_M


def real_instances():
    """(points, R_gt, t_gt) of every instance in the real YCB-Video frames (metres)."""
    classes = (SHARED / "ycbv" / "classes.txt").read_text().split()
    scene = SHARED / "ycbv_real" / "test" / "000001" / "scene_gt.json"
    for instances in json.loads(scene.read_text()).values():
        for inst in instances:
            name = classes[inst["obj_id"] - 1]
            points = np.loadtxt(SHARED / "ycbv" / "models" / name / "points.xyz")
            r = np.asarray(inst["cam_R_m2c"], dtype=np.float64).reshape(3, 3)
            yield name, points, r, np.asarray(inst["cam_t_m2c"], dtype=np.float64) / 1000.0


@pytest.mark.skipif(
    not (SHARED / "ycbv_real").is_dir(), reason="../shared/assets/ycbv_real not present"
)
def test_real_frames_with_perturbed_poses_match_the_formula():
    count = 0
    for name, points, r_gt, t_gt in real_instances():
        for r_err, shift in perturbations():
            r_est, t_est = r_gt @ r_err, t_gt + shift
            expected = adi(r_est, t_est, r_gt, t_gt, points)
            got = adds(r_est, t_est, r_gt, t_gt, points)
            assert abs(got - expected) < TOLERANCE_M, f"{name}: {got} vs {expected}"
            count += 1
    assert count == 25  # five instances in the two frames, five estimates each

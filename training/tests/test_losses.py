import math

import torch
import torch.nn.functional as F

from densegrasp_train.geometry import quaternion_to_matrix
from densegrasp_train.losses import estimator_loss, pose_distance, refiner_loss, segmentation_loss

W = 0.015
HALF_TURN_Z = torch.tensor([[-1.0, 0, 0], [0, -1, 0], [0, 0, 1]])


def box_points(n: int = 300) -> torch.Tensor:
    g = torch.Generator().manual_seed(0)
    return (torch.rand(n, 3, generator=g) * 2 - 1) * torch.tensor([0.03, 0.02, 0.05])


def setup(batch: int = 2, n: int = 6):
    q = torch.tensor([[0.9, 0.1, -0.3, 0.2], [0.2, 0.7, 0.1, -0.5]])[:batch]
    q = q / q.norm(dim=1, keepdim=True)
    t = torch.tensor([[0.05, -0.02, 0.6], [-0.1, 0.0, 0.8]])[:batch]
    model = box_points()[None].expand(batch, -1, -1)
    conf = torch.full((batch, n), 0.4)
    return q, t, model, conf


def per_point(q, t, n):
    return q[:, None].expand(-1, n, 4), t[:, None].expand(-1, n, 3)


def test_loss_is_the_confidence_term_at_the_true_pose():
    q, t, model, conf = setup()
    r = quaternion_to_matrix(q)
    for symmetric in (torch.tensor([False, False]), torch.tensor([True, True])):
        loss, dist = estimator_loss(*per_point(q, t, 6), conf, model, r, t, symmetric, W)
        assert torch.allclose(dist, torch.zeros(2), atol=1e-6)
        assert math.isclose(float(loss), -W * math.log(0.4), rel_tol=1e-5)


def test_add_of_a_translation_offset_is_its_length():
    q, t, model, conf = setup()
    shift = torch.tensor([0.0, 0.03, 0.04])  # 5 cm
    loss, dist = estimator_loss(
        *per_point(q, t + shift, 6),
        conf,
        model,
        quaternion_to_matrix(q),
        t,
        torch.tensor([False, False]),
        W,
    )
    assert torch.allclose(dist, torch.full((2,), 0.05), atol=1e-6)
    assert math.isclose(float(loss), 0.05 * 0.4 - W * math.log(0.4), rel_tol=1e-5)


def test_symmetric_object_loss_unchanged_under_its_symmetry():
    """A box is symmetric under a half turn about z: ADD-S is blind to it, ADD is not."""
    q, t, model, conf = setup()
    # model points symmetric under the half turn (the box's own symmetry)
    model = torch.cat([model, model @ HALF_TURN_Z.T], 1)
    r_true = quaternion_to_matrix(q)
    r_sym = r_true @ HALF_TURN_Z
    from densegrasp_train.geometry import matrix_to_quaternion

    q_sym = matrix_to_quaternion(r_sym)
    sym = torch.tensor([True, True])
    at_truth, _ = estimator_loss(*per_point(q, t, 6), conf, model, r_true, t, sym, W)
    at_sym, dist_sym = estimator_loss(*per_point(q_sym, t, 6), conf, model, r_true, t, sym, W)
    assert torch.allclose(at_sym, at_truth, atol=1e-6)
    assert torch.allclose(dist_sym, torch.zeros(2), atol=1e-6)
    _, dist_add = estimator_loss(*per_point(q_sym, t, 6), conf, model, r_true, t, ~sym, W)
    assert (dist_add > 0.01).all()


def test_gradients_are_finite_at_the_true_pose():
    q, t, model, conf = setup()
    rq, tt = (x.clone().requires_grad_() for x in per_point(q, t, 6))
    c = conf.clone().requires_grad_()
    loss, _ = estimator_loss(
        rq, tt, c, model, quaternion_to_matrix(q), t, torch.tensor([False, True]), W
    )
    loss.backward()
    for g in (rq.grad, tt.grad, c.grad):
        assert torch.isfinite(g).all()
    # d/dc of mean(L c − w log c) at L = 0 is −w / (c · count)
    assert torch.allclose(c.grad, torch.full_like(c, -W / 0.4 / c.numel()), rtol=1e-4)


def test_refiner_loss_zero_at_truth_and_equal_to_offset():
    q, t, model, _ = setup()
    r = quaternion_to_matrix(q)
    sym = torch.tensor([False, True])
    assert float(refiner_loss(r, t, model, r, t, sym)) < 1e-7
    d = pose_distance(
        r, t + torch.tensor([0.02, 0.0, 0.0]), model, r, t, torch.tensor([False, False])
    )
    assert torch.allclose(d, torch.full((2,), 0.02), atol=1e-6)


def test_segmentation_loss_matches_negative_log_softmax():
    logits = torch.randn(1, 3, 2, 2, generator=torch.Generator().manual_seed(3))
    labels = torch.tensor([[[0, 1], [2, 1]]])
    manual = -F.log_softmax(logits, 1).gather(1, labels[:, None]).mean()
    assert torch.allclose(segmentation_loss(logits, labels), manual)

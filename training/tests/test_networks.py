import pytest
import torch
import torch.nn.functional as F

from densegrasp_train.config import VARIANTS, load_config
from densegrasp_train.networks import (
    ColourEmbedding,
    DenseFusion,
    PoseEstimator,
    Segmentation,
    adaptive_pool_matrix,
)


def inputs(cfg, batch: int, num_objects: int):
    s, n = cfg.data.crop_size, cfg.data.num_points
    g = torch.Generator().manual_seed(0)
    return (
        torch.randn(batch, 3, s, s, generator=g),
        torch.randn(batch, n, 3, generator=g),
        torch.randint(0, s * s, (batch, n), generator=g),
        torch.arange(batch) % num_objects,
    )


@pytest.mark.parametrize("variant", VARIANTS)
def test_every_variant_has_the_contract_shapes(tiny_config, variant):
    cfg = tiny_config(f"model.variant={variant}")
    model = DenseFusion(cfg.model, num_objects=3).eval()
    n, e = cfg.data.num_points, cfg.model.embedding.dim
    rot, trans, conf, emb = model.estimator(*inputs(cfg, 5, 3))
    assert rot.shape == (5, n, 4) and trans.shape == (5, n, 3)
    assert conf.shape == (5, n) and emb.shape == (5, e, n)
    assert torch.allclose(rot.norm(dim=-1), torch.ones(5, n), atol=1e-5)
    assert ((conf > 0) & (conf < 1)).all()
    assert (model.refiner is not None) == (variant == "iterative")
    if model.refiner is not None:
        dq, dt = model.refiner(torch.randn(5, n, 3), emb, torch.arange(5) % 3)
        assert dq.shape == (5, 4) and dt.shape == (5, 3)


def test_a_new_refiner_is_the_identity_residual(tiny_config):
    """Before training, refining leaves every pose as it is, whatever the input."""
    cfg = tiny_config()
    model = DenseFusion(cfg.model, num_objects=3).eval()
    n, e = cfg.data.num_points, cfg.model.embedding.dim
    g = torch.Generator().manual_seed(1)
    dq, dt = model.refiner(
        torch.randn(4, n, 3, generator=g), torch.randn(4, e, n, generator=g), torch.arange(4) % 3
    )
    assert torch.equal(dq, torch.tensor([[1.0, 0.0, 0.0, 0.0]]).expand(4, 4))
    assert torch.equal(dt, torch.zeros(4, 3))


def test_batching_is_per_sample(tiny_config):
    """Each sample of a batch gets the same outputs as alone, with its own class head."""
    cfg = tiny_config()
    est = PoseEstimator(cfg.model, 3).eval()
    crop, pts, choose, _ = inputs(cfg, 3, 3)
    obj = torch.tensor([2, 0, 1])
    batched = est(crop, pts, choose, obj)
    for b in range(3):
        alone = est(crop[b : b + 1], pts[b : b + 1], choose[b : b + 1], obj[b : b + 1])
        for x, y in zip(batched, alone, strict=True):
            assert torch.allclose(x[b : b + 1], y, atol=1e-5)
    other = est(crop, pts, choose, torch.tensor([0, 0, 1]))
    assert not torch.allclose(other[0][0], batched[0][0])  # another class, another head


def test_paper_preset_shapes():
    cfg = load_config("paper")
    est = PoseEstimator(cfg.model, 21).eval()
    cfg.data.num_points = 200  # shapes only; the network is size-agnostic in N
    with torch.no_grad():
        rot, trans, conf, emb = est(*inputs(cfg, 1, 21))
    assert rot.shape == (1, 200, 4) and emb.shape == (1, 32, 200)
    # the reference head input: 128 + 256 + 1024 = 1408
    assert est.head_r[0].in_channels == 1408 and est.head_r[-1].out_channels == 21 * 4


def test_segmentation_shape(tiny_config):
    cfg = tiny_config()
    seg = Segmentation(cfg.model.segmentation, 3)
    assert seg(torch.randn(2, 3, 32, 32)).shape == (2, 4, 32, 32)


def test_pool_matrix_is_adaptive_average_pooling():
    x = torch.randn(2, 3, 10, 7)
    for size in (1, 2, 3, 6):
        ph, pw = adaptive_pool_matrix(10, size, x), adaptive_pool_matrix(7, size, x)
        ref = torch.nn.functional.adaptive_avg_pool2d(x, size)
        assert torch.allclose(ph @ x @ pw.T, ref, atol=1e-6)


def test_the_embedding_at_chosen_pixels_equals_the_whole_map_gathered(tiny_config):
    """The last layers evaluated at the chosen pixels only give the values of the whole map
    (computed here with torch's own convolution) at those pixels — borders included."""
    cfg = tiny_config().model.embedding
    cnn = ColourEmbedding(cfg).eval()
    g = torch.Generator().manual_seed(3)
    x = torch.randn(2, 3, 32, 32, generator=g)
    corners = torch.tensor([0, 31, 32 * 31, 32 * 32 - 1])
    choose = torch.cat([corners, torch.randint(0, 32 * 32, (60,), generator=g)]).repeat(2, 1)
    with torch.no_grad():
        p = cnn.up_2(cnn.up_1(cnn.psp(cnn.feats(x))))
        whole = F.log_softmax(cnn.final(cnn.up_3(p)), dim=1).reshape(2, cfg.dim, -1)
        expected = torch.gather(whole, 2, choose[:, None, :].expand(-1, cfg.dim, -1))
        assert torch.allclose(cnn(x, choose), expected, atol=1e-5)

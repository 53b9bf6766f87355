"""Import of reference DenseFusion checkpoints. The state dicts are built here from the
reference's layer definitions (j96w/DenseFusion lib/network.py, pspnet.py, extractors.py:
PSPNet-ResNet18 without batch norm, psp_size 512, DataParallel-wrapped as `cnn.model.module`)."""

import pytest
import torch

from densegrasp_train.errors import DataError
from densegrasp_train.importer import import_reference


def conv(name, cout, cin, k, bias=True):
    out = {f"{name}.weight": (cout, cin, k, k) if k else (cout, cin)}
    if bias:
        out[f"{name}.bias"] = (cout,)
    return out


def conv1d(name, cout, cin):
    return {f"{name}.weight": (cout, cin, 1), f"{name}.bias": (cout,)}


def reference_posenet(num_obj: int) -> dict[str, tuple]:
    p = "cnn.model.module."
    s = conv(p + "feats.conv1", 64, 3, 7, bias=False)
    inplanes = 64
    for layer, planes in enumerate((64, 128, 256, 512), start=1):
        for block in range(2):
            name = f"{p}feats.layer{layer}.{block}"
            s |= conv(f"{name}.conv1", planes, inplanes if block == 0 else planes, 3, bias=False)
            s |= conv(f"{name}.conv2", planes, planes, 3, bias=False)
            if block == 0 and inplanes != planes:
                s |= conv(f"{name}.downsample.0", planes, inplanes, 1, bias=False)
        inplanes = planes
    for k in range(4):
        s |= conv(f"{p}psp.stages.{k}.1", 512, 512, 1, bias=False)
    s |= conv(p + "psp.bottleneck", 1024, 512 * 5, 1)
    for name, cin, cout in (("up_1", 1024, 256), ("up_2", 256, 64), ("up_3", 64, 64)):
        s |= conv(f"{p}{name}.conv.1", cout, cin, 3)
        s[f"{p}{name}.conv.2.weight"] = (1,)  # PReLU
    s |= conv(p + "final.0", 32, 64, 1)
    s |= conv(p + "classifier.0", 256, 256, 0) | conv(p + "classifier.2", 21, 256, 0)
    for name, cout, cin in (
        ("conv1", 64, 3),
        ("conv2", 128, 64),
        ("e_conv1", 64, 32),
        ("e_conv2", 128, 64),
        ("conv5", 512, 256),
        ("conv6", 1024, 512),
    ):
        s |= conv1d(f"feat.{name}", cout, cin)
    for h, per in (("r", 4), ("t", 3), ("c", 1)):
        for k, (cout, cin) in enumerate(
            ((640, 1408), (256, 640), (128, 256), (num_obj * per, 128)), 1
        ):
            s |= conv1d(f"conv{k}_{h}", cout, cin)
    return s


def reference_refiner(num_obj: int) -> dict[str, tuple]:
    s = {}
    for name, cout, cin in (
        ("conv1", 64, 3),
        ("conv2", 128, 64),
        ("e_conv1", 64, 32),
        ("e_conv2", 128, 64),
        ("conv5", 512, 384),
        ("conv6", 1024, 512),
    ):
        s |= conv1d(f"feat.{name}", cout, cin)
    for h, per in (("r", 4), ("t", 3)):
        for k, (cout, cin) in enumerate(((512, 1024), (128, 512), (num_obj * per, 128)), 1):
            s |= {f"conv{k}_{h}.weight": (cout, cin), f"conv{k}_{h}.bias": (cout,)}
    return s


def materialise(shapes: dict, seed: int) -> dict[str, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    return {k: torch.randn(v, generator=g) * 0.01 for k, v in shapes.items()}


def test_imports_reference_weights_into_the_paper_preset(tmp_path):
    pose, refine = materialise(reference_posenet(13), 0), materialise(reference_refiner(13), 1)
    torch.save(pose, tmp_path / "pose_model_1_0.0100.pth")
    torch.save(refine, tmp_path / "pose_refine_model_1_0.0080.pth")
    cfg, model = import_reference(
        tmp_path / "pose_model_1_0.0100.pth",
        tmp_path / "pose_refine_model_1_0.0080.pth",
        num_points=500,
    )
    assert cfg.preset == "paper" and model.estimator.num_objects == 13
    ours = model.state_dict()
    assert torch.equal(
        ours["estimator.cnn.feats.layer3.0.downsample.0.weight"],
        pose["cnn.model.module.feats.layer3.0.downsample.0.weight"],
    )
    assert torch.equal(ours["estimator.head_c.3.bias"], pose["conv4_c.bias"])
    assert torch.equal(ours["refiner.head_t.2.weight"], refine["conv3_t.weight"])
    assert torch.equal(ours["refiner.feat.conv5.weight"], refine["feat.conv5.weight"])
    imported = sum(v.numel() for k, v in pose.items() if ".classifier." not in k)
    assert imported == sum(p.numel() for p in model.estimator.parameters())
    out = model.estimator(
        torch.randn(1, 3, 80, 80),
        torch.randn(1, 500, 3) * 0.05,
        torch.randint(0, 6400, (1, 500)),
        torch.tensor([4]),
    )
    assert out[0].shape == (1, 500, 4)


def test_wrong_shape_is_named(tmp_path):
    pose = materialise(reference_posenet(13), 0)
    pose["feat.conv5.weight"] = torch.zeros(512, 300, 1)
    torch.save(pose, tmp_path / "pose.pth")
    with pytest.raises(DataError) as err:
        import_reference(tmp_path / "pose.pth")
    assert err.value.field == "feat.conv5.weight" and "pose.pth" in str(err.value)

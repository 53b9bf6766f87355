"""A model folder read back into checkpoints: the same weights (the exporter's constant folding
and batch-norm fusion undone), lineage kept, training goes on from it; bad folders refused."""

import shutil

import pytest
import torch

from densegrasp_train.errors import DataError
from densegrasp_train.export import export_model
from densegrasp_train.model_import import write_imported
from densegrasp_train.networks import Segmentation
from densegrasp_train.train import train


@pytest.fixture
def exported(tiny_config, tmp_path):
    cfg = tiny_config("train.epochs=2", "train.refine_threshold=10.0", "train.seg_epochs=1")
    pose = train(cfg, tmp_path / "run")
    seg = train(cfg, tmp_path / "run", stage_name="segmentation")
    export_model(pose, seg, tmp_path / "model")  # the refiner trained in epoch 2
    return tmp_path / "model", pose, seg


def test_import_recovers_the_exported_weights(exported, tiny_config, tmp_path):
    folder, pose, seg = exported
    pose_pt, seg_pt = write_imported(folder, tmp_path / "imported")
    original, imported = (torch.load(p, weights_only=False) for p in (pose, pose_pt))
    # estimator and refiner: every parameter exactly (their constants are only reshaped)
    want, got = original["stage"]["model"], imported["stage"]["model"]
    assert want.keys() == got.keys()
    for key in want:
        assert torch.equal(want[key], got[key]), key
    # segmentation: batch norms come back fused into the convolutions, the outputs the same
    cfg = tiny_config()
    nets = []
    for path in (seg, seg_pt):
        net = Segmentation(cfg.model.segmentation, 3)
        net.load_state_dict(torch.load(path, weights_only=False)["stage"]["model"])
        nets.append(net.eval())
    rgb = torch.randn(2, 3, 32, 32, generator=torch.Generator().manual_seed(3))
    with torch.no_grad():
        assert torch.allclose(nets[0](rgb), nets[1](rgb), atol=1e-5)
    steps = original["position"]["step"]
    assert imported["lineage"][-1]["steps"] == steps and imported["position"]["step"] == 0
    assert imported["stage"]["objects"] == [1, 2, 3]
    # training goes on from the import; the lineage reaches back through the folder
    more = train(cfg, tmp_path / "more", max_steps=1, init_from=pose_pt)
    assert [run["steps"] for run in torch.load(more, weights_only=False)["lineage"]] == [steps, 0]


def test_import_refuses_a_folder_that_is_not_a_model(exported, tmp_path):
    folder, _, _ = exported
    with pytest.raises(DataError, match="manifest.yaml: file"):
        write_imported(tmp_path, tmp_path / "out")
    shutil.copy(folder / "refiner.onnx", folder / "estimator.onnx")  # another network's file
    with pytest.raises(DataError, match="estimator.onnx"):
        write_imported(folder, tmp_path / "out")
    (folder / "estimator.onnx").write_bytes(b"not onnx")
    with pytest.raises(DataError, match="estimator.onnx: graph"):
        write_imported(folder, tmp_path / "out")
    assert not (tmp_path / "out").exists()

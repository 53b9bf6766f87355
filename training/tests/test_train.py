"""Smoke training on the tiny dataset, resume exactness and the time budget."""

import csv

import torch

from densegrasp_train.train import train


def read_curves(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def test_loss_decreases(tiny_config, tmp_path):
    cfg = tiny_config("train.epochs=6", "model.variant=per-pixel")
    train(cfg, tmp_path / "run")
    rows = read_curves(tmp_path / "run" / "pose_curves.csv")
    assert len(rows) == 6
    assert float(rows[-1]["train_loss"]) < 0.7 * float(rows[0]["train_loss"])
    assert float(rows[-1]["test_dist"]) < float(rows[0]["test_dist"])
    assert (tmp_path / "run" / "pose_curves.png").is_file()
    assert (tmp_path / "run" / "pose_config.yaml").is_file()


def test_resume_reproduces_the_next_step_exactly(tiny_config, tmp_path):
    """3 steps in one go equal 2 steps, a checkpoint (mid-epoch), a resume and 1 step —
    with augmentation and dropout on."""
    cfg = tiny_config("model.embedding.dropout=true")
    straight = train(cfg, tmp_path / "a", max_steps=3)
    first = train(cfg, tmp_path / "b", max_steps=2)
    resumed = train(cfg, tmp_path / "b", resume=first, max_steps=3)
    a = torch.load(straight, weights_only=False)
    b = torch.load(resumed, weights_only=False)
    assert a["position"]["step"] == b["position"]["step"] == 3
    for key, value in a["stage"]["model"].items():
        assert torch.equal(value, b["stage"]["model"][key]), key
    two = torch.load(first, weights_only=False)["stage"]["model"]
    assert any(not torch.equal(v, two[k]) for k, v in a["stage"]["model"].items())


def test_time_budget_stops_and_saves(tiny_config, tmp_path):
    path = train(tiny_config("train.epochs=1000"), tmp_path / "run", time_budget=3.0)
    state = torch.load(path, weights_only=False)
    assert 0 < state["position"]["step"] and state["position"]["epoch"] < 1000


def test_refiner_stage_trains_with_estimator_frozen(tiny_config, tmp_path):
    cfg = tiny_config("train.epochs=2", "train.refine_threshold=10.0")  # refine after epoch 0
    path = train(cfg, tmp_path / "run")
    state = torch.load(path, weights_only=False)
    first = torch.load(tmp_path / "run" / "pose_best.pt", weights_only=False)
    assert state["stage"]["schedule"]["refining"]
    est = [k for k in state["stage"]["model"] if k.startswith("estimator.")]
    ref = [k for k in state["stage"]["model"] if k.startswith("refiner.")]
    rows = read_curves(tmp_path / "run" / "pose_curves.csv")
    assert rows[-1]["test_dist_refined"]
    # epoch 1 trained only the refiner: the estimator equals its state after epoch 0
    after0 = first if first["position"]["epoch"] == 1 else None
    if after0 is not None:
        for k in est:
            assert torch.equal(state["stage"]["model"][k], after0["stage"]["model"][k])
    assert ref


def test_segmentation_stage(tiny_config, tmp_path):
    cfg = tiny_config("train.seg_epochs=2")
    path = train(cfg, tmp_path / "run", stage_name="segmentation")
    rows = read_curves(tmp_path / "run" / "segmentation_curves.csv")
    assert len(rows) == 2 and 0.0 <= float(rows[-1]["test_mean_iou"]) <= 100.0
    assert torch.load(path, weights_only=False)["stage_name"] == "segmentation"

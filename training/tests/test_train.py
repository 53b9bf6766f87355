"""Smoke training on the tiny dataset, resume exactness and the time budget."""

import csv
import shutil

import pytest
import torch

from densegrasp_train.errors import ConfigError
from densegrasp_train.runlog import is_score
from densegrasp_train.train import train


def read_curves(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def test_loss_decreases(tiny_config, tmp_path):
    cfg = tiny_config("train.epochs=4", "model.variant=per-pixel")
    train(cfg, tmp_path / "run")
    rows = read_curves(tmp_path / "run" / "pose_curves.csv")
    assert len(rows) == 4
    assert float(rows[-1]["train_loss"]) < 0.7 * float(rows[0]["train_loss"])
    assert float(rows[-1]["test_dist"]) < float(rows[0]["test_dist"])
    assert (tmp_path / "run" / "pose_curves.png").is_file()
    assert (tmp_path / "run" / "pose_config.yaml").is_file()


def test_resume_reproduces_the_next_step_exactly(tiny_config, tmp_path):
    """3 steps in one go equal 2 steps, a checkpoint (mid-epoch), a resume and 1 step —
    with augmentation and dropout on."""
    cfg = tiny_config("model.embedding.dropout=true")
    straight = train(cfg, tmp_path / "a", max_steps=3)
    first = shutil.copy(train(cfg, tmp_path / "b", max_steps=2), tmp_path / "two.pt")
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
    """The threshold is met after epoch 0 (6 steps): from then on only the refiner moves."""
    cfg = tiny_config("train.epochs=2", "train.refine_threshold=10.0")
    after0 = shutil.copy(train(cfg, tmp_path / "run", max_steps=6), tmp_path / "epoch0.pt")
    final = train(cfg, tmp_path / "run", resume=after0)
    a = torch.load(after0, weights_only=False)
    b = torch.load(final, weights_only=False)
    assert a["stage"]["schedule"]["refining"] and b["position"]["step"] == 12
    for key, value in b["stage"]["model"].items():
        same = torch.equal(value, a["stage"]["model"][key])
        assert same == key.startswith("estimator."), key
    rows = read_curves(tmp_path / "run" / "pose_curves.csv")
    assert rows[-1]["test_dist_refined"]
    # the plot puts percentages on the score axis, metres on the loss axis, refined or not
    scores = {c for c in rows[-1] if c.startswith(("train_", "test_")) and is_score(c)}
    assert scores == {
        "test_addx_auc",
        "test_addx_below_2cm",
        "test_addx_auc_refined",
    }, scores


def test_segmentation_stage(tiny_config, tmp_path):
    cfg = tiny_config("train.seg_epochs=2")
    path = train(cfg, tmp_path / "run", stage_name="segmentation")
    rows = read_curves(tmp_path / "run" / "segmentation_curves.csv")
    assert len(rows) == 2 and 0.0 <= float(rows[-1]["test_mean_iou"]) <= 100.0
    assert torch.load(path, weights_only=False)["stage_name"] == "segmentation"


def test_init_from_takes_the_weights_and_starts_a_fresh_schedule(tiny_config, tmp_path):
    """One step from another run's weights differs from its checkpoint by exactly one step's
    update: equal to resuming it under a fresh schedule, not to training from scratch."""
    cfg = tiny_config("train.refine_threshold=10.0", "train.epochs=2")
    source = torch.load(train(cfg, tmp_path / "a", max_steps=6), weights_only=False)
    assert source["stage"]["schedule"]["refining"]
    fresh = tiny_config("train.lr=1e-6")
    started = train(fresh, tmp_path / "b", max_steps=1, init_from=tmp_path / "a" / "pose_last.pt")
    state = torch.load(started, weights_only=False)
    assert state["position"]["step"] == 1
    assert [(run["checkpoint"], run["steps"]) for run in state["lineage"]] == [
        (str(tmp_path / "a" / "pose_last.pt"), 6)
    ]
    assert not state["stage"]["schedule"]["refining"]
    assert state["stage"]["schedule"]["lr"] == 1e-6
    for key, value in state["stage"]["model"].items():
        theirs = source["stage"]["model"][key]
        if key.startswith("refiner."):
            assert torch.equal(value, theirs), key  # the estimator stage leaves it alone
        else:
            assert torch.allclose(value, theirs, atol=1e-5), key  # one step at lr 1e-6
    resumed = torch.load(
        train(fresh, tmp_path / "b", resume=started, max_steps=2), weights_only=False
    )
    assert resumed["lineage"] == state["lineage"]  # a resume continues the same run


def test_init_from_refuses_a_checkpoint_of_other_objects(tiny_config, tmp_path):
    source = train(tiny_config(), tmp_path / "a", max_steps=1)
    state = torch.load(source, weights_only=False)
    state["stage"]["objects"] = [o + 100 for o in state["stage"]["objects"]]
    torch.save(state, tmp_path / "other.pt")
    with pytest.raises(ConfigError, match="objects"):
        train(tiny_config(), tmp_path / "b", max_steps=1, init_from=tmp_path / "other.pt")
    with pytest.raises(ConfigError, match="either"):
        train(tiny_config(), tmp_path / "c", resume=source, init_from=source)


def test_init_objects_in_order_maps_other_ids_by_position(tiny_config, tmp_path):
    source = train(tiny_config(), tmp_path / "a", max_steps=1)
    state = torch.load(source, weights_only=False)
    ours = list(state["stage"]["objects"])
    theirs = [o + 100 for o in ours]
    state["stage"]["objects"] = theirs
    torch.save(state, tmp_path / "other.pt")
    started = train(
        tiny_config(),
        tmp_path / "b",
        max_steps=0,
        init_from=tmp_path / "other.pt",
        init_objects_in_order=True,
    )
    fresh = torch.load(started, weights_only=False)
    for key, value in fresh["stage"]["model"].items():
        assert torch.equal(value, state["stage"]["model"][key]), key
    assert fresh["lineage"][-1]["object_ids_mapped"] == dict(zip(theirs, ours, strict=True))
    # A different number of objects cannot be mapped.
    state["stage"]["objects"] = theirs[:-1]
    torch.save(state, tmp_path / "fewer.pt")
    with pytest.raises(ConfigError, match="objects"):
        train(
            tiny_config(),
            tmp_path / "c",
            max_steps=0,
            init_from=tmp_path / "fewer.pt",
            init_objects_in_order=True,
        )


def test_reset_refiner_keeps_the_estimator_and_starts_a_new_refiner(tiny_config, tmp_path):
    cfg = tiny_config("train.refine_threshold=10.0", "train.epochs=2")
    source_path = train(cfg, tmp_path / "a", max_steps=12)
    source = torch.load(source_path, weights_only=False)
    fresh_dir = tmp_path / "b"
    reset = train(tiny_config(), fresh_dir, max_steps=0, init_from=source_path, reset_refiner=True)
    fresh = torch.load(reset, weights_only=False)
    for key, value in fresh["stage"]["model"].items():
        same = torch.equal(value, source["stage"]["model"][key])
        assert same == key.startswith("estimator."), key
    with pytest.raises(ConfigError, match="reset_refiner"):
        train(tiny_config(), tmp_path / "c", max_steps=1, reset_refiner=True)

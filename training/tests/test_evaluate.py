"""The evaluator: perfect and missing estimates from a results CSV, the targets chosen by
visibility, and the pipeline's poses written as a CSV and scored again give the same figures."""

import json
import math
import shutil

import numpy as np
import pytest
import torch

from densegrasp_train.bop import BopDataset
from densegrasp_train.errors import DataError
from densegrasp_train.evaluate import (
    closest_hypothesis,
    evaluate_pipeline,
    evaluate_results,
    write_results_csv,
)
from densegrasp_train.inference import Pipeline
from densegrasp_train.networks import DenseFusion


def gt_rows(ds, split):
    rows = []
    for f in ds.frames(split):
        for inst in f.instances:
            rows.append(
                {
                    "scene_id": f.scene_id,
                    "im_id": f.im_id,
                    "obj_id": inst.obj_id,
                    "score": 1.0,
                    "R": " ".join(str(float(v)) for v in inst.rotation.reshape(-1)),
                    "t": " ".join(str(float(v) * 1000) for v in inst.translation),
                    "time": 0.1,
                }
            )
    return rows


def test_perfect_and_missing_estimates(tiny_dataset, tmp_path):
    ds = BopDataset(tiny_dataset)
    rows = gt_rows(ds, "test")
    write_results_csv(tmp_path / "all.csv", rows)
    pooled = evaluate_results(tmp_path / "all.csv", ds, "test")["estimates"]["pooled"]
    assert pooled["instances"] == len(rows)
    assert math.isclose(pooled["adds_auc"], 100.0, abs_tol=1e-4)
    assert math.isclose(pooled["add_auc"], 100.0, abs_tol=1e-4)
    write_results_csv(tmp_path / "some.csv", rows[1:])
    pooled = evaluate_results(tmp_path / "some.csv", ds, "test")["estimates"]["pooled"]
    assert pooled["instances"] == len(rows)
    assert math.isclose(pooled["adds_below_2cm"], 100.0 * (len(rows) - 1) / len(rows))


def test_instances_below_the_visibility_floor_are_not_targets(tiny_dataset, tmp_path):
    root = tmp_path / "data"
    shutil.copytree(tiny_dataset, root)
    frame = BopDataset(root).frames("test")[0]
    info_path = frame.scene_dir / "scene_gt_info.json"
    infos = json.loads(info_path.read_text())
    entry = infos[str(frame.im_id)][frame.instances[0].gt_index]
    entry["visib_fract"] = 0.05  # below BOP's 0.1: not a target
    info_path.write_text(json.dumps(infos))
    ds = BopDataset(root)
    rows = gt_rows(ds, "test")  # rows[0]: that instance
    csv = tmp_path / "without_it.csv"
    write_results_csv(csv, rows[1:])

    default = evaluate_results(csv, ds, "test")
    assert (default["excluded"], default["min_visib_fract"]) == (1, 0.1)
    assert default["estimates"]["pooled"]["instances"] == len(rows) - 1
    assert math.isclose(default["estimates"]["pooled"]["adds_below_2cm"], 100.0)
    every = evaluate_results(csv, ds, "test", min_visib_fract=0.0)
    assert every["excluded"] == 0
    assert every["estimates"]["pooled"]["instances"] == len(rows)
    assert math.isclose(
        every["estimates"]["pooled"]["adds_below_2cm"], 100.0 * (len(rows) - 1) / len(rows)
    )

    del entry["visib_fract"]
    info_path.write_text(json.dumps(infos))
    ds = BopDataset(root)
    where = rf"scene_gt_info.json: {frame.im_id}\[{frame.instances[0].gt_index}\]\.visib_fract"
    with pytest.raises(DataError, match=where):
        evaluate_results(csv, ds, "test")
    assert evaluate_results(csv, ds, "test", min_visib_fract=0.0)["excluded"] == 0


def test_pipeline_poses_rescored_from_csv_agree(tiny_config, tiny_dataset, tmp_path):
    cfg = tiny_config()
    ds = BopDataset(tiny_dataset)
    torch.manual_seed(0)
    pipeline = Pipeline(cfg, ds.objects, DenseFusion(cfg.model, len(ds.objects)))
    direct = evaluate_pipeline(pipeline, ds, "test", "gt", results_csv=tmp_path / "r.csv")
    again = evaluate_results(tmp_path / "r.csv", ds, "test")["estimates"]
    for key in ("adds_auc", "add_auc", "adds_below_2cm", "addx_below_0.1d"):
        assert np.isclose(direct["iteration_2"]["pooled"][key], again["pooled"][key], atol=1e-3)
    assert direct["per_pixel"]["pooled"]["instances"] == again["pooled"]["instances"]


def test_closest_hypothesis_ranks_by_add_or_by_adds_for_symmetric_objects():
    # A cylinder sampled at eight angles: a quarter turn about its axis maps it onto itself.
    angles = np.arange(8) * np.pi / 4
    points = np.array(
        [
            [0.03 * np.cos(a), 0.03 * np.sin(a), z]
            for a in angles
            for z in np.linspace(-0.05, 0.05, 10)
        ]
    )
    gt_r, gt_t = np.eye(3), np.array([0.1, -0.05, 0.8])
    quarter_turn = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]  # wxyz about z
    tilted = [np.cos(0.3), np.sin(0.3), 0.0, 0.0]
    rotations = np.array([tilted, tilted, [1.0, 0, 0, 0], quarter_turn, tilted])
    translations = np.array([gt_t + 0.05, gt_t, gt_t + [0.01, 0, 0], gt_t, gt_t - 0.02])
    assert closest_hypothesis(rotations, translations, points, gt_r, gt_t, False) == 2
    assert closest_hypothesis(rotations, translations, points, gt_r, gt_t, True) == 3


def test_best_point_bounds_the_most_confident_pose(tiny_config, tiny_dataset):
    cfg = tiny_config()
    ds = BopDataset(tiny_dataset)
    torch.manual_seed(0)
    model = DenseFusion(cfg.model, len(ds.objects))
    # Untrained, but each point's translation is the observed point itself (a zero offset):
    # errors of centimetres that the choice of point changes, within the AUC's 0.1 m.
    last = model.estimator.head_t[-1]
    torch.nn.init.zeros_(last.weight)
    torch.nn.init.zeros_(last.bias)
    pipeline = Pipeline(cfg, ds.objects, model)
    result = evaluate_pipeline(pipeline, ds, "test", "gt", best_point=True)
    best, confident = result["best_point"]["pooled"], result["per_pixel"]["pooled"]
    assert best["instances"] == confident["instances"]
    assert best["adds_auc"] > confident["adds_auc"]
    assert best["addx_auc"] > confident["addx_auc"]
    assert "best_point" not in evaluate_pipeline(pipeline, ds, "test", "gt")

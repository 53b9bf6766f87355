"""The evaluator: perfect and missing estimates from a results CSV, and the pipeline's
poses written as a CSV and scored again give the same figures."""

import math

import numpy as np
import torch

from densegrasp_train.bop import BopDataset
from densegrasp_train.evaluate import evaluate_pipeline, evaluate_results, write_results_csv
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

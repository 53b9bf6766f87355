"""A model folder evaluated from the folder alone: the figures of the checkpoints it was
exported from, and --update-manifest replacing the manifest's metrics and nothing else."""

import json
import shlex
import shutil
from datetime import datetime

import pytest
import torch
import yaml
from conftest import TINY

from densegrasp_train.cli import main, strict_json
from densegrasp_train.config import load_config
from densegrasp_train.errors import DataError
from densegrasp_train.evaluate import manifest_metrics
from densegrasp_train.export import export_model
from densegrasp_train.inference import load_pipeline
from densegrasp_train.model_eval import load_model_pipeline, remeasure_manifest
from densegrasp_train.train import train

STAGES = ("per_pixel", "iteration_1", "iteration_2")


@pytest.fixture(scope="module")
def exported(tiny_dataset, tmp_path_factory):
    """A tiny model trained (refiner included) and exported without metrics, and its
    checkpoints."""
    tmp = tmp_path_factory.mktemp("model_eval")
    torch.set_num_threads(1)
    cfg = load_config(
        "compact",
        overrides=TINY
        + [f"data.root={tiny_dataset}", f"data.cache_dir={tmp / 'cache'}"]
        + ["train.epochs=2", "train.refine_threshold=10.0", "train.seg_epochs=1"],
    )
    pose = train(cfg, tmp / "run")
    seg = train(cfg, tmp / "run", stage_name="segmentation")
    export_model(pose, seg, tmp / "model")
    return tmp / "model", pose, seg


def test_a_model_folder_scores_as_the_checkpoints_it_was_exported_from(exported):
    folder, pose, seg = exported
    from_folder, dataset = load_model_pipeline(folder)
    from_checkpoints, _ = load_pipeline(pose, seg)
    assert from_folder.refine_iterations == from_checkpoints.refine_iterations == 2
    got = manifest_metrics(from_folder, dataset, "test", None)
    want = manifest_metrics(from_checkpoints, dataset, "test", None)
    assert want["gt"]["iteration_2"]["pooled"]["adds_auc"] > 0  # not all missed
    for masks in ("gt", "net"):
        # estimator and refiner are read back exactly; the segmentation network's batch norms
        # come back fused (the same outputs to float rounding)
        tolerance = 1e-9 if masks == "gt" else 1e-3
        for stage in STAGES:
            assert got[masks][stage].keys() == want[masks][stage].keys()
            for group, figures in want[masks][stage].items():
                for key, value in figures.items():
                    assert got[masks][stage][group][key] == pytest.approx(value, abs=tolerance), (
                        masks,
                        stage,
                        group,
                        key,
                    )


def test_update_manifest_replaces_only_the_metrics(exported, tiny_dataset, tmp_path, capsys):
    folder = shutil.copytree(exported[0], tmp_path / "model")
    manifest_path = folder / "manifest.yaml"
    before = yaml.safe_load(manifest_path.read_text())
    entries = {p.name for p in folder.iterdir()}
    assert before["metrics"] == {}  # exported without --eval-frames
    argv = ["eval", "--model", str(folder), "--split", "test", "--limit", "3", "--update-manifest"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    after = yaml.safe_load(manifest_path.read_text())
    assert {p.name for p in folder.iterdir()} == entries  # no temporary file left
    metrics = after.pop("metrics")
    assert list(metrics) == ["gt", "net"] and printed == strict_json(metrics)
    for masks, result in metrics.items():
        assert result["masks"] == masks and result["split"] == "test" and result["frames"] == 3
        assert result["min_visib_fract"] == 0.1 and list(result)[-3:] == list(STAGES)
    record = after["provenance"].pop("metrics_measured")
    assert record["command"] == shlex.join(["densegrasp-train", *argv])
    assert record["data"] == str(tiny_dataset) and record["commit"]
    datetime.strptime(record["date"], "%Y-%m-%dT%H:%M:%SZ")
    del before["metrics"]
    assert after == before and list(after) == list(before)
    assert list(after["provenance"]) == list(before["provenance"])
    # measured again: the record replaced, not added to; the metrics the same
    remeasure_manifest(folder, None, "test", 3, "again")
    again = yaml.safe_load(manifest_path.read_text())
    assert again["provenance"]["metrics_measured"]["command"] == "again"
    assert list(again["provenance"]) == [*before["provenance"], "metrics_measured"]
    assert again["metrics"] == metrics


def test_update_manifest_refuses_what_export_does_not_measure(exported, capsys):
    folder = str(exported[0])
    text = (exported[0] / "manifest.yaml").read_text()
    for extra in (["--masks", "net"], ["--best-point"], ["--min-visib-fract", "0"]):
        assert main(["eval", "--model", folder, "--update-manifest", *extra]) == 2
        assert extra[0] in capsys.readouterr().err
    assert main(["eval", "--checkpoint", str(exported[1]), "--update-manifest"]) == 2
    assert main(["eval", "--model", folder, "--checkpoint", str(exported[1])]) == 2
    assert main(["eval", "--model", folder, "--results", "r.csv", "--data", folder]) == 2
    assert main(["eval", "--results", "r.csv", "--data", folder, "--update-manifest"]) == 2
    assert (exported[0] / "manifest.yaml").read_text() == text


def test_bad_input_is_a_data_error_naming_the_file(exported, tiny_dataset, tmp_path):
    folder = exported[0]
    text = (folder / "manifest.yaml").read_text()
    for call in (
        lambda: load_model_pipeline(tmp_path),
        lambda: remeasure_manifest(tmp_path, None, "test", 1, "eval"),
    ):
        with pytest.raises(DataError, match=rf"{tmp_path / 'manifest.yaml'}: file: not found"):
            call()
    with pytest.raises(DataError, match=rf"{tmp_path / 'nowhere'}: dataset"):
        load_model_pipeline(folder, str(tmp_path / "nowhere"))
    other = shutil.copytree(tiny_dataset, tmp_path / "other")
    info_path = other / "models" / "models_info.json"
    info = json.loads(info_path.read_text())
    info["1"]["diameter"] *= 1.5  # another object under the same id
    info_path.write_text(json.dumps(info))
    with pytest.raises(DataError, match=rf"{info_path}: 1.diameter"):
        remeasure_manifest(folder, str(other), "test", 1, "eval")
    del info["3"]
    info_path.write_text(json.dumps(info))
    with pytest.raises(
        DataError, match=rf"{other / 'models'}: objects: \[1, 2\] differ from \[1, 2, 3\]"
    ):
        load_model_pipeline(folder, str(other))
    with pytest.raises(DataError, match=rf"{tiny_dataset / 'val'}: split"):
        remeasure_manifest(folder, None, "val", 1, "eval")
    assert (folder / "manifest.yaml").read_text() == text

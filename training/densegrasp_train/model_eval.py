"""`densegrasp-train eval --model`: the figures of a model folder, from the folder alone (its
ONNX weights read back as `import-model` reads them), on any BOP split. With
`--update-manifest` they replace the manifest's `metrics`, measured as `export --eval-frames`
measures them, and `provenance.metrics_measured` records how (command, date, data, commit);
every other field stays as it was."""

from __future__ import annotations

from datetime import datetime, timezone
from pathlib import Path

import torch

from .bop import BopDataset, open_dataset
from .config import config_from_dict
from .errors import DataError
from .evaluate import manifest_metrics
from .inference import Pipeline
from .model_import import import_model, read_manifest
from .runlog import git_commit, write_yaml

DIAMETER_TOLERANCE = 1e-3  # relative; the manifest holds diameters rounded to 1 µm


def check_objects(dataset: BopDataset, manifest: dict, manifest_path: Path) -> None:
    """The dataset must hold the model's objects, in its order, with its diameters and
    symmetries (the metrics depend on both)."""
    want = manifest["objects"]
    ids = [o.obj_id for o in dataset.objects]
    if ids != [o["id"] for o in want]:
        raise DataError(
            dataset.root / "models",
            "objects",
            f"{ids} differ from {[o['id'] for o in want]} of {manifest_path}",
        )
    info = dataset.info_path
    for obj, entry in zip(dataset.objects, want, strict=True):
        if abs(obj.diameter - entry["diameter"]) > DIAMETER_TOLERANCE * entry["diameter"]:
            raise DataError(
                info,
                f"{obj.obj_id}.diameter",
                f"{obj.diameter * 1000:.3f} mm, {manifest_path} has "
                f"{entry['diameter'] * 1000:.3f} mm: another object",
            )
        if obj.symmetric != entry["symmetric"]:
            raise DataError(
                info,
                f"{obj.obj_id}.symmetries",
                f"symmetric {obj.symmetric}, {manifest_path} has {entry['symmetric']}",
            )


def load_model_pipeline(
    folder: Path,
    data_root: str | None = None,
    split: str | None = None,
    manifest: dict | None = None,
) -> tuple[Pipeline, BopDataset]:
    """(pipeline holding the folder's weights, the dataset to score on). The dataset is
    `data_root`, or the one the folder's config names; it (and `split`, if given) is checked
    before the import's minute. `manifest`: the folder's, when the caller has read it already.
    Torch runs on the config's threads."""
    path = folder / "manifest.yaml"
    manifest = manifest if manifest is not None else read_manifest(folder)
    cfg = config_from_dict(manifest["provenance"]["config"])
    torch.set_num_threads(cfg.threads)
    root = data_root or cfg.data.root
    if not root:
        raise DataError(path, "provenance.config.data.root", "missing: give --data")
    iterations = manifest.get("refine_iterations")
    if not isinstance(iterations, int) or iterations < 0:
        raise DataError(path, "refine_iterations", f"{iterations!r} is not a count")
    cfg.data.root = root
    dataset = open_dataset(cfg.data)
    check_objects(dataset, manifest, path)
    if split is not None:
        dataset.frames(split)
    cfg, _, model, segmentation, _ = import_model(folder)
    cfg.data.root = root
    return Pipeline(cfg, dataset.objects, model, segmentation, iterations), dataset


def measurement_record(command: str, data_root) -> dict:
    return {
        "command": command,
        "date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "data": str(data_root),
        "commit": git_commit(),
    }


def remeasure_manifest(
    folder: Path,
    data_root: str | None,
    split: str | None,
    frames: int | None,
    command: str,
) -> dict:
    """Measures the folder's metrics (both masks, as export does; `split` default: the test
    split of the folder's config) and writes them into its manifest.yaml, atomically. Returns
    the metrics."""
    manifest = read_manifest(folder)
    path = folder / "manifest.yaml"
    text = path.read_text()
    split = split or config_from_dict(manifest["provenance"]["config"]).data.test_split
    pipeline, dataset = load_model_pipeline(folder, data_root, split, manifest)
    metrics = manifest_metrics(pipeline, dataset, split, frames)
    if path.read_text() != text:
        raise DataError(path, "file", "changed while its metrics were measured: measure again")
    manifest["metrics"] = metrics
    manifest["provenance"]["metrics_measured"] = measurement_record(command, pipeline.cfg.data.root)
    write_yaml(path, manifest)
    return metrics

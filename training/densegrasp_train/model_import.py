"""`densegrasp-train import-model`: a model folder (docs/model-contract.md) back into pose and
segmentation checkpoints, so training can go on from a shipped model (`--init-from`) when the
runs that made it are gone — the folder is what a project keeps.

The exporter folds constants: a 1-d convolution's weight arrives reshaped under an op's name,
a batch norm fused into the convolution before it. Which initializer holds which parameter is
learnt from a probe: the same architecture with distinct random values, exported by the same
exporter, whose initializers are then found among its own parameters. The weights read back
must reproduce the file's outputs (parity, ≤ 1e-4), or the import fails."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import onnx
import torch
import yaml
from onnx import numpy_helper
from torch import nn

from .config import Config, config_from_dict
from .errors import DataError
from .export import ONNX_IO, ParityError, check_parity, export_onnx, parity_inputs
from .networks import DenseFusion, Segmentation
from .train import run_record, save_weights

PROBE_SEED = 0


def read_graph(path: Path) -> tuple[dict[str, np.ndarray], dict[tuple[str, int], str]]:
    """(initializer name → value, (node, input slot) → initializer name at that input)."""
    if not path.is_file():
        raise DataError(path, "file", "not found")
    try:
        graph = onnx.load(str(path)).graph
    except Exception as e:  # onnx raises its own decode errors
        raise DataError(path, "graph", f"not an ONNX model: {e}") from None
    values = {init.name: numpy_helper.to_array(init) for init in graph.initializer}
    uses = {
        (node.name or str(k), slot): name
        for k, node in enumerate(graph.node)
        for slot, name in enumerate(node.input)
        if name in values
    }
    return values, uses


def identity_batch_norms(module: nn.Module) -> None:
    """Every batch norm to y = x + bias: what a norm fused into its convolution leaves."""
    for bn in module.modules():
        if isinstance(bn, nn.BatchNorm2d):
            bn.weight.data.fill_(1.0)
            bn.running_mean.zero_()
            bn.running_var.fill_(1.0 - bn.eps)


def probe_mapping(module: nn.Module, inputs: tuple, name: str, batched: bool) -> dict:
    """(node, input slot) → (state-dict key, transposed) for this architecture and exporter.
    By node, not by initializer name: the exporter merges initializers of equal value (a
    refiner's zero-initialised layers) under one name."""
    g = torch.Generator().manual_seed(PROBE_SEED)
    with torch.no_grad():
        for value in module.state_dict().values():
            if value.is_floating_point():
                value.copy_(torch.randn(value.shape, generator=g))
    identity_batch_norms(module)
    params = {k: v.numpy().ravel() for k, v in module.state_dict().items() if v.is_floating_point()}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.onnx"
        export_onnx(module.eval(), inputs, path, *ONNX_IO[name], batched)
        values, uses = read_graph(path)
    mapping = {}
    for use, init_name in uses.items():
        value = values[init_name]
        candidates = [value.ravel()] + ([value.T.ravel()] if value.ndim == 2 else [])
        for key, param in params.items():
            hit = [
                k
                for k, c in enumerate(candidates)
                if c.size == param.size and np.allclose(c, param, rtol=1e-5, atol=1e-6)
            ]
            if hit:
                mapping[use] = (key, hit[0] == 1)
                break
    return mapping


def load_onnx_weights(module: nn.Module, path: Path, name: str, inputs: tuple, checks: tuple):
    """Fills `module` with the weights of ONNX file `path` (written by export for `name`)."""
    batched = name != "segmentation"
    mapping = probe_mapping(module, inputs, name, batched)
    values, uses = read_graph(path)
    state = module.state_dict()
    covered = {key for key, _ in mapping.values()}
    fused = {k.rsplit(".", 1)[0] for k in covered if k.endswith(".bias")}
    for key, value in state.items():
        owner = key.rsplit(".", 1)[0]
        norm_statistic = isinstance(module.get_submodule(owner), nn.BatchNorm2d) and owner in fused
        if key not in covered and value.is_floating_point() and not norm_statistic:
            raise DataError(path, key, "no initializer holds this parameter")
    identity_batch_norms(module)
    with torch.no_grad():
        for (node, slot), (key, transposed) in mapping.items():
            if (node, slot) not in uses:
                raise DataError(
                    path,
                    f"{node} input {slot}",
                    "no initializer: another exporter, or a layer of constant value (an untrained"
                    " refiner's zeros) folded into other operations",
                )
            value = values[uses[node, slot]]
            value = value.T if transposed else value
            state[key].copy_(torch.tensor(value).view(state[key].shape))
    try:
        check_parity(module.eval(), path, checks if batched else inputs, ONNX_IO[name][0])
    except ParityError as e:
        raise DataError(path, "weights", f"read back, they differ from the file: {e}") from None


def read_manifest(folder: Path) -> dict:
    path = folder / "manifest.yaml"
    if not path.is_file():
        raise DataError(path, "file", "not found: not a model folder")
    manifest = yaml.safe_load(path.read_text())
    for key in ("objects", "provenance", "estimator", "segmentation"):
        if key not in (manifest or {}):
            raise DataError(path, key, "missing")
    if "config" not in manifest["provenance"]:
        raise DataError(path, "provenance.config", "missing: the trainer's config is needed")
    return manifest


def import_model(folder: Path) -> tuple[Config, list[int], DenseFusion, Segmentation, dict]:
    """→ (config, object ids, pose model, segmentation, manifest) holding the folder's weights."""
    manifest = read_manifest(folder)
    cfg = config_from_dict(manifest["provenance"]["config"])
    seg = manifest["segmentation"]
    cfg.model.segmentation.input_height = seg["input_height"]
    cfg.model.segmentation.input_width = seg["input_width"]
    ids = [o["id"] for o in manifest["objects"]]
    model = DenseFusion(cfg.model, len(ids))
    segmentation = Segmentation(cfg.model.segmentation, len(ids))
    # the export's inputs: traced with batch 2, parity on others with batch 3
    traced = dict(zip(ONNX_IO, parity_inputs(cfg, len(ids), batch=2), strict=True))
    checks = dict(zip(ONNX_IO, parity_inputs(cfg, len(ids), batch=3, seed=1), strict=True))
    parts = {"estimator": model.estimator, "segmentation": segmentation}
    if model.refiner is not None:
        if not manifest.get("refiner"):
            raise DataError(folder / "manifest.yaml", "refiner", "missing for an iterative model")
        parts["refiner"] = model.refiner
    for name, module in parts.items():
        file = folder / manifest[name]["file"]
        load_onnx_weights(module, file, name, traced[name], checks[name])
    return cfg, ids, model, segmentation, manifest


def write_imported(folder: Path, out_dir: Path) -> tuple[Path, Path]:
    """pose.pt and segmentation.pt in `out_dir`; the pose checkpoint's lineage is the folder's
    (its runs, then the one it was exported from)."""
    cfg, ids, model, segmentation, manifest = import_model(folder)
    prov = manifest["provenance"]
    lineage = [
        *prov.get("lineage", []),
        run_record(
            f"{folder} (model folder)",
            prov.get("steps", 0),
            prov.get("wall_time_s", 0.0),
            prov.get("commit"),
        ),
    ]
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = out_dir / "pose.pt", out_dir / "segmentation.pt"
    save_weights(paths[0], cfg, "pose", model.state_dict(), ids, lineage)
    save_weights(paths[1], cfg, "segmentation", segmentation.state_dict(), ids)
    return paths

"""`densegrasp-train export`: the model folder of docs/model-contract.md — three ONNX files,
manifest.yaml, points/, golden/ — checked for onnxruntime/torch parity (≤ 1e-4)."""

from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path

import numpy as np
import onnxruntime as ort
import torch
import yaml
from PIL import Image

from .bop import BopDataset, open_dataset
from .dataset import IMAGE_MEAN, IMAGE_STD
from .errors import DataError
from .inference import Pipeline, load_pipeline
from .runlog import git_commit, write_yaml

PARITY_TOLERANCE = 1e-4
FORMAT_VERSION = 1
# what export_model writes into the model folder; an --include may not take one of these names
MODEL_FOLDER_ENTRIES = frozenset(
    {"manifest.yaml", "estimator.onnx", "refiner.onnx", "segmentation.onnx", "points", "golden"}
)


# each ONNX file's input and output names (docs/model-contract.md), in parity_inputs' order
ONNX_IO = {
    "estimator": (
        ["rgb_crop", "points", "choose", "obj_index"],
        ["rotation", "translation", "confidence", "embedding"],
    ),
    "refiner": (["points", "embedding", "obj_index"], ["rotation", "translation"]),
    "segmentation": (["rgb"], ["logits"]),
}


class ParityError(RuntimeError):
    pass


def export_onnx(module, inputs: tuple, path: Path, input_names, output_names, batched: bool):
    """torch.export-based ONNX export; only the batch axis is dynamic."""
    batch = torch.export.Dim("B", min=1, max=256)
    shapes = tuple({0: batch} for _ in inputs) if batched else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        program = torch.onnx.export(
            module,
            inputs,
            input_names=input_names,
            output_names=output_names,
            dynamic_shapes=shapes,
            dynamo=True,
            verbose=False,
        )
    program.save(str(path))


def check_parity(module, path: Path, inputs: tuple, input_names) -> float:
    """Max |onnxruntime − torch| over all outputs; ParityError above the tolerance."""
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    got = session.run(None, {n: x.numpy() for n, x in zip(input_names, inputs, strict=True)})
    with torch.no_grad():
        want = module(*inputs)
    want = want if isinstance(want, tuple) else (want,)
    diff = max(float(np.abs(g - w.numpy()).max()) for g, w in zip(got, want, strict=True))
    if diff > PARITY_TOLERANCE:
        raise ParityError(f"{path.name}: onnxruntime differs from torch by {diff:.3g}")
    return diff


def parity_inputs(cfg, num_objects: int, batch: int, seed: int = 0):
    """Fixed, plausible inputs: crops of normalised noise, points 0.5 m ahead."""
    g = torch.Generator().manual_seed(seed)
    s, n, e = cfg.data.crop_size, cfg.data.num_points, cfg.model.embedding.dim
    crop = torch.randn(batch, 3, s, s, generator=g)
    points = torch.randn(batch, n, 3, generator=g) * 0.03 + torch.tensor([0.0, 0.0, 0.5])
    choose = torch.randint(0, s * s, (batch, n), generator=g)
    obj = torch.arange(batch) % num_objects
    local = torch.randn(batch, n, 3, generator=g) * 0.03
    emb = torch.log_softmax(torch.randn(batch, e, n, generator=g), 1)
    seg = cfg.model.segmentation
    rgb = torch.randn(1, 3, seg.input_height, seg.input_width, generator=g)
    return (crop, points, choose, obj), (local, emb, obj), (rgb,)  # the order of ONNX_IO


def write_golden(pipeline: Pipeline, dataset: BopDataset, split: str, out: Path) -> dict:
    """The first frame of `split` with an object found: images, and the pipeline's outputs."""
    for frame in dataset.frames(split):
        rgb, depth = frame.load_rgb(), frame.load_depth()
        depth_mm = np.round(depth * 1000.0).astype(np.uint16)
        depth = (depth_mm.astype(np.float64) * 1e-3).astype(np.float32)  # as Rust reads it
        masks = {}
        for inst in frame.instances:  # one mask per object id (the first instance)
            masks.setdefault(inst.obj_id, (inst.obj_id, frame.load_mask(inst.gt_index)))
        results = pipeline.estimate(rgb, depth, masks, frame.camera)
        if results:
            break
    else:
        raise DataError(dataset.root / split, "golden", "no frame with a visible object")
    out.mkdir(parents=True)
    Image.fromarray(rgb).save(out / "rgb.png")
    Image.fromarray(depth_mm).save(out / "depth.png")
    objects = []
    for obj_id, (_, mask) in masks.items():
        name = f"mask_{obj_id:06d}.png"
        Image.fromarray(mask.astype(np.uint8) * 255).save(out / name)
        entry = {"obj_id": obj_id, "mask": name}
        res = results.get(obj_id)
        if res is not None:
            q, t, c = res.per_pixel
            entry.update(
                {
                    "choose": res.prepared.choose.tolist(),
                    "points": res.prepared.points.astype(np.float32).tolist(),
                    "per_pixel": {
                        "rotation_wxyz": q.tolist(),
                        "translation": t.tolist(),
                        "confidence": c,
                    },
                    "iterations": [
                        {"rotation_wxyz": q.tolist(), "translation": t.tolist()}
                        for q, t in res.iterations
                    ],
                }
            )
        objects.append(entry)
    golden = {
        "scene_id": frame.scene_id,
        "im_id": frame.im_id,
        "camera": {k: frame.camera[k] for k in ("width", "height", "fx", "fy", "cx", "cy")},
        "objects": objects,
    }
    if pipeline.segmentation is not None:
        Image.fromarray(pipeline.segment(rgb)).save(out / "labels.png")
        golden["segmentation"] = {"labels_png": "labels.png"}
    (out / "golden.json").write_text(json.dumps(golden))
    return golden


def check_includes(extra_files: list[Path]) -> None:
    """Files to copy into the model folder must exist and may not replace one of its own."""
    for extra in extra_files:
        if not Path(extra).is_file():
            raise DataError(extra, "include", "not a file")
        if Path(extra).name in MODEL_FOLDER_ENTRIES:
            raise DataError(extra, "include", f"{Path(extra).name} is a file of the model folder")


def synthesis_sources(root: Path, licence: str | None) -> dict:
    """The object and distractor meshes a `densegrasp synth` dataset was rendered from, whether
    it was randomized, and the meshes' licence."""
    out: dict = {}
    config = root / "synth_config.yaml"
    if config.is_file():
        synth = yaml.safe_load(config.read_text()) or {}
        out["source_meshes"] = {
            "objects": synth.get("objects"),
            "distractors": synth.get("distractors", "builtin"),
            "randomized": synth.get("randomization") is not None,
        }
    if licence:
        out["meshes_licence"] = licence
    return out


def export_model(
    pose_checkpoint: Path,
    seg_checkpoint: Path | None,
    out_dir: Path,
    data_root: str | None = None,
    golden_split: str | None = None,
    metrics: dict | None = None,
    extra_files: list[Path] = (),
    meshes_licence: str | None = None,
) -> dict:
    """Writes the folder to OUT.tmp and renames it over OUT once complete and checked. The
    provenance names the meshes the data was rendered from (the dataset's `synth_config.yaml`,
    when it has one) and `meshes_licence`."""
    check_includes(extra_files)
    pipeline, state = load_pipeline(pose_checkpoint, seg_checkpoint, data_root)
    if pipeline.segmentation is None:
        raise DataError(pose_checkpoint, "segmentation", "export needs --seg-checkpoint")
    cfg, objects = pipeline.cfg, pipeline.objects
    dataset = open_dataset(cfg.data)
    tmp = out_dir.with_name(out_dir.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    est_in, ref_in, seg_in = parity_inputs(cfg, len(objects), batch=2)
    modules = {
        "estimator": (pipeline.model.estimator, est_in, True),
        "segmentation": (pipeline.segmentation, seg_in, False),
    }
    if pipeline.model.refiner is not None:
        modules["refiner"] = (pipeline.model.refiner, ref_in, True)
    # parity on other inputs than the traced ones, with another batch size
    checks = dict(zip(ONNX_IO, parity_inputs(cfg, len(objects), batch=3, seed=1), strict=True))
    parity = {}
    for name, (module, inputs, batched) in modules.items():
        path = tmp / f"{name}.onnx"
        export_onnx(module.eval(), inputs, path, *ONNX_IO[name], batched)
        parity[name] = check_parity(
            module, path, checks[name] if batched else inputs, ONNX_IO[name][0]
        )
    (tmp / "points").mkdir()
    object_entries = []
    for obj in objects:
        rel = f"points/obj_{obj.obj_id:06d}.xyz"
        # Nine significant digits round-trip float32: the runtime and the trainer then
        # evaluate on the same points.
        np.savetxt(tmp / rel, obj.points, fmt="%.9g")
        object_entries.append(
            {
                "id": obj.obj_id,
                "name": obj.name,
                "symmetric": obj.symmetric,
                "diameter": round(obj.diameter, 6),
                "points": rel,
            }
        )
    write_golden(pipeline, dataset, golden_split or cfg.data.test_split, tmp / "golden")
    position, lineage = state["position"], state.get("lineage", [])
    manifest = {
        "format_version": FORMAT_VERSION,
        "objects": object_entries,
        "num_points": cfg.data.num_points,
        "crop_size": cfg.data.crop_size,
        "crop_margin": cfg.data.crop_margin,
        "embedding_dim": cfg.model.embedding.dim,
        "image_normalisation": {"mean": list(IMAGE_MEAN), "std": list(IMAGE_STD)},
        "segmentation": {
            "file": "segmentation.onnx",
            "input_height": cfg.model.segmentation.input_height,
            "input_width": cfg.model.segmentation.input_width,
        },
        "estimator": {"file": "estimator.onnx"},
        "refiner": {"file": "refiner.onnx"} if "refiner" in modules else None,
        "refine_iterations": pipeline.refine_iterations,
        "provenance": {
            "data": str(cfg.data.root),
            **synthesis_sources(Path(str(cfg.data.root)), meshes_licence),
            "config": cfg.to_dict(),
            "preset": cfg.preset,
            "variant": cfg.model.variant,
            "seed": cfg.seed,
            "commit": state.get("commit", "unknown"),
            "export_commit": git_commit(),
            "steps": position["step"],
            "wall_time_s": round(position["wall_time_s"], 1),
            # the runs before this checkpoint's, as --init-from chained them
            "lineage": lineage,
            "steps_in_all": position["step"] + sum(run["steps"] for run in lineage),
            "wall_time_s_in_all": round(
                position["wall_time_s"] + sum(run["wall_time_s"] for run in lineage), 1
            ),
            "parity_max_abs": parity,
        },
        "metrics": metrics or {},
    }
    write_yaml(tmp / "manifest.yaml", manifest)
    for extra in extra_files:
        shutil.copy(extra, tmp / Path(extra).name)
    if out_dir.exists():
        shutil.rmtree(out_dir)
    tmp.rename(out_dir)
    return manifest

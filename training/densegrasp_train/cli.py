"""`densegrasp-train {train,eval,export,import-reference,import-model}`."""

from __future__ import annotations

import argparse
import json
import logging
import math
import shlex
import sys
from pathlib import Path

from .bop import MIN_VISIB_FRACT
from .config import load_config
from .errors import ConfigError, DataError


def add_config_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", default="compact", help="paper | compact (default compact)")
    p.add_argument("--config", type=Path, help="YAML file over the preset")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config field, e.g. --set train.lr=3e-4 (repeatable)",
    )
    p.add_argument("--data", help="BOP dataset root (data.root)")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="densegrasp-train", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)

    t = sub.add_parser("train", help="train the pose networks or the segmentation network")
    add_config_args(t)
    t.add_argument("--run-dir", type=Path, required=True, help="checkpoints, config, curves")
    t.add_argument("--stage", choices=["pose", "segmentation"], default="pose")
    t.add_argument("--resume", type=Path, help="checkpoint to continue from (its config wins)")
    t.add_argument(
        "--init-from",
        type=Path,
        help="start a fresh run from this checkpoint's weights (fine-tuning, a new schedule)",
    )
    t.add_argument(
        "--init-objects-in-order",
        action="store_true",
        help="with --init-from: the checkpoint's k-th object becomes the dataset's k-th "
        "(a warm start for other objects or ids)",
    )
    t.add_argument("--time-budget", type=float, help="seconds; stop cleanly and save")
    t.add_argument("--max-steps", type=int, help="stop after this many steps in total")
    t.add_argument(
        "--start-refiner",
        action="store_true",
        help="train the refiner from now on (estimator frozen) without waiting for the threshold",
    )
    t.add_argument(
        "--reset-refiner",
        action="store_true",
        help="with --init-from: a new refiner instead of the checkpoint's (estimator trained on)",
    )

    e = sub.add_parser(
        "eval", help="ADD / ADD-S / AUC of a checkpoint, of a model folder or of a results CSV"
    )
    e.add_argument("--checkpoint", type=Path, help="pose checkpoint (pose_*.pt)")
    e.add_argument("--seg-checkpoint", type=Path, help="segmentation checkpoint (--masks net)")
    e.add_argument("--model", type=Path, help="model folder (manifest.yaml) instead of checkpoints")
    e.add_argument(
        "--update-manifest",
        action="store_true",
        help="with --model: measure with both masks as export does and replace the manifest's "
        "metrics (nothing else)",
    )
    e.add_argument("--results", type=Path, help="BOP results CSV to score instead")
    e.add_argument("--data", help="BOP dataset root (default: the checkpoint's or model's)")
    e.add_argument("--split", default="test")
    e.add_argument("--masks", choices=["gt", "net"], help="default gt")
    e.add_argument("--limit", type=int, help="first N frames only")
    e.add_argument("--write-results", type=Path, help="also write the poses as a BOP CSV")
    e.add_argument("--output", type=Path, help="write the metrics JSON here too")
    e.add_argument(
        "--best-point",
        action="store_true",
        help="also score each instance's per-point pose closest to the truth (the bound a "
        "perfect confidence would reach)",
    )
    e.add_argument(
        "--min-visib-fract",
        type=float,
        default=MIN_VISIB_FRACT,
        help="score only instances at least this visible (scene_gt_info visib_fract; BOP's "
        f"visib_gt_min, default {MIN_VISIB_FRACT}); 0 scores every annotated instance",
    )

    x = sub.add_parser("export", help="ONNX model folder with manifest and golden file")
    x.add_argument("--checkpoint", type=Path, required=True)
    x.add_argument("--seg-checkpoint", type=Path, required=True)
    x.add_argument("--out", type=Path, required=True)
    x.add_argument("--data", help="dataset for objects and the golden frame")
    x.add_argument("--golden-split", help="default: the test split")
    x.add_argument(
        "--eval-frames",
        type=int,
        default=0,
        help="evaluate on this many held-out frames into the manifest's metrics",
    )
    x.add_argument(
        "--include",
        type=Path,
        action="append",
        default=[],
        help="extra file to copy into the folder (learning curves)",
    )
    x.add_argument(
        "--meshes-licence",
        help="licence of the meshes the data was rendered from, for the manifest's provenance",
    )

    i = sub.add_parser("import-reference", help="reference DenseFusion .pth → checkpoint")
    i.add_argument("--pose", type=Path, required=True, help="pose_model_*.pth")
    i.add_argument("--refine", type=Path, help="pose_refine_model_*.pth")
    i.add_argument("--data", required=True, help="BOP dataset with the same objects, in order")
    i.add_argument("--num-points", type=int, help="1000 for YCB-Video, 500 for LineMOD")
    i.add_argument("--out", type=Path, required=True)
    m = sub.add_parser(
        "import-model", help="model folder → pose.pt and segmentation.pt (to train on from)"
    )
    m.add_argument("--model", type=Path, required=True, help="model folder (manifest.yaml)")
    m.add_argument("--out", type=Path, required=True, help="folder for the two checkpoints")
    return ap


def cmd_train(args) -> None:
    from .train import train

    overrides = list(args.overrides) + ([f"data.root={args.data}"] if args.data else [])
    cfg = load_config(args.preset, args.config, overrides)
    if cfg.data.root is None and not args.resume:
        raise ConfigError("data.root", "give --data")
    path = train(
        cfg,
        args.run_dir,
        args.stage,
        args.resume,
        args.time_budget,
        args.max_steps,
        args.start_refiner,
        args.init_from,
        args.reset_refiner,
        args.init_objects_in_order,
    )
    print(path)


def cmd_eval(args) -> dict:
    from .bop import BopDataset, open_dataset
    from .evaluate import evaluate_pipeline, evaluate_results

    if args.model:
        return cmd_eval_model(args)
    if args.update_manifest:
        raise ConfigError("--update-manifest", "needs --model")
    if args.results:
        if not args.data:
            raise ConfigError("--data", "scoring a results CSV needs the dataset")
        return evaluate_results(
            args.results, BopDataset(args.data), args.split, args.min_visib_fract
        )
    if not args.checkpoint:
        raise ConfigError("--checkpoint", "give a checkpoint, --model or --results")
    from .inference import load_pipeline

    pipeline, _ = load_pipeline(args.checkpoint, args.seg_checkpoint, args.data)
    dataset = open_dataset(pipeline.cfg.data)
    return evaluate_pipeline(
        pipeline,
        dataset,
        args.split,
        args.masks or "gt",
        args.limit,
        args.write_results,
        args.best_point,
        args.min_visib_fract,
    )


def cmd_eval_model(args) -> dict:
    """`eval --model`: the folder's figures; with --update-manifest, written into it."""
    from .evaluate import evaluate_pipeline
    from .model_eval import load_model_pipeline, remeasure_manifest

    for flag, given in (
        ("--checkpoint", args.checkpoint),
        ("--seg-checkpoint", args.seg_checkpoint),
        ("--results", args.results),
    ):
        if given:
            raise ConfigError(flag, "give either --model or checkpoints / a results CSV")
    if args.update_manifest:
        # the manifest's metrics are what export measures: both masks, BOP's targets
        for flag, given in (
            ("--masks", args.masks),
            ("--best-point", args.best_point),
            ("--write-results", args.write_results),
            ("--min-visib-fract", args.min_visib_fract != MIN_VISIB_FRACT),
        ):
            if given:
                raise ConfigError(flag, "--update-manifest measures as export does, without it")
        return remeasure_manifest(args.model, args.data, args.split, args.limit, args.command_line)
    pipeline, dataset = load_model_pipeline(args.model, args.data, args.split)
    return evaluate_pipeline(
        pipeline,
        dataset,
        args.split,
        args.masks or "gt",
        args.limit,
        args.write_results,
        args.best_point,
        args.min_visib_fract,
    )


def cmd_export(args) -> None:
    from .bop import open_dataset
    from .evaluate import manifest_metrics
    from .export import check_includes, export_model
    from .inference import load_pipeline

    check_includes(args.include)  # before the evaluation's minutes, not after
    metrics = None
    if args.eval_frames:
        pipeline, _ = load_pipeline(args.checkpoint, args.seg_checkpoint, args.data)
        dataset = open_dataset(pipeline.cfg.data)
        split = args.golden_split or pipeline.cfg.data.test_split
        metrics = manifest_metrics(pipeline, dataset, split, args.eval_frames)
    manifest = export_model(
        args.checkpoint,
        args.seg_checkpoint,
        args.out,
        args.data,
        args.golden_split,
        metrics,
        args.include,
        args.meshes_licence,
    )
    print(json.dumps(manifest["provenance"]["parity_max_abs"]))


def cmd_import(args) -> None:
    from .bop import BopDataset
    from .importer import import_reference
    from .train import save_weights

    cfg, model = import_reference(args.pose, args.refine, args.num_points)
    cfg.data.root = args.data
    objects = BopDataset(args.data).objects
    if len(objects) != model.estimator.num_objects:
        raise DataError(
            args.data,
            "models",
            f"{len(objects)} objects, the checkpoint has {model.estimator.num_objects}",
        )
    save_weights(args.out, cfg, "pose", model.state_dict(), [o.obj_id for o in objects])
    print(args.out)


def cmd_import_model(args) -> None:
    from .model_import import write_imported

    for path in write_imported(args.model, args.out):
        print(path)


def strict_json(value):
    """JSON has no infinities or NaN (a median over missed instances is +inf): they become null,
    so any JSON reader takes the file."""
    if isinstance(value, dict):
        return {k: strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def main(argv: list[str] | None = None) -> int:
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(levelname)s %(message)s")
    logging.getLogger("densegrasp_train").setLevel(logging.INFO)
    args = parser().parse_args(argv)
    args.command_line = shlex.join(["densegrasp-train", *(sys.argv[1:] if argv is None else argv)])
    try:
        if args.command == "train":
            cmd_train(args)
        elif args.command == "eval":
            result = cmd_eval(args)
            text = json.dumps(strict_json(result), indent=1, allow_nan=False)
            if args.output:
                args.output.write_text(text)
            print(text)
        elif args.command == "export":
            cmd_export(args)
        elif args.command == "import-reference":
            cmd_import(args)
        else:
            cmd_import_model(args)
    except (DataError, ConfigError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

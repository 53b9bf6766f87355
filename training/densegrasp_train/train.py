"""Training: a generic resumable loop (epochs of seeded batches, held-out evaluation each
epoch, checkpoints, time budget, curves) and its two stages: pose (estimator, then the
refiner once the schedule says so) and segmentation."""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.distributed as dist
from torch import nn
from tqdm import tqdm

from .bop import open_dataset
from .cache import build_cache, load_cache
from .config import Config, config_from_dict
from .dataset import PoseDataset, SegmentationDataset
from .errors import ConfigError
from .geometry import compose, inverse_transform_points, quaternion_to_matrix
from .losses import estimator_loss, pose_distance, segmentation_loss
from .metrics import auc, share_below
from .networks import DenseFusion, Segmentation
from .runlog import atomic_torch_save, git_commit, write_curves, write_yaml

log = logging.getLogger("densegrasp_train")


# ---------------------------------------------------------------- distributed (torchrun)
def dist_env() -> tuple[int, int]:
    """(rank, world size); torchrun sets WORLD_SIZE > 1 for multi-process training."""
    return int(os.environ.get("RANK", 0)), int(os.environ.get("WORLD_SIZE", 1))


def init_distributed() -> torch.device:
    rank, world = dist_env()
    if world == 1:
        return torch.device("cpu")
    backend = "nccl" if torch.cuda.is_available() else "gloo"
    if not dist.is_initialized():  # train() may run more than once in a process (tests)
        dist.init_process_group(backend)
    if backend == "nccl":
        local = int(os.environ.get("LOCAL_RANK", 0))
        torch.cuda.set_device(local)
        return torch.device("cuda", local)
    return torch.device("cpu")


def wrap_ddp(module: nn.Module, device: torch.device, find_unused: bool = False) -> nn.Module:
    """`find_unused`: the module has parameters its loss never uses (DDP fails at the second
    step unless told)."""
    if dist_env()[1] == 1:
        return module
    ids = [device.index] if device.type == "cuda" else None
    return nn.parallel.DistributedDataParallel(
        module.to(device), device_ids=ids, find_unused_parameters=find_unused
    )


# ---------------------------------------------------------------- helpers
def collate(items: list[dict], device: torch.device) -> dict[str, torch.Tensor]:
    return {k: torch.stack([it[k] for it in items]).to(device) for k in items[0]}


def epoch_batches(n: int, seed: int, epoch: int, batch: int, count: int | None) -> list:
    """The epoch's batches of instance indices (seeded by epoch; `count` instances, cycling
    through fresh permutations if more than n); this rank's share under DDP."""
    rng = np.random.default_rng([seed, epoch, 1])
    count = count or n
    order = np.concatenate([rng.permutation(n) for _ in range(-(-count // n))])[:count]
    rank, world = dist_env()
    # equal shares, so that DDP processes step in lockstep
    order = order[: len(order) - len(order) % world][rank::world]
    return [order[k : k + batch] for k in range(0, len(order) - batch + 1, batch)]


def best_pose(rotation, translation, confidence):
    """The most confident point's pose: R [B, 3, 3], t [B, 3]."""
    best = confidence.argmax(1)
    rows = torch.arange(len(best))
    return quaternion_to_matrix(rotation[rows, best]), translation[rows, best]


def refine(refiner, rotation, translation, points, embedding, obj_index, iterations: int):
    """The contract's refinement loop; yields the pose after each iteration. The pose fed to
    an iteration is detached (each iteration learns its own residual)."""
    for _ in range(iterations):
        local = inverse_transform_points(rotation.detach(), translation.detach(), points)
        dq, dt = refiner(local, embedding, obj_index)
        rotation, translation = compose(
            rotation.detach(), translation.detach(), quaternion_to_matrix(dq), dt
        )
        yield rotation, translation


# ---------------------------------------------------------------- stages
class PoseStage:
    """Estimator training, then (variant iterative) refiner training with it frozen."""

    name = "pose"

    def __init__(self, cfg: Config, device: torch.device):
        self.cfg, self.device = cfg, device
        dataset = open_dataset(cfg.data)
        self.objects = dataset.objects
        self.train_set = PoseDataset(
            load_cache(build_cache(cfg, dataset, cfg.data.train_split)), self.objects, cfg, True
        )
        self.test_set = PoseDataset(
            load_cache(build_cache(cfg, dataset, cfg.data.test_split)), self.objects, cfg, False
        )
        self.model = DenseFusion(cfg.model, len(self.objects)).to(device)
        if cfg.train.channels_last:
            self.model.estimator.cnn.to(memory_format=torch.channels_last)
        # pointfusion's estimator never runs the fusion's shared MLP (feat.conv5, conv6)
        self.estimator = wrap_ddp(
            self.model.estimator, device, find_unused=cfg.model.variant == "pointfusion"
        )
        self.refiner = wrap_ddp(self.model.refiner, device) if self.model.refiner else None
        self.schedule = {"lr": cfg.train.lr, "w": cfg.train.w, "decayed": False, "refining": False}
        self.optimiser = self._optimiser()
        self.epochs = cfg.train.epochs

    def _optimiser(self) -> torch.optim.Optimizer:
        if self.schedule["refining"]:
            lr = self.cfg.train.refine_lr or self.schedule["lr"]
            return torch.optim.Adam(self.model.refiner.parameters(), lr=lr)
        return torch.optim.Adam(self.model.estimator.parameters(), lr=self.schedule["lr"])

    def batches(self, epoch: int) -> list:
        t = self.cfg.train
        return epoch_batches(
            len(self.train_set), self.cfg.seed, epoch, t.batch_size, t.epoch_instances
        )

    def load_batch(self, indices, epoch: int) -> dict:
        return collate([self.train_set.item(int(i), epoch) for i in indices], self.device)

    def _crop(self, batch):
        crop = batch["rgb_crop"]
        return (
            crop.contiguous(memory_format=torch.channels_last)
            if self.cfg.train.channels_last
            else crop
        )

    def step(self, batch) -> dict[str, float]:
        b = batch
        gt = (b["model_points"], b["rotation"], b["translation"], b["symmetric"])
        if not self.schedule["refining"]:
            self.estimator.train()
            r, t, c, _ = self.estimator(self._crop(b), b["points"], b["choose"], b["obj_index"])
            loss, dist_best = estimator_loss(r, t, c, *gt, w=self.schedule["w"])
        else:
            self.model.estimator.eval()
            self.refiner.train()
            with torch.no_grad():
                r, t, c, emb = self.estimator(
                    self._crop(b), b["points"], b["choose"], b["obj_index"]
                )
            pose = best_pose(r, t, c)
            dists = [
                pose_distance(rr, tt, *gt)
                for rr, tt in refine(
                    self.refiner,
                    *pose,
                    b["points"],
                    emb,
                    b["obj_index"],
                    self.cfg.train.refine_iterations,
                )
            ]
            loss = torch.stack([d.mean() for d in dists]).mean()
            dist_best = dists[-1].detach()
        self.optimiser.zero_grad(set_to_none=True)
        loss.backward()
        self.optimiser.step()
        return {"loss": loss.item(), "dist": dist_best.mean().item()}

    @torch.no_grad()
    def evaluate(self) -> dict[str, float]:
        """ADD(-S) of the most confident point (and after refinement) on a fixed held-out
        subset, deterministic sampling."""
        self.model.eval()
        n = len(self.test_set)
        count = min(n, self.cfg.train.eval_instances or n)
        order = np.random.default_rng([self.cfg.seed, 99]).permutation(n)[:count]
        est, ref = [], []
        for k in range(0, count, self.cfg.train.batch_size):
            b = collate(
                [self.test_set.item(int(i), 0) for i in order[k : k + self.cfg.train.batch_size]],
                self.device,
            )
            gt = (b["model_points"], b["rotation"], b["translation"], b["symmetric"])
            r, t, c, emb = self.model.estimator(
                self._crop(b), b["points"], b["choose"], b["obj_index"]
            )
            pose = best_pose(r, t, c)
            est.append(pose_distance(*pose, *gt))
            if self.model.refiner is not None and self.schedule["refining"]:
                *_, last = refine(
                    self.model.refiner,
                    *pose,
                    b["points"],
                    emb,
                    b["obj_index"],
                    self.cfg.train.refine_iterations,
                )
                ref.append(pose_distance(*last, *gt))
        est_d = torch.cat(est).cpu().numpy()
        out = {
            "test_dist": float(est_d.mean()),
            "test_addx_auc": auc(est_d),
            "test_addx_below_2cm": share_below(est_d, 0.02),
        }
        if ref:
            ref_d = torch.cat(ref).cpu().numpy()
            out.update(
                {"test_dist_refined": float(ref_d.mean()), "test_addx_auc_refined": auc(ref_d)}
            )
        return out

    def after_evaluation(self, metrics: dict[str, float]) -> float:
        """The reference schedule; returns the score that selects the best checkpoint."""
        t, s = self.cfg.train, self.schedule
        score = metrics.get("test_dist_refined", metrics["test_dist"])
        if not s["decayed"] and score < t.decay_threshold:
            s["decayed"], s["lr"], s["w"] = True, s["lr"] * t.decay_factor, s["w"] * t.decay_factor
            self.optimiser = self._optimiser()
            log.info("decay: lr %.3g, w %.3g", s["lr"], s["w"])
        if not s["refining"] and score < t.refine_threshold:
            self.start_refiner()
        return score

    def start_refiner(self) -> None:
        """Freezes the estimator and trains the refiner from now on (variant iterative)."""
        if self.model.refiner is None or self.schedule["refining"]:
            return
        self.schedule["refining"] = True
        self.optimiser = self._optimiser()
        log.info("refiner training starts (estimator frozen)")

    def state_dict(self) -> dict:
        return {
            "model": self.model.state_dict(),
            "optimiser": self.optimiser.state_dict(),
            "schedule": dict(self.schedule),
            "objects": [o.obj_id for o in self.objects],
        }

    def load_state_dict(self, state: dict) -> None:
        self.model.load_state_dict(state["model"])
        self.schedule = dict(state["schedule"])
        self.optimiser = self._optimiser()
        self.optimiser.load_state_dict(state["optimiser"])


class SegmentationStage:
    name = "segmentation"

    def __init__(self, cfg: Config, device: torch.device):
        self.cfg, self.device = cfg, device
        dataset = open_dataset(cfg.data)
        self.objects = dataset.objects
        self.train_set = SegmentationDataset(
            load_cache(build_cache(cfg, dataset, cfg.data.train_split)), cfg, True
        )
        self.test_set = SegmentationDataset(
            load_cache(build_cache(cfg, dataset, cfg.data.test_split)), cfg, False
        )
        self.model = Segmentation(cfg.model.segmentation, len(self.objects)).to(device)
        if cfg.train.channels_last:
            self.model.to(memory_format=torch.channels_last)
        self.net = wrap_ddp(self.model, device)
        self.optimiser = torch.optim.Adam(self.model.parameters(), lr=cfg.train.seg_lr)
        self.epochs = cfg.train.seg_epochs

    def batches(self, epoch: int) -> list:
        return epoch_batches(
            len(self.train_set), self.cfg.seed, epoch, self.cfg.train.seg_batch_size, None
        )

    def load_batch(self, indices, epoch: int):
        self.train_set.epoch = epoch
        rgb, labels = zip(*(self.train_set[int(i)] for i in indices), strict=True)
        return torch.stack(rgb).to(self.device), torch.stack(labels).to(self.device)

    def step(self, batch) -> dict[str, float]:
        self.net.train()
        rgb, labels = batch
        if self.cfg.train.channels_last:
            rgb = rgb.contiguous(memory_format=torch.channels_last)
        loss = segmentation_loss(self.net(rgb), labels)
        self.optimiser.zero_grad(set_to_none=True)
        loss.backward()
        self.optimiser.step()
        return {"loss": loss.item()}

    @torch.no_grad()
    def evaluate(self) -> dict[str, float]:
        self.model.eval()
        classes = len(self.objects) + 1
        inter, union = np.zeros(classes), np.zeros(classes)
        for k in range(len(self.test_set)):
            rgb, labels = self.test_set[k]
            pred = self.model(rgb[None].to(self.device)).argmax(1)[0].cpu().numpy()
            truth = labels.numpy()
            for c in range(classes):
                inter[c] += np.sum((pred == c) & (truth == c))
                union[c] += np.sum((pred == c) | (truth == c))
        present = union[1:] > 0
        iou = inter[1:][present] / union[1:][present]
        return {"test_mean_iou": float(iou.mean() * 100.0) if len(iou) else 0.0}

    def after_evaluation(self, metrics: dict[str, float]) -> float:
        return -metrics["test_mean_iou"]

    def state_dict(self) -> dict:
        return {
            "model": self.model.state_dict(),
            "optimiser": self.optimiser.state_dict(),
            "objects": [o.obj_id for o in self.objects],
        }

    def load_state_dict(self, state: dict) -> None:
        self.model.load_state_dict(state["model"])
        self.optimiser.load_state_dict(state["optimiser"])


# ---------------------------------------------------------------- the loop
def load_weights(
    stage, path: Path, estimator_only: bool = False, objects_in_order: bool = False
) -> list[dict]:
    """The network weights of checkpoint `path` into `stage` (only the pose estimator's with
    `estimator_only`); its objects must be the same, or with `objects_in_order` as many, the
    checkpoint's k-th object becoming the dataset's k-th (a warm start for other objects or
    other ids). Returns the lineage of the weights: the runs they were trained in, the
    checkpoint's own last (with the id mapping when there was one)."""
    state = torch.load(path, weights_only=False)
    if state.get("stage_name") not in (None, stage.name):
        raise ConfigError("init_from", f"{path} is a {state['stage_name']} checkpoint")
    theirs = state["stage"]["objects"]
    ours = [o.obj_id for o in stage.objects]
    mapped = theirs != ours
    if mapped and not (objects_in_order and len(theirs) == len(ours)):
        hint = "" if objects_in_order else " (--init-objects-in-order maps them by position)"
        raise ConfigError("init_from", f"{path} has objects {theirs}, the dataset {ours}{hint}")
    target, weights = stage.model, state["stage"]["model"]
    if estimator_only:
        target = stage.model.estimator
        weights = {
            k.removeprefix("estimator."): v
            for k, v in weights.items()
            if k.startswith("estimator.")
        }
    try:
        target.load_state_dict(weights)
    except RuntimeError as e:
        raise ConfigError("init_from", f"{path} does not fit this model: {e}") from None
    position = state.get("position", {})
    record = run_record(
        path, position.get("step", 0), position.get("wall_time_s", 0.0), state.get("commit")
    )
    if mapped:
        record["object_ids_mapped"] = dict(zip(theirs, ours, strict=True))
    return [*state.get("lineage", []), record]


def run_record(checkpoint, steps: int, wall_time_s: float, commit: str | None) -> dict:
    """One run of a lineage: where its weights were and how long they had trained."""
    return {
        "checkpoint": str(checkpoint),
        "steps": steps,
        "wall_time_s": round(wall_time_s, 1),
        "commit": commit or "unknown",
    }


def save_weights(
    path: Path, cfg: Config, stage_name: str, model: dict, objects: list[int], lineage=()
) -> None:
    """A checkpoint of weights only (no optimiser, schedule or position): what --init-from,
    eval and export read; imports write these."""
    atomic_torch_save(
        {
            "config": cfg.to_dict(),
            "commit": git_commit(),
            "stage_name": stage_name,
            "stage": {"model": model, "objects": objects},
            "position": {"epoch": 0, "batch": 0, "step": 0, "wall_time_s": 0.0},
            "lineage": list(lineage),
        },
        path,
    )


def checkpoint_path(run_dir: Path, stage: str, which: str = "last") -> Path:
    return run_dir / f"{stage}_{which}.pt"


def train(
    cfg: Config,
    run_dir: Path,
    stage_name: str = "pose",
    resume: Path | None = None,
    time_budget: float | None = None,
    max_steps: int | None = None,
    start_refiner: bool = False,
    init_from: Path | None = None,
    reset_refiner: bool = False,
    init_objects_in_order: bool = False,
) -> Path:
    """Runs (or resumes) one stage until its epochs, the time budget or max_steps run out;
    always leaves a complete checkpoint. Returns the checkpoint path. `start_refiner` starts
    the refiner stage now instead of waiting for the held-out threshold (short runs).
    `init_from` starts a fresh run (schedule, optimiser, position) from another checkpoint's
    weights: fine-tuning, or more training under a new schedule; with `reset_refiner` only its
    estimator's, the refiner stays the new one (for an estimator trained further);
    `init_objects_in_order` maps other objects by position (see `load_weights`)."""
    if resume and init_from:
        raise ConfigError("init_from", "give either a checkpoint to resume or one to start from")
    if reset_refiner and init_from is None:
        raise ConfigError("reset_refiner", "a new refiner replaces one loaded by --init-from")
    started = time.monotonic()
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    state = torch.load(resume, weights_only=False) if resume else None
    if state is not None:
        cfg = config_from_dict(state["config"])
    device = init_distributed()
    rank, world = dist_env()
    run_dir.mkdir(parents=True, exist_ok=True)
    stage = (PoseStage if stage_name == "pose" else SegmentationStage)(cfg, device)
    position = {"epoch": 0, "batch": 0, "step": 0, "wall_time_s": 0.0, "best": None}
    history: list[dict] = []
    # the earlier runs the weights come from (--init-from chains), for the model's provenance
    lineage: list[dict] = []
    if state is not None:
        stage.load_state_dict(state["stage"])
        position, history = state["position"], state["history"]
        lineage = state.get("lineage", [])
        torch.set_rng_state(state["torch_rng"])
    if init_from is not None:
        lineage = load_weights(
            stage,
            init_from,
            reset_refiner and isinstance(stage, PoseStage),
            init_objects_in_order,
        )
    if start_refiner and isinstance(stage, PoseStage):
        stage.start_refiner()
    if rank == 0:
        write_yaml(run_dir / f"{stage.name}_config.yaml", cfg.to_dict())
        write_yaml(
            run_dir / f"{stage.name}_run.yaml",
            {
                "seed": cfg.seed,
                "commit": git_commit(),
                "argv": sys.argv,
                "resumed_from": str(resume) if resume else None,
                "initialised_from": str(init_from) if init_from else None,
            },
        )
    log.info(
        "stage %s, preset %s, seed %d, commit %s", stage.name, cfg.preset, cfg.seed, git_commit()
    )
    wall_before = position["wall_time_s"]

    def save(which: str = "last") -> Path:
        path = checkpoint_path(run_dir, stage.name, which)
        position["wall_time_s"] = wall_before + time.monotonic() - started
        if rank == 0:
            atomic_torch_save(
                {
                    "config": cfg.to_dict(),
                    "stage": stage.state_dict(),
                    "position": dict(position),
                    "history": history,
                    "lineage": lineage,
                    "torch_rng": torch.get_rng_state(),
                    "commit": git_commit(),
                    "stage_name": stage.name,
                },
                path,
            )
        return path

    def out_of_time() -> bool:
        over_budget = time_budget is not None and time.monotonic() - started >= time_budget
        if time_budget is not None and world > 1:
            # Under DDP all processes must stop at the same step: each reads its own clock,
            # and one that stops alone leaves the others waiting in the gradient all-reduce
            # (gloo: "Connection closed by peer"). Any process over the budget stops them all.
            flag = torch.tensor([float(over_budget)], device=device)
            dist.all_reduce(flag, op=dist.ReduceOp.MAX)
            over_budget = bool(flag.item())
        return over_budget or (max_steps is not None and position["step"] >= max_steps)

    while position["epoch"] < stage.epochs:
        epoch = position["epoch"]
        batches = stage.batches(epoch)
        losses = []
        bar = tqdm(
            batches[position["batch"] :],
            desc=f"{stage.name} epoch {epoch}",
            unit="batch",
            disable=rank != 0,
            leave=False,
        )
        for indices in bar:
            if out_of_time():
                bar.close()
                log.info(
                    "stopping at step %d (time budget / max steps); resumable", position["step"]
                )
                return save()
            metrics = stage.step(stage.load_batch(indices, epoch))
            losses.append(metrics)
            position["batch"] += 1
            position["step"] += 1
            bar.set_postfix({k: f"{v:.4f}" for k, v in metrics.items()})
        row = {
            "epoch": epoch,
            "step": position["step"],
            "wall_time_s": round(wall_before + time.monotonic() - started, 1),
        }
        for key in losses[0] if losses else []:
            row[f"train_{key}"] = float(np.mean([m[key] for m in losses]))
        row.update(stage.evaluate())
        score = stage.after_evaluation(row)
        if stage.name == "pose":
            row.update(
                {
                    "lr": stage.schedule["lr"],
                    "w": stage.schedule["w"],
                    "refining": int(stage.schedule["refining"]),
                }
            )
        history.append(row)
        position["epoch"], position["batch"] = epoch + 1, 0
        log.info("epoch %d: %s", epoch, ", ".join(f"{k} {v:.4g}" for k, v in row.items()))
        if rank == 0:
            write_curves(run_dir, f"{stage.name}_curves", history)
        if position["best"] is None or score < position["best"]:
            position["best"] = score
            save("best")
        save()
    return save()

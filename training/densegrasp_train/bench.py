"""Training-step throughput of a preset on synthetic inputs (samples/s), the cost side of
the presets' accuracy/cost trade-off: `python -m densegrasp_train.bench --preset compact`."""

from __future__ import annotations

import argparse
import time

import torch

from .config import load_config
from .geometry import normalise_quaternion, quaternion_to_matrix
from .losses import estimator_loss
from .networks import DenseFusion


def measure(preset: str, steps: int, threads: int, num_objects: int = 5) -> dict[str, float]:
    cfg = load_config(preset)
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    model = DenseFusion(cfg.model, num_objects)
    model.estimator.cnn.to(memory_format=torch.channels_last)
    optimiser = torch.optim.Adam(model.estimator.parameters(), lr=cfg.train.lr)
    b, n, s, m = (
        cfg.train.batch_size,
        cfg.data.num_points,
        cfg.data.crop_size,
        cfg.train.model_points,
    )
    crop = torch.randn(b, 3, s, s).contiguous(memory_format=torch.channels_last)
    points = torch.randn(b, n, 3) * 0.03 + torch.tensor([0.0, 0.0, 0.6])
    choose = torch.randint(0, s * s, (b, n))
    obj = torch.arange(b) % num_objects
    model_points = torch.randn(b, m, 3) * 0.03
    gt_r = quaternion_to_matrix(normalise_quaternion(torch.randn(b, 4)))
    gt_t = points.mean(1)
    symmetric = torch.arange(b) % 2 == 0
    times = []
    for _ in range(steps + 1):
        start = time.perf_counter()
        r, t, c, _ = model.estimator(crop, points, choose, obj)
        loss, _ = estimator_loss(r, t, c, model_points, gt_r, gt_t, symmetric, cfg.train.w)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        times.append(time.perf_counter() - start)
    step = sorted(times[1:])[len(times[1:]) // 2]  # median, the first step warms up
    params = sum(p.numel() for p in model.parameters()) / 1e6
    return {
        "preset": preset,
        "params_m": round(params, 2),
        "step_s": round(step, 3),
        "samples_per_s": round(b / step, 2),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--preset", action="append", help="repeatable; default compact and paper")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    for preset in args.preset or ["compact", "paper"]:
        print(measure(preset, args.steps, args.threads))


if __name__ == "__main__":
    main()

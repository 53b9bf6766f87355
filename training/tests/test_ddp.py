"""torchrun (DDP, gloo on the CPU): one launch of two processes with batch B per process runs
the trainer's own command line (ddp_jobs.py); each pose run must end where one process with
batch 2·B on the same instances in the same order ends, to float rounding: the weights and
Adam's moments (which hold the averaged gradients: a sum in place of DDP's mean, or ranks
training on their own shares, fails; the weights alone would not show a scale, Adam undoes
it). Also: a time budget stops both processes at the same step, the segmentation stage runs."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import torch.distributed as dist
from conftest import TINY

from densegrasp_train.train import train

B = 2  # batch per process; the reference is one process with 2·B
STEPS = 2
TIMEOUT_S = 120  # the launch takes ~10 s on 2 cores
# Dropout draws from torch's global generator, seeded alike in every process, so two
# processes × B draw other masks than one × 2·B: off. Augmentation stays on: it is seeded per
# (seed, epoch, instance), the same in any process.
COMMON = ["model.embedding.dropout=false"]
CASES = {  # run folder: extra overrides, --start-refiner
    "estimator": ([], False),
    "refiner": ([], True),  # the refiner trains, the estimator frozen
    "pointfusion": (["model.variant=pointfusion"], False),  # has parameters its loss never uses
}

pytestmark = pytest.mark.skipif(
    not (dist.is_available() and dist.is_gloo_available()),
    reason="this torch build has no torch.distributed with the gloo backend",
)


def sets(overrides: list[str]) -> list[str]:
    return [arg for o in overrides for arg in ("--set", o)]


@pytest.fixture(scope="module")
def ddp(tiny_dataset, tmp_path_factory) -> Path:
    """The run folders of one `torchrun --nproc-per-node 2` launch. Its own cache folder, so
    that both processes build the cache at once, as a first run on a cluster does."""
    tmp = tmp_path_factory.mktemp("ddp")
    common = ["train", "--data", str(tiny_dataset)] + sets(
        TINY
        + COMMON
        + [f"data.cache_dir={tmp / 'cache'}", f"train.batch_size={B}", f"train.seg_batch_size={B}"]
    )
    jobs = [
        {
            "argv": [*common, "--run-dir", str(tmp / name), "--max-steps", str(STEPS)]
            + sets(extra)
            + (["--start-refiner"] if refiner else [])
        }
        for name, (extra, refiner) in CASES.items()
    ]
    jobs += [
        {
            "argv": [*common, "--run-dir", str(tmp / "seg"), "--stage", "segmentation"]
            + ["--max-steps", "2"]
        },
        # rank 1 starts 0.5 s late, so that rank 0's clock runs out many steps before its own
        # (last: a process that stops alone exits, and the other fails at once)
        {
            "argv": [*common, "--run-dir", str(tmp / "budget"), "--time-budget", "1.5"]
            + sets(["train.epochs=1000"]),
            "delay_s": {"1": 0.5},
        },
    ]
    (tmp / "jobs.json").write_text(json.dumps(jobs))
    command = [
        *(sys.executable, "-m", "torch.distributed.run"),  # torchrun
        *("--nnodes", "1", "--nproc-per-node", "2"),
        *("--rdzv-backend", "c10d", "--rdzv-endpoint", "localhost:0"),  # a free port
        str(Path(__file__).with_name("ddp_jobs.py")),
        str(tmp / "jobs.json"),
    ]
    # CPU and gloo even where a GPU is present; one thread per process (2 cores)
    env = {**os.environ, "OMP_NUM_THREADS": "1", "CUDA_VISIBLE_DEVICES": ""}
    # output to a file: the workers (in sessions of their own) would hold a pipe open
    log = tmp / "torchrun.log"
    with log.open("w") as out:
        proc = subprocess.Popen(command, cwd=tmp, env=env, stdout=out, stderr=subprocess.STDOUT)
        try:
            proc.wait(timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.terminate()  # torchrun stops its workers on SIGTERM
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            pytest.fail(f"torchrun still running after {TIMEOUT_S} s:\n{log.read_text()[-6000:]}")
    assert proc.returncode == 0, log.read_text()[-6000:]
    return tmp


def load(path: Path) -> dict:
    return torch.load(path, weights_only=False)


def assert_close(got: torch.Tensor, want: torch.Tensor, rtol: float, what: str) -> None:
    """Relative to the tensor's norm (a per-element test would trip on elements near 0)."""
    err = float((got - want).norm())
    assert err <= rtol * float(want.norm()) + 1e-12, f"{what}: |Δ| {err:.3g}, |x| {want.norm():.3g}"


@pytest.mark.parametrize("case", CASES)
def test_two_processes_train_as_one_with_the_doubled_batch(case, ddp, tiny_config, tmp_path):
    extra, refiner = CASES[case]
    cfg = tiny_config(*COMMON, *extra, f"train.batch_size={2 * B}", f"train.seg_batch_size={B}")
    want = load(train(cfg, tmp_path / "ref", max_steps=STEPS, start_refiner=refiner))
    got = load(ddp / case / "pose_last.pt")
    assert got["position"]["step"] == want["position"]["step"] == STEPS
    assert got["stage"]["schedule"]["refining"] == want["stage"]["schedule"]["refining"] == refiner
    # the same configuration but for the batch per process and the cache folder
    for c in (got["config"], want["config"]):
        c["train"]["batch_size"], c["data"]["cache_dir"] = None, None
    assert got["config"] == want["config"]

    for key, value in want["stage"]["model"].items():
        assert_close(got["stage"]["model"][key], value, 1e-5, key)
    g_opt, w_opt = got["stage"]["optimiser"]["state"], want["stage"]["optimiser"]["state"]
    assert g_opt.keys() == w_opt.keys() and len(w_opt) > 0
    for index, state in w_opt.items():
        assert int(state["step"]) == int(g_opt[index]["step"]) == STEPS
        for moment in ("exp_avg", "exp_avg_sq"):
            # measured ≤ 3e-6 (weights ≤ 4e-7); a wrong scale is off by 1 or more
            assert_close(g_opt[index][moment], state[moment], 5e-5, f"{moment} of #{index}")


def test_a_time_budget_stops_every_process_at_the_same_step(ddp):
    """Each process reads its own clock; without agreeing, rank 0 (its clock ahead) stopped
    while rank 1 went on into the next step's all-reduce, and the launch failed (the fixture
    checks it)."""
    state = load(ddp / "budget" / "pose_last.pt")
    assert 0 < state["position"]["step"] and state["position"]["epoch"] < 1000


def test_the_segmentation_stage_runs(ddp):
    """Smoke only: its batch norms normalise over each process's batch, so two processes × B
    are not one process × 2·B there."""
    assert load(ddp / "seg" / "segmentation_last.pt")["position"]["step"] == 2

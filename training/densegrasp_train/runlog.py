"""Run bookkeeping: commit, learning curves (CSV and PNG), atomic writes."""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import torch
import yaml


def git_commit() -> str:
    """HEAD of the repository holding this package, '+dirty' if it has local changes."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=here,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout
        return head + ("+dirty" if dirty.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def atomic_torch_save(obj, path: Path) -> None:
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    torch.save(obj, tmp)
    tmp.replace(path)


def atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    tmp.write_text(text)
    tmp.replace(path)


def write_yaml(path: Path, data) -> None:
    atomic_write_text(path, yaml.safe_dump(data, sort_keys=False))


def is_score(column: str) -> bool:
    """A percentage (AUC, IoU, share below a threshold), plotted apart from losses in metres."""
    parts = column.split("_")
    return "auc" in parts or "iou" in parts or "below" in parts


def write_curves(run_dir: Path, name: str, rows: list[dict]) -> None:
    """NAME.csv with every logged epoch and NAME.png plotting the numeric columns by step."""
    if not rows:
        return
    columns = list(dict.fromkeys(k for row in rows for k in row))
    csv_path = run_dir / f"{name}.csv"
    tmp = csv_path.with_name(csv_path.name + ".tmp")
    with tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, columns)
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(csv_path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plotted = [c for c in columns if c.startswith(("train_", "test_"))]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    steps = [row["step"] for row in rows]
    for column in plotted:
        values = [row.get(column) for row in rows]
        if all(isinstance(v, (int, float)) for v in values):
            axis = axes[1] if is_score(column) else axes[0]
            axis.plot(steps, values, marker=".", label=column)
    for axis, label in zip(axes, ("loss / distance (m)", "score (%)"), strict=True):
        axis.set_xlabel("step")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        if axis.lines:
            axis.legend(fontsize=7)
    axes[0].set_yscale("log")
    fig.tight_layout()
    png = run_dir / f"{name}.png"
    fig.savefig(png.with_name(png.name + ".tmp.png"), dpi=90)
    plt.close(fig)
    png.with_name(png.name + ".tmp.png").replace(png)

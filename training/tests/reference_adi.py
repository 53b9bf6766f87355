"""An independent ADD-S for the tests: the YCB-Video toolbox's and bop_toolkit's `adi`, written
from the formula with NumPy alone (it imports nothing of the project).

    e = mean over x in M of  min over y in M of  ‖(R_gt x + t_gt) − (R_est y + t_est)‖

Every point of the model in the TRUE pose is matched to its nearest point of the model in the
ESTIMATED pose, by brute force over all pairs.

As a program it reads a JSON file {"points": [[x, y, z], …], "cases": [{"R_est": 9 numbers
row-major, "t_est": 3, "R_gt": 9, "t_gt": 3}, …]} and prints one JSON list of distances.
"""

from __future__ import annotations

import json
import sys

import numpy as np

CHUNK = 512  # true points per block of the pairwise distance matrix


def adi(r_est, t_est, r_gt, t_gt, points) -> float:
    pts = np.asarray(points, dtype=np.float64)
    true_posed = pts @ np.asarray(r_gt, dtype=np.float64).reshape(3, 3).T + np.asarray(t_gt)
    est_posed = pts @ np.asarray(r_est, dtype=np.float64).reshape(3, 3).T + np.asarray(t_est)
    nearest = []
    for start in range(0, len(true_posed), CHUNK):
        block = true_posed[start : start + CHUNK]
        diff = block[:, None, :] - est_posed[None, :, :]
        nearest.append(np.sqrt((diff**2).sum(axis=2)).min(axis=1))
    return float(np.concatenate(nearest).mean())


def main(path: str) -> None:
    with open(path) as f:
        spec = json.load(f)
    points = spec["points"]
    out = [adi(c["R_est"], c["t_est"], c["R_gt"], c["t_gt"], points) for c in spec["cases"]]
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])

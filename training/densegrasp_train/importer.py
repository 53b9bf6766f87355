"""Import of the reference implementation's checkpoints (j96w/DenseFusion:
pose_model_*.pth — PoseNet — and pose_refine_model_*.pth — PoseRefineNet) into the `paper`
preset. The module names here mirror the reference's, so the mapping is a renaming."""

from __future__ import annotations

import re
from pathlib import Path

import torch

from .config import Config, load_config
from .errors import DataError
from .networks import DenseFusion

UNUSED = ("classifier.",)  # PSPNet's auxiliary classifier: never used by the reference forward


def estimator_key(key: str) -> str | None:
    key = key.replace("module.", "")
    if key.startswith("cnn.model."):
        rest = key[len("cnn.model.") :]
        return None if rest.startswith(UNUSED) else f"estimator.cnn.{rest}"
    if key.startswith("feat."):
        return f"estimator.{key}"
    m = re.fullmatch(r"conv(\d)_([rtc])\.(weight|bias)", key)
    if m:
        return f"estimator.head_{m[2]}.{int(m[1]) - 1}.{m[3]}"
    return "?" + key


def refiner_key(key: str) -> str:
    key = key.replace("module.", "")
    if key.startswith("feat."):
        return f"refiner.{key}"
    m = re.fullmatch(r"conv(\d)_([rt])\.(weight|bias)", key)
    return f"refiner.head_{m[2]}.{int(m[1]) - 1}.{m[3]}" if m else "?" + key


def load_reference(path: Path) -> dict[str, torch.Tensor]:
    if not Path(path).is_file():
        raise DataError(path, "file", "checkpoint not found")
    state = torch.load(path, map_location="cpu", weights_only=True)
    if not isinstance(state, dict):
        raise DataError(path, "state_dict", "expected a state dict")
    return state


def import_reference(
    pose_path: Path, refine_path: Path | None = None, num_points: int | None = None
) -> tuple[Config, DenseFusion]:
    """→ (paper config, model) holding the reference weights; checks every name and shape."""
    pose = load_reference(pose_path)
    r4 = pose.get("conv4_r.weight", pose.get("module.conv4_r.weight"))
    if r4 is None:
        raise DataError(pose_path, "conv4_r.weight", "missing: not a PoseNet checkpoint")
    cfg = load_config("paper")
    if num_points:
        cfg.data.num_points = num_points
    if refine_path is None:
        cfg.model.variant = "per-pixel"
    model = DenseFusion(cfg.model, r4.shape[0] // 4)
    ours = model.state_dict()
    mapped = {}
    sources = [(pose_path, pose, estimator_key)]
    if refine_path is not None:
        sources.append((refine_path, load_reference(refine_path), refiner_key))
    for path, state, rename in sources:
        for key, value in state.items():
            target = rename(key)
            if target is None:
                continue
            if target not in ours:
                raise DataError(path, key, "not a parameter of the reference network")
            if tuple(ours[target].shape) != tuple(value.shape):
                raise DataError(
                    path,
                    key,
                    f"shape {tuple(value.shape)}, expected {tuple(ours[target].shape)} ({target})",
                )
            mapped[target] = value
    prefixes = ("estimator.",) + (("refiner.",) if refine_path else ())
    missing = [k for k in ours if k.startswith(prefixes) and k not in mapped]
    if missing:
        raise DataError(pose_path, missing[0], f"missing ({len(missing)} parameters absent)")
    model.load_state_dict(mapped, strict=False)
    return cfg, model

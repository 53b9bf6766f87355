"""Typed configuration: a named preset (YAML in presets/), an optional user YAML and
`key.sub=value` overrides on top, in that order. Unknown keys are errors."""

from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError

PRESET_DIR = Path(__file__).parent / "presets"
VARIANTS = ("pointfusion", "single", "per-pixel", "iterative")


@dataclass
class DataConfig:
    root: str | None = None
    train_split: str = "train"
    test_split: str = "test"
    cache_dir: str | None = None  # default: ROOT/.densegrasp_cache
    crop_mode: str = "fixed"  # fixed (the model contract) | reference (40-px growth)
    crop_size: int = 80
    crop_margin: float = 1.2
    num_points: int = 500
    candidates: int = 2000  # pixels kept per instance in the cache to sample from
    min_pixels: int = 50  # instances with fewer visible valid pixels are skipped in training
    mask: str = "mask_visib"
    objects: list[int] | None = None  # object ids the networks know; None = all in models/
    object_names: dict[int, str] = field(default_factory=dict)  # names for the manifest


@dataclass
class AugmentConfig:
    brightness: float = 0.2
    contrast: float = 0.2
    saturation: float = 0.2
    hue: float = 0.03
    translation_noise: float = 0.03  # metres, uniform ± on points and target together
    occlusion_prob: float = 0.3
    occlusion_max_fraction: float = 0.4  # of the crop side


@dataclass
class EmbeddingConfig:
    widths: list[int] = field(default_factory=lambda: [64, 128, 256, 512])
    blocks: list[int] = field(default_factory=lambda: [2, 2, 2, 2])
    psp_out: int = 1024
    up: list[int] = field(default_factory=lambda: [256, 64, 64])
    dim: int = 32
    log_softmax: bool = True  # the reference's final LogSoftmax over channels
    dropout: bool = True


@dataclass
class SegmentationConfig:
    widths: list[int] = field(default_factory=lambda: [16, 32, 64, 128])
    input_height: int = 240
    input_width: int = 320


@dataclass
class ModelConfig:
    variant: str = "iterative"
    embedding: EmbeddingConfig = field(default_factory=EmbeddingConfig)
    geometry: list[int] = field(default_factory=lambda: [64, 128])
    colour: list[int] = field(default_factory=lambda: [64, 128])
    fusion: list[int] = field(default_factory=lambda: [512, 1024])
    heads: list[int] = field(default_factory=lambda: [640, 256, 128])
    refiner_heads: list[int] = field(default_factory=lambda: [512, 128])
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)


@dataclass
class TrainConfig:
    batch_size: int = 8
    lr: float = 1e-4
    w: float = 0.015
    decay_threshold: float = 0.016  # metres of mean held-out distance
    decay_factor: float = 0.3
    refine_threshold: float = 0.013
    refine_lr: float | None = None  # default: lr at the time the refiner starts
    refine_iterations: int = 2
    model_points: int = 100  # model points subsampled per step for the loss
    epochs: int = 1000
    epoch_instances: int | None = None  # instances per epoch; None = the whole train split
    eval_instances: int | None = 400  # held-out instances evaluated each epoch
    channels_last: bool = True
    seg_lr: float = 1e-3
    seg_batch_size: int = 4
    seg_epochs: int = 20


@dataclass
class Config:
    preset: str = "compact"
    seed: int = 0
    threads: int = 2
    data: DataConfig = field(default_factory=DataConfig)
    augment: AugmentConfig = field(default_factory=AugmentConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def validate(self) -> Config:
        if self.model.variant not in VARIANTS:
            raise ConfigError("model.variant", f"{self.model.variant!r} is not one of {VARIANTS}")
        if self.data.crop_mode not in ("fixed", "reference"):
            raise ConfigError("data.crop_mode", f"{self.data.crop_mode!r}: fixed | reference")
        for name in ("crop_size", "num_points", "candidates"):
            if getattr(self.data, name) <= 0:
                raise ConfigError(f"data.{name}", "must be > 0")
        if self.data.candidates < self.data.num_points:
            raise ConfigError("data.candidates", "must be >= data.num_points")
        if len(self.model.geometry) != 2 or len(self.model.colour) != 2:
            raise ConfigError("model.geometry/colour", "two widths each (the two fusion levels)")
        if len(self.model.fusion) != 2:
            raise ConfigError("model.fusion", "two widths (shared MLP before pooling)")
        return self

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def _checked(name: str, value: Any, hint: Any) -> Any:
    """`value` as the field's type `hint` wants it. YAML 1.1 reads `3e-4` as a string, so
    numbers written that way become floats; any other mismatch is an error naming the field."""
    union = typing.get_origin(hint) in (typing.Union, types.UnionType)
    allowed = typing.get_args(hint) if union else (hint,)
    if value is None:
        if type(None) in allowed:
            return None
        raise ConfigError(name, "must be given (null is not allowed)")
    kind = next(a for a in allowed if a is not type(None))
    origin = typing.get_origin(kind) or kind
    if origin is float and not isinstance(value, bool):
        if isinstance(value, (int, float)):
            return float(value)
        if isinstance(value, str):
            try:
                return float(value)
            except ValueError:
                pass
    elif origin is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    elif origin in (bool, str, dict) and isinstance(value, origin):
        return value
    elif origin is list and isinstance(value, list):
        (item,) = typing.get_args(kind) or (Any,)
        if item is Any:
            return value
        return [_checked(f"{name}[{i}]", v, item) for i, v in enumerate(value)]
    elif origin not in (float, int, bool, str, dict, list):
        return value
    raise ConfigError(name, f"{value!r} is not of type {kind.__name__}")


def _merge(target: Any, values: dict[str, Any], prefix: str) -> None:
    known = {f.name: f for f in dataclasses.fields(target)}
    hints = typing.get_type_hints(type(target))
    for key, value in values.items():
        name = f"{prefix}{key}"
        if key not in known:
            raise ConfigError(name, f"unknown key (known: {', '.join(known)})")
        current = getattr(target, key)
        if dataclasses.is_dataclass(current):
            if not isinstance(value, dict):
                raise ConfigError(name, "expected a mapping")
            _merge(current, value, f"{name}.")
        else:
            setattr(target, key, _checked(name, value, hints[key]))


def _read_yaml(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise ConfigError(str(path), "file not found")
    loaded = yaml.safe_load(path.read_text()) or {}
    if not isinstance(loaded, dict):
        raise ConfigError(str(path), "top level must be a mapping")
    return loaded


def _read_user_config(path: Path, chain: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A user config file; `extends: OTHER.yaml` (relative to it) takes OTHER's values first,
    so a config for other objects restates only what differs."""
    values = _read_yaml(path)
    base = values.pop("extends", None)
    if base is None:
        return values
    base_path = (path.parent / str(base)).resolve()
    if base_path in chain or base_path == path.resolve():
        raise ConfigError(f"{path}: extends", f"{base} extends itself (through {len(chain)} files)")
    return _deep_merged(_read_user_config(base_path, (*chain, path.resolve())), values)


def _deep_merged(base: dict[str, Any], top: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict) and key != "object_names":
            out[key] = _deep_merged(out[key], value)
        else:
            out[key] = value
    return out


def parse_override(text: str) -> dict[str, Any]:
    """`train.lr=3e-4` → {"train": {"lr": 0.0003}} (the value is parsed as YAML)."""
    if "=" not in text:
        raise ConfigError(text, "override must be KEY=VALUE")
    key, raw = text.split("=", 1)
    nested: dict[str, Any] = {}
    node = nested
    parts = key.strip().split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = yaml.safe_load(raw)
    return nested


def load_config(
    preset: str = "compact",
    path: str | Path | None = None,
    overrides: list[str] | None = None,
) -> Config:
    """Preset, then the user file (and the files it extends), then overrides. A user file may
    name its own preset."""
    user = _read_user_config(Path(path)) if path else {}
    preset = user.get("preset", preset)
    preset_file = PRESET_DIR / f"{preset}.yaml"
    if not preset_file.is_file():
        names = sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))
        raise ConfigError("preset", f"{preset!r} is not one of {names}")
    cfg = Config()
    _merge(cfg, _read_yaml(preset_file), "")
    _merge(cfg, user, "")
    for text in overrides or []:
        _merge(cfg, parse_override(text), "")
    cfg.preset = preset
    return cfg.validate()


def config_from_dict(values: dict[str, Any]) -> Config:
    """Rebuilds a config saved with `to_dict` (checkpoints, run folders)."""
    cfg = Config()
    _merge(cfg, values, "")
    return cfg.validate()

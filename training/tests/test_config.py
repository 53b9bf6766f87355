import pytest

from densegrasp_train.cli import main
from densegrasp_train.config import config_from_dict, load_config
from densegrasp_train.errors import ConfigError


def test_presets_and_overrides():
    paper, compact = load_config("paper"), load_config("compact")
    assert paper.model.heads == [640, 256, 128] and paper.train.lr == 1e-4
    assert compact.model.heads == [256, 128] and compact.data.num_points == 500
    cfg = load_config("compact", overrides=["train.lr=0.01", "model.variant=single"])
    assert cfg.train.lr == 0.01 and cfg.model.variant == "single"
    assert config_from_dict(cfg.to_dict()) == cfg


def test_bad_values_are_named():
    with pytest.raises(ConfigError, match="train.lrr"):
        load_config("compact", overrides=["train.lrr=1"])
    with pytest.raises(ConfigError, match="model.variant"):
        load_config("compact", overrides=["model.variant=dense"])
    with pytest.raises(ConfigError, match="preset"):
        load_config("huge")


def test_values_are_checked_against_the_field_types(tmp_path):
    # YAML 1.1 reads 3e-4 as a string: in a file and in --set it still means the number.
    user = tmp_path / "user.yaml"
    user.write_text("train:\n  lr: 3e-4\n  batch_size: 4\n")
    cfg = load_config("compact", user, ["train.w=1.5e-2", "train.refine_lr=null"])
    assert cfg.train.lr == 3e-4 and cfg.train.w == 0.015 and cfg.train.refine_lr is None
    assert isinstance(cfg.train.lr, float) and cfg.train.batch_size == 4
    for override, field in [
        ("train.lr=fast", "train.lr"),
        ("train.batch_size=2.5", "train.batch_size"),
        ("train.batch_size=true", "train.batch_size"),
        ("train.channels_last=1", "train.channels_last"),
        ("model.heads=[256, wide]", r"model.heads\[1\]"),
        ("train.lr=null", "train.lr"),
    ]:
        with pytest.raises(ConfigError, match=field):
            load_config("compact", overrides=[override])


def test_a_config_extends_another_and_restates_only_what_differs(tmp_path):
    (tmp_path / "base.yaml").write_text(
        "preset: compact\ntrain:\n  lr: 2.0e-4\n  batch_size: 4\n"
        "data:\n  objects: [1, 2]\n  object_names: {1: a, 2: b}\n"
    )
    (tmp_path / "mine.yaml").write_text(
        "extends: base.yaml\ntrain:\n  batch_size: 2\n"
        "data:\n  objects: [4, 5]\n  object_names: {4: c, 5: d}\n"
    )
    cfg = load_config("paper", tmp_path / "mine.yaml")
    assert cfg.preset == "compact" and cfg.train.lr == 2.0e-4 and cfg.train.batch_size == 2
    assert cfg.data.objects == [4, 5] and cfg.data.object_names == {4: "c", 5: "d"}
    (tmp_path / "loop.yaml").write_text("extends: loop.yaml\n")
    with pytest.raises(ConfigError, match="extends"):
        load_config("compact", tmp_path / "loop.yaml")
    (tmp_path / "gone.yaml").write_text("extends: nowhere.yaml\n")
    with pytest.raises(ConfigError, match="nowhere.yaml"):
        load_config("compact", tmp_path / "gone.yaml")


def test_cli_reports_bad_data_without_a_traceback(tmp_path, capsys):
    code = main(["train", "--data", str(tmp_path / "nowhere"), "--run-dir", str(tmp_path / "r")])
    assert code == 2
    err = capsys.readouterr().err
    assert "nowhere" in err and "Traceback" not in err


def test_cli_export_checks_its_includes_before_evaluating(tmp_path, capsys):
    """The checkpoint does not exist either: the include error comes first, before any
    checkpoint is loaded or frame evaluated."""
    missing = tmp_path / "curves.csv"
    argv = ["export", "--checkpoint", str(tmp_path / "pose.pt"), "--out", str(tmp_path / "m")]
    argv += ["--seg-checkpoint", str(tmp_path / "seg.pt"), "--eval-frames", "5"]
    code = main([*argv, "--include", str(missing)])
    assert code == 2
    err = capsys.readouterr().err
    assert "curves.csv" in err and "include" in err and "pose.pt" not in err and "seg.pt" not in err

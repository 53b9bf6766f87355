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


def test_cli_reports_bad_data_without_a_traceback(tmp_path, capsys):
    code = main(["train", "--data", str(tmp_path / "nowhere"), "--run-dir", str(tmp_path / "r")])
    assert code == 2
    err = capsys.readouterr().err
    assert "nowhere" in err and "Traceback" not in err

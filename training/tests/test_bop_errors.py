"""Bad datasets fail in the main process, naming the file and the field."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from densegrasp_train.bop import BopDataset
from densegrasp_train.cache import build_cache
from densegrasp_train.errors import DataError


@pytest.fixture
def copy(tiny_dataset, tmp_path):
    root = tmp_path / "bad"
    shutil.copytree(tiny_dataset, root, ignore=shutil.ignore_patterns(".cache"))
    return root


def cache(cfg_factory, root):
    cfg = cfg_factory(f"data.root={root}")
    return build_cache(cfg, BopDataset(root), "train")


def edit_json(path, change):
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


def test_reads_the_tiny_dataset_in_metres(tiny_dataset):
    ds = BopDataset(tiny_dataset)
    assert [o.obj_id for o in ds.objects] == [1, 2, 3]
    assert ds.objects[0].diameter == pytest.approx(2 * np.linalg.norm([0.03, 0.02, 0.012]))
    assert [o.symmetric for o in ds.objects] == [False, True, False]
    frame = ds.frames("train")[0]
    assert 0.3 < frame.instances[0].translation[2] < 0.45  # metres
    assert frame.load_depth().max() < 1.0


def test_missing_depth_file(copy, tiny_config):
    (copy / "train/000000/depth/000003.png").unlink()
    with pytest.raises(DataError) as err:
        cache(tiny_config, copy)
    assert "000003.png" in str(err.value) and err.value.field == "depth"


def test_model_in_metres(copy, tiny_config):
    edit_json(copy / "models/models_info.json", lambda d: d["1"].update(diameter=0.076))
    with pytest.raises(DataError) as err:
        BopDataset(copy)
    assert "models_info.json" in str(err.value) and err.value.field == "1.diameter"


def test_pose_in_metres(copy):
    def to_metres(d):
        d["2"][1]["cam_t_m2c"] = [x / 1000 for x in d["2"][1]["cam_t_m2c"]]

    edit_json(copy / "train/000000/scene_gt.json", to_metres)
    with pytest.raises(DataError) as err:
        BopDataset(copy).frames("train")
    assert "scene_gt.json" in str(err.value) and err.value.field == "2[1].cam_t_m2c"


def test_unknown_object_id(copy):
    edit_json(copy / "train/000000/scene_gt.json", lambda d: d["0"][0].update(obj_id=42))
    with pytest.raises(DataError) as err:
        BopDataset(copy).frames("train")
    assert err.value.field == "0[0].obj_id" and "42" in str(err.value)


def test_empty_mask(copy, tiny_config):
    path = copy / "train/000000/mask_visib/000001_000000.png"
    Image.fromarray(np.zeros((64, 64), np.uint8)).save(path)
    with pytest.raises(DataError) as err:
        cache(tiny_config, copy)
    assert "000001_000000.png" in str(err.value) and "empty" in str(err.value)


SHARED_LMO = Path(__file__).resolve().parents[2] / ".." / "shared" / "assets" / "lmo"


@pytest.mark.skipif(not SHARED_LMO.is_dir(), reason="../shared/assets/lmo not present")
def test_reads_linemod_occluded_in_bop_format():
    """A real BOP dataset: PLY with normals and colours, mm → m, 200 images, 1517 instances."""
    ds = BopDataset(SHARED_LMO)
    assert [o.obj_id for o in ds.objects] == [1, 5, 6, 8, 9, 10, 11, 12]
    ape = ds.objects[0]
    assert 0.09 < ape.diameter < 0.11  # 102.1 mm
    extent = ape.points.max(0) - ape.points.min(0)
    assert 0.5 * ape.diameter < np.linalg.norm(extent) < 1.8 * ape.diameter
    frames = ds.frames("test")
    assert len(frames) == 200 and sum(len(f.instances) for f in frames) == 1517
    assert all(0.3 < i.translation[2] < 2.0 for f in frames for i in f.instances)


def test_object_subset_drops_other_instances(tiny_dataset):
    ds = BopDataset(tiny_dataset, [1, 3], {1: "flat_box"})
    assert [o.obj_id for o in ds.objects] == [1, 3] and ds.class_of == {1: 0, 3: 1}
    assert ds.objects[0].name == "flat_box" and ds.objects[1].name == "obj_000003"
    ids = {i.obj_id for f in ds.frames("train") for i in f.instances}
    assert ids == {1, 3}
    with pytest.raises(DataError, match="data.objects"):
        BopDataset(tiny_dataset, [1, 7])

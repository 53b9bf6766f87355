"""Export of a tiny trained model: ONNX parity, manifest, and the golden file replayed
through onnxruntime the way the Rust runtime will (the contract, independently coded)."""

import json

import numpy as np
import onnxruntime as ort
import pytest
import torch
import yaml
from PIL import Image

from densegrasp_train.errors import DataError
from densegrasp_train.export import (
    MODEL_FOLDER_ENTRIES,
    check_includes,
    export_model,
    synthesis_sources,
)
from densegrasp_train.train import train


def quat_to_matrix(q):
    w, x, y, z = np.asarray(q, np.float64) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def contract_inputs(rgb, depth, mask, cam, m):
    """docs/model-contract.md pre-processing, written out again without the package."""
    s_out, n_pts = m["crop_size"], m["num_points"]
    ys, xs = np.nonzero(mask)
    c = ((xs.min() + xs.max() + 1) / 2, (ys.min() + ys.max() + 1) / 2)
    s = m["crop_margin"] * max(xs.max() - xs.min() + 1, ys.max() - ys.min() + 1)
    x0, y0 = c[0] - s / 2, c[1] - s / 2
    crop = np.zeros((s_out, s_out, 3), np.uint8)
    for j in range(s_out):
        for i in range(s_out):
            u = int(np.floor(x0 + (i + 0.5) * (s / s_out)))
            v = int(np.floor(y0 + (j + 0.5) * (s / s_out)))
            if 0 <= u < rgb.shape[1] and 0 <= v < rgb.shape[0]:
                crop[j, i] = rgb[v, u]
    vs, us = np.nonzero(mask & (depth > 0))
    n = len(us)
    pick = [(k * n) // n_pts if n >= n_pts else k % n for k in range(n_pts)]
    us, vs = us[pick], vs[pick]
    z = depth[vs, us]
    points = np.stack([(us - cam["cx"]) * z / cam["fx"], (vs - cam["cy"]) * z / cam["fy"], z], 1)
    ci = np.clip(np.floor((us + 0.5 - x0) * s_out / s), 0, s_out - 1).astype(np.int64)
    cj = np.clip(np.floor((vs + 0.5 - y0) * s_out / s), 0, s_out - 1).astype(np.int64)
    norm = m["image_normalisation"]
    x = (crop / 255.0 - np.array(norm["mean"])) / np.array(norm["std"])
    return x.transpose(2, 0, 1).astype(np.float32), points, cj * s_out + ci


def test_export_parity_and_golden_replay(tiny_config, tmp_path):
    cfg = tiny_config("train.epochs=2", "train.refine_threshold=10.0", "train.seg_epochs=1")
    first = train(cfg, tmp_path / "run")
    pose = train(cfg, tmp_path / "more", max_steps=1, init_from=first)  # a chain of two runs
    seg = train(cfg, tmp_path / "run", stage_name="segmentation")
    out = tmp_path / "model"
    manifest = export_model(pose, seg, out)
    assert max(manifest["provenance"]["parity_max_abs"].values()) <= 1e-4
    assert {p.name for p in out.iterdir()} == MODEL_FOLDER_ENTRIES
    provenance, first_steps = (
        manifest["provenance"],
        torch.load(first, weights_only=False)["position"]["step"],
    )
    assert [run["checkpoint"] for run in provenance["lineage"]] == [str(first)]
    assert provenance["steps"] == 1 and provenance["steps_in_all"] == first_steps + 1
    m = yaml.safe_load((out / "manifest.yaml").read_text())
    assert [o["id"] for o in m["objects"]] == [1, 2, 3] and m["refine_iterations"] == 2
    assert np.loadtxt(out / m["objects"][0]["points"]).shape[1] == 3
    est = ort.InferenceSession(str(out / "estimator.onnx"))
    ref = ort.InferenceSession(str(out / "refiner.onnx"))
    assert [i.shape for i in est.get_inputs()][1] == [est.get_inputs()[1].shape[0], 32, 3]

    golden = json.loads((out / "golden" / "golden.json").read_text())
    g = out / "golden"
    rgb = np.asarray(Image.open(g / "rgb.png"))
    depth_f32 = (np.asarray(Image.open(g / "depth.png")).astype(np.float64) * 1e-3).astype(
        np.float32
    )
    depth = depth_f32.astype(np.float64)
    checked = 0
    for obj in golden["objects"]:
        if "choose" not in obj:
            continue
        mask = np.asarray(Image.open(g / obj["mask"])) > 0
        crop, points, choose = contract_inputs(rgb, depth, mask, golden["camera"], m)
        assert choose.tolist() == obj["choose"]
        assert np.array_equal(points.astype(np.float32), np.asarray(obj["points"], np.float32))
        cls = [o["id"] for o in m["objects"]].index(obj["obj_id"])
        feeds = {
            "rgb_crop": crop[None],
            "points": points[None].astype(np.float32),
            "choose": choose[None],
            "obj_index": np.array([cls]),
        }
        rot, trans, conf, emb = est.run(None, feeds)
        best = int(conf[0].argmax())
        assert np.allclose(rot[0, best], obj["per_pixel"]["rotation_wxyz"], atol=1e-4)
        assert np.allclose(trans[0, best], obj["per_pixel"]["translation"], atol=1e-4)
        r, t = quat_to_matrix(rot[0, best]), trans[0, best].astype(np.float64)
        for it in obj["iterations"]:
            local = ((points - t) @ r).astype(np.float32)
            dq, dt = ref.run(
                None, {"points": local[None], "embedding": emb, "obj_index": np.array([cls])}
            )
            r, t = r @ quat_to_matrix(dq[0]), r @ dt[0] + t
            assert np.allclose(t, it["translation"], atol=1e-4)
            assert np.allclose(r, quat_to_matrix(it["rotation_wxyz"]), atol=1e-4)
        checked += 1
    assert checked >= 1
    labels = np.asarray(Image.open(g / "labels.png"))
    assert labels.shape == rgb.shape[:2] and labels.max() <= 3

    again = tmp_path / "again"  # an include may not replace one of the model's own files
    with pytest.raises(DataError, match="manifest.yaml is a file of the model folder"):
        export_model(pose, seg, again, extra_files=[out / "manifest.yaml"])
    assert not again.exists() and not (tmp_path / "again.tmp").exists()
    with pytest.raises(DataError, match="points is a file of the model folder"):
        check_includes([make_file(tmp_path / "points")])


def make_file(path):
    path.write_text("x")
    return path


def test_export_refuses_a_missing_include_before_writing(tmp_path):
    out = tmp_path / "model"
    with pytest.raises(DataError, match=r"curves\.csv.*include"):
        export_model(tmp_path / "pose.pt", None, out, extra_files=[tmp_path / "curves.csv"])
    assert not out.exists() and not (tmp_path / "model.tmp").exists()


def test_provenance_names_the_meshes_a_synthesized_dataset_came_from(tmp_path):
    assert synthesis_sources(tmp_path, None) == {}
    (tmp_path / "synth_config.yaml").write_text(
        "objects: {dir: /assets/ycb16k, unit: m, names: [], ids: [], masses: {}, "
        "geometry_only: false}\ndistractors: builtin\nrandomization: {surfaces: {textured: 0.8}}\n"
    )
    sources = synthesis_sources(tmp_path, "CC BY 4.0")
    assert sources["source_meshes"]["objects"]["dir"] == "/assets/ycb16k"
    assert sources["source_meshes"]["distractors"] == "builtin"
    assert sources["source_meshes"]["randomized"] is True
    assert sources["meshes_licence"] == "CC BY 4.0"

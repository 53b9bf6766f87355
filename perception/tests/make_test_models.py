"""Writes a tiny model folder (manifest + three ONNX files + points) with analytic behaviour,
for the Rust runtime's loading, shape-check and pipeline tests.

usage: make_test_models.py OUT_ROOT
writes one folder per variant: OUT_ROOT/{ok, wrong_points, wrong_dtype, wrong_name}

Networks (N = 16 points, S = 8 crop, E = 6, segmentation 24 x 32, two objects):
- segmentation: logits = [0, x_R - x_G - 1, x_G - x_R - 1] per pixel of the normalised image,
  so red pixels are class 1, green class 2, everything else background.
- estimator: rotation = 90 deg about z for every point; translation = the point itself;
  confidence = sigmoid(z); embedding = [points^T ; rgb_crop gathered at choose].
- refiner: rotation = 90 deg about x; translation = mean of the object-frame points.
"""
import math
import sys
from pathlib import Path

import numpy as np
import onnx
import yaml
from onnx import TensorProto, helper, numpy_helper

N, S, E, H, W = 16, 8, 6, 24, 32


def save(graph, path):
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, path)


def const(name, array):
    return numpy_helper.from_array(np.asarray(array), name)


def segmentation(path):
    weights = np.zeros((3, 3, 1, 1), np.float32)
    weights[1, :, 0, 0] = [1, -1, 0]
    weights[2, :, 0, 0] = [-1, 1, 0]
    bias = np.array([0, -1, -1], np.float32)
    graph = helper.make_graph(
        [helper.make_node("Conv", ["rgb", "w", "b"], ["logits"])],
        "segmentation",
        [helper.make_tensor_value_info("rgb", TensorProto.FLOAT, [1, 3, H, W])],
        [helper.make_tensor_value_info("logits", TensorProto.FLOAT, [1, 3, H, W])],
        [const("w", weights), const("b", bias)],
    )
    save(graph, path)


def per_point_constant(name, values, like, out):
    """Broadcasts `values` to [B, N, len(values)] using the batch of `like` ([B, N, 3])."""
    return [
        helper.make_node("Slice", [like, "zero1", "one1", "two1"], [f"{name}_col"]),  # [B, N, 1]
        helper.make_node("Mul", [f"{name}_col", "zero_f"], [f"{name}_zeros"]),
        helper.make_node("Add", [f"{name}_zeros", name], [out]),
    ]


def estimator(path, variant):
    n_points = 10 if variant == "wrong_points" else N
    choose_type = TensorProto.INT32 if variant == "wrong_dtype" else TensorProto.INT64
    conf_name = "score" if variant == "wrong_name" else "confidence"
    quat_z = [math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)]
    nodes = per_point_constant("quat", quat_z, "points", "rotation")
    nodes += [
        helper.make_node("Identity", ["points"], ["translation"]),
        helper.make_node("Slice", ["points", "two1", "three1", "two1"], ["z"]),
        helper.make_node("Squeeze", ["z", "two1"], ["z_flat"]),
        helper.make_node("Sigmoid", ["z_flat"], [conf_name]),
        helper.make_node("Transpose", ["points"], ["points_t"], perm=[0, 2, 1]),
        helper.make_node("Reshape", ["rgb_crop", "flat_shape"], ["crop_flat"]),
        helper.make_node("Cast", ["choose"], ["choose64"], to=TensorProto.INT64),
        helper.make_node("Unsqueeze", ["choose64", "one1"], ["choose_1"]),
        helper.make_node("Shape", ["points_t"], ["pt_shape"]),
        helper.make_node("Expand", ["choose_1", "pt_shape"], ["choose_3"]),
        helper.make_node("GatherElements", ["crop_flat", "choose_3"], ["colour"], axis=2),
        helper.make_node("Concat", ["points_t", "colour"], ["embedding"], axis=1),
    ]
    inits = [
        const("quat", np.array(quat_z, np.float32)),
        const("zero_f", np.array(0.0, np.float32)),
        const("zero1", np.array([0], np.int64)),
        const("one1", np.array([1], np.int64)),
        const("two1", np.array([2], np.int64)),
        const("three1", np.array([3], np.int64)),
        const("flat_shape", np.array([0, 3, S * S], np.int64)),
    ]
    graph = helper.make_graph(
        nodes,
        "estimator",
        [
            helper.make_tensor_value_info("rgb_crop", TensorProto.FLOAT, ["B", 3, S, S]),
            helper.make_tensor_value_info("points", TensorProto.FLOAT, ["B", n_points, 3]),
            helper.make_tensor_value_info("choose", choose_type, ["B", n_points]),
            helper.make_tensor_value_info("obj_index", TensorProto.INT64, ["B"]),
        ],
        [
            helper.make_tensor_value_info("rotation", TensorProto.FLOAT, ["B", n_points, 4]),
            helper.make_tensor_value_info("translation", TensorProto.FLOAT, ["B", n_points, 3]),
            helper.make_tensor_value_info(conf_name, TensorProto.FLOAT, ["B", n_points]),
            helper.make_tensor_value_info("embedding", TensorProto.FLOAT, ["B", E, n_points]),
        ],
        inits,
    )
    save(graph, path)


def refiner(path):
    quat_x = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]
    nodes = [
        helper.make_node("ReduceMean", ["points"], ["translation"], axes=[1], keepdims=0),
        helper.make_node("Slice", ["translation", "zero1", "one1", "one1"], ["t_col"]),
        helper.make_node("Mul", ["t_col", "zero_f"], ["zeros"]),
        helper.make_node("Add", ["zeros", "quat"], ["rotation"]),
    ]
    inits = [
        const("quat", np.array(quat_x, np.float32)),
        const("zero_f", np.array(0.0, np.float32)),
        const("zero1", np.array([0], np.int64)),
        const("one1", np.array([1], np.int64)),
    ]
    graph = helper.make_graph(
        nodes,
        "refiner",
        [
            helper.make_tensor_value_info("points", TensorProto.FLOAT, ["B", N, 3]),
            helper.make_tensor_value_info("embedding", TensorProto.FLOAT, ["B", E, N]),
            helper.make_tensor_value_info("obj_index", TensorProto.INT64, ["B"]),
        ],
        [
            helper.make_tensor_value_info("rotation", TensorProto.FLOAT, ["B", 4]),
            helper.make_tensor_value_info("translation", TensorProto.FLOAT, ["B", 3]),
        ],
        inits,
    )
    save(graph, path)


VARIANTS = ["ok", "wrong_points", "wrong_dtype", "wrong_name"]


def write_folder(out, variant):
    (out / "points").mkdir(parents=True, exist_ok=True)
    segmentation(out / "segmentation.onnx")
    estimator(out / "estimator.onnx", variant)
    refiner(out / "refiner.onnx")
    objects = []
    for obj_id, name in [(1, "red_cube"), (2, "green_cube")]:
        corners = np.array([[x, y, z] for x in (-0.02, 0.02) for y in (-0.02, 0.02) for z in (-0.02, 0.02)])
        rel = f"points/obj_{obj_id:06d}.xyz"
        np.savetxt(out / rel, corners, fmt="%.6f")
        objects.append({"id": obj_id, "name": name, "symmetric": False, "diameter": 0.0693, "points": rel})
    manifest = {
        "format_version": 1,
        "objects": objects,
        "num_points": N,
        "crop_size": S,
        "crop_margin": 1.2,
        "embedding_dim": E,
        "image_normalisation": {"mean": [0.485, 0.456, 0.406], "std": [0.229, 0.224, 0.225]},
        "segmentation": {"file": "segmentation.onnx", "input_height": H, "input_width": W},
        "estimator": {"file": "estimator.onnx"},
        "refiner": {"file": "refiner.onnx"},
        "refine_iterations": 2,
        "provenance": {"data": "analytic test networks", "seed": 0},
        "metrics": {},
    }
    (out / "manifest.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False))


if __name__ == "__main__":
    for name in VARIANTS:
        write_folder(Path(sys.argv[1]) / name, name)

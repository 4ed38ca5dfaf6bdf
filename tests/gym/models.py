"""Tiny fixed ONNX policies for the tests, built with onnx's helpers (no training): a steering
law that a test can predict, in the learned observation's layout."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def steering_model(path: Path, sectors: int = 8, sonars: int = 10, speed: float = 0.25, gain: float = 1.5,
                   names: tuple[str, ...] = ("sectors", "sonar", "goal", "points", "velocity")) -> Path:  # fmt: skip
    """v = ``speed``; w = ``gain`` times the lateral offset (y, chair frame) of the leg's goal:
    drives at the goal, which a door's far control point on its axis makes a door pass."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    shapes = {"sectors": [sectors], "sonar": [sonars], "goal": [2], "points": [2, 2], "velocity": [2]}
    inputs = [helper.make_tensor_value_info(name, TensorProto.FLOAT, ["batch", *shapes.get(name, [2])])
              for name in names]  # fmt: skip
    weights = numpy_helper.from_array(np.array([[0.0, 0.0], [0.0, gain]], np.float32), "weights")
    bias = numpy_helper.from_array(np.array([speed, 0.0], np.float32), "bias")
    goal = "goal" if "goal" in names else names[0]
    nodes = [helper.make_node("MatMul", [goal, "weights"], ["steer"]),
             helper.make_node("Add", ["steer", "bias"], ["action"])]  # fmt: skip
    output = helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", 2])
    graph = helper.make_graph(nodes, "steering", inputs, [output], initializer=[weights, bias])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    path.write_bytes(model.SerializeToString())
    return path

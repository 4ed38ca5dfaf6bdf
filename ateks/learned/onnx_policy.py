"""A policy exported to ONNX, run with onnxruntime on one thread (the same numbers at any load).

The model takes one float32 input per observation key (:data:`ateks.learned.layout.KEYS`), each with
a batch axis first, and its first output is the action, shape (batch, 2): (v, w).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from ateks.learned.layout import KEYS, check_layout, shapes


class OnnxPolicy:
    """A loaded model whose inputs have been checked against the observation layout."""

    def __init__(self, path: Path):
        import onnxruntime

        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = 1
        try:
            self.session = onnxruntime.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own exception types for a bad file
            raise ValueError(f"{path} is not an ONNX model onnxruntime can run: {_first_line(exc)}") from None
        self.path = path
        self.inputs = {i.name: tuple(i.shape[1:]) for i in self.session.get_inputs()}
        self.output = self.session.get_outputs()[0]
        problems = [p for p in check_layout(self.inputs, 0, 0) if not _varies(p)]
        if problems or any(len(i.shape) < 1 for i in self.session.get_inputs()):
            raise ValueError(f"{path} does not take the learned observation: {'; '.join(problems)}")
        width = self.output.shape[-1] if self.output.shape else None
        if isinstance(width, int) and width != 2:
            raise ValueError(f"{path}: its first output {self.output.name!r} has {width} values, not (v, w)")

    def problems(self, sectors: int, sonars: int) -> list[str]:
        """Where the model's inputs differ from the observation of a chair with ``sectors``
        sectors and ``sonars`` sonars; empty when it fits."""
        fixed = {key: tuple(d if isinstance(d, int) else wanted for d, wanted in zip(shape, shapes(sectors, sonars)[key], strict=False))
                 for key, shape in self.inputs.items() if key in KEYS}  # fmt: skip
        return [f"{self.path}: {p}" for p in check_layout({**self.inputs, **fixed}, sectors, sonars)]

    def __call__(self, seen: dict[str, np.ndarray]) -> tuple[float, float]:
        """(v, w) for one observation."""
        feed = {key: np.asarray(seen[key], np.float32)[None] for key in self.inputs}
        action = np.asarray(self.session.run([self.output.name], feed)[0], float).reshape(-1)
        return float(action[0]), float(action[1])


def _varies(problem: str) -> bool:
    """A problem about the sector or sonar count, which only the run knows (checked there)."""
    return problem.startswith(("input 'sectors'", "input 'sonar'"))


def _first_line(exc: Exception) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]


@lru_cache(maxsize=16)
def _cached(path: Path, stamp: tuple[int, int]) -> OnnxPolicy:
    return OnnxPolicy(path)


def load_policy(path: Path) -> OnnxPolicy:
    """The model at ``path`` (loaded once per file version); ValueError when it is missing, not
    ONNX, or does not take the learned observation."""
    if not path.is_file():
        raise ValueError(f"model file {path} not found")
    found = path.stat()
    return _cached(path.resolve(), (found.st_mtime_ns, found.st_size))

"""Golden runs: per-tick digests of a few seeded runs, to hold speed work to the same bits.

Each tick of each run gives four short digests: the Kinect cloud, the grid counts (eq. 6), the
sector table (Table II) and the trajectory (true pose, estimate, command, encoders). A change
that only makes things faster must leave every one of them as it was; ``tests/test_golden.py``
compares them and names the first tick and the first part that differ.

Bits depend on the machine's vector units and on the numeric libraries (numpy picks SIMD loops
at run time), so the file records both and the test compares only where they match. After a
change that is meant to move the bits, write the file again and say so in the commit::

    python -m tests.golden
"""

from __future__ import annotations

import hashlib
import json
import sys
from importlib.metadata import version
from pathlib import Path

import numpy as np

from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import run_scenario

GOLDEN_FILE = Path(__file__).with_name("golden_runs.json")
#: (name, scenario file, Kinect resolution): the doorway and corridor of scenario 1 at two
#: resolutions, and a manoeuvre into a 1.1 m aisle (footprint lattice and tracker).
RUNS = (
    ("scenario1_160x120", "worlds/teknopark/scenario1.yaml", (160, 120)),
    ("scenario1_640x480", "worlds/teknopark/scenario1.yaml", (640, 480)),
    ("aisles_in_160x120", "worlds/aisles/scenario_in.yaml", (160, 120)),
)
PARTS = ("cloud", "counts", "sectors", "trajectory")
LIBRARIES = ("numpy", "numba", "llvmlite", "pymunk", "scipy")


def machine() -> dict[str, object]:
    """What the bits depend on besides our code: the CPU features numpy dispatches on, the
    numeric libraries' versions."""
    from numpy._core._multiarray_umath import __cpu_features__

    return {"cpu_features": sorted(k for k, on in __cpu_features__.items() if on),
            "libraries": {name: version(name) for name in LIBRARIES}}  # fmt: skip


def _short(*arrays: np.ndarray) -> str:
    digest = hashlib.sha256()
    for array in arrays:
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()[:16]


def _xyt(pose) -> tuple[float, float, float]:
    return pose.x, pose.y, pose.theta


def tick_digests(scenario_file: str, kinect: tuple[int, int]) -> dict[str, list[str]]:
    """The four digests of every tick of one run (the scenario's own seed)."""
    scenario = load_scenario(REPO_ROOT / scenario_file)
    digests: dict[str, list[str]] = {part: [] for part in PARTS}

    def record(tick) -> None:
        percept = tick.percepts.get(scenario.perception)
        sectors = percept.sectors
        digests["cloud"].append(_short(tick.frame.cloud))
        digests["counts"].append(_short(percept.counts))
        digests["sectors"].append(_short(sectors.bisector, sectors.count, sectors.mean_range))
        digests["trajectory"].append(_short(np.float64([
            tick.time, *_xyt(tick.true_pose), *_xyt(tick.pose_estimate), tick.v_cmd, tick.w_cmd,
            tick.measured_v, tick.measured_w])))  # fmt: skip

    run_scenario(scenario, kinect=kinect, progress=record)
    return digests


def write() -> None:
    runs = {name: tick_digests(file, kinect) for name, file, kinect in RUNS}
    GOLDEN_FILE.write_text(json.dumps({"machine": machine(), "runs": runs}) + "\n")
    ticks = ", ".join(f"{name} {len(run['trajectory'])} ticks" for name, run in runs.items())
    print(f"wrote {GOLDEN_FILE.relative_to(REPO_ROOT)}: {ticks}", file=sys.stderr)


if __name__ == "__main__":
    write()

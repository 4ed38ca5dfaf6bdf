"""``ateks bench sensors``: the Kinect at two resolutions, a sonar scan and a physics step."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ateks.bench.timing import POSES, median_seconds
from ateks.files.resources import DEFAULT_WORLD
from ateks.sim import (
    ChairSpec,
    Kinect,
    KinectSpec,
    PhysicsWorld,
    SonarRing,
    SonarSpec,
    compile_obstacles,
    load_world,
)


def bench_sensors(world_path: Path = DEFAULT_WORLD, repeats: int = 200) -> dict[str, float]:
    """Kinect at two resolutions, one sonar scan and one physics step with the AKBL controller."""
    obstacles = compile_obstacles(load_world(world_path))
    rng = np.random.default_rng(0)
    figures = {}
    for width, height in ((640, 480), (160, 120)):
        kinect = Kinect(KinectSpec(width=width, height=height), obstacles, rng)
        seconds = median_seconds(lambda i, k=kinect: k.render(POSES[i % len(POSES)]), repeats)
        figures[f"kinect_{width}x{height}_ms"] = seconds * 1e3
    sonar = SonarRing(SonarSpec(), obstacles, rng)
    figures["sonar_scan_ms"] = median_seconds(lambda i: sonar.scan(POSES[i % len(POSES)]),
                                              repeats * 5) * 1e3  # fmt: skip
    physics = PhysicsWorld(obstacles, ChairSpec())
    physics.set_pose(POSES[1])
    figures["physics_step_us"] = median_seconds(lambda i: physics.step(0.3, 0.05),
                                                repeats * 10) * 1e6  # fmt: skip
    return figures

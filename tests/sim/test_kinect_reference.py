"""The Kinect's culled, bound-ordered render against a brute-force one that tries every primitive.

The kernel skips primitives outside a column's azimuth span and stops at the first one whose lower
bound cannot beat the nearest hit; neither shortcut may change a pixel.
"""

import math

import numpy as np
import pytest

from ateks.files.resources import DEFAULT_WORLD
from ateks.geometry import Pose2D
from ateks.sim import KinectSpec, compile_obstacles, load_world
from ateks.sim.kinect import Kinect
from ateks.sim.obstacles import KINECT_VISIBLE, RECT
from ateks.sim.raycast import entry_exit


def brute_force_depths(kinect: Kinect, pose: Pose2D) -> np.ndarray:
    """Depth of every pixel (row-major; nan where nothing is in range), every primitive tried."""
    obs = kinect.obstacles
    ox, oy, oz = kinect.camera_origin(pose)
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ kinect.to_robot[:3, :3]
    prims = obs.visible_to(KINECT_VISIBLE)
    depths = []
    for yn in kinect.yn:
        for xn in kinect.xn:
            dx, dy, dz = rot @ np.array([xn, yn, 1.0])
            hits = [-oz / dz] if dz < 0 else []
            for k in prims:
                rx, ry = ox - obs.center[k, 0], oy - obs.center[k, 1]
                if obs.kind[k] == RECT:
                    rx, ry = rx * obs.cos[k] + ry * obs.sin[k], -rx * obs.sin[k] + ry * obs.cos[k]
                t_in, t_out, _ = entry_exit(int(obs.kind[k]), rx, ry, obs.half[k, 0],
                                            obs.half[k, 1], obs.cos[k], obs.sin[k], dx, dy)  # fmt: skip
                if not math.isfinite(t_in):
                    continue
                z_lo, z_hi = obs.z[k]
                if dz == 0:
                    band = (t_in, t_out) if z_lo <= oz <= z_hi else (1.0, 0.0)
                else:
                    band = sorted(((z_lo - oz) / dz, (z_hi - oz) / dz))
                start, stop = max(t_in, band[0]), min(t_out, band[1])
                if start <= stop:
                    hits.append(start)
            depth = min(hits, default=math.inf)
            valid = kinect.spec.min_range <= depth < kinect.spec.max_range
            depths.append(depth if valid else math.nan)
    return np.array(depths)


@pytest.mark.parametrize("seed", range(4))
def test_culled_render_matches_brute_force_in_the_teknopark_world(seed):
    spec = KinectSpec(width=48, height=36, noise=False, quantization=False)
    obstacles = compile_obstacles(load_world(DEFAULT_WORLD))
    kinect = Kinect(spec, obstacles, np.random.default_rng(0))
    rng = np.random.default_rng(seed)
    for _ in range(6):
        pose = Pose2D(
            rng.uniform(0.0, 24.0), rng.uniform(0.0, 14.0), rng.uniform(-math.pi, math.pi)
        )
        expected = brute_force_depths(kinect, pose)
        cloud = kinect.render(pose)
        assert len(cloud) == np.isfinite(expected).sum(), pose
        np.testing.assert_allclose(cloud[:, 2], expected[np.isfinite(expected)], atol=2e-5)


def test_a_wound_heading_renders_the_same_frame():
    """Headings from the physics accumulate whole turns; the frame must not depend on them."""
    obstacles = compile_obstacles(load_world(DEFAULT_WORLD))
    kinect = Kinect(KinectSpec(noise=False), obstacles, np.random.default_rng(0))
    plain = kinect.render(Pose2D(4.0, 7.1, 0.3))
    wound = kinect.render(Pose2D(4.0, 7.1, 0.3 + 20 * math.pi))
    assert len(plain) == len(wound) > 100_000
    np.testing.assert_allclose(plain, wound, atol=1e-4)

"""A 2.5D Kinect v1: depth pixels ray-cast against prisms (2D footprints with height bands).

Per tick, each image column gets the short list of primitives inside its azimuth span (an exact
angular-overlap test); each pixel then intersects its own 3D ray with those prisms (side, top or
bottom face) and with the floor, nearest first. Depth is planar Z; noise follows Nguyen et al.
(2012) and disparity quantisation (both applied inside the render loop; rows render in parallel). Points come back in the optical camera frame (x right, y down,
z forward), float32, invalid pixels dropped.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.geometry import MountPose, Pose2D
from ateks.sim.obstacles import KINECT_VISIBLE, RECT, Obstacles
from ateks.sim.raycast import entry_exit, footprint_distance


class KinectSpec(BaseModel):
    """Kinect v1 defaults; ``noise`` and ``quantization`` switch the error model on and off."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    width: int = Field(640, ge=2, le=640)
    height: int = Field(480, ge=2, le=480)
    hfov_deg: float = Field(57.0, gt=0, lt=180)
    vfov_deg: float = Field(43.0, gt=0, lt=180)
    min_range: float = Field(0.8, gt=0, description="nearest valid depth [m] (0.4 in near mode)")
    max_range: float = Field(4.0, gt=0, description="farthest valid depth [m] (3.0 in near mode)")
    mount: MountPose = MountPose(x=0.35, y=0.0, z=1.0, tilt=math.radians(15.0))
    noise: bool = True
    quantization: bool = True
    disparity_step: float = Field(0.00307, gt=0, description="depth step / z^2 [1/m]")

    @model_validator(mode="after")
    def _range_order(self) -> KinectSpec:
        if self.max_range <= self.min_range:
            raise ValueError("max_range must exceed min_range")
        return self


@numba.njit(cache=True, nogil=True)
def depth_sigma(depth):
    """Axial noise of Nguyen et al. 2012: 0.0012 + 0.0019 (z - 0.4)^2 metres."""
    return 0.0012 + 0.0019 * (depth - 0.4) ** 2


@numba.njit(cache=True, nogil=True, inline="always")
def _unit_normal(seed, index):
    """Approximately standard-normal noise from a counter-based hash (splitmix64).

    The sum of four 16-bit uniforms (Irwin-Hall) rescaled to unit variance: cheap, independent of
    the order pixels are visited in, and bounded at +-3.46 sigma.
    """
    z = seed + np.uint64(index + 1) * np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    mask = np.uint64(0xFFFF)
    total = (
        (z & mask)
        + ((z >> np.uint64(16)) & mask)
        + ((z >> np.uint64(32)) & mask)
        + ((z >> np.uint64(48)) & mask)
    )
    return (np.float64(total) / 65536.0 - 2.0) * 1.7320508075688772


@numba.njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def _render(dir_f, dir_l, slope, hscale, xn, yn, col_mid, col_half, cam_x, cam_y, cam_z, yaw,
            kind, cx, cy, hx, hy, pc, ps, zmin, zmax, near, ang_mid, ang_half,
            min_depth, max_depth, noise_seed, noise, quant_step, out):  # fmt: skip
    height, width = dir_f.shape
    n_prims = kind.shape[0]
    cy_, sy_ = math.cos(yaw), math.sin(yaw)
    local_x = np.empty(n_prims)
    local_y = np.empty(n_prims)
    for k in range(n_prims):
        rx = cam_x - cx[k]
        ry = cam_y - cy[k]
        if kind[k] == 0:
            local_x[k] = rx * pc[k] + ry * ps[k]
            local_y[k] = -rx * ps[k] + ry * pc[k]
        else:
            local_x[k] = rx
            local_y[k] = ry
    candidates = np.empty((width, n_prims), np.int32)
    n_candidates = np.zeros(width, np.int32)
    for u in range(width):
        mid = col_mid[u] + yaw
        for k in range(n_prims):
            diff = (mid - ang_mid[k] + math.pi) % (2.0 * math.pi) - math.pi
            if abs(diff) <= col_half[u] + ang_half[k] + 1e-9:
                candidates[u, n_candidates[u]] = k
                n_candidates[u] += 1
    row_count = np.zeros(height, np.int64)
    half = (height + 1) // 2
    for k in numba.prange(height):
        # Interleave the top and bottom of the image so each thread gets sky, walls and floor.
        v = k // 2 if k % 2 == 0 else half + k // 2
        n = v * width
        for u in range(width):
            f = dir_f[v, u]
            l_ = dir_l[v, u]
            dx = cy_ * f - sy_ * l_
            dy = sy_ * f + cy_ * l_
            s = slope[v, u]
            best = max_depth * hscale[v, u]
            found = False
            if s < 0.0:
                t_floor = -cam_z / s
                if t_floor < best:
                    best = t_floor
                    found = True
            for c in range(n_candidates[u]):
                k = candidates[u, c]
                if near[k] >= best:
                    break
                t_in, t_out, _ = entry_exit(kind[k], local_x[k], local_y[k], hx[k], hy[k], pc[k],
                                          ps[k], dx, dy)  # fmt: skip
                if t_in >= best:
                    continue
                z_in = cam_z + s * t_in
                z_out = cam_z + s * t_out
                if zmin[k] <= z_in <= zmax[k]:
                    t = t_in
                elif z_in > zmax[k] and z_out <= zmax[k]:
                    t = (zmax[k] - cam_z) / s
                elif z_in < zmin[k] and z_out >= zmin[k]:
                    t = (zmin[k] - cam_z) / s
                else:
                    continue
                if t < best:
                    best = t
                    found = True
            if not found:
                continue
            depth = best / hscale[v, u]
            if noise:
                depth += depth_sigma(depth) * _unit_normal(noise_seed, v * width + u)
            if quant_step > 0.0:
                depth = 1.0 / (round(1.0 / (depth * quant_step)) * quant_step)
            if depth < min_depth or depth > max_depth:
                continue
            out[n, 0] = depth * xn[v, u]
            out[n, 1] = depth * yn[v, u]
            out[n, 2] = depth
            n += 1
        row_count[v] = n - v * width
    total = 0
    for v in range(height):  # rows move down only, so compacting in order never overwrites
        start = v * width
        if total != start:
            out[total : total + row_count[v]] = out[start : start + row_count[v]]
        total += row_count[v]
    return total


class Kinect:
    """Renders point clouds from a pose in a world; deterministic for a given generator."""

    def __init__(self, spec: KinectSpec, obstacles: Obstacles, rng: np.random.Generator):
        self.spec = spec
        self.obstacles = obstacles
        self.rng = rng
        self.visible = obstacles.visible_to(KINECT_VISIBLE)
        self.to_robot = spec.mount.camera_to_robot_matrix()
        w, h = spec.width, spec.height
        fx = (w / 2) / math.tan(math.radians(spec.hfov_deg) / 2)
        fy = (h / 2) / math.tan(math.radians(spec.vfov_deg) / 2)
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        self.xn = (u - w / 2) / fx
        self.yn = (v - h / 2) / fy
        rays = (
            np.stack((self.xn, self.yn, np.ones_like(self.xn)), axis=-1) @ self.to_robot[:3, :3].T
        )
        horizontal = np.hypot(rays[..., 0], rays[..., 1])
        self.dir_f = rays[..., 0] / horizontal
        self.dir_l = rays[..., 1] / horizontal
        self.slope = rays[..., 2] / horizontal
        self.hscale = horizontal
        azimuth = np.arctan2(rays[..., 1], rays[..., 0])
        lo, hi = azimuth.min(axis=0), azimuth.max(axis=0)
        self.col_mid = (lo + hi) / 2
        self.col_half = (hi - lo) / 2
        self.reach = spec.max_range * float(horizontal.max())

    def camera_origin(self, pose: Pose2D) -> tuple[float, float, float]:
        """World position of the optical centre."""
        mount = self.spec.mount
        centre = pose.compose(Pose2D(mount.x, mount.y, 0.0))
        return centre.x, centre.y, mount.z

    def render(self, pose: Pose2D) -> np.ndarray:
        """One frame from the chair at ``pose``: (N, 3) float32 points in the camera frame."""
        ox, oy, oz = self.camera_origin(pose)
        origin = np.array([ox, oy])
        obs = self.obstacles
        near = footprint_distance(obs, self.visible, origin)
        close = near <= self.reach
        order = np.argsort(near[close], kind="stable")
        prims, near = self.visible[close][order], near[close][order]
        ang_mid, ang_half = _angular_extent(obs, prims, origin, near)
        out = np.empty((self.spec.width * self.spec.height, 3), np.float32)
        n = _render(
            self.dir_f, self.dir_l, self.slope, self.hscale, self.xn, self.yn,
            self.col_mid, self.col_half, ox, oy, oz, pose.theta,
            obs.kind[prims].astype(np.int64), obs.center[prims, 0], obs.center[prims, 1],
            obs.half[prims, 0], obs.half[prims, 1], obs.cos[prims], obs.sin[prims],
            obs.z[prims, 0], obs.z[prims, 1], near, ang_mid, ang_half,
            self.spec.min_range, self.spec.max_range,
            np.uint64(self.rng.integers(2**63)), self.spec.noise,
            self.spec.disparity_step if self.spec.quantization else 0.0, out,
        )  # fmt: skip
        return out[:n]


def _angular_extent(
    obs: Obstacles, prims: np.ndarray, origin: np.ndarray, near: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Azimuth centre and half-width that cover each primitive as seen from ``origin``.

    A primitive the origin stands in (``near`` = 0) covers every azimuth.
    """
    offset = obs.center[prims] - origin
    mid = np.arctan2(offset[:, 1], offset[:, 0])
    half = np.full(len(prims), math.pi)
    outside = near > 0
    is_circle = obs.kind[prims] != RECT
    circles = outside & is_circle
    distance = np.hypot(offset[circles, 0], offset[circles, 1])
    half[circles] = np.arcsin(np.minimum(obs.half[prims[circles], 0] / distance, 1.0))
    rects = outside & ~is_circle
    if rects.any():
        k = prims[rects]
        signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], float)
        lx = obs.half[k, 0][:, None] * signs[:, 0]
        ly = obs.half[k, 1][:, None] * signs[:, 1]
        c, s = obs.cos[k][:, None], obs.sin[k][:, None]
        px = offset[rects, 0][:, None] + c * lx - s * ly
        py = offset[rects, 1][:, None] + s * lx + c * ly
        rel = (np.arctan2(py, px) - mid[rects][:, None] + math.pi) % (2 * math.pi) - math.pi
        half[rects] = np.abs(rel).max(axis=1)
    return mid, half

"""A 2.5D Kinect v1: depth pixels ray-cast against prisms (2D footprints with height bands).

Per tick, each image column gets the short list of primitives inside its azimuth span (an exact
angular-overlap test), ordered by a lower bound on how near each can be along that column's rays;
each pixel then intersects its own 3D ray with those prisms (side, top or bottom face) and with the
floor, and stops at the first primitive that cannot beat the nearest hit so far. Rays are scaled to
unit depth, so ray parameters are planar depths. Noise (Nguyen et al. 2012) and disparity
quantisation run as a separate, vectorised pass over each row; rows render in parallel (on one
thread below ``PARALLEL_MIN_PIXELS``). Depths are float32, as a
depth driver's ``32FC1`` image carries them, and points come back in the optical camera frame (x
right, y down, z forward), float32, invalid pixels dropped.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.geometry import MountPose, Pose2D
from ateks.sim.obstacles import KINECT_VISIBLE, RECT, Obstacles
from ateks.sim.raycast import entry_exit, footprint_distances_inline

#: Below this many pixels a frame renders on one thread: opening a parallel region costs more than
#: it saves, and on a core another process keeps busy it waits for the slowest thread.
PARALLEL_MIN_PIXELS = 40_000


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


@numba.njit(cache=True, nogil=True)
def _column_candidates(col_mid, col_half, yaw, kind, local_x, local_y, hx, hy, pc, ps, near,
                       near_angle, ang_mid, ang_half):  # fmt: skip
    """Per image column, the primitives inside its azimuth span, nearest lower bound first.

    The bound is how near the primitive can come along any ray of the column. The directions in
    which a convex footprint is entered within distance r are those of its convex part inside the
    disc of radius r, one interval, so the entry distance is quasi-convex in the direction: over the
    column's wedge its minimum is at the footprint's nearest point if the wedge holds that point's
    direction, otherwise on one of the wedge's two edge rays. Returns the candidate indices, their
    squared bounds and the count per column.
    """
    width = col_mid.shape[0]
    n_prims = kind.shape[0]
    candidates = np.empty((width, n_prims), np.int32)
    bound2 = np.empty((width, n_prims))
    counts = np.zeros(width, np.int32)
    for u in range(width):
        mid = col_mid[u] + yaw
        half = col_half[u]
        lo_x, lo_y = math.cos(mid - half), math.sin(mid - half)
        hi_x, hi_y = math.cos(mid + half), math.sin(mid + half)
        for k in range(n_prims):
            if abs(_angle_between(mid, ang_mid[k])) > half + ang_half[k] + 1e-9:
                continue
            if near[k] == 0.0 or abs(_angle_between(mid, near_angle[k])) <= half + 1e-9:
                bound = near[k]
            else:
                t_lo = entry_exit(kind[k], local_x[k], local_y[k], hx[k], hy[k], pc[k], ps[k],
                                  lo_x, lo_y)[0]  # fmt: skip
                t_hi = entry_exit(kind[k], local_x[k], local_y[k], hx[k], hy[k], pc[k], ps[k],
                                  hi_x, hi_y)[0]  # fmt: skip
                bound = max(near[k], min(t_lo, t_hi))
            c = counts[u]
            while c > 0 and bound2[u, c - 1] > bound * bound:
                candidates[u, c] = candidates[u, c - 1]
                bound2[u, c] = bound2[u, c - 1]
                c -= 1
            candidates[u, c] = k
            bound2[u, c] = bound * bound
            counts[u] += 1
    return candidates, bound2, counts


@numba.njit(cache=True, nogil=True, inline="always")
def _angle_between(a, b):
    """``a - b`` wrapped to [-pi, pi); the costly modulo only runs when the difference is outside."""
    d = a - b
    if d >= math.pi or d < -math.pi:
        d = (d + math.pi) % (2.0 * math.pi) - math.pi
    return d


@numba.njit(cache=True, nogil=True)
def _frame_primitives(obs_kind, center, half, cos, sin, visible, cam_x, cam_y, reach):
    """The visible primitives whose footprint comes within ``reach`` of the camera, nearest first
    (ties in index order), with their footprint distance, the azimuth of their nearest footprint
    point, and the azimuth centre and half-width that cover each (every azimuth for a primitive
    the camera stands in)."""
    camera = np.empty((1, 2))
    camera[0, 0], camera[0, 1] = cam_x, cam_y
    distance = footprint_distances_inline(obs_kind, center, half, cos, sin, visible, camera)[0]
    close = np.flatnonzero(distance <= reach)
    order = close[np.argsort(distance[close], kind="mergesort")]
    prims = visible[order]
    near = distance[order]
    n = prims.shape[0]
    near_angle = np.empty(n)
    ang_mid = np.empty(n)
    ang_half = np.full(n, math.pi)
    for i in range(n):
        k = prims[i]
        rx = cam_x - center[k, 0]
        ry = cam_y - center[k, 1]
        c, s = cos[k], sin[k]
        if obs_kind[k] == RECT:
            lx = min(max(rx * c + ry * s, -half[k, 0]), half[k, 0])
            ly = min(max(-rx * s + ry * c, -half[k, 1]), half[k, 1])
        else:
            lx = ly = 0.0
        near_angle[i] = math.atan2(lx * s + ly * c - ry, lx * c - ly * s - rx)
        off_x = center[k, 0] - cam_x
        off_y = center[k, 1] - cam_y
        mid = math.atan2(off_y, off_x)
        ang_mid[i] = mid
        if near[i] <= 0.0:
            continue
        if obs_kind[k] != RECT:
            ang_half[i] = math.asin(min(half[k, 0] / math.hypot(off_x, off_y), 1.0))
            continue
        widest = 0.0
        for sx, sy in ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)):
            lx = half[k, 0] * sx
            ly = half[k, 1] * sy
            px = off_x + c * lx - s * ly
            py = off_y + s * lx + c * ly
            rel = (math.atan2(py, px) - mid + math.pi) % (2 * math.pi) - math.pi
            widest = max(widest, abs(rel))
        ang_half[i] = widest
    return prims, near, near_angle, ang_mid, ang_half


@numba.njit(cache=True, nogil=True)
def _prepare(col_mid, col_half, cam_x, cam_y, yaw, reach, obs_kind, center, half, cos, sin, z,
             visible):  # fmt: skip
    """The frame's primitives (see :func:`_frame_primitives`) as flat arrays, the camera in each
    one's frame, and each column's candidates."""
    prims, near, near_angle, ang_mid, ang_half = _frame_primitives(
        obs_kind, center, half, cos, sin, visible, cam_x, cam_y, reach)  # fmt: skip
    n_prims = prims.shape[0]
    kind = np.empty(n_prims, np.int64)
    hx, hy, pc, ps = np.empty(n_prims), np.empty(n_prims), np.empty(n_prims), np.empty(n_prims)
    zmin, zmax = np.empty(n_prims), np.empty(n_prims)
    local_x = np.empty(n_prims)
    local_y = np.empty(n_prims)
    for i in range(n_prims):
        k = prims[i]
        kind[i] = obs_kind[k]
        hx[i], hy[i], pc[i], ps[i] = half[k, 0], half[k, 1], cos[k], sin[k]
        zmin[i], zmax[i] = z[k, 0], z[k, 1]
        rx = cam_x - center[k, 0]
        ry = cam_y - center[k, 1]
        if kind[i] == 0:
            local_x[i] = rx * pc[i] + ry * ps[i]
            local_y[i] = -rx * ps[i] + ry * pc[i]
        else:
            local_x[i] = rx
            local_y[i] = ry
    candidates, bound2, n_candidates = _column_candidates(
        col_mid, col_half, yaw, kind, local_x, local_y, hx, hy, pc, ps, near, near_angle,
        ang_mid, ang_half,
    )  # fmt: skip
    return kind, local_x, local_y, hx, hy, pc, ps, zmin, zmax, candidates, bound2, n_candidates


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _render_row(v, xn, yn, rot, floor_depth, cam_z, kind, local_x, local_y, hx, hy, pc, ps, zmin,
                zmax, candidates, bound2, n_candidates, min_depth, max_depth, noise_seed, noise,
                quant_step, depths):  # fmt: skip
    """Renders image row ``v`` into ``depths[v]`` (float32, inf where nothing is seen); returns how
    many of its depths are in range.

    ``rot`` turns a camera-frame ray (xn, yn, 1) into the world frame, so a ray's parameter is depth.
    """
    width = xn.shape[0]
    y_n = yn[v]
    row_x = y_n * rot[0, 1] + rot[0, 2]
    row_y = y_n * rot[1, 1] + rot[1, 2]
    row_z = y_n * rot[2, 1] + rot[2, 2]
    row = depths[v]
    for u in range(width):
        dx = xn[u] * rot[0, 0] + row_x
        dy = xn[u] * rot[1, 0] + row_y
        s = xn[u] * rot[2, 0] + row_z
        best = min(max_depth, floor_depth[v, u])
        found = best < max_depth
        horizontal2 = dx * dx + dy * dy
        for c in range(n_candidates[u]):
            if bound2[u, c] >= best * best * horizontal2:
                break
            k = candidates[u, c]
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
        row[u] = best if found else math.inf
    if noise:
        _add_noise(row, noise_seed, v * width)
    if quant_step > 0.0:
        _quantize(row, quant_step)
    valid = 0
    for u in range(width):
        valid += min_depth <= row[u] <= max_depth
    return valid


@numba.njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def _render_parallel(xn, yn, rot, floor_depth, cam_z, kind, local_x, local_y, hx, hy, pc, ps, zmin,
                     zmax, candidates, bound2, n_candidates, min_depth, max_depth, noise_seed, noise,
                     quant_step, depths):  # fmt: skip
    """Every row, on the threads; returns the number of depths in range per row."""
    height = yn.shape[0]
    row_count = np.zeros(height, np.int64)
    half = (height + 1) // 2
    for k in numba.prange(height):
        # Interleave the top and bottom of the image so each thread gets sky, walls and floor.
        v = k // 2 if k % 2 == 0 else half + k // 2
        row_count[v] = _render_row(v, xn, yn, rot, floor_depth, cam_z, kind, local_x, local_y, hx,
                                   hy, pc, ps, zmin, zmax, candidates, bound2, n_candidates,
                                   min_depth, max_depth, noise_seed, noise, quant_step, depths)  # fmt: skip
    return row_count


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _render_serial(xn, yn, rot, floor_depth, cam_z, kind, local_x, local_y, hx, hy, pc, ps, zmin,
                   zmax, candidates, bound2, n_candidates, min_depth, max_depth, noise_seed, noise,
                   quant_step, depths):  # fmt: skip
    """Every row, on this thread: no parallel region to open, none to wait on (a small frame)."""
    height = yn.shape[0]
    row_count = np.zeros(height, np.int64)
    for v in range(height):
        row_count[v] = _render_row(v, xn, yn, rot, floor_depth, cam_z, kind, local_x, local_y, hx,
                                   hy, pc, ps, zmin, zmax, candidates, bound2, n_candidates,
                                   min_depth, max_depth, noise_seed, noise, quant_step, depths)  # fmt: skip
    return row_count


@numba.njit(cache=True, nogil=True, inline="always")
def _add_noise(row, seed, first_index):
    """Axial noise on every finite depth of one row; a branch-free loop the compiler vectorises."""
    for u in range(row.shape[0]):
        depth = row[u]
        noisy = depth + depth_sigma(depth) * _unit_normal(seed, first_index + u)
        row[u] = noisy if depth < math.inf else depth


@numba.njit(cache=True, nogil=True, inline="always")
def _quantize(row, step):
    """Rounds every finite depth of one row to the nearest disparity level (depth = 1 / (k step))."""
    for u in range(row.shape[0]):
        depth = row[u]
        level = math.floor(1.0 / (depth * step) + 0.5)
        row[u] = 1.0 / (level * step) if depth < math.inf else depth


@numba.njit(cache=True, nogil=True)
def _row_offsets(row_count):
    height = row_count.shape[0]
    offsets = np.zeros(height + 1, np.int64)
    for v in range(height):
        offsets[v + 1] = offsets[v] + row_count[v]
    return offsets


@numba.njit(cache=True, nogil=True, inline="always")
def _row_points(v, first, depths, xn, yn, min_depth, max_depth, out):
    """Row ``v``'s camera-frame points of depths in range, into ``out`` from index ``first``."""
    n = first
    for u in range(depths.shape[1]):
        depth = depths[v, u]
        if min_depth <= depth <= max_depth:
            out[n, 0] = depth * xn[u]
            out[n, 1] = depth * yn[v]
            out[n, 2] = depth
            n += 1


@numba.njit(cache=True, nogil=True)
def _row_counts(depths, min_depth, max_depth):
    counts = np.zeros(depths.shape[0], np.int64)
    for v in range(depths.shape[0]):
        for u in range(depths.shape[1]):
            counts[v] += min_depth <= depths[v, u] <= max_depth
    return counts


def depth_points(depth: np.ndarray, rays: tuple[np.ndarray, np.ndarray], min_depth: float,
                 max_depth: float) -> np.ndarray:  # fmt: skip
    """The camera-frame points (N, 3) float32 of a depth image [m] (any value outside
    [min_depth, max_depth], NaN included, is no point), the same computation a simulated frame's
    cloud comes from: a recorded image gives the cloud the run had, bit for bit."""
    depth = np.ascontiguousarray(depth, np.float32)
    xn, yn = rays
    return _points(depth, xn, yn, _row_counts(depth, min_depth, max_depth), min_depth, max_depth)


def pixel_rays(width: int, height: int, fx: float, fy: float, cx: float,
               cy: float) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Each column's x and each row's y of the ray through a pixel centre at unit depth (the
    pinhole model of a ROS ``CameraInfo``: pixel centres at integer coordinates)."""
    return (np.arange(width) - cx) / fx, (np.arange(height) - cy) / fy


@numba.njit(cache=True, nogil=True)
def _points(depths, xn, yn, row_count, min_depth, max_depth):
    """The camera-frame points of every depth in range, in one new array, on this thread: a copy
    that a second thread would speed up by less than waking it costs (docs/simulator.md)."""
    offsets = _row_offsets(row_count)
    out = np.empty((offsets[-1], 3), np.float32)
    for v in range(depths.shape[0]):
        _row_points(v, offsets[v], depths, xn, yn, min_depth, max_depth, out)
    return out


class Kinect:
    """Renders depth images and their point clouds from a pose in a world; deterministic for a
    given generator. Each frame is a new image (it goes on in ``Readings.depth``), so a frame
    never changes under whoever kept the last one.
    """

    def __init__(self, spec: KinectSpec, obstacles: Obstacles, rng: np.random.Generator):
        self.spec = spec
        self.obstacles = obstacles
        self.rng = rng
        self.visible = obstacles.visible_to(KINECT_VISIBLE)
        self.to_robot = spec.mount.camera_to_robot_matrix()
        w, h = spec.width, spec.height
        self.xn, self.yn = pixel_rays(w, h, *kinect_intrinsics(spec))
        xn, yn = np.meshgrid(self.xn, self.yn)
        rays = np.stack((xn, yn, np.ones_like(xn)), axis=-1) @ self.to_robot[:3, :3].T
        down = rays[..., 2] < 0
        self.floor_depth = np.full((h, w), np.inf)
        self.floor_depth[down] = -spec.mount.z / rays[down, 2]
        azimuth = np.arctan2(rays[..., 1], rays[..., 0])
        lo, hi = azimuth.min(axis=0), azimuth.max(axis=0)
        self.col_mid = (lo + hi) / 2
        self.col_half = (hi - lo) / 2
        self.reach = spec.max_range * float(np.hypot(rays[..., 0], rays[..., 1]).max())

    def camera_origin(self, pose: Pose2D) -> tuple[float, float, float]:
        """World position of the optical centre."""
        mount = self.spec.mount
        centre = pose.compose(Pose2D(mount.x, mount.y, 0.0))
        return centre.x, centre.y, mount.z

    def render(self, pose: Pose2D) -> np.ndarray:
        """One frame from the chair at ``pose``: (N, 3) float32 points in the camera frame."""
        return self.capture(pose)[1]

    def capture(self, pose: Pose2D) -> tuple[np.ndarray, np.ndarray]:
        """One frame from the chair at ``pose``: the depth image (H, W) float32 [m] (a depth
        outside the range limits, inf where nothing is seen, is no depth) and its points (N, 3)
        float32 in the camera frame."""
        ox, oy, oz = self.camera_origin(pose)
        obs = self.obstacles
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ self.to_robot[:3, :3]
        (kind, local_x, local_y, hx, hy, pc, ps, zmin, zmax, candidates, bound2,
         n_candidates) = _prepare(self.col_mid, self.col_half, ox, oy, pose.theta, self.reach,
                                  obs.kind, obs.center, obs.half, obs.cos, obs.sin, obs.z,
                                  self.visible)  # fmt: skip
        depths = np.empty((self.spec.height, self.spec.width), np.float32)
        serial = self.spec.width * self.spec.height < PARALLEL_MIN_PIXELS or numba.get_num_threads() == 1
        rows = (_render_serial if serial else _render_parallel)(
            self.xn, self.yn, rot, self.floor_depth, oz, kind, local_x, local_y, hx, hy, pc, ps,
            zmin, zmax, candidates, bound2, n_candidates,
            self.spec.min_range, self.spec.max_range, np.uint64(self.rng.integers(2**63)),
            self.spec.noise, self.spec.disparity_step if self.spec.quantization else 0.0, depths,
        )  # fmt: skip
        return depths, _points(depths, self.xn, self.yn, rows, self.spec.min_range, self.spec.max_range)


def kinect_intrinsics(spec: KinectSpec) -> tuple[float, float, float, float]:
    """The pinhole camera of the spec as ``(fx, fy, cx, cy)`` in pixels, ROS's convention."""
    fx = (spec.width / 2) / math.tan(math.radians(spec.hfov_deg) / 2)
    fy = (spec.height / 2) / math.tan(math.radians(spec.vfov_deg) / 2)
    return fx, fy, spec.width / 2 - 0.5, spec.height / 2 - 0.5


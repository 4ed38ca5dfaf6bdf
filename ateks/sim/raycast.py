"""2D ray casting against the obstacle primitives, with range culling.

Rays are ``origin + t * direction`` with unit directions, so ``t`` is the horizontal distance.
The Kinect's per-pixel kernel (``ateks.sim.kinect``) and the sonar rays (:func:`first_hits`)
share :func:`entry_exit`, and both cull by :func:`footprint_distances` first.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ateks.sim.obstacles import RECT, Obstacles


def footprint_distance(obstacles: Obstacles, prims: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance from each point to each primitive's footprint (0 inside it).

    ``points`` is one point (2,) or any stack of them (..., 2); the result has shape (..., P)
    for P = ``len(prims)``.
    """
    points, prims = np.asarray(points, float), np.asarray(prims)
    if prims.dtype == bool:
        prims = np.flatnonzero(prims)
    flat = np.ascontiguousarray(points.reshape(-1, 2))
    distances = footprint_distances(obstacles.kind, obstacles.center, obstacles.half,
                                    obstacles.cos, obstacles.sin, prims.astype(np.int64), flat)  # fmt: skip
    return distances.reshape(points.shape[:-1] + (len(prims),))


@numba.njit(cache=True, nogil=True)
def footprint_distances(kind, center, half, cos, sin, prims, points):
    """:func:`footprint_distance` of (N, 2) points on flat obstacle arrays, shape (N, P), for
    Python callers (the metrics' clearance of a whole run)."""
    return footprint_distances_inline(kind, center, half, cos, sin, prims, points)


@numba.njit(cache=True, nogil=True, inline="always")
def footprint_distances_inline(kind, center, half, cos, sin, prims, points):
    """The same, for kernels (the sensors' culling every tick), which inline it. With numba 0.68,
    one cached function called both by cached kernels and from Python once failed to hand its
    array back to Python ("'descr' is NULL", twice in a row, then not again on demand), so no
    cached function here is both."""
    out = np.empty((points.shape[0], prims.shape[0]))
    for n in range(points.shape[0]):
        x, y = points[n, 0], points[n, 1]
        for i in range(prims.shape[0]):
            k = prims[i]
            rx = x - center[k, 0]
            ry = y - center[k, 1]
            if kind[k] == RECT:
                lx = abs(rx * cos[k] + ry * sin[k]) - half[k, 0]
                ly = abs(-rx * sin[k] + ry * cos[k]) - half[k, 1]
                out[n, i] = math.hypot(max(lx, 0.0), max(ly, 0.0))
            else:
                out[n, i] = max(math.hypot(rx, ry) - half[k, 0], 0.0)
    return out


@numba.njit(cache=True, nogil=True, inline="always")
def _slab(half, origin, direction):
    """Parameters where a ray along one axis enters and leaves the slab |x| <= ``half``
    ((inf, -inf), an empty interval, for a ray parallel to it and outside)."""
    if direction != 0.0:
        inverse = 1.0 / direction  # one division instead of two: this runs for every Kinect pixel
        a = (-half - origin) * inverse
        b = (half - origin) * inverse
        return min(a, b), max(a, b)
    if abs(origin) > half:
        return math.inf, -math.inf
    return -math.inf, math.inf


@numba.njit(cache=True, nogil=True, inline="always")
def entry_exit(kind, lx, ly, hx, hy, pc, ps, dx, dy):
    """Entry and exit parameters of a horizontal ray through one footprint, and the cosine of the
    ray's incidence on the entry face times the direction's length ((inf, inf, 0) on a miss; a ray
    starting inside enters at 0 head-on).

    ``(lx, ly)`` is the ray origin in the primitive's own frame (rectangles) or relative to its
    centre (circles): the caller computes it once per origin (the Kinect, once per frame).
    ``(dx, dy)`` need not be a unit vector: the parameters are in multiples of its length (the
    Kinect passes rays scaled to unit depth, the sonar unit vectors, so its cosine is exact).
    """
    if kind == 0:
        ux = dx * pc + dy * ps
        uy = -dx * ps + dy * pc
        x_in, x_out = _slab(hx, lx, ux)
        y_in, y_out = _slab(hy, ly, uy)
        lo, hi = max(x_in, y_in), min(x_out, y_out)
        if lo > hi or hi <= 0.0:
            return math.inf, math.inf, 0.0
        if lo < 0.0:
            return 0.0, hi, 1.0
        return lo, hi, abs(uy) if y_in > x_in else abs(ux)
    length2 = dx * dx + dy * dy
    b = lx * dx + ly * dy
    disc = b * b - length2 * (lx * lx + ly * ly - hx * hx)
    if disc < 0.0:
        return math.inf, math.inf, 0.0
    root = math.sqrt(disc)
    if -b + root <= 0.0:
        return math.inf, math.inf, 0.0
    lo = (-b - root) / length2
    hi = (-b + root) / length2
    if lo <= 0.0:
        return 0.0, hi, 1.0
    px, py = lx + lo * dx, ly + lo * dy
    return lo, hi, -(dx * px + dy * py) / math.sqrt(px * px + py * py)


@numba.njit(cache=True, nogil=True)
def first_hits(kind, cx, cy, hx, hy, pc, ps, ox, oy, dx, dy, cos_limit):  # fmt: skip
    """Per ray (origins ``ox, oy``, unit directions ``dx, dy``): the entry distance of the nearest
    primitive whose entry face the ray meets with cos(incidence) >= ``cos_limit`` (-1: any angle);
    inf when there is none. A ray that starts inside a primitive hits it at 0."""
    n_rays = ox.shape[0]
    out = np.full(n_rays, np.inf)
    for r in range(n_rays):
        for k in range(kind.shape[0]):
            rx = ox[r] - cx[k]
            ry = oy[r] - cy[k]
            if kind[k] == 0:
                rx, ry = rx * pc[k] + ry * ps[k], -rx * ps[k] + ry * pc[k]
            t_in, _, facing = entry_exit(kind[k], rx, ry, hx[k], hy[k], pc[k], ps[k], dx[r], dy[r])
            if t_in < out[r] and facing >= cos_limit:
                out[r] = t_in
    return out

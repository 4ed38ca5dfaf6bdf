"""2D ray casting against the obstacle primitives, with range culling.

Rays are ``origin + t * direction`` with unit directions, so ``t`` is the horizontal distance.
The Kinect has its own per-pixel kernel (``ateks.sim.kinect``); the sonar rays use
:func:`first_hits`. Both cull by :func:`footprint_distance` first.
"""

from __future__ import annotations

import numba
import numpy as np

from ateks.sim.obstacles import RECT, Obstacles


def footprint_distance(obstacles: Obstacles, prims: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Distance from ``point`` to each primitive's footprint (0 inside it)."""
    rel = np.asarray(point, float) - obstacles.center[prims]
    half = obstacles.half[prims]
    cs, sn = obstacles.cos[prims], obstacles.sin[prims]
    lx = np.abs(rel[:, 0] * cs + rel[:, 1] * sn) - half[:, 0]
    ly = np.abs(-rel[:, 0] * sn + rel[:, 1] * cs) - half[:, 1]
    to_rect = np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0))
    to_circle = np.maximum(np.hypot(rel[:, 0], rel[:, 1]) - half[:, 0], 0.0)
    return np.where(obstacles.kind[prims] == RECT, to_rect, to_circle)


def nearby(
    obstacles: Obstacles, candidates: np.ndarray, origin: np.ndarray, reach: float
) -> np.ndarray:
    """Range culling: the candidate primitives whose footprint comes within ``reach`` of ``origin``."""
    if len(candidates) == 0:
        return candidates
    return candidates[footprint_distance(obstacles, candidates, origin) <= reach]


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
                lx = rx * pc[k] + ry * ps[k]
                ly = -rx * ps[k] + ry * pc[k]
                ux = dx[r] * pc[k] + dy[r] * ps[k]
                uy = -dx[r] * ps[k] + dy[r] * pc[k]
                lo, hi, facing = -np.inf, np.inf, 1.0
                if ux != 0.0:
                    a, b = (-hx[k] - lx) / ux, (hx[k] - lx) / ux
                    if min(a, b) > lo:
                        lo, facing = min(a, b), abs(ux)
                    hi = min(hi, max(a, b))
                elif abs(lx) > hx[k]:
                    continue
                if uy != 0.0:
                    a, b = (-hy[k] - ly) / uy, (hy[k] - ly) / uy
                    if min(a, b) > lo:
                        lo, facing = min(a, b), abs(uy)
                    hi = min(hi, max(a, b))
                elif abs(ly) > hy[k]:
                    continue
                if lo > hi or hi <= 0.0:
                    continue
                if lo < 0.0:
                    lo, facing = 0.0, 1.0
            else:
                b = rx * dx[r] + ry * dy[r]
                disc = b * b - (rx * rx + ry * ry - hx[k] * hx[k])
                if disc < 0.0 or -b + np.sqrt(disc) <= 0.0:
                    continue
                lo = max(-b - np.sqrt(disc), 0.0)
                px, py = rx + lo * dx[r], ry + lo * dy[r]
                norm = np.hypot(px, py)
                facing = 1.0 if norm == 0.0 else -(dx[r] * px + dy[r] * py) / norm
            if lo < out[r] and facing >= cos_limit:
                out[r] = lo
    return out

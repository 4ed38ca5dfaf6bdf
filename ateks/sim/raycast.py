"""Vectorised 2D ray casting against the obstacle primitives, with range culling.

Rays are ``origin + t * direction`` with unit directions, so ``t`` is the horizontal distance.
For each ray and primitive the caster returns the entry and exit distances of the ray through the
primitive's footprint (inf when it misses), which is what a 2.5D sensor needs: a prism is hit on its
side, its top or its bottom depending on the ray's height between entry and exit.
"""

from __future__ import annotations

from dataclasses import dataclass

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


@dataclass(frozen=True, slots=True)
class RayHits:
    """``t_in``/``t_out`` (R, P): entry and exit distance per ray and primitive; ``normal_*`` the
    outward normal of the entry face (for incidence angles)."""

    t_in: np.ndarray
    t_out: np.ndarray
    normal_x: np.ndarray
    normal_y: np.ndarray


def cast(
    obstacles: Obstacles, prims: np.ndarray, origins: np.ndarray, directions: np.ndarray
) -> RayHits:
    """Entry/exit of every ray (origins and unit directions (R, 2)) through primitives ``prims``.

    A ray that starts inside a primitive enters it at t = 0; one that misses gets inf for both.
    """
    o = np.asarray(origins, float)[:, None, :]
    d = np.asarray(directions, float)[:, None, :]
    c = obstacles.center[prims][None]
    rel = o - c
    t_in = np.full((len(o), len(prims)), np.inf)
    t_out = np.full_like(t_in, np.inf)
    nx = np.zeros_like(t_in)
    ny = np.zeros_like(t_in)
    is_rect = obstacles.kind[prims] == RECT
    with np.errstate(divide="ignore", invalid="ignore"):
        if is_rect.any():
            r = np.flatnonzero(is_rect)
            cs, sn = obstacles.cos[prims[r]], obstacles.sin[prims[r]]
            half = obstacles.half[prims[r]]
            # Ray in each rectangle's own frame, then the slab test on both axes.
            ox = rel[:, r, 0] * cs + rel[:, r, 1] * sn
            oy = -rel[:, r, 0] * sn + rel[:, r, 1] * cs
            dx = d[:, :, 0] * cs + d[:, :, 1] * sn
            dy = -d[:, :, 0] * sn + d[:, :, 1] * cs
            lo_x, hi_x = _slab(ox, dx, half[:, 0])
            lo_y, hi_y = _slab(oy, dy, half[:, 1])
            enter = np.maximum(lo_x, lo_y)
            leave = np.minimum(hi_x, hi_y)
            ok = (enter <= leave) & (leave > 0)
            enter_x = lo_x >= lo_y
            sign_x = -np.sign(dx)
            sign_y = -np.sign(dy)
            local_nx = np.where(enter_x, sign_x, 0.0)
            local_ny = np.where(enter_x, 0.0, sign_y)
            t_in[:, r] = np.where(ok, np.maximum(enter, 0.0), np.inf)
            t_out[:, r] = np.where(ok, leave, np.inf)
            nx[:, r] = local_nx * cs - local_ny * sn
            ny[:, r] = local_nx * sn + local_ny * cs
        if (~is_rect).any():
            k = np.flatnonzero(~is_rect)
            radius = obstacles.half[prims[k], 0]
            b = rel[:, k, 0] * d[:, :, 0] + rel[:, k, 1] * d[:, :, 1]
            cc = rel[:, k, 0] ** 2 + rel[:, k, 1] ** 2 - radius**2
            disc = b * b - cc
            root = np.sqrt(np.maximum(disc, 0.0))
            enter = -b - root
            leave = -b + root
            ok = (disc >= 0) & (leave > 0)
            t0 = np.maximum(enter, 0.0)
            t_in[:, k] = np.where(ok, t0, np.inf)
            t_out[:, k] = np.where(ok, leave, np.inf)
            px = rel[:, k, 0] + t0 * d[:, :, 0]
            py = rel[:, k, 1] + t0 * d[:, :, 1]
            nx[:, k] = px / radius
            ny[:, k] = py / radius
    return RayHits(t_in, t_out, nx, ny)


def _slab(origin: np.ndarray, direction: np.ndarray, half: np.ndarray):
    """Parameter interval in which ``origin + t * direction`` lies within [-half, half]."""
    t1 = (-half - origin) / direction
    t2 = (half - origin) / direction
    lo = np.minimum(t1, t2)
    hi = np.maximum(t1, t2)
    parallel = direction == 0
    inside = np.abs(origin) <= half
    lo = np.where(parallel, np.where(inside, -np.inf, np.inf), lo)
    hi = np.where(parallel, np.where(inside, np.inf, -np.inf), hi)
    return lo, hi

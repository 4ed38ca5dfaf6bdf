"""Point cloud to occupancy-grid counts (paper eq. 6), fused with the frame transform (eq. 1-2).

One pass over the cloud does the camera-to-robot transform, the height cut, the cell index and the
nearest-obstacle clearance; a large cloud is split over the cores (about 0.8 ms for 640x480 on
two with spinning threads), a Kinect frame's on one thread (see ``PARALLEL_MIN_POINTS``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ateks.perception.params import PerceptionParams

#: Below this many points one thread is faster than splitting the cloud: a 640 x 480 frame
#: (307,200 pixels at most) counts in 0.49 ms on one thread and took 0.96 ms on two, waking the
#: second one with ``OMP_WAIT_POLICY=passive`` on a 2-core virtual machine (docs/simulator.md).
PARALLEL_MIN_POINTS = 400_000
#: Points per block handed out round-robin to the threads.
BLOCK_POINTS = 4096


@numba.njit(cache=True, nogil=True)
def _count_range(points, transform, use_transform, rx, ry, ux, uy, z_lo, z_hi, half_l, half_w,
                 near_cell, near_y, start, stop, counts, near, low, high):  # fmt: skip
    """Counts points[start:stop] into ``counts``; returns the squared nearest gap and the gap ahead.
    ``low`` and ``high`` keep each near-field cell's lowest and highest point."""
    nx, ny = counts.shape
    nfx, nfy = near.shape
    best = math.inf
    ahead = math.inf
    for k in range(start, stop):
        px = np.float64(points[k, 0])
        py = np.float64(points[k, 1])
        pz = np.float64(points[k, 2])
        if use_transform:
            x = transform[0, 0] * px + transform[0, 1] * py + transform[0, 2] * pz + transform[0, 3]
            y = transform[1, 0] * px + transform[1, 1] * py + transform[1, 2] * pz + transform[1, 3]
            z = transform[2, 0] * px + transform[2, 1] * py + transform[2, 2] * pz + transform[2, 3]
        else:
            x, y, z = px, py, pz
        if not (z > z_lo and z <= z_hi):
            continue
        gap_x = max(abs(x) - half_l, 0.0)
        gap_y = max(abs(y) - half_w, 0.0)
        gap = gap_x * gap_x + gap_y * gap_y
        if gap < best:
            best = gap
        if gap_y == 0.0 and x > 0.0 and gap_x < ahead:
            ahead = gap_x
        fi = math.floor(x / near_cell)
        fj = math.floor((y + near_y) / near_cell)
        if 0 <= fi < nfx and 0 <= fj < nfy:
            near[fi, fj] += 1
            low[fi, fj] = min(low[fi, fj], z)
            high[fi, fj] = max(high[fi, fj], z)
        i = math.floor((rx - y) / ux)
        j = math.floor((ry - x) / uy)
        if 0 <= i < nx and 0 <= j < ny:
            counts[i, j] += 1
    return best, ahead


@numba.njit(cache=True, parallel=True)
def _count_cells(points, transform, use_transform, rx, ry, ux, uy, z_lo, z_hi, half_l, half_w,
                 nx, ny, near_cell, nfx, nfy, chunks):  # fmt: skip
    """Counts the cloud in ``chunks`` parallel partial grids, then sums them.

    Chunk c takes every ``chunks``-th block of ``BLOCK_POINTS``: a Kinect cloud holds the image's
    top rows (walls, costly) before its bottom rows (floor, cut at once), so contiguous halves
    would leave one thread idle.
    """
    n = points.shape[0]
    partial = np.zeros((chunks, nx, ny), np.int32)
    near = np.zeros((chunks, nfx, nfy), np.int32)
    low = np.full((chunks, nfx, nfy), np.inf, np.float32)
    high = np.full((chunks, nfx, nfy), -np.inf, np.float32)
    gaps = np.full(chunks, math.inf)
    aheads = np.full(chunks, math.inf)
    near_y = nfy * near_cell / 2
    blocks = (n + BLOCK_POINTS - 1) // BLOCK_POINTS
    for c in numba.prange(chunks):
        for b in range(c, blocks, chunks):
            gap, ahead = _count_range(
                points, transform, use_transform, rx, ry, ux, uy, z_lo, z_hi, half_l, half_w,
                near_cell, near_y, b * BLOCK_POINTS, min(n, (b + 1) * BLOCK_POINTS),
                partial[c], near[c], low[c], high[c],
            )  # fmt: skip
            gaps[c] = min(gaps[c], gap)
            aheads[c] = min(aheads[c], ahead)
    lowest, highest = low[0].copy(), high[0].copy()
    for c in range(1, chunks):
        lowest, highest = np.minimum(lowest, low[c]), np.maximum(highest, high[c])
    return (partial.sum(axis=0).astype(np.int32), near.sum(axis=0).astype(np.int32), lowest, highest,
            math.sqrt(gaps.min()), aheads.min())  # fmt: skip


@numba.njit(cache=True, nogil=True)
def _count_cells_serial(points, transform, use_transform, rx, ry, ux, uy, z_lo, z_hi, half_l,
                        half_w, nx, ny, near_cell, nfx, nfy):  # fmt: skip
    """The same counts in one pass on this thread: no parallel region to open or wait on."""
    counts = np.zeros((nx, ny), np.int32)
    near = np.zeros((nfx, nfy), np.int32)
    low = np.full((nfx, nfy), np.inf, np.float32)
    high = np.full((nfx, nfy), -np.inf, np.float32)
    gap, ahead = _count_range(points, transform, use_transform, rx, ry, ux, uy, z_lo, z_hi, half_l,
                              half_w, near_cell, nfy * near_cell / 2, 0, points.shape[0], counts,
                              near, low, high)  # fmt: skip
    return counts, near, low, high, math.sqrt(gap), ahead


@dataclass(frozen=True, slots=True)
class GridCounts:
    """One pass over a cloud: eq. 6 counts, the fine near-field counts and two clearances."""

    counts: np.ndarray
    near: np.ndarray
    #: Each near-field cell's lowest and highest point (robot frame z; inf and -inf if empty).
    near_low: np.ndarray
    near_high: np.ndarray
    clearance: float
    ahead: float


def grid_key(params: PerceptionParams) -> tuple:
    """The params :func:`grid_counts` reads: two params with the same key give the same counts
    for a cloud, so a tick grids its cloud once per key, not once per behavior's params."""
    return (params.grid_rx, params.grid_ry, params.cell_ux, params.cell_uy, params.floor_cut,
            params.height_cut, params.footprint_length, params.footprint_width, params.near_cell,
            params.near_extent_x, params.near_extent_y)  # fmt: skip


def grid_counts(
    points: np.ndarray, params: PerceptionParams, to_robot: np.ndarray | None = None
) -> GridCounts:
    """Per-cell point counts of eq. 6 and the clearance of the nearest obstacle point.

    ``points`` is an (N, 3) float32 cloud; ``to_robot`` the 4x4 transform into the robot frame
    (None when the cloud is already in it). Cell ``(i, j) = (floor((RX - y) / UX), floor((RY - x) / UY))``:
    i runs from the left edge, j from the far edge, matching the paper's indices. Points at or below
    ``floor_cut``, above ``height_cut``, outside the grid or not finite are not counted.
    Also returned, for the collision check: the clearance, the distance from the chair's footprint
    rectangle to the nearest point in the height band, and the gap ahead, the distance from the
    front of the footprint to the nearest such point straight ahead of it (both inf if none); and
    ``near``, counts on a fine grid (``near_cell``) in front of the chair, for the near-field memory:
    cell (a, b) spans x in [a, a + 1) * near_cell and y in [b * near_cell - near_extent_y, ...),
    with the height of its lowest and highest point (``near_low``, ``near_high``).
    """
    cloud = np.ascontiguousarray(points, dtype=np.float32).reshape(-1, 3)
    transform = np.eye(4) if to_robot is None else np.ascontiguousarray(to_robot, dtype=np.float64)
    nx, ny = params.grid_shape
    nfx, nfy = params.near_shape
    geometry = (params.grid_rx, params.grid_ry, params.cell_ux, params.cell_uy, params.floor_cut,
             params.height_cut, params.footprint_length / 2, params.footprint_width / 2, nx, ny,
             params.near_cell, nfx, nfy)  # fmt: skip
    threads = numba.get_num_threads()
    if len(cloud) < PARALLEL_MIN_POINTS or threads == 1:
        counts, near, low, high, clearance, ahead = _count_cells_serial(
            cloud, transform, to_robot is not None, *geometry)  # fmt: skip
    else:
        counts, near, low, high, clearance, ahead = _count_cells(
            cloud, transform, to_robot is not None, *geometry, threads)  # fmt: skip
    return GridCounts(counts, near, low, high, float(clearance), float(ahead))


def near_points(near: np.ndarray, params: PerceptionParams) -> np.ndarray:
    """Robot-frame centres (M, 2) of the fine near-field cells with ``near_min_points`` points."""
    return _near_points(near, params.near_min_points, params.near_cell, params.near_extent_y)


def near_heights(grid: GridCounts, params: PerceptionParams) -> np.ndarray:
    """The lowest and highest point (M, 2) of each of :func:`near_points`' cells, same order."""
    occupied = grid.near >= params.near_min_points
    return np.column_stack((grid.near_low[occupied], grid.near_high[occupied])).astype(float)


@numba.njit(cache=True, nogil=True)
def _near_points(near, min_points, cell, extent_y):
    rows, cols = np.nonzero(near >= min_points)
    out = np.empty((rows.shape[0], 2))
    for n in range(rows.shape[0]):
        out[n, 0] = (rows[n] + 0.5) * cell
        out[n, 1] = (cols[n] + 0.5) * cell - extent_y
    return out


def cell_centres(params: PerceptionParams) -> np.ndarray:
    """Robot-frame (x, y) centre of every cell, shape (nx, ny, 2), inverting eq. 6."""
    nx, ny = params.grid_shape
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    y = params.grid_rx - (i + 0.5) * params.cell_ux
    x = params.grid_ry - (j + 0.5) * params.cell_uy
    return np.stack((x, y), axis=-1)

"""Manoeuvres for the chair's rectangle: a search over position and heading, with turns on the spot
and reversing.

Not in the paper. The clearance route (``ateks.navigation.routing``) plans for the chair's width only, which
is enough in open rooms; in a 1 m aisle it is not, because the 1.1 m chair cannot swing its front
into the aisle's mouth while it follows a centre line that bends there. Here a state is a cell and
one of ``HEADINGS`` headings; the chair drives one step along its heading (forward or back) or
turns one heading step on the spot, and a state is open only where the whole footprint keeps its
margins, a turn only where the footprint keeps them at the angle halfway through it too. The
search (A* on seconds of driving) finds where to turn before an aisle and when to back out of a
pocket. Both kernels are numba: a state's footprint gap is found when the search first asks for it
(the centre's clearance settles most states, the rest look at the obstacle points of the buckets
around), the search runs on a binary heap.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numba
import numpy as np

from ateks.navigation.routing import ClearanceGrid

#: Heading steps in a full turn (22.5 degrees each).
HEADINGS = 16
#: One step along each heading, in cells (column, row): the 16 directions of a 5x5 neighbourhood.
STEPS = np.array([(1, 0), (2, 1), (1, 1), (1, 2), (0, 1), (-1, 2), (-1, 1), (-2, 1),
                  (-1, 0), (-2, -1), (-1, -1), (-1, -2), (0, -1), (1, -2), (1, -1), (2, -1)],
                 dtype=np.int64)  # fmt: skip
#: Move kinds of a planned state: how the chair got there.
FORWARD, REVERSE, TURN = 1, -1, 0


@dataclass(frozen=True)
class LatticeParams:
    """The chair and the margins a manoeuvre keeps, and what its moves cost in seconds."""

    length: float
    width: float
    side_margin: float
    end_margin: float
    comfort: float
    speed: float
    reverse_speed: float
    turn_rate: float
    tight_cost: float = 2.0
    #: How much dearer a metre backwards is than its time says: the user faces the way back, so
    #: a manoeuvre reverses only where driving forward costs far more (out of a dead end).
    reverse_cost: float = 3.0
    #: [m] how far from its start a chair already nearer than the margins may move without coming
    #: nearer still (else every way out of a tight spot would be closed)
    escape: float = 0.5
    #: How much the search trusts the straight-line estimate (1: the quickest manoeuvre; more:
    #: a manoeuvre found sooner that may take a little longer).
    greed: float = 1.5


@numba.njit(cache=True, nogil=True)
def _gap(a, r, c, memo, angles, points, bucket_start, bucket_rows, bucket_cols, bucket_size,
         clearance, origin_x, origin_y, cell, half_l, half_w, reach):  # fmt: skip
    """The least gap (capped at ``reach``) between the chair's rectangle centred on cell (r, c) at
    heading angles[a] and the obstacle points, memoised in ``memo`` (negative: not known yet).

    The centre's clearance settles most cells without a look at the points: a chair whose centre
    is farther than its corner's reach from everything is clear at every heading, one nearer than
    its half-width touches at every heading (gap 0).
    """
    known = memo[a, r, c]
    if known >= 0.0:
        return known
    extent = math.hypot(half_l, half_w) + reach
    free = clearance[r, c]
    if free >= extent + cell:
        memo[a, r, c] = reach
        return reach
    if free + cell < half_w:
        memo[a, r, c] = 0.0
        return 0.0
    x = origin_x + (c + 0.5) * cell
    y = origin_y + (r + 0.5) * cell
    ca = math.cos(angles[a])
    sa = math.sin(angles[a])
    best = reach
    br = int(math.floor((y - origin_y) / bucket_size))
    bc = int(math.floor((x - origin_x) / bucket_size))
    for i in range(max(br - 1, 0), min(br + 2, bucket_rows)):
        for j in range(max(bc - 1, 0), min(bc + 2, bucket_cols)):
            b = i * bucket_cols + j
            for k in range(bucket_start[b], bucket_start[b + 1]):
                dx = points[k, 0] - x
                dy = points[k, 1] - y
                u = abs(ca * dx + sa * dy) - half_l
                v = abs(-sa * dx + ca * dy) - half_w
                gap = math.hypot(max(u, 0.0), max(v, 0.0))
                if gap < best:
                    best = gap
    memo[a, r, c] = best
    return best


@numba.njit(cache=True, nogil=True)
def _search(field, side, escape_side, escape_cells, reach, allowed, steps, start, headings,
            goal_mask, goal_x, goal_y, step_cost, reverse_cost, turn_cost, tight_cost, greed):  # fmt: skip
    """A* from the states at cell ``start`` (heading, row, col; or every heading of ``headings``
    when that is not empty) to any open state on a ``goal_mask`` cell, on the obstacles of
    ``field`` (the arguments of ``_gap`` after ``a, r, c``): a state is open with a gap of
    ``side``, or of ``escape_side`` within ``escape_cells`` of the start. Returns the states from
    start to goal, (M, 4) of heading, row, col and move kind; empty when none is reached."""
    memo = field[0]
    cell = field[10]
    n_angles, rows, cols = memo.shape
    n_h = n_angles // 2
    total = n_h * rows * cols
    cost = np.full(total, np.inf)
    parent = np.full(total, -1, dtype=np.int64)
    kind = np.zeros(total, dtype=np.int64)
    done = np.zeros(total, dtype=np.bool_)
    s0 = (start[0] * rows + start[1]) * cols + start[2]
    cost[s0] = 0.0
    heap = [(0.0, s0)]
    for h in headings:
        other = (h * rows + start[1]) * cols + start[2]
        cost[other] = 0.0
        heap.append((0.0, other))
    found = -1
    while len(heap) > 0:
        _, s = heapq.heappop(heap)
        if done[s]:
            continue
        done[s] = True
        h = s // (rows * cols)
        r = (s // cols) % rows
        c = s % cols
        if goal_mask[r, c] and (cost[s] == 0.0 or _gap(2 * h, r, c, *field) >= side):
            found = s
            break
        for move in range(4):
            if move < 2:
                sign = 1 if move == 0 else -1
                nh = h
                nr = r + sign * steps[h, 1]
                nc = c + sign * steps[h, 0]
                if nr < 0 or nr >= rows or nc < 0 or nc >= cols or not allowed[nr, nc]:
                    continue
                gap = _gap(2 * nh, nr, nc, *field)
                near_start = (nr - start[1]) ** 2 + (nc - start[2]) ** 2 <= escape_cells**2
                if gap < (escape_side if near_start else side):
                    continue
                length = math.hypot(steps[h, 0], steps[h, 1]) * cell
                step = length * (step_cost if move == 0 else reverse_cost)
                if gap < reach:
                    step *= tight_cost
                nkind = 1 if move == 0 else -1
            else:
                nr, nc = r, c
                nh = (h + 1) % n_h if move == 2 else (h - 1) % n_h
                halfway = 2 * h + 1 if move == 2 else (2 * h - 1) % n_angles
                near_start = (nr - start[1]) ** 2 + (nc - start[2]) ** 2 <= escape_cells**2
                need = escape_side if near_start else side
                if _gap(2 * nh, nr, nc, *field) < need or _gap(halfway, nr, nc, *field) < need:
                    continue
                step = turn_cost
                nkind = 0
            ns = (nh * rows + nr) * cols + nc
            if done[ns]:
                continue
            g = cost[s] + step
            if g < cost[ns]:
                cost[ns] = g
                parent[ns] = s
                kind[ns] = nkind
                heuristic = math.hypot((nc + 0.5) * cell - goal_x, (nr + 0.5) * cell - goal_y) * greed
                heapq.heappush(heap, (g + heuristic, ns))
    if found < 0:
        return np.zeros((0, 4), dtype=np.int64)
    count = 0
    s = found
    while s >= 0:
        count += 1
        s = parent[s]
    states = np.zeros((count, 4), dtype=np.int64)
    s = found
    for i in range(count - 1, -1, -1):
        states[i, 0] = s // (rows * cols)
        states[i, 1] = (s // cols) % rows
        states[i, 2] = s % cols
        states[i, 3] = kind[s]
        s = parent[s]
    return states


@dataclass(frozen=True)
class Manoeuvre:
    """A planned manoeuvre: poses (M, 3) of x, y and heading [rad], and how the chair reached each
    (``FORWARD``, ``REVERSE`` or ``TURN``; the first is the start)."""

    poses: np.ndarray
    moves: np.ndarray


class FootprintLattice:
    """The headings the footprint fits at in the cells of a box, for one set of obstacles; found
    as the search asks (most cells of a room are settled by their clearance alone)."""

    def __init__(self, obstacles: np.ndarray, clearance: ClearanceGrid, params: LatticeParams):
        self.grid = clearance
        self.params = params
        rows, cols = clearance.clearance.shape
        self.shape = (rows, cols)
        p = params
        half_l = p.length / 2 + p.end_margin - p.side_margin
        reach = p.side_margin + p.comfort
        bucket = math.hypot(half_l, p.width / 2) + reach
        points = _unique_points(np.asarray(obstacles, float).reshape(-1, 2), clearance.cell / 2)
        origin = clearance.origin
        brows = max(1, math.ceil(rows * clearance.cell / bucket))
        bcols = max(1, math.ceil(cols * clearance.cell / bucket))
        # A point outside the box goes to the edge bucket nearest it: its gaps are still exact.
        bucket_row = np.clip(np.floor((points[:, 1] - origin[1]) / bucket).astype(np.int64), 0, brows - 1)
        bucket_col = np.clip(np.floor((points[:, 0] - origin[0]) / bucket).astype(np.int64), 0, bcols - 1)
        index = bucket_row * bcols + bucket_col
        order = np.argsort(index, kind="stable")
        starts = np.searchsorted(index[order], np.arange(brows * bcols + 1))
        angles = np.arange(2 * HEADINGS) * (math.pi / HEADINGS)  # each heading and each half-way angle
        memo = np.full((2 * HEADINGS, rows, cols), -1.0, dtype=np.float32)
        free = np.minimum(clearance.clearance, 1e9).astype(np.float64)
        self.field = (memo, angles, np.ascontiguousarray(points[order]), starts.astype(np.int64),
                      brows, bcols, bucket, free, origin[0], origin[1], clearance.cell, half_l,
                      p.width / 2, reach)  # fmt: skip

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of a world point, clipped into the box."""
        (row,), (col,) = self.grid.index(np.array([(x, y)]))
        return int(row), int(col)

    def fits(self, x: float, y: float, theta: float) -> bool:
        """Whether the footprint keeps its side margin at the pose's cell and nearest heading."""
        row, col = self.cell_of(x, y)
        return _gap(2 * heading_index(theta), row, col, *self.field) >= self.params.side_margin

    def plan(self, start: tuple[float, float, float], goal: tuple[float, float], goal_radius: float,
             allowed: np.ndarray | None = None, any_heading: bool = False) -> Manoeuvre | None:  # fmt: skip
        """The quickest manoeuvre from the pose ``start`` (or, ``any_heading``, from its point at
        whichever heading fits) to within ``goal_radius`` of ``goal`` at any heading, through
        cells ``allowed`` (R, C) (all when None); None when there is none. The start state itself
        may be tight (the chair is where it is)."""
        p = self.params
        rows, cols = self.shape
        grid = self.grid
        row, col = self.cell_of(start[0], start[1])
        centres = grid.centres(*np.indices(self.shape).reshape(2, -1)).reshape(rows, cols, 2)
        goal_mask = np.hypot(*(centres - goal).transpose(2, 0, 1)) <= goal_radius
        if allowed is None:
            allowed = np.ones(self.shape, dtype=bool)
        heading = heading_index(start[2])
        escape_side = min(p.side_margin, 0.9 * _gap(2 * heading, row, col, *self.field))
        headings = np.zeros(0, dtype=np.int64)
        if any_heading:
            headings = np.array([h for h in range(HEADINGS)
                                 if _gap(2 * h, row, col, *self.field) >= p.side_margin], dtype=np.int64)  # fmt: skip
            escape_side = p.side_margin
        states = _search(self.field, p.side_margin, escape_side, p.escape / grid.cell,
                         p.side_margin + p.comfort, allowed, STEPS,
                         np.array([heading, row, col], dtype=np.int64), headings, goal_mask,
                         goal[0] - grid.origin[0], goal[1] - grid.origin[1], 1.0 / p.speed,
                         p.reverse_cost / p.reverse_speed, (2 * math.pi / HEADINGS) / p.turn_rate, p.tight_cost,
                         p.greed / p.speed)  # fmt: skip
        if len(states) == 0:
            return None
        poses = np.column_stack((grid.centres(states[:, 1], states[:, 2]),
                                 states[:, 0] * (2 * math.pi / HEADINGS)))  # fmt: skip
        return Manoeuvre(poses, states[:, 3].copy())


def heading_index(theta: float) -> int:
    """The lattice heading nearest ``theta`` [rad]."""
    return int(round(theta / (2 * math.pi / HEADINGS))) % HEADINGS


def _unique_points(points: np.ndarray, resolution: float) -> np.ndarray:
    """One point per ``resolution`` square (the splat costs per point; a dense wall adds nothing)."""
    if len(points) == 0:
        return points
    keys = np.floor(points / resolution).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return np.ascontiguousarray(points[np.sort(first)])


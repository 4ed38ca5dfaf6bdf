"""Things that move, found in what the Kinect senses: blobs of near-field points tracked from frame
to frame with a velocity estimate.

Not in the paper, whose collision avoidance treats every reading as standing still. A person is
only ever sensed (DESIGN.md, third wave): here as a blob of near-field cells, in the world frame of
the pose estimate, no larger than ``max_extent``. Blobs are matched to tracks by the nearest
predicted position within ``gate``; a track's velocity is smoothed over about ``smoothing``
seconds; a blob smaller than ``min_extent`` (the edge of a box at the border of the view) is no
track. A track is *moving* once it has been seen ``min_updates`` times, goes faster than
``min_speed`` and has travelled ``min_travel`` from where it was first seen: a static box whose
visible part shifts as the chair drives past moves its centre a little, never that far, and no
track starts moving while the chair turns faster than ``max_turn`` (its view sweeps across the
furniture), unless it comes straight at the chair faster than ``turning_approach``: the sweep
slides a box's visible part across the line of sight, never along it. Points on
the plan's walls are left out before blobs are formed, so a wall that slides through the view is no
blob at all.

Moving tracks serve two things: what the near-field memory and the route map must not keep (a
walked-through corridor is not blocked, and what a sonar would hear where someone who walked
stands is them, not an obstacle), and the velocities a yielding behavior predicts with. Someone
who walked and is lost to the view stays where last seen for ``remember`` seconds, and for as
long as a sonar hears something there (up to ``remember_heard``): beside the chair the Kinect
is blind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.geometry import Pose2D
from ateks.perception.clearance import sonar_cone_points


class MoverParams(BaseModel):
    """How blobs are formed and when a track counts as moving."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    cell: float = Field(0.1, gt=0, le=0.5, description="cell that joins points into blobs [m]")
    max_extent: float = Field(0.9, gt=0, description="largest blob that can be a person [m]")
    min_extent: float = Field(0.3, ge=0, description="smallest blob that can be a person: the edge of a box at the view's border is smaller [m]")
    min_points: int = Field(6, ge=1, description="near-field cells a blob needs")
    gate: float = Field(0.6, gt=0, description="farthest a blob may be from a track's prediction [m]")
    smoothing: float = Field(0.5, gt=0, description="time constant of the velocity estimate [s]")
    min_speed: float = Field(0.3, ge=0, description="speed above which a track moves [m/s]")
    min_travel: float = Field(0.6, ge=0, description="travel from where it was first seen [m]")
    min_updates: int = Field(4, ge=1, description="frames a track needs before it moves")
    lost_after: float = Field(1.0, gt=0, description="a track unseen this long is dropped [s]")
    max_turn: float = Field(0.15, gt=0, description="while the chair turns faster, no track starts moving [rad/s]")
    turning_approach: float = Field(0.6, gt=0, description="...unless it comes straight at the chair faster than this [m/s]")
    wall_band: float = Field(0.15, ge=0, description="points this near a plan wall are the wall [m]")
    remember: float = Field(3.0, ge=0, description="how long someone who walked and then left every view still stands where last seen [s]")
    heard_gap: float = Field(0.3, ge=0, description="a sonar echo off the plan's walls this near (beyond their radius) where someone lost to the sensors was last seen says they still stand there [m]")
    remember_heard: float = Field(15.0, ge=0, description="how long after it last saw them a sonar that hears something there keeps someone lost to the sensors [s]")


@dataclass(frozen=True, slots=True)
class Mover:
    """A tracked blob, world frame: centre, velocity, radius (half its extent)."""

    id: int
    x: float
    y: float
    vx: float
    vy: float
    radius: float
    moving: bool
    #: It has moved at some time since it was first seen: a person, though standing now.
    walked: bool = False
    #: False: someone who walked and is lost to the sensors, kept where they were last seen
    #: (the Kinect sees ahead only, and the sonar ring has gaps beside the chair).
    seen: bool = True

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    def at(self, seconds: float) -> tuple[float, float]:
        """Where it will be in ``seconds`` at its present velocity."""
        return self.x + self.vx * seconds, self.y + self.vy * seconds


@dataclass
class _Track:
    id: int
    x: float
    y: float
    first: tuple[float, float]
    time: float
    radius: float
    vx: float = 0.0
    vy: float = 0.0
    updates: int = 1
    moving: bool = False
    walked: bool = False
    #: The blob of this frame that it matched (-1: none).
    blob: int = -1
    #: When a sonar last heard something where it was lost.
    heard: float = -math.inf


@numba.njit(cache=True, nogil=True)
def _blob_table(points, walls, band, cell):
    """Blobs of the points off the walls: each point's blob (-1 on a wall), and per blob its
    number of points, mean and extent (the larger side of its bounding box)."""
    n = points.shape[0]
    off = ~near_segments(points, walls, band) if band > 0 else np.ones(n, np.bool_)
    index = np.flatnonzero(off)
    cells = np.empty((index.shape[0], 2), np.int64)
    for a in range(index.shape[0]):
        cells[a, 0] = math.floor(points[index[a], 0] / cell)
        cells[a, 1] = math.floor(points[index[a], 1] / cell)
    roots = cell_labels(cells)
    labels = np.full(n, -1, np.int64)
    blob_of_root = np.full(index.shape[0], -1, np.int64)
    blobs = 0
    for a in range(index.shape[0]):
        if blob_of_root[roots[a]] < 0:
            blob_of_root[roots[a]] = blobs
            blobs += 1
        labels[index[a]] = blob_of_root[roots[a]]
    count = np.zeros(blobs, np.int64)
    mean = np.zeros((blobs, 2))
    low = np.full((blobs, 2), np.inf)
    high = np.full((blobs, 2), -np.inf)
    for a in range(index.shape[0]):
        b, x, y = labels[index[a]], points[index[a], 0], points[index[a], 1]
        count[b] += 1
        mean[b, 0] += x
        mean[b, 1] += y
        low[b, 0], low[b, 1] = min(low[b, 0], x), min(low[b, 1], y)
        high[b, 0], high[b, 1] = max(high[b, 0], x), max(high[b, 1], y)
    extent = np.empty(blobs)
    for b in range(blobs):
        mean[b, 0] /= count[b]
        mean[b, 1] /= count[b]
        extent[b] = max(high[b, 0] - low[b, 0], high[b, 1] - low[b, 1])
    return labels, count, mean, extent


def blob_labels(points: np.ndarray, cell: float) -> np.ndarray:
    """Each point's blob (N,) of touching cells (8-neighbours), numbered 0, 1, ... in the order
    of their first points."""
    labels, *_ = _blob_table(np.asarray(points, float).reshape(-1, 2), np.zeros((0, 4)), 0.0, cell)
    return labels


def blobs(points: np.ndarray, cell: float) -> list[np.ndarray]:
    """The points (N, 2) grouped into blobs of touching cells (8-neighbours), index arrays, the
    blob of the first point first."""
    labels = blob_labels(points, cell)
    return [np.flatnonzero(labels == b) for b in range(int(labels.max()) + 1)] if len(labels) else []


@numba.njit(cache=True, nogil=True)
def cell_labels(cells):
    """A label per point: the index of the first point of its blob (union-find over the points,
    two joined when their cells touch; cells sorted by row keep the pairs to look at few)."""
    n = cells.shape[0]
    parent = np.arange(n)
    order = np.argsort(cells[:, 0] * 4_000_037 + cells[:, 1])
    for a in range(n):
        i = order[a]
        for b in range(a + 1, n):
            j = order[b]
            if cells[j, 0] - cells[i, 0] > 1:
                break
            if abs(cells[j, 1] - cells[i, 1]) <= 1:
                ri, rj = i, j
                while parent[ri] != ri:
                    ri = parent[ri]
                while parent[rj] != rj:
                    rj = parent[rj]
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
    labels = np.empty(n, np.int64)
    for i in range(n):
        root = i
        while parent[root] != root:
            root = parent[root]
        labels[i] = root
    return labels


@numba.njit(cache=True, nogil=True)
def near_segments(points, segments, band):
    """Whether each point (N, 2) lies within ``band`` of some segment (S, 4: ax, ay, bx, by)."""
    out = np.zeros(points.shape[0], np.bool_)
    for s in range(segments.shape[0]):
        ax, ay, bx, by = segments[s, 0], segments[s, 1], segments[s, 2], segments[s, 3]
        dx, dy = bx - ax, by - ay
        length2 = max(dx * dx + dy * dy, 1e-12)
        low_x, high_x = min(ax, bx) - band, max(ax, bx) + band
        low_y, high_y = min(ay, by) - band, max(ay, by) + band
        for n in range(points.shape[0]):
            x, y = points[n, 0], points[n, 1]
            if out[n] or x < low_x or x > high_x or y < low_y or y > high_y:
                continue
            t = min(max(((x - ax) * dx + (y - ay) * dy) / length2, 0.0), 1.0)
            out[n] = math.hypot(x - ax - t * dx, y - ay - t * dy) < band
    return out


class MoverTracker:
    """Tracks of the blobs of near-field points; :meth:`update` once per Kinect frame."""

    def __init__(self, params: MoverParams | None = None, walls: np.ndarray | None = None):
        """``walls``: the plan's wall faces (S, 4), whose points are never a blob."""
        self.params = params or MoverParams()
        self.walls = np.zeros((0, 4)) if walls is None else np.asarray(walls, float).reshape(-1, 4)
        self._tracks: list[_Track] = []
        self._unseen: list[_Track] = []
        self._next_id = 0
        self.movers: tuple[Mover, ...] = ()

    def update(self, time: float, pose: Pose2D, near_robot: np.ndarray, turn_rate: float = 0.0) -> np.ndarray:
        """Match this frame's blobs to the tracks; the mask (N,) of ``near_robot``'s points that
        belong to a moving track (they are not to be remembered). ``turn_rate`` is the chair's
        measured yaw rate (the encoders': the estimate's heading jitters with every fix)."""
        p = self.params
        near_robot = np.asarray(near_robot, float).reshape(-1, 2)
        if len(near_robot) == 0 and not self._tracks and not self._unseen:
            self.movers = ()
            return np.zeros(0, bool)
        points = pose.to_parent(near_robot) if len(near_robot) else np.zeros((0, 2))
        labels, count, mean, extent = _blob_table(points, self.walls, p.wall_band, p.cell)
        person_sized = np.flatnonzero((count >= p.min_points) & (extent <= p.max_extent)
                                      & (extent >= p.min_extent))  # fmt: skip
        found = [(mean[k], max(extent[k] / 2, 0.1), k) for k in person_sized]
        self._match(time, found)
        turning = abs(turn_rate) > p.max_turn
        moving = np.zeros(len(points), bool)
        movers = []
        for track in self._tracks:
            if track.time != time:
                continue
            track.moving = self._is_moving(track) and (track.moving or not turning
                                                        or self._coming_at(track, pose))  # fmt: skip
            is_moving = track.moving
            track.walked = track.walked or is_moving
            if is_moving:
                moving |= labels == track.blob
            movers.append(Mover(track.id, track.x, track.y, track.vx, track.vy, track.radius,
                                is_moving, track.walked))  # fmt: skip
        self._unseen = [t for t in self._unseen if time - max(t.time + p.lost_after, t.heard) <= p.remember
                        and all(math.dist((t.x, t.y), (m.x, m.y)) > p.gate for m in movers)]  # fmt: skip
        movers += [Mover(t.id, t.x, t.y, 0.0, 0.0, t.radius, False, True, False) for t in self._unseen]
        self.movers = tuple(movers)
        return moving

    def people_in_view(self) -> list[Mover]:
        """The tracks the view has now that are people: moving, or standing having walked. What
        the memory holds where they stand, that a sonar would hear, is them, not an obstacle to
        keep: the Kinect shows them while in view, and lost to it the tracker keeps them where
        last seen. Kept, the cells of someone who stood at the chair's front, nearer than the
        Kinect sees, stayed after they walked off, and the chair stood before nobody until its
        escape gave up."""
        return [m for m in self.movers if m.seen and m.walked]

    def hear(self, time: float, pose: Pose2D, ranges: np.ndarray, mounts: np.ndarray, cone_deg: float) -> None:
        """Someone who walked and was lost to the view still stands where last seen while a sonar
        hears something there, off the plan's walls: beside the chair, where the Kinect is blind,
        a person waits as long as the chair does (``remember`` alone let a chair that stood for
        someone at its front corner turn into them four seconds later)."""
        p = self.params
        lost = [t for t in self._unseen if time - t.time <= p.remember_heard]
        if not lost:
            return
        spread = 5
        arcs = sonar_cone_points(ranges, mounts, cone_deg, spread)
        if not len(arcs):
            return
        points = pose.to_parent(arcs)
        on_wall = near_segments(points, self.walls, p.wall_band).reshape(-1, spread).any(axis=1)
        points = points.reshape(-1, spread, 2)[~on_wall].reshape(-1, 2)
        for track in lost:
            if len(points) and np.hypot(*(points - (track.x, track.y)).T).min() <= track.radius + p.heard_gap:
                track.heard = time

    def _coming_at(self, track: _Track, pose: Pose2D) -> bool:
        """It comes straight at the chair faster than ``turning_approach``: a box the turning
        view sweeps over seems to slide across the line of sight, never along it."""
        dx, dy = pose.x - track.x, pose.y - track.y
        distance = math.hypot(dx, dy)
        return distance > 1e-9 and (track.vx * dx + track.vy * dy) / distance > self.params.turning_approach

    def _is_moving(self, track: _Track) -> bool:
        p = self.params
        travelled = math.dist((track.x, track.y), track.first)
        return (track.updates >= p.min_updates and math.hypot(track.vx, track.vy) > p.min_speed
                and travelled >= p.min_travel)  # fmt: skip

    def _match(self, time: float, found: list) -> None:
        """Greedy nearest matching of blobs to the tracks' predicted positions, nearest first."""
        p = self.params
        self._unseen += [t for t in self._tracks if time - t.time > p.lost_after and t.walked]
        self._tracks = [t for t in self._tracks if time - t.time <= p.lost_after]
        pairs = []
        for b, (centre, _, _) in enumerate(found):
            for k, track in enumerate(self._tracks):
                dt = time - track.time
                predicted = (track.x + track.vx * dt, track.y + track.vy * dt)
                distance = math.dist(centre, predicted)
                if distance <= p.gate:
                    pairs.append((distance, b, k))
        used_blobs, used_tracks = set(), set()
        for _, b, k in sorted(pairs):
            if b in used_blobs or k in used_tracks:
                continue
            used_blobs.add(b)
            used_tracks.add(k)
            self._advance(self._tracks[k], time, *found[b])
        for b, (centre, radius, blob) in enumerate(found):
            if b not in used_blobs:
                track = _Track(self._next_id, float(centre[0]), float(centre[1]),
                               (float(centre[0]), float(centre[1])), time, radius, blob=int(blob),
                               walked=self._someone_was_near(centre))  # fmt: skip
                self._next_id += 1
                self._tracks.append(track)

    def _someone_was_near(self, centre: np.ndarray) -> bool:
        """A new blob within ``gate`` of a track that walked and was lost (a person the view lost
        a moment, or whose blob split off a wall or a neighbour) is that person: it has walked."""
        return any(t.walked and math.dist(centre, (t.x, t.y)) <= self.params.gate
                   for t in (*self._tracks, *self._unseen))  # fmt: skip

    def _advance(self, track: _Track, time: float, centre: np.ndarray, radius: float, blob: int) -> None:
        dt = time - track.time
        if dt > 1e-9:
            gain = 1.0 - math.exp(-dt / self.params.smoothing)
            track.vx += gain * ((centre[0] - track.x) / dt - track.vx)
            track.vy += gain * ((centre[1] - track.y) / dt - track.vy)
        track.x, track.y = float(centre[0]), float(centre[1])
        track.time, track.radius, track.blob = time, radius, int(blob)
        track.updates += 1

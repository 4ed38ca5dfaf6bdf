"""Following a manoeuvre (``ateks.navigation.lattice``): turns on the spot to each turn's heading, and pure
pursuit along each straight or curved run, forward or back.

Not in the paper. A manoeuvre is only worth what its follower keeps of its margins: the chair
drives each run at its speed, slows into the run's end (a turn or a change of direction follows
there), curves no sharper than ``max_curvature``, and stops when its heading is far off the way
(a turn there was never planned: the manoeuvre is planned again from where the chair stands).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ateks.geometry import Pose2D, wrap_angle
from ateks.navigation.lattice import TURN, Manoeuvre


@dataclass(frozen=True)
class TrackParams:
    """Speeds [m/s, rad/s], how close counts as on a run's end or heading, and the pursuit."""

    speed: float = 0.3
    reverse_speed: float = 0.15
    turn_rate: float = 0.4
    turn_gain: float = 1.5
    lookahead: float = 0.35
    heading_tolerance: float = math.radians(4.0)
    align_angle: float = math.radians(30.0)
    end_tolerance: float = 0.02
    stop_speed: float = 0.06
    braking: float = 0.4
    #: [1/m] the sharpest curve a drive takes (2: a 0.5 m radius): a chair that is off its run
    #: comes back onto it over a distance instead of swinging its corners round on the spot
    max_curvature: float = 2.0


@dataclass(frozen=True)
class Run:
    """Consecutive states of one move kind: a turn to ``poses[-1]``'s heading, or a drive through
    ``poses`` (the run's start first) with ``sign`` +1 forward, -1 back."""

    poses: np.ndarray
    sign: int

    @property
    def turn(self) -> bool:
        return self.sign == 0


def runs_of(manoeuvre: Manoeuvre) -> list[Run]:
    """The manoeuvre cut where its move kind changes."""
    moves, poses = manoeuvre.moves, manoeuvre.poses
    runs: list[Run] = []
    first = 1
    for i in range(2, len(moves) + 1):
        if i == len(moves) or moves[i] != moves[first]:
            runs.append(Run(poses[first - 1 : i], int(np.sign(moves[first])) if moves[first] != TURN else 0))
            first = i
    return runs


class ManoeuvreTracker:
    """(v, w) commands that follow one manoeuvre's runs in order; ``done`` once the last ends."""

    def __init__(self, manoeuvre: Manoeuvre, params: TrackParams | None = None):
        self.params = params or TrackParams()
        self.runs = runs_of(manoeuvre)
        self.index = 0
        self.along = 0  # the run's segment the chair was last nearest
        #: The chair turned too far off a run to drive on along it; it stands until planned again.
        self.lost = False

    @property
    def done(self) -> bool:
        return self.index >= len(self.runs)

    @property
    def current(self) -> Run | None:
        return None if self.done else self.runs[self.index]

    def command(self, pose: Pose2D) -> tuple[float, float]:
        if self.lost:
            return 0.0, 0.0
        while not self.done:
            run = self.runs[self.index]
            command = self._turn(pose, run) if run.turn else self._drive(pose, run)
            if command is not None:
                return command
            self.index += 1
            self.along = 0
        return 0.0, 0.0

    def _turn(self, pose: Pose2D, run: Run) -> tuple[float, float] | None:
        error = float(wrap_angle(run.poses[-1, 2] - pose.theta))
        if abs(error) <= self.params.heading_tolerance:
            return None
        return 0.0, self._turn_rate(error)

    def _turn_rate(self, error: float) -> float:
        p = self.params
        rate = min(p.turn_rate, max(p.turn_gain * abs(error), 0.1))
        return math.copysign(rate, error)

    def _drive(self, pose: Pose2D, run: Run) -> tuple[float, float] | None:
        p = self.params
        points = run.poses[:, :2]
        here = np.array([pose.x, pose.y])
        end = points[-1]
        direction = run.poses[-1, 2] + (math.pi if run.sign < 0 else 0.0)
        heading_end = np.array([math.cos(direction), math.sin(direction)])
        past_end = float(np.dot(here - end, heading_end)) >= -p.end_tolerance
        if math.dist(here, end) <= p.end_tolerance or (past_end and self.along >= len(points) - 2):
            return None
        self.along = self._nearest(points, here)
        left = _length(points[self.along:]) + math.dist(here, points[self.along])
        # The carrot runs on past the end along the run's last direction: aimed at the end point
        # itself, a chair a little beside it would swing round onto it.
        extended = np.vstack((points, end + heading_end * p.lookahead))
        carrot = _point_along(extended, self.along, here, p.lookahead)
        facing = pose.theta + (math.pi if run.sign < 0 else 0.0)
        alpha = float(wrap_angle(math.atan2(carrot[1] - pose.y, carrot[0] - pose.x) - facing))
        if abs(alpha) > p.align_angle:  # off the run: a turn here was never planned; stop
            self.lost = True
            return 0.0, 0.0
        cruise = p.speed if run.sign > 0 else p.reverse_speed
        speed = min(cruise, max(p.stop_speed, math.sqrt(2 * p.braking * max(left - p.end_tolerance, 0.0))))
        curvature = 2.0 * math.sin(alpha) / max(math.dist(here, carrot), p.lookahead / 2)
        curvature = max(-p.max_curvature, min(p.max_curvature, curvature))
        w = speed * curvature
        if abs(w) > p.turn_rate:  # keep the curve: slow down rather than cut it
            speed *= p.turn_rate / abs(w)
            w = math.copysign(p.turn_rate, w)
        return run.sign * speed, w

    def _nearest(self, points: np.ndarray, here: np.ndarray) -> int:
        """The nearest segment start at or after the last one (the chair does not go back on a run)."""
        ahead = points[self.along:]
        return self.along + int(np.argmin(np.hypot(*(ahead - here).T)))


def _length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0


def _point_along(points: np.ndarray, index: int, here: np.ndarray, distance: float) -> np.ndarray:
    """The point ``distance`` along the run from its ``index``-th point on (the end if shorter)."""
    left = distance
    for a, b in zip(points[index:-1], points[index + 1:], strict=True):
        step = math.dist(a, b)
        if step >= left:
            return a + (b - a) * (left / step)
        left -= step
    return points[-1]

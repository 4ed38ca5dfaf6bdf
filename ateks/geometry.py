"""Planar poses and frame transforms (paper eq. 1-2) plus the sensor mounting transform.

Conventions (DESIGN.md): SI units, world frame x east / y north, robot frame x forward / y left,
angles counter-clockwise and wrapped to (-pi, pi].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """Wrap an angle (or an array of angles) into (-pi, pi].

    >>> round(wrap_angle(3 * math.pi / 2), 6) == round(-math.pi / 2, 6)
    True
    >>> wrap_angle(-math.pi) == math.pi
    True
    """
    if isinstance(angle, (float, int)):  # a number: the same operation without numpy's overhead
        return math.pi - (math.pi - float(angle)) % (2.0 * math.pi)
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)
    if np.ndim(wrapped) == 0:
        return float(wrapped)
    return wrapped


def segment_distance(point: tuple[float, float], a: tuple[float, float],
                     b: tuple[float, float]) -> float:  # fmt: skip
    """Distance from ``point`` to the segment from ``a`` to ``b``.

    >>> segment_distance((1.0, 1.0), (0.0, 0.0), (2.0, 0.0))
    1.0
    """
    (ax, ay), (bx, by) = a, b
    length_sq = (bx - ax) ** 2 + (by - ay) ** 2
    t = (
        0.0
        if length_sq == 0
        else ((point[0] - ax) * (bx - ax) + (point[1] - ay) * (by - ay)) / length_sq
    )
    t = min(max(t, 0.0), 1.0)
    return math.hypot(point[0] - ax - t * (bx - ax), point[1] - ay - t * (by - ay))


def segment_points(a: tuple[float, float], b: tuple[float, float], spacing: float) -> np.ndarray:
    """Points from ``a`` to ``b`` (both ends included) at most ``spacing`` apart, (N, 2)."""
    count = max(2, math.ceil(math.dist(a, b) / spacing) + 1)
    t = np.linspace(0.0, 1.0, count)[:, None]
    return np.asarray(a, float) + t * (np.asarray(b, float) - np.asarray(a, float))


def polyline_faces(points, thickness: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Both faces of each segment of a thick polyline (a wall), half the thickness off its centre
    line; zero-length segments have none.

    >>> polyline_faces(((0.0, 0.0), (2.0, 0.0)), 0.2)
    [((0.0, 0.1), (2.0, 0.1)), ((0.0, -0.1), (2.0, -0.1))]
    """
    faces = []
    for a, b in zip(points, points[1:], strict=False):
        dx, dy = b[0] - a[0], b[1] - a[1]
        length = math.hypot(dx, dy)
        if length < 1e-9:
            continue
        nx, ny = -dy / length * thickness / 2, dx / length * thickness / 2
        faces.append(((a[0] + nx, a[1] + ny), (b[0] + nx, b[1] + ny)))
        faces.append(((a[0] - nx, a[1] - ny), (b[0] - nx, b[1] - ny)))
    return faces


def footprint_circle_gap(x, y, theta, px, py, radius, length: float, width: float):
    """Gap between a ``length`` x ``width`` footprint at pose (x, y, theta) and a circle of
    ``radius`` at (px, py), negative where they overlap; numbers or arrays, elementwise.

    >>> float(footprint_circle_gap(0.0, 0.0, 0.0, 1.55, 0.0, 0.25, 1.1, 0.65))
    0.75
    >>> round(float(footprint_circle_gap(0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 1.1, 0.65)), 6)
    -0.425
    """
    c, s = np.cos(theta), np.sin(theta)
    dx, dy = px - x, py - y
    lx = np.abs(c * dx + s * dy) - length / 2
    ly = np.abs(-s * dx + c * dy) - width / 2
    return np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0)) + np.minimum(np.maximum(lx, ly), 0.0) - radius


def footprint_outline(length: float, width: float, along: int = 9, across: int = 5) -> np.ndarray:
    """Points spread along the outline of a ``length`` x ``width`` rectangle centred on the origin."""
    xs = np.linspace(-length / 2, length / 2, along)
    ys = np.linspace(-width / 2, width / 2, across)
    sides = [(x, y) for x in xs for y in (ys[0], ys[-1])]
    ends = [(x, y) for x in (xs[0], xs[-1]) for y in ys[1:-1]]
    return np.array(sides + ends)


@numba.njit(cache=True, nogil=True, inline="always")
def parent_xy(px, py, x, y, c, s):
    """One robot-frame point (px, py) in the parent frame of the pose (x, y) whose heading has
    cosine ``c`` and sine ``s``: eq. 2, for kernels (the numpy form's operations and bits)."""
    return c * px - s * py + x, s * px + c * py + y


@numba.njit(cache=True, nogil=True, inline="always")
def local_xy(px, py, x, y, c, s):
    """The inverse of :func:`parent_xy`."""
    dx, dy = px - x, py - y
    return c * dx + s * dy, -s * dx + c * dy


@numba.njit(cache=True, nogil=True)
def _to_parent(p, x, y, c, s):
    """:meth:`Pose2D.to_parent` of float64 points in one loop (these run a dozen times a tick on
    a few hundred points)."""
    out = np.empty((p.shape[0], 2))
    for n in range(p.shape[0]):
        out[n, 0], out[n, 1] = parent_xy(p[n, 0], p[n, 1], x, y, c, s)
    return out


@numba.njit(cache=True, nogil=True)
def _to_local(p, x, y, c, s):
    """:meth:`Pose2D.to_local` of float64 points in one loop."""
    out = np.empty((p.shape[0], 2))
    for n in range(p.shape[0]):
        out[n, 0], out[n, 1] = local_xy(p[n, 0], p[n, 1], x, y, c, s)
    return out


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A planar pose: position (x, y) in metres and heading theta in radians."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def matrix(self) -> np.ndarray:
        """The homogeneous transform of eq. 1: maps robot-frame points to the parent frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.array([[c, -s, self.x], [s, c, self.y], [0.0, 0.0, 1.0]])

    def to_parent(self, points: np.ndarray) -> np.ndarray:
        """Eq. 2 for an (N, 2) array: robot-frame points expressed in the parent (world) frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        p = np.asarray(points)
        if p.dtype == np.float64 and p.ndim == 2:
            return _to_parent(p, self.x, self.y, c, s)
        return np.stack((c * p[:, 0] - s * p[:, 1] + self.x, s * p[:, 0] + c * p[:, 1] + self.y), 1)

    def to_local(self, points: np.ndarray) -> np.ndarray:
        """The inverse of :meth:`to_parent`: parent-frame (N, 2) points in this pose's frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        p = np.asarray(points)
        if p.dtype == np.float64 and p.ndim == 2:
            return _to_local(p, self.x, self.y, c, s)
        dx, dy = p[:, 0] - self.x, p[:, 1] - self.y
        return np.stack((c * dx + s * dy, -s * dx + c * dy), 1)

    def compose(self, other: Pose2D) -> Pose2D:
        """This pose followed by ``other`` expressed in this pose's frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return Pose2D(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            float(wrap_angle(self.theta + other.theta)),
        )

    def distance_to(self, x: float, y: float) -> float:
        """Euclidean distance from this pose's position to a point."""
        return math.hypot(x - self.x, y - self.y)


class MountPose(BaseModel):
    """Where a sensor sits on the chair, in the robot frame.

    ``tilt`` pitches the sensor down (positive values look at the floor); there is no roll.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    x: float = Field(0.35, description="forward offset from the centre of gravity [m]")
    y: float = Field(0.0, description="lateral offset, left positive [m]")
    z: float = Field(1.0, gt=0.0, description="height above the floor [m]")
    yaw: float = Field(0.0, ge=-math.pi, le=math.pi, description="heading in the robot frame [rad]")
    tilt: float = Field(
        math.radians(10.0), ge=-math.pi / 2, le=math.pi / 2, description="pitch down [rad]"
    )

    def camera_to_robot_matrix(self) -> np.ndarray:
        """4x4 transform from the optical camera frame (x right, y down, z forward) to the robot frame.

        The optical frame is the one the Kinect driver publishes: depth is the camera's z axis.
        """
        # Optical axes expressed in an untilted body frame (x forward, y left, z up).
        optical_to_body = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
        ct, st = math.cos(self.tilt), math.sin(self.tilt)
        pitch_down = np.array([[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]])
        cy, sy = math.cos(self.yaw), math.sin(self.yaw)
        yaw = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        transform = np.eye(4)
        transform[:3, :3] = yaw @ pitch_down @ optical_to_body
        transform[:3, 3] = (self.x, self.y, self.z)
        return transform

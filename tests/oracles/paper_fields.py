"""Eq. 3-5 and the ratio law, written from the paper's text alone (section III, Table III).

It imports nothing from ``ateks``: it is what the paper says, so the tests can hold both
profiles' force code to it. Angles are radians from the chair's forward axis, counter-clockwise;
the chair frame has x forward and y to the left.

- Eq. 3-4: an obstacle at range R (a sector's mean range, or a sonar echo) pushes with
  FR = 1 - R / dmax while R < dmax, along the line to it, away from it; a sonar's push is scaled
  by its reliability factor.
- Eq. 5: the goal pulls with a unit vector toward it, in the chair's frame (yaw phi).
- "The transformation of forces to velocities is a simple process of taking ratios considering
  Vmax and wmax": v = Vmax * Fx and w = wmax * Fy, clipped to the limits (v kept >= 0: the
  Kinect looks forward, the chair does not back up on forces).
"""

from __future__ import annotations

import math


def push(range_: float, bearing: float, d_max: float, factor: float = 1.0) -> tuple[float, float]:
    """Eq. 3-4 for one obstacle."""
    if range_ >= d_max:
        return 0.0, 0.0
    magnitude = factor * (1.0 - range_ / d_max)
    return -magnitude * math.cos(bearing), -magnitude * math.sin(bearing)


def pull(chair: tuple[float, float, float], goal: tuple[float, float]) -> tuple[float, float]:
    """Eq. 5: (dGX, dGY) turned into the chair's frame by its yaw, as a unit vector."""
    x, y, phi = chair
    dx, dy = goal[0] - x, goal[1] - y
    ahead = dx * math.cos(phi) + dy * math.sin(phi)
    left = -dx * math.sin(phi) + dy * math.cos(phi)
    length = math.hypot(ahead, left)
    return (0.0, 0.0) if length == 0 else (ahead / length, left / length)


def command(force: tuple[float, float], v_max: float, w_max: float) -> tuple[float, float]:
    """The ratio law."""
    return v_max * min(max(force[0], 0.0), 1.0), w_max * min(max(force[1], -1.0), 1.0)


def paper_command(chair, goal, obstacles, d_max, v_max, w_max) -> tuple[float, float]:
    """One tick of the paper's law: ``obstacles`` are (range, bearing, factor) triples."""
    fx, fy = pull(chair, goal)
    for range_, bearing, factor in obstacles:
        px, py = push(range_, bearing, d_max, factor)
        fx, fy = fx + px, fy + py
    return command((fx, fy), v_max, w_max)

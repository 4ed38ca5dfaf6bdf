"""Pose estimate for the behaviors: wheel odometry corrected by the positioning fixes.

The positioning system (the paper's IÇKON) is unbiased but noisy; encoders are smooth but drift.
A complementary filter keeps the smoothness of one and the absolute reference of the other. With
white fix noise the estimate's noise is the fix's times sqrt(gain / (2 - gain)); the gain that
balances fix noise against encoder drift is about drift-per-fix over fix noise (the steady-state
Kalman gain when the one is much smaller than the other), so a noisier fix gets a smaller gain:
0.15 for the default fix (2 cm, 0.5 degrees), 0.03 for a real indoor fix of 10 cm and 3 degrees,
which the filter brings down to about 1.2 cm and 0.3 degrees.
"""

from __future__ import annotations

import math

from ateks.geometry import Pose2D, wrap_angle

#: Encoder drift the filter assumes between two fixes: 3 mm and 0.075 degrees (about 1 % of the
#: distance driven and 0.2 % of the angle turned at full speed and 10 fixes a second).
ODOMETRY_DRIFT = (0.003, math.radians(0.075))


def drive(pose: Pose2D, v: float, w: float, dt: float) -> Pose2D:
    """``pose`` after driving at (v, w) for ``dt``, on the chord at the mid-period heading."""
    mid = pose.theta + w * dt / 2
    return Pose2D(pose.x + v * dt * math.cos(mid), pose.y + v * dt * math.sin(mid),
                  float(wrap_angle(pose.theta + w * dt)))  # fmt: skip


class Odometry:
    """The distance driven by the wheel encoders, along the pose estimate's heading; started at
    the first fix.

    Its position drifts (about 1 % of the distance driven) but never jumps, so what was seen a
    few seconds ago and kept in its frame stays where it is relative to the chair, whatever a
    noisy fix does to the estimate's position meanwhile: the frame of a ROS local costmap
    (``odom``), not of the map. The heading is the estimate's, which the fixes keep from the
    drift the encoders have when the chair spins in place (its wheels scrub)."""

    def __init__(self):
        self.pose: Pose2D | None = None

    def update(self, fix: Pose2D, v: float, heading: float, dt: float) -> Pose2D:
        """The odometry pose after ``dt`` at measured speed ``v``, turned to ``heading``; the first
        call starts at ``fix``. A non-finite speed counts as standing still."""
        if self.pose is None:
            self.pose = _first(fix)
            return self.pose
        v = _motion(v, 0.0)[0]
        mid = self.pose.theta + float(wrap_angle(heading - self.pose.theta)) / 2
        self.pose = Pose2D(self.pose.x + v * dt * math.cos(mid), self.pose.y + v * dt * math.sin(mid),
                           heading)  # fmt: skip
        return self.pose


def _finite(pose: Pose2D) -> bool:
    return math.isfinite(pose.x) and math.isfinite(pose.y) and math.isfinite(pose.theta)


def _first(fix: Pose2D) -> Pose2D:
    if not _finite(fix):
        raise ValueError(f"the first positioning fix is not finite ({fix}): nothing to start from")
    return fix


def _motion(v: float, w: float) -> tuple[float, float]:
    """Measured (v, w), with a NaN or infinite reading taken as no motion rather than spread
    into every later pose."""
    return (v if math.isfinite(v) else 0.0), (w if math.isfinite(w) else 0.0)


class PoseFilter:
    """Predict with measured (v, w), then move a fraction ``gain`` of the position error and
    ``heading_gain`` of the heading error toward each new fix."""

    def __init__(self, gain: float = 0.15, heading_gain: float | None = None):
        heading_gain = gain if heading_gain is None else heading_gain
        if not (0 < gain <= 1 and 0 < heading_gain <= 1):
            raise ValueError("gains must lie in (0, 1]")
        self.gain = gain
        self.heading_gain = heading_gain
        self.pose: Pose2D | None = None
        self._last_fix: Pose2D | None = None

    @classmethod
    def for_fix_noise(cls, sigma_xy: float, sigma_theta: float) -> PoseFilter:
        """The filter for fixes of the given noise (per axis [m], heading [rad]); exact fixes
        (zero noise) are taken as they come."""
        def balanced(drift: float, noise: float) -> float:
            return 1.0 if noise <= drift else drift / noise

        return cls(balanced(ODOMETRY_DRIFT[0], sigma_xy), balanced(ODOMETRY_DRIFT[1], sigma_theta))

    def update(self, fix: Pose2D, v: float, w: float, dt: float) -> Pose2D:
        """The filtered pose after a period ``dt`` driven at measured (v, w) and the latest fix.
        A fix that is not finite is no fix: the estimate carries on with odometry alone and takes
        the next finite fix as it comes; a fix that does not change is no new fix either."""
        if self.pose is None:
            self.pose = self._last_fix = _first(fix)
            return fix
        predicted = drive(self.pose, *_motion(v, w), dt)
        if fix != self._last_fix and _finite(fix):
            g, h = self.gain, self.heading_gain
            predicted = Pose2D(
                predicted.x + g * (fix.x - predicted.x),
                predicted.y + g * (fix.y - predicted.y),
                float(wrap_angle(predicted.theta + h * wrap_angle(fix.theta - predicted.theta))),
            )
            self._last_fix = fix
        self.pose = predicted
        return predicted

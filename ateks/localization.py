"""Pose estimate for the behaviors: wheel odometry corrected by the positioning fixes.

The positioning system (the paper's IÇKON) is unbiased but noisy; encoders are smooth but drift.
A complementary filter keeps the smoothness of one and the absolute reference of the other, so
heading noise drops from the fix's 0.5 degrees to about 0.15.
"""

from __future__ import annotations

import math

from ateks.geometry import Pose2D, wrap_angle


class PoseFilter:
    """Predict with measured (v, w), then move a fraction ``gain`` toward each new fix."""

    def __init__(self, gain: float = 0.15):
        if not 0 < gain <= 1:
            raise ValueError("gain must lie in (0, 1]")
        self.gain = gain
        self.pose: Pose2D | None = None
        self._last_fix: Pose2D | None = None

    def update(self, fix: Pose2D, v: float, w: float, dt: float) -> Pose2D:
        """The filtered pose after a period ``dt`` driven at measured (v, w) and the latest fix."""
        if self.pose is None:
            self.pose, self._last_fix = fix, fix
            return fix
        mid = self.pose.theta + w * dt / 2
        predicted = Pose2D(
            self.pose.x + v * dt * math.cos(mid),
            self.pose.y + v * dt * math.sin(mid),
            float(wrap_angle(self.pose.theta + w * dt)),
        )
        if fix != self._last_fix:
            g = self.gain
            predicted = Pose2D(
                predicted.x + g * (fix.x - predicted.x),
                predicted.y + g * (fix.y - predicted.y),
                float(wrap_angle(predicted.theta + g * wrap_angle(fix.theta - predicted.theta))),
            )
            self._last_fix = fix
        self.pose = predicted
        return predicted

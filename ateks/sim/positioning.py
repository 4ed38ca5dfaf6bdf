"""Indoor positioning (the paper's IÇKON): a noisy pose fix at a fixed rate, held in between."""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.geometry import Pose2D, wrap_angle


class PositioningSpec(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    rate_hz: float = Field(10.0, gt=0, description="fixes per second")
    sigma_xy: float = Field(0.02, ge=0, le=10, description="position noise per axis [m]")
    sigma_theta_deg: float = Field(0.5, ge=0, le=180, description="heading noise [deg]")


class Positioning:
    """Returns the latest fix; a new one is drawn each time a fix period has elapsed."""

    def __init__(self, spec: PositioningSpec, rng: np.random.Generator):
        self.spec = spec
        self.rng = rng
        self.reset()

    def reset(self) -> None:
        self._next_fix = 0.0
        self._fix: Pose2D | None = None

    def estimate(self, time: float, truth: Pose2D) -> Pose2D:
        if self._fix is None or time >= self._next_fix - 1e-9:
            dx, dy = self.spec.sigma_xy * self.rng.standard_normal(2)
            dtheta = math.radians(self.spec.sigma_theta_deg) * self.rng.standard_normal()
            self._fix = Pose2D(truth.x + dx, truth.y + dy, float(wrap_angle(truth.theta + dtheta)))
            self._next_fix = time + 1.0 / self.spec.rate_hz
        return self._fix

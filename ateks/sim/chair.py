"""The wheelchair's physical description and its low-level controller (the paper's AKBL).

The AKBL turns a commanded (v, w) into two wheel forces: the command is rate-limited to the chair's
acceleration limits, split into wheel speeds, and each wheel runs a PI loop on its encoder speed.
Measured velocities therefore lag the commands, as in the paper's Fig. 11.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field


class ChairSpec(BaseModel):
    """Defaults: an electric wheelchair with its user (DESIGN.md)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    length: float = Field(1.10, ge=0.3, le=3.0, description="footprint along x [m]")
    width: float = Field(0.65, ge=0.3, le=2.0, description="footprint along y [m]")
    height: float = Field(
        1.30, ge=0.3, le=3.0, description="top of chair and user; higher obstacles clear it [m]"
    )
    mass: float = Field(150.0, ge=50, le=400, description="chair plus user [kg]")
    track: float = Field(0.56, gt=0, le=2.0, description="distance between the drive wheels [m]")
    max_wheel_force: float = Field(300.0, gt=0, description="traction force limit per wheel [N]")
    kp: float = Field(600.0, ge=0, description="wheel PI proportional gain [N/(m/s)]")
    ki: float = Field(1500.0, ge=0, description="wheel PI integral gain [N/m]")
    max_linear_accel: float = Field(0.8, gt=0, description="commanded v ramp limit [m/s^2]")
    max_angular_accel: float = Field(1.6, gt=0, description="commanded w ramp limit [rad/s^2]")
    traction: float = Field(0.8, gt=0, description="tyre friction coefficient (lateral grip)")
    rolling_resistance: float = Field(0.015, ge=0, description="rolling resistance coefficient")
    encoder_resolution: float = Field(
        1e-4, ge=0, description="wheel travel per encoder tick [m] (0 = ideal encoders)"
    )

    @property
    def moment(self) -> float:
        """Yaw moment of inertia of a uniform box [kg m^2]."""
        return self.mass * (self.length**2 + self.width**2) / 12.0


@dataclass
class WheelEncoders:
    """Accumulates wheel travel in whole ticks; speeds are differences of those counts."""

    resolution: float
    left_travel: float = 0.0
    right_travel: float = 0.0

    def counts(self) -> tuple[float, float]:
        """Travel of each wheel as the encoders report it (truncated to whole ticks) [m]."""
        if self.resolution <= 0:
            return self.left_travel, self.right_travel
        r = self.resolution
        return math.floor(self.left_travel / r) * r, math.floor(self.right_travel / r) * r

    def advance(self, v_left: float, v_right: float, dt: float) -> None:
        self.left_travel += v_left * dt
        self.right_travel += v_right * dt


class LowLevelController:
    """AKBL: (v, w) command -> rate-limited reference -> per-wheel PI force with anti-windup."""

    def __init__(self, spec: ChairSpec):
        self.spec = spec
        self.reset()

    def reset(self) -> None:
        self.v_ref = 0.0
        self.w_ref = 0.0
        self._integral = [0.0, 0.0]

    def forces(self, v_cmd: float, w_cmd: float, wheel_speeds: tuple[float, float], dt: float):
        """Wheel forces (left, right) [N] for one physics step of length ``dt``."""
        spec = self.spec
        self.v_ref += _clamp(v_cmd - self.v_ref, spec.max_linear_accel * dt)
        self.w_ref += _clamp(w_cmd - self.w_ref, spec.max_angular_accel * dt)
        half_track = spec.track / 2
        return (self._wheel(0, self.v_ref - self.w_ref * half_track, wheel_speeds[0], dt),
                self._wheel(1, self.v_ref + self.w_ref * half_track, wheel_speeds[1], dt))

    def _wheel(self, side: int, target: float, speed: float, dt: float) -> float:
        """One wheel's PI force; the integral is kept only while the force is within the limit."""
        spec = self.spec
        error = target - speed
        integral = self._integral[side] + error * dt
        force = spec.kp * error + spec.ki * integral
        if abs(force) <= spec.max_wheel_force:
            self._integral[side] = integral
            return force
        return math.copysign(spec.max_wheel_force, force)


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))

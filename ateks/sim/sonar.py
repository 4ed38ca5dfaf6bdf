"""The SMO15 sonar ring: ten cones around the chair, each the nearest echo of several sub-rays.

Sonars listen at one height, so they hear a table leg but not a table top above them, and they
hear glass that the Kinect sees through. Fault models (noise, drop-outs, specular misses at grazing
incidence) are off by default and switched on per spec.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ateks.geometry import Pose2D, parent_xy
from ateks.sim.obstacles import SONAR_VISIBLE, Obstacles
from ateks.sim.raycast import first_hits, footprint_distances_inline


class SonarMount(BaseModel):
    """One sonar's place on the chair (robot frame) and the way it faces."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str = Field(min_length=1, max_length=100)
    x: float = Field(ge=-5, le=5, description="[m], robot frame")
    y: float = Field(ge=-5, le=5, description="[m], robot frame")
    yaw_deg: float = Field(ge=-180, le=180)


#: Ten sonars on the 1.10 x 0.65 m footprint, named for the side they face.
DEFAULT_RING = (
    SonarMount(name="front", x=0.55, y=0.0, yaw_deg=0),
    SonarMount(name="front_left", x=0.55, y=0.25, yaw_deg=35),
    SonarMount(name="front_right", x=0.55, y=-0.25, yaw_deg=-35),
    SonarMount(name="left", x=0.30, y=0.325, yaw_deg=90),
    SonarMount(name="right", x=0.30, y=-0.325, yaw_deg=-90),
    SonarMount(name="rear_left_side", x=-0.30, y=0.325, yaw_deg=90),
    SonarMount(name="rear_right_side", x=-0.30, y=-0.325, yaw_deg=-90),
    SonarMount(name="rear_left", x=-0.55, y=0.25, yaw_deg=145),
    SonarMount(name="rear_right", x=-0.55, y=-0.25, yaw_deg=-145),
    SonarMount(name="rear", x=-0.55, y=0.0, yaw_deg=180),
)


class SonarSpec(BaseModel):
    """SMO15 defaults: 2-500 cm, 1 cm resolution, a 20 degree cone of 5 sub-rays, 0.4 m high."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    mounts: tuple[SonarMount, ...] = Field(DEFAULT_RING, max_length=64, description="the ring: at least one sonar")
    height: float = Field(0.4, gt=0, description="height the sonars listen at [m]")
    cone_deg: float = Field(20.0, gt=0, lt=90)
    sub_rays: int = Field(5, ge=5, le=64)
    min_range: float = Field(0.02, ge=0)
    max_range: float = Field(5.0, gt=0)
    resolution: float = Field(0.01, gt=0)
    noise_sigma: float = Field(0.0, ge=0, description="Gaussian range noise [m]")
    dropout_probability: float = Field(0.0, ge=0, le=1, description="chance of no echo per scan")
    specular_limit_deg: float | None = Field(
        None, gt=0, le=90, description="incidence beyond which a sub-ray's echo is lost"
    )

    @field_validator("mounts")
    @classmethod
    def _not_empty(cls, mounts: tuple[SonarMount, ...]) -> tuple[SonarMount, ...]:
        if not mounts:
            raise ValueError("a sonar ring needs at least one sonar")
        return mounts

    @model_validator(mode="after")
    def _names_unique(self) -> SonarSpec:
        names = [m.name for m in self.mounts]
        if len(set(names)) != len(names):
            raise ValueError("sonar names must be unique")
        if self.max_range <= self.min_range:
            raise ValueError("max_range must exceed min_range")
        return self

    def mount_array(self) -> np.ndarray:
        """(S, 3) x, y, yaw [rad] per sonar, as :func:`ateks.perception.sonar_points` takes it."""
        return np.array([(m.x, m.y, math.radians(m.yaw_deg)) for m in self.mounts])


class SonarRing:
    """Scans the ring from a pose; NaN means no echo."""

    def __init__(self, spec: SonarSpec, obstacles: Obstacles, rng: np.random.Generator):
        self.spec = spec
        self.obstacles = obstacles
        self.rng = rng
        heard = obstacles.visible_to(SONAR_VISIBLE)
        band = obstacles.z[heard]
        self.audible = heard[(band[:, 0] <= spec.height) & (spec.height <= band[:, 1])]
        self.mounts = spec.mount_array()
        spread = np.linspace(-0.5, 0.5, spec.sub_rays) * math.radians(spec.cone_deg)
        self.ray_yaw = (self.mounts[:, 2][:, None] + spread[None, :]).ravel()
        self.ray_mount = np.repeat(np.arange(len(self.mounts)), spec.sub_rays)
        self.reach = spec.max_range + float(np.hypot(self.mounts[:, 0], self.mounts[:, 1]).max())
        self.ray_mount_xy = np.ascontiguousarray(self.mounts[self.ray_mount, :2])

    def scan(self, pose: Pose2D) -> np.ndarray:
        """One reading per sonar [m], quantised to the resolution and to float32, NaN where nothing
        echoes."""
        spec = self.spec
        o = self.obstacles
        limit = -1.0
        if spec.specular_limit_deg is not None:
            limit = math.cos(math.radians(spec.specular_limit_deg))
        per_sonar = _nearest_echoes(o.kind, o.center, o.half, o.cos, o.sin, self.audible, self.reach,
                                    pose.x, pose.y, math.cos(pose.theta), math.sin(pose.theta),
                                    pose.theta, self.ray_mount_xy, self.ray_yaw, len(self.mounts),
                                    spec.sub_rays, limit)  # fmt: skip
        ranges = np.where(np.isfinite(per_sonar), per_sonar, np.nan)
        if spec.noise_sigma > 0:
            ranges = ranges + spec.noise_sigma * self.rng.standard_normal(len(ranges))
        if spec.dropout_probability > 0:
            ranges[self.rng.random(len(ranges)) < spec.dropout_probability] = np.nan
        ranges = np.round(ranges / spec.resolution) * spec.resolution
        with np.errstate(invalid="ignore"):
            ranges[(ranges < spec.min_range) | (ranges > spec.max_range)] = np.nan
        return ranges.astype(np.float32).astype(float)  # what a Range message's float32 carries


@numba.njit(cache=True, nogil=True)
def _nearest_echoes(kind, center, half, cos, sin, audible, reach, x, y, c, s, theta, mount_xy,
                    ray_yaw, n_sonars, sub_rays, cos_limit):  # fmt: skip
    """Per sonar, the nearest first hit of its sub-rays from the chair at (x, y, theta), among the
    audible primitives within ``reach`` (inf where none echoes): the culling, the ray origins and
    directions and :func:`first_hits` in one call."""
    point = np.empty((1, 2))
    point[0, 0], point[0, 1] = x, y
    prims = audible[footprint_distances_inline(kind, center, half, cos, sin, audible, point)[0] <= reach]
    out = np.full(n_sonars, np.inf)
    if prims.shape[0] == 0:
        return out
    origins = np.empty((ray_yaw.shape[0], 2))
    for r in range(ray_yaw.shape[0]):
        origins[r, 0], origins[r, 1] = parent_xy(mount_xy[r, 0], mount_xy[r, 1], x, y, c, s)
    yaw = ray_yaw + theta
    per_ray = first_hits(kind[prims].astype(np.int64), center[prims, 0], center[prims, 1],
                         half[prims, 0], half[prims, 1], cos[prims], sin[prims], origins[:, 0].copy(),
                         origins[:, 1].copy(), np.cos(yaw), np.sin(yaw), cos_limit)  # fmt: skip
    for k in range(n_sonars):
        for j in range(sub_rays):
            out[k] = min(out[k], per_ray[k * sub_rays + j])
    return out

"""The simulated ATEKS: a world, the chair and its sensors behind a small reset/step contract.

Like Gymnasium's ``Env``: :meth:`Simulation.reset` places the chair and returns the first
:class:`SensorFrame`; :meth:`Simulation.step` applies a (v, w) command for one control period and
returns the next. All randomness comes from one seed, split once into one stream per sensor.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.geometry import Pose2D
from ateks.sim.chair import ChairSpec
from ateks.sim.kinect import Kinect, KinectSpec
from ateks.sim.obstacles import Obstacles, compile_obstacles
from ateks.sim.people import Crowd
from ateks.sim.physics import Contact, PhysicsWorld
from ateks.sim.positioning import Positioning, PositioningSpec
from ateks.sim.sonar import SonarRing, SonarSpec
from ateks.sim.walkers import Walker, person_primitives
from ateks.sim.world import WorldFile


class SimSpec(BaseModel):
    """Everything about the simulated chair that is not the world."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    chair: ChairSpec = ChairSpec()
    kinect: KinectSpec = KinectSpec()
    sonar: SonarSpec = SonarSpec()
    positioning: PositioningSpec = PositioningSpec()
    physics_rate_hz: float = Field(100.0, ge=10, le=2000)
    control_rate_hz: float = Field(10.0, ge=1, le=100)

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return max(1, round(self.physics_rate_hz / self.control_rate_hz))


@dataclass(frozen=True, slots=True)
class SensorFrame:
    """What the sensors report at one control tick (plus the truth, for recording and metrics)."""

    time: float
    true_pose: Pose2D
    pose_estimate: Pose2D
    cloud: np.ndarray
    sonar: np.ndarray
    measured_v: float
    measured_w: float
    #: Where each walker is (P, 2), the truth: for the record and the metrics, never a behavior.
    people: np.ndarray | None = None
    #: The depth image the cloud came from (H, W) float32 [m]; out of the range limits: no depth.
    depth: np.ndarray | None = None


class Simulation:
    """One chair (and any walkers) in one world; deterministic for a given seed."""

    def __init__(self, world: WorldFile, spec: SimSpec | None = None, seed: int = 0,
                 people: Sequence[Walker] = ()):  # fmt: skip
        self.world = world
        self.spec = spec or SimSpec()
        self.obstacles: Obstacles = compile_obstacles(world)
        self.walkers = tuple(people)
        self.seed = seed
        self._build()

    def _build(self) -> None:
        spec = self.spec
        kinect_rng, sonar_rng, positioning_rng = np.random.default_rng(self.seed).spawn(3)
        self.physics = PhysicsWorld(self.obstacles, spec.chair, 1.0 / spec.physics_rate_hz)
        self.crowd = Crowd(self.walkers, self.obstacles, spec.chair.length, spec.chair.width) \
            if self.walkers else None  # fmt: skip
        if self.crowd is not None:
            self.physics.add_people([w.radius for w in self.walkers], self.crowd.positions,
                                    [f"person {w.name!r}" for w in self.walkers])  # fmt: skip
        self._sensors(self.obstacles, kinect_rng, sonar_rng)
        self.positioning = Positioning(spec.positioning, positioning_rng)
        self._travel = (0.0, 0.0)

    def _sensors(self, static: Obstacles, kinect_rng, sonar_rng) -> None:
        """Sensors that see ``static`` and, after it, one cylinder per walker (last, so their
        centres can move in place)."""
        sensed = static.merged(person_primitives(self.walkers)) if self.walkers else static
        self.static, self.sensed = static, sensed
        self.kinect = Kinect(self.spec.kinect, sensed, kinect_rng)
        self.sonar = SonarRing(self.spec.sonar, sensed, sonar_rng)

    @property
    def time(self) -> float:
        return self.physics.time

    @property
    def pose(self) -> Pose2D:
        return self.physics.pose

    @property
    def contacts(self) -> list[Contact]:
        return self.physics.contacts

    def add_obstacles(self, fragment: WorldFile) -> None:
        """Obstacles that appear now (a box pushed into the chair's way, say): every sensor and the
        physics see them from the next step on. A :meth:`reset` removes them again."""
        extra = compile_obstacles(fragment)
        self.physics.add_static(extra)
        self._sensors(self.static.merged(extra), self.kinect.rng, self.sonar.rng)

    def reset(self, pose: Pose2D) -> SensorFrame:
        """Fresh physics and sensor streams (same seed), the chair at rest at ``pose``."""
        self._build()
        self.physics.set_pose(pose)
        return self._sense(0.0, 0.0)

    def step(self, v: float, w: float) -> SensorFrame:
        """Hold the command (v, w) for one control period, then read every sensor."""
        if not (np.isfinite(v) and np.isfinite(w)):
            raise ValueError(f"command must be finite, got v={v}, w={w}")
        substeps = self.spec.substeps
        period = substeps * self.physics.dt
        if self.crowd is not None:
            moving = tuple(self.physics.body.velocity)
            self.physics.move_people(self.crowd.plan(self.time, period, self.pose, moving,
                                                     self.physics.body.angular_velocity))
        for _ in range(substeps):
            self.physics.step(v, w)
        left, right = self.physics.encoders.counts()
        v_left = (left - self._travel[0]) / period
        v_right = (right - self._travel[1]) / period
        self._travel = (left, right)
        return self._sense((v_left + v_right) / 2, (v_right - v_left) / self.spec.chair.track)

    def _sense(self, measured_v: float, measured_w: float) -> SensorFrame:
        truth = self.physics.pose
        people = None
        if self.crowd is not None:
            people = np.array(self.physics.people_positions(), float)
            self.crowd.positions[:] = people
            self.sensed.center[-len(people):] = people
        depth, cloud = self.kinect.capture(truth)
        return SensorFrame(
            time=self.time,
            true_pose=truth,
            pose_estimate=self.positioning.estimate(self.time, truth),
            cloud=cloud,
            sonar=self.sonar.scan(truth),
            measured_v=measured_v,
            measured_w=measured_w,
            people=people,
            depth=depth,
        )

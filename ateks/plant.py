"""What the runner drives: a :class:`Plant` (the simulator, a real chair, or a kinematic stand-in).

``KinematicPlant`` integrates the commands exactly and has no sensors; chart logic runs on it in
milliseconds, without physics.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from ateks.geometry import MountPose, Pose2D, wrap_angle
from ateks.readings import PlantFrame, Readings
from ateks.sim.physics import Contact
from ateks.sim.simulation import SensorFrame, Simulation
from ateks.sim.sonar import SonarSpec


class EndOfData(Exception):
    """A plant that plays recorded data has no more: the run ends there, with this reason."""


class Plant(Protocol):
    """Something that takes (v, w) for one control period and returns what its sensors report."""

    control_period: float
    kinect_to_robot: np.ndarray
    kinect_mount: MountPose
    kinect_hfov: float
    kinect_vfov: float
    sonar_mounts: np.ndarray
    #: Height the sonar ring listens at [m].
    sonar_height: float
    sonar_names: tuple[str, ...]
    #: Noise of the pose fixes (per axis [m], heading [rad]), as the positioning system states it.
    fix_sigma: tuple[float, float]

    def reset(self, pose: Pose2D) -> PlantFrame: ...

    def step(self, v: float, w: float) -> PlantFrame:
        """The next period's frame; raises :class:`EndOfData` when recorded data runs out."""
        ...

    @property
    def contacts(self) -> list[Contact]: ...


class SimulatedPlant:
    """The pymunk simulation as a plant."""

    def __init__(self, simulation: Simulation):
        self.simulation = simulation
        spec = simulation.spec
        self.control_period = spec.substeps / spec.physics_rate_hz
        self.kinect_to_robot = spec.kinect.mount.camera_to_robot_matrix()
        self.kinect_mount = spec.kinect.mount
        self.kinect_hfov = math.radians(spec.kinect.hfov_deg)
        self.kinect_vfov = math.radians(spec.kinect.vfov_deg)
        self.sonar_mounts = spec.sonar.mount_array()
        self.sonar_height = spec.sonar.height
        self.sonar_names = tuple(m.name for m in spec.sonar.mounts)
        fix = spec.positioning
        self.fix_sigma = (fix.sigma_xy, math.radians(fix.sigma_theta_deg))

    def reset(self, pose: Pose2D) -> PlantFrame:
        return plant_frame(self.simulation.reset(pose))

    def step(self, v: float, w: float) -> PlantFrame:
        return plant_frame(self.simulation.step(v, w))

    @property
    def contacts(self) -> list[Contact]:
        return self.simulation.contacts


class KinematicPlant:
    """A unicycle that does exactly what it is told; no obstacles, an empty cloud, silent sonars."""

    def __init__(self, control_period: float = 0.1):
        self.control_period = control_period
        self.kinect_to_robot = np.eye(4)
        self.kinect_mount = MountPose()
        self.kinect_hfov = math.radians(57.0)
        self.kinect_vfov = math.radians(43.0)
        self.sonar_mounts = SonarSpec().mount_array()
        self.sonar_height = SonarSpec().height
        self.sonar_names = tuple(m.name for m in SonarSpec().mounts)
        self.fix_sigma = (0.0, 0.0)
        self.time = 0.0
        self.pose = Pose2D()
        self._v = self._w = 0.0

    @property
    def contacts(self) -> list[Contact]:
        return []

    def reset(self, pose: Pose2D) -> PlantFrame:
        self.time, self.pose, self._v, self._w = 0.0, pose, 0.0, 0.0
        return self._frame()

    def step(self, v: float, w: float) -> PlantFrame:
        dt, p = self.control_period, self.pose
        if abs(w) < 1e-9:
            x, y = p.x + v * dt * math.cos(p.theta), p.y + v * dt * math.sin(p.theta)
        else:
            radius = v / w
            x = p.x + radius * (math.sin(p.theta + w * dt) - math.sin(p.theta))
            y = p.y - radius * (math.cos(p.theta + w * dt) - math.cos(p.theta))
        self.pose = Pose2D(x, y, float(wrap_angle(p.theta + w * dt)))
        self.time += dt
        self._v, self._w = v, w
        return self._frame()

    def _frame(self) -> PlantFrame:
        return plant_frame(SensorFrame(
            time=self.time,
            true_pose=self.pose,
            pose_estimate=self.pose,
            cloud=np.zeros((0, 3), np.float32),
            sonar=np.full(len(self.sonar_mounts), np.nan),
            measured_v=self._v,
            measured_w=self._w,
        ))


def plant_frame(frame: SensorFrame) -> PlantFrame:
    """A simulator frame split into what the sensors report and the truth. The time is whole
    nanoseconds, as a ROS stamp carries it, so a recorded bag replays on the same clock."""
    readings = Readings(round(frame.time * 1e9) / 1e9, frame.pose_estimate, frame.cloud,
                        frame.sonar, frame.measured_v, frame.measured_w, depth=frame.depth)  # fmt: skip
    return PlantFrame(readings, frame.true_pose, frame.people)

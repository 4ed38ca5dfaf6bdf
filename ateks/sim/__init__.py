"""The simulated world: world files, pymunk physics, the chair and its sensors."""

from ateks.sim.chair import ChairSpec, LowLevelController
from ateks.sim.kinect import Kinect, KinectSpec
from ateks.sim.obstacles import Obstacles, compile_obstacles
from ateks.sim.physics import Contact, PhysicsWorld
from ateks.sim.positioning import Positioning, PositioningSpec
from ateks.sim.simulation import SensorFrame, SimSpec, Simulation
from ateks.sim.sonar import SonarMount, SonarRing, SonarSpec
from ateks.sim.world import WorldFile, load_world

__all__ = [
    "ChairSpec",
    "Contact",
    "Kinect",
    "KinectSpec",
    "LowLevelController",
    "Obstacles",
    "PhysicsWorld",
    "Positioning",
    "PositioningSpec",
    "SensorFrame",
    "SimSpec",
    "Simulation",
    "SonarMount",
    "SonarRing",
    "SonarSpec",
    "WorldFile",
    "compile_obstacles",
    "load_world",
]

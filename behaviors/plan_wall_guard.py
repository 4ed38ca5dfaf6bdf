"""The plan's walls as collision avoidance's backstop, where the sensors may miss a wall.

Nearer than 0.8 m the Kinect sees nothing, a doorway leg keeps no memory, and the sonar ring has
gaps: a corner swung into a jamb, or into the wall across a corridor, is caught only by the
building's plan. Where the Kinect has looked through a plan wall (a fix that is off puts a jamb
into a real opening) or a sonar hears past it, the plan is not believed.
"""

from __future__ import annotations

import math

import numpy as np

from ateks.behavior import Observation
from ateks.behaviors.navigation import standing_walls
from ateks.geometry import Pose2D
from ateks.perception import heard_past, into_walls

#: How much nearer a plan's wall a motion must bring the footprint before that wall stops it [m]
#: (``PlanWallGuard.blocked``): rounding, not a tolerance. With 5 mm a chair crept into a wall a
#: few tenths of a millimetre a tick.
WALL_GAIN = 0.001
#: A plan's wall point this much nearer than the echo of a sonar whose axis it lies on is not there [m].
WALL_HEARD = 0.05
#: The least way a motion is swept along against the plan's walls [m]: a slow creep at a shallow
#: angle is judged by where it goes, not by its few millimetres of stopping distance.
WALL_LOOK = 0.05


class PlanWallGuard:
    """The plan's walls near the chair in its frame, one tick at a time (``look``), and which
    motions sweep the footprint into them. ``wall_berth`` caps the gap kept from them: where the
    sensors see a wall, the leg's minimum holds by what they see."""

    def __init__(self, cone_deg: float, wall_berth: float) -> None:
        self.plan = None
        self.cone_deg = cone_deg
        self.wall_berth = wall_berth
        self.observation: Observation | None = None
        self.local: tuple[Pose2D, np.ndarray, np.ndarray] | None = None

    def look(self, observation: Observation, plan) -> None:
        """This tick's observation (its standing wall points and its sonar echoes) and plan."""
        self.observation, self.plan, self.local = observation, plan, None

    @property
    def world(self) -> np.ndarray:
        """The plan's wall outlines as points (world frame), their door openings left out (the
        plan draws walls across them): where a sonar hears something known to be static."""
        return self.plan.solid_walls if self.plan is not None else np.zeros((0, 2))

    def near(self, pose: Pose2D, reach: float) -> np.ndarray:
        """The plan's wall points within ``reach`` of the chair's centre, in its frame, leaving
        out those the Kinect has seen through (``Observation.walls``). Each tick puts them in the
        chair's frame once."""
        if self.local is None or self.local[0] is not pose:
            local = pose.to_local(self.world if self.observation is None else standing_walls(self.observation, self.plan))
            self.local = (pose, local, np.hypot(*local.T))
        return self.local[1][self.local[2] < reach]

    def blocking(self, pose: Pose2D, reach: float) -> np.ndarray:
        """``near``, less the points a sonar hears past (``WALL_HEARD``; a fix that is off puts a
        jamb where a sonar hears the opening, nearer than the Kinect looks). What stops a motion,
        not what explains an echo."""
        local, now = self.near(pose, reach), self.observation
        if now is None:
            return local
        return local[~heard_past(local, now.readings.sonar, now.percepts.sonar_mounts, self.cone_deg, WALL_HEARD)]

    def blocked(self, walls: np.ndarray, commands: np.ndarray, horizon: float, perception,
                minimum: float, turning: bool = False) -> np.ndarray:  # fmt: skip
        """Which of ``commands`` (K, 2) sweep the footprint within ``minimum`` (``wall_berth`` at
        most) of the plan's ``walls`` (robot frame) and nearer than it is now by ``WALL_GAIN``
        (``ateks.perception.into_walls``): an escape from someone may edge nearer a wall the
        sensors see. ``turning``: each also still turning at the measured rate (the wheels go on
        for half a second: creeping along a wall 2 cm off, still turning, touched it)."""
        berth = min(minimum, self.wall_berth)
        blocked = into_walls(walls, commands, horizon, perception, berth, WALL_GAIN)
        if turning and self.observation is not None:
            still = np.column_stack((commands[:, 0], np.full(len(commands), self.observation.measured_w)))
            blocked |= into_walls(walls, still, horizon, perception, berth, WALL_GAIN)
        return blocked

    def into(self, pose: Pose2D, motions: tuple[tuple[float, float, float], ...], perception,
             minimum: float) -> bool:  # fmt: skip
        """Any of ``motions``, each (v, w, seconds), sweeps the footprint into the plan's walls
        (``blocked``): a corner swung into a wall that no sonar cone covers and that is too near
        for the Kinect."""
        longest = max(abs(v) * seconds for v, _, seconds in motions)
        reach = math.hypot(perception.footprint_length, perception.footprint_width) / 2 + longest + minimum + WALL_GAIN
        walls = self.blocking(pose, reach)
        return any(bool(self.blocked(walls, np.array([(v, w)]), seconds, perception, minimum)[0])
                   for v, w, seconds in motions)  # fmt: skip

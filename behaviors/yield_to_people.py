"""Yield to People: give way to someone whose path is about to meet the chair's.

Not in the paper, whose collision avoidance fires only when a reading is already too near. It
runs in the chart's ``people`` region, above the mission and below the safety layer. It knows
people only as what the sensors show: moving tracks of sensed points
(:mod:`ateks.perception.movers`), each with a velocity.

In ``watch`` mode it predicts, over ``horizon`` seconds, the chair along its present motion (at
least ``resume_speed`` forward, the speed it would go on at) and each moving track along its
velocity; when the gap between the footprint and a track's circle would fall under ``gap``, it
raises ``give_way``. In ``yield`` mode it gives way: it follows someone walking ahead the same way
at their speed (less ``follow_margin``) on the chair's present curvature, and stops for anyone
else (a person crossing, one coming toward the chair, one coming out of a door), keeping still
while they pass; ``way_clear`` once no track's path meets the chair's for ``clear_ticks`` ticks.
The chart times it out (the shipped chart: 30 s) into a failed leg with its reason.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import leg_perception
from ateks.geometry import footprint_circle_gap
from ateks.perception.movers import Mover


class YieldParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: Literal["watch", "yield"] = Field("watch", description="what this chart state does")
    horizon: float = Field(3.0, gt=0, le=10, description="how far ahead paths are predicted [s]")
    gap: float = Field(0.45, ge=0, description="predicted gap to a person that calls for giving way [m]")
    resume_speed: float = Field(0.3, ge=0, description="speed the chair's path is predicted at when slower [m/s]")
    clear_ticks: int = Field(5, ge=1, description="ticks no path may meet the chair's before going on")
    follow_margin: float = Field(0.1, ge=0, description="how much slower than someone ahead it follows [m/s]")
    same_way: float = Field(45.0, ge=0, le=90, description="a person within this angle of the chair's heading walks the same way [deg]")


class YieldToPeople(Behavior):
    name = "yield_to_people"
    Params = YieldParams
    priority = 50

    @classmethod
    def declared_outcomes(cls, params: YieldParams) -> tuple[str, ...]:
        return ("give_way",) if params.mode == "watch" else ("way_clear",)

    def start(self, context) -> None:
        super().start(context)
        self.clear_for = 0

    def conflicts(self, observation: Observation, speed: float) -> list[tuple[Mover, float]]:
        """The moving tracks whose predicted path comes within ``gap`` of the chair's, with the
        least predicted gap of each."""
        p, perception = self.params, leg_perception(self.context)
        times = np.linspace(0.0, p.horizon, 16)
        pose, w = observation.pose, observation.measured_w
        if abs(w) < 1e-6:
            heading = np.full_like(times, pose.theta)
            x = pose.x + speed * times * math.cos(pose.theta)
            y = pose.y + speed * times * math.sin(pose.theta)
        else:
            heading = pose.theta + w * times
            x = pose.x + speed / w * (np.sin(heading) - math.sin(pose.theta))
            y = pose.y - speed / w * (np.cos(heading) - math.cos(pose.theta))
        found = []
        for mover in observation.movers:
            if not mover.moving:
                continue
            gaps = footprint_circle_gap(x, y, heading, mover.x + mover.vx * times, mover.y + mover.vy * times,
                                        mover.radius, perception.footprint_length, perception.footprint_width)  # fmt: skip
            if gaps.min() < p.gap:
                found.append((mover, float(gaps.min())))
        return found

    def step(self, observation: Observation) -> Command | None:
        p = self.params
        speed = max(observation.measured_v, p.resume_speed)
        conflicts = self.conflicts(observation, speed)
        if p.mode == "watch":
            return Command(0.0, 0.0, outcome="give_way") if conflicts else None
        self.clear_for = 0 if conflicts else self.clear_for + 1
        if self.clear_for >= p.clear_ticks:
            return Command(0.0, 0.0, outcome="way_clear")
        return self._give_way(observation, [mover for mover, _ in conflicts])

    def _give_way(self, observation: Observation, movers: list[Mover]) -> Command:
        """Follow someone ahead walking the same way at their pace; stop for anyone else."""
        pose = observation.pose
        heading = np.array([math.cos(pose.theta), math.sin(pose.theta)])
        follow = math.inf
        for mover in movers:
            along = mover.vx * heading[0] + mover.vy * heading[1]
            ahead = (mover.x - pose.x) * heading[0] + (mover.y - pose.y) * heading[1] > 0
            same_way = along > mover.speed * math.cos(math.radians(self.params.same_way))
            follow = min(follow, along - self.params.follow_margin) if ahead and same_way else -math.inf
        v = max(0.0, min(follow, observation.measured_v)) if movers else 0.0
        curvature = observation.measured_w / observation.measured_v if observation.measured_v > 0.05 else 0.0
        return Command(v, v * curvature)

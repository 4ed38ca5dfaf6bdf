"""Collision Avoidance: the safety layer that runs in a parallel region of the chart.

In ``watch`` mode it has no opinion until a reading (Kinect, sonar, or the near-field memory of
obstacles that just left the view) violates the active leg's minimum distance, or comes closer ahead
than that distance plus the chair's stopping distance at its measured speed;
then it raises ``collision_imminent``. In ``avoid`` mode it overrides every mission command (a
higher priority): it brakes, then picks the escape motion (turn, creep or back off) whose swept
footprint keeps the most clearance, and raises ``path_clear`` once the readings have stayed clear
for a few ticks.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.perception import footprint_clearance
from behaviors.navigation import leg_perception, limit

#: Minimum distances by leg kind where the leg does not set its own (the paper: doorway passing,
#: moving in a room and following a corridor need different spaces).
KIND_MIN_DISTANCE = {"doorway_passing": 0.03, "parking": 0.04, "turn": 0.04}


class CollisionParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: Literal["watch", "avoid"] = "watch"
    min_distance: float = Field(0.25, ge=0, description="default minimum distance [m]")
    kind_min_distance: dict[str, float] = Field(
        default_factory=lambda: dict(KIND_MIN_DISTANCE),
        description="minimum distance per leg kind, when the leg sets none [m]",
    )
    deceleration: float = Field(0.8, gt=0, description="braking the chair can count on [m/s^2]")
    reaction_time: float = Field(0.2, ge=0, description="sensing and control latency [s]")
    clear_margin: float = Field(0.1, ge=0, description="extra distance before handing back [m]")
    clear_ticks: int = Field(3, ge=1, description="ticks the readings must stay clear")
    turn_rate: float = Field(0.3, ge=0, description="turn rate of the escape candidates [rad/s]")
    creep_speed: float = Field(0.1, ge=0, description="speed of the escape candidates [m/s]")
    horizon: float = Field(1.0, gt=0, description="how far ahead escape motions are checked [s]")
    clear_cap: float = Field(0.6, gt=0, description="clearance beyond which escapes rank equal [m]")


class CollisionAvoidance(Behavior):
    name = "collision_avoidance"
    Params = CollisionParams
    priority = 100

    @classmethod
    def declared_outcomes(cls, params: CollisionParams) -> tuple[str, ...]:
        return ("collision_imminent",) if params.mode == "watch" else ("path_clear",)

    def start(self, context):
        super().start(context)
        self.clear_for = 0
        self.escape: int | None = None

    def _min_distance(self) -> float:
        leg = self.context.leg
        if leg is None:
            return self.params.min_distance
        if leg.min_distance is not None:
            return leg.min_distance
        return self.params.kind_min_distance.get(leg.kind, self.params.min_distance)

    def _stopping_distance(self, speed: float) -> float:
        speed = max(speed, 0.0)
        return speed * self.params.reaction_time + speed * speed / (2 * self.params.deceleration)

    def step(self, observation: Observation) -> Command | None:
        perception = leg_perception(self.context)
        percept = observation.perceive(perception)
        seen = np.concatenate((observation.remembered, percept.near_points))
        obstacles = np.concatenate((seen, percept.sonar_points))
        clearance = min(footprint_clearance(obstacles, perception)[0], percept.clearance)
        # A sonar echo is placed on its cone's axis, so it says how near, not where: it counts
        # for the clearance all round, but only the Kinect and its memory say what lies ahead.
        ahead = min(footprint_clearance(seen, perception)[1], percept.kinect_ahead)
        minimum = self._min_distance()
        stopping = self._stopping_distance(observation.frame.measured_v)
        if self.params.mode == "watch":
            if clearance < minimum or ahead < minimum + stopping:
                return Command(0.0, 0.0, outcome="collision_imminent")
            return None
        margin = self.params.clear_margin
        clear = clearance >= minimum + margin and ahead >= minimum + margin + stopping
        self.clear_for = self.clear_for + 1 if clear else 0
        escape = self._escape(obstacles, perception, observation.frame.measured_v, minimum)
        v, w = limit(*escape, perception)
        outcome = "path_clear" if self.clear_for >= self.params.clear_ticks else None
        return Command(v, w, outcome=outcome)

    def _escape(self, obstacles: np.ndarray, perception, speed: float,
                minimum: float) -> tuple[float, float]:  # fmt: skip
        """An escape motion judged by sweeping the footprint along it for the next second.

        While the chair still rolls it only brakes. Then, of the candidates (creep, turn, back off)
        that keep ``minimum`` clearance all along, it prefers creeping forward; when none does, only
        a motion that gains clearance. A turn in place swings the rear, so it is checked like any
        other motion.
        """
        if abs(speed) > 0.05 or len(obstacles) == 0:
            return 0.0, 0.0
        p = self.params
        candidates = np.array([(0.0, 0.0), (0.0, p.turn_rate), (0.0, -p.turn_rate),
                               (p.creep_speed, p.turn_rate), (p.creep_speed, -p.turn_rate),
                               (p.creep_speed, 0.0), (-p.creep_speed, 0.0)])  # fmt: skip
        clearances = np.array(
            [self._swept_clearance(v, w, obstacles, perception) for v, w in candidates]
        )
        safe = clearances >= minimum
        safe[0] = False  # standing still is always safe, and never clears the way
        if safe.any():  # keep moving where it is safe, forward first
            score = np.where(
                safe, np.minimum(clearances, p.clear_cap) + 2.0 * candidates[:, 0], -np.inf
            )
        else:  # nothing is safe: only a motion that gains clearance
            score = np.where(clearances > clearances[0] + 1e-3, clearances, -np.inf)
            score[0] = clearances[0]
        best = int(np.argmax(score))
        if self.escape is not None and safe[self.escape]:
            best = self.escape  # keep going the way it started while that stays safe
        self.escape = best if safe[best] else None
        return float(candidates[best, 0]), float(candidates[best, 1])

    def _swept_clearance(self, v: float, w: float, points: np.ndarray, perception) -> float:
        """Smallest footprint clearance to ``points`` along the arc (v, w) over the horizon."""
        half_l, half_w = perception.footprint_length / 2, perception.footprint_width / 2
        worst = np.inf
        for t in np.linspace(0.0, self.params.horizon, 6)[1:]:
            theta = w * t
            if abs(w) < 1e-9:
                dx, dy = v * t, 0.0
            else:
                dx, dy = v / w * np.sin(theta), v / w * (1 - np.cos(theta))
            c, s = np.cos(theta), np.sin(theta)
            rx, ry = points[:, 0] - dx, points[:, 1] - dy
            lx, ly = c * rx + s * ry, -s * rx + c * ry
            gap = np.hypot(
                np.maximum(np.abs(lx) - half_l, 0.0), np.maximum(np.abs(ly) - half_w, 0.0)
            )
            worst = min(worst, float(gap.min()))
        return worst

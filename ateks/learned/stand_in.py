"""A behavior that stands in for one leg kind with a policy: it builds the learned layout's
observation (:mod:`ateks.learned.layout`) each tick, asks :meth:`LegStandIn.act` for (v, w), drives
it within the chair's limits and no more than ``SPEED_LEAD`` from the measured speed, and ends the
leg where the built-in behavior of that kind would (:mod:`ateks.learned.legs`).

The ``learned_policy`` plugin acts with an ONNX model; the Gymnasium environment acts with the
agent's action. Both are the same class below that, so a policy sees the same numbers in both.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, BehaviorContext, Command, Observation
from ateks.learned.layout import observe
from ateks.learned.legs import LEG_KINDS, LegTarget, leg_target

LegKind = Literal["doorway_passing", "follow_corridor", "move_in_room"]
#: How far the commanded v may lead the measured one [m/s]. A policy's jump from 0.15 to 0.5 m/s
#: leaves the chair's speed reference far ahead of what the encoders measure, and the chair went
#: on gaining speed for 0.2 s after the safety region's stop, into a wall (a random agent in
#: ateks/Doorway-v0).
SPEED_LEAD = 0.1


class StandInParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    leg: LegKind = Field(description="the leg kind the policy stands in for")


def accomplished(kind: str) -> str:
    """The outcome that ends a leg of ``kind``: the built-in behavior's (``<kind>_accomplished``)."""
    return f"{kind}_accomplished"


class LegStandIn(Behavior):
    """Observes, acts, and ends the leg with ``<kind>_accomplished`` where the leg is done."""

    outcomes = tuple(accomplished(kind) for kind in LEG_KINDS)
    Params = StandInParams

    @classmethod
    def declared_outcomes(cls, params: StandInParams) -> tuple[str, ...]:
        return (accomplished(params.leg),)

    def start(self, context: BehaviorContext) -> None:
        super().start(context)
        leg = context.leg
        if leg is None:
            raise ValueError(f"state {context.state!r} runs before Decide picked a mission leg")
        if leg.kind != self.params.leg:
            raise ValueError(f"a policy for {self.params.leg} legs cannot fly a {leg.kind} leg")
        if context.plan is None:
            raise ValueError(f"state {context.state!r} needs a building plan to find its leg's targets")
        self.perception = leg.perception_params(context.perception)
        self.target: LegTarget | None = None  # from the first pose: a door's near side

    def step(self, observation: Observation) -> Command:
        pose = observation.pose
        if self.target is None:
            self.target = leg_target(self.context.leg, self.context.plan, pose, self.perception)
        seen = self.observe(observation)
        if self.target.reached(pose):
            return self.done(seen, observation)
        v, w = self.limited(*self.act(seen, observation))
        lead = observation.measured_v - SPEED_LEAD, observation.measured_v + SPEED_LEAD
        return Command(float(np.clip(v, *lead)), w)

    def limited(self, v: float, w: float) -> tuple[float, float]:
        """(v, w) clipped to the chair's limits; a non-finite wish is a stop."""
        if not (np.isfinite(v) and np.isfinite(w)):
            return 0.0, 0.0
        p = self.perception
        return float(np.clip(v, -p.v_max, p.v_max)), float(np.clip(w, -p.w_max, p.w_max))

    def observe(self, observation: Observation) -> dict[str, np.ndarray]:
        """This tick's observation in the learned layout."""
        percept = observation.perceive(self.perception)
        target = self.target
        return observe(observation.pose, percept.sectors.mean_range, percept.reach, observation.readings.sonar,
                       target.goal, target.points, (observation.measured_v, observation.measured_w),
                       self.perception)  # fmt: skip

    def act(self, seen: dict[str, np.ndarray], observation: Observation) -> tuple[float, float]:
        """(v, w) for this tick's observation ``seen``; clipped to the chair's limits after."""
        raise NotImplementedError

    def done(self, seen: dict[str, np.ndarray], observation: Observation) -> Command:
        """The command of the tick the leg is done: its outcome, at the measured speed, so the
        next leg takes over a moving chair."""
        return Command(*self.limited(observation.measured_v, 0.0), outcome=accomplished(self.params.leg))

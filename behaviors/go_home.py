"""Go Home: replace the rest of the mission with the way back to where the run started."""

from __future__ import annotations

import math

from ateks.behavior import Behavior, BehaviorContext, Command, Observation
from ateks.mission import way_back

HOME_PLANNED = "home_planned"


class GoHome(Behavior):
    """On entry it swaps the legs after the current one for those that retrace the legs flown so
    far (:func:`ateks.mission.way_back`) to the plan's node nearest the start pose, then raises
    ``home_planned`` in the same tick; Decide flies the new legs from there. The chair holds
    still meanwhile."""

    name = "go_home"
    outcomes = (HOME_PLANNED,)

    def start(self, context: BehaviorContext) -> None:
        super().start(context)
        if context.plan is None or not context.plan.nodes or context.home is None:
            raise ValueError("going home needs the building plan's nodes and the start pose")
        home = min(context.plan.nodes, key=lambda name: math.dist(
            context.plan.nodes[name], (context.home.x, context.home.y)))  # fmt: skip
        cursor = context.mission
        cursor.replace_rest(way_back(cursor.plan.legs, cursor.index, home))

    def step(self, observation: Observation) -> Command:
        return Command(0.0, 0.0, outcome=HOME_PLANNED)

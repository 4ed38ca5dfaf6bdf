"""Replan: after a door failed, shut it and plan the rest of a goal mission again from here."""

from __future__ import annotations

from ateks.behavior import Behavior, Command, Observation

REPLANNED = "replanned"
NO_ROUTE = "no_route"


class Replan(Behavior):
    """In the tick it starts: when the mission was planned from a goal and the leg that failed
    names a door, the goal's planner shuts that door and plans from the pose estimate; the new
    legs replace the rest of the mission (Decide flies them) and the outcome is ``replanned``.
    ``no_route`` when the mission was written by hand, the failed leg names no door, the replans
    are used up or no open route is left; the planner's history says which."""

    name = "replan"
    outcomes = (REPLANNED, NO_ROUTE)

    def step(self, observation: Observation) -> Command:
        context = self.context
        leg = context.leg
        if context.planner is None or leg is None or leg.door is None:
            return Command(0.0, 0.0, outcome=NO_ROUTE)
        planned = context.planner.replan((observation.pose.x, observation.pose.y), leg.door)
        if planned is None:
            return Command(0.0, 0.0, outcome=NO_ROUTE)
        context.plan.nodes.update(planned.nodes)
        context.mission.replace_rest(planned.legs)
        return Command(0.0, 0.0, outcome=REPLANNED)

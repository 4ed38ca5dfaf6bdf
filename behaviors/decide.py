"""Decide: read the next mission leg and raise its start event (the paper's Decide state)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation

FINISHED = "target_reached"


class DecideParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    kinds: tuple[str, ...] = Field(
        ("turn", "move_in_room", "doorway_passing", "follow_corridor"),
        description="leg kinds this chart can fly; each needs a start_<kind> route",
    )


class Decide(Behavior):
    """Advances the mission cursor; outcome ``start_<kind>`` for the next leg, ``target_reached``
    when none is left. It ends in the tick it starts."""

    name = "decide"
    Params = DecideParams

    @classmethod
    def declared_outcomes(cls, params: DecideParams) -> tuple[str, ...]:
        return (*(f"start_{kind}" for kind in params.kinds), FINISHED)

    def step(self, observation: Observation) -> Command:
        leg = self.context.mission.advance()
        if leg is None:
            return Command(outcome=FINISHED)
        if leg.kind not in self.params.kinds:
            raise ValueError(f"leg {self.context.mission.index} has kind {leg.kind!r}, which this "
                             f"chart's decide state does not route (kinds: {self.params.kinds})")  # fmt: skip
        return Command(outcome=leg.event())

"""Hold: the chair brakes to a stop and stays there (the user chart's pause)."""

from __future__ import annotations

from ateks.behavior import Behavior, Command, Observation


class Hold(Behavior):
    """Commands zero velocities every tick; the drive's own deceleration brakes the chair. It
    raises nothing: an outside event (``resume``, say) ends it."""

    name = "hold"

    def step(self, observation: Observation) -> Command:
        return Command(0.0, 0.0)

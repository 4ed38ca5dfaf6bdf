"""Listen: a state that only waits for events (a user-command region's modes, say)."""

from __future__ import annotations

from ateks.behavior import Behavior, Observation


class Listen(Behavior):
    """Has no opinion on the motion (returns None every tick) and raises nothing: the state's
    ``on:`` routes are its only ways out."""

    name = "listen"

    def step(self, observation: Observation) -> None:
        return None

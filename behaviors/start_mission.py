"""Start Mission: activate the control mechanism (the paper's Start Mission state)."""

from __future__ import annotations

from ateks.behavior import Behavior, Command, Observation


class StartMission(Behavior):
    """Holds the chair still for one tick and raises ``mission_started``."""

    name = "start_mission"
    outcomes = ("mission_started",)

    def step(self, observation: Observation) -> Command:
        return Command(0.0, 0.0, outcome="mission_started")

"""Scripted stand-ins for the mission behaviors: fixed commands, outcomes after a set time."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, create_model

from ateks.behavior import Behavior, Command, registry


class ScriptParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    seconds: float = 0.3
    v: float = 0.4
    w: float = 0.0


def scripted(name: str, outcome: str, **defaults) -> type[Behavior]:
    """A behavior that drives (v, w) and raises ``outcome`` once ``seconds`` have passed."""
    fields = {key: (float, value) for key, value in defaults.items()}
    params_model = create_model(f"{name}_params", __base__=ScriptParams, **fields)

    class Scripted(Behavior):
        outcomes = (outcome,)
        Params = params_model

        def step(self, observation):
            done = observation.time - self.context.start_time >= self.params.seconds - 1e-9
            return Command(self.params.v, self.params.w, outcome=outcome if done else None)

    Scripted.name = name
    Scripted.__name__ = f"Scripted_{name}"
    return Scripted


class MoveInRoom(Behavior):
    """Reaches its node after a while; asks for parking when the leg names something to park by."""

    name = "move_in_room"
    outcomes = ("move_in_room_accomplished", "start_parking", "no_progress")
    Params = ScriptParams

    def step(self, observation):
        if observation.time - self.context.start_time < self.params.seconds - 1e-9:
            return Command(self.params.v, 0.0)
        leg = self.context.leg
        return Command(self.params.v, 0.0,
                       outcome="start_parking" if leg.park else "move_in_room_accomplished")  # fmt: skip


class DoorwayParams(ScriptParams):
    phase: Literal["approach", "align", "pass", "back_out"] = "approach"


class DoorwayPassing(Behavior):
    """Each phase drives (v, w) for ``seconds`` and ends in its way forward."""

    name = "doorway_passing"
    Params = DoorwayParams
    forward = {"approach": "at_control_point", "align": "aligned",
               "pass": "doorway_passing_accomplished", "back_out": "backed_out"}  # fmt: skip
    outcomes = (*forward.values(), "misaligned", "blocked", "gave_up")

    @classmethod
    def declared_outcomes(cls, params):
        return {"approach": ("at_control_point",), "align": ("aligned",),
                "pass": ("doorway_passing_accomplished", "misaligned", "blocked"),
                "back_out": ("backed_out", "gave_up")}[params.phase]  # fmt: skip

    def step(self, observation):
        done = observation.time - self.context.start_time >= self.params.seconds - 1e-9
        outcome = self.forward[self.params.phase] if done else None
        return Command(self.params.v, self.params.w, outcome=outcome)


class SafetyParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: Literal["watch", "avoid", "escape"] = "watch"


class CollisionAvoidance(Behavior):
    """Watches until ``trigger_at``, then takes over with a turn for ``hold`` seconds."""

    name = "collision_avoidance"
    Params = SafetyParams
    priority = 10
    trigger_at = 1.0
    hold = 0.5

    @classmethod
    def declared_outcomes(cls, params):
        return {"watch": ("collision_imminent",), "avoid": ("path_clear",),
                "escape": ("path_clear", "escape_failed")}[params.mode]  # fmt: skip

    def step(self, observation):
        if self.params.mode == "watch":
            fire = abs(observation.time - self.trigger_at) < 1e-6
            return Command(outcome="collision_imminent") if fire else None
        clear = observation.time - self.context.start_time >= self.hold - 1e-9
        return Command(0.0, -0.3, outcome="path_clear" if clear else None)


def paper_registry(**overrides) -> dict[str, type[Behavior]]:
    """The built-in Decide, Start Mission, Replan and Yield to People (which has no opinion where
    nobody moves) plus scripted mission and safety behaviors."""
    behaviors = {
        "decide": registry()["decide"],
        "start_mission": registry()["start_mission"],
        "replan": registry()["replan"],
        "turn": scripted("turn", "turn_accomplished", v=0.0, w=0.4),
        "move_in_room": MoveInRoom,
        "parking": scripted("parking", "parking_accomplished", v=0.1, w=0.1),
        "doorway_passing": DoorwayPassing,
        "follow_corridor": scripted("follow_corridor", "follow_corridor_accomplished", v=0.5),
        "collision_avoidance": CollisionAvoidance,
        "yield_to_people": registry()["yield_to_people"],
    }
    behaviors.update(overrides)
    return behaviors

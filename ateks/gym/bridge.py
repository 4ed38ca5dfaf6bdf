"""Turns the runner's loop inside out for Gymnasium: the runner flies the chart in a thread of its
own, and the stand-in behavior of the learned leg hands each observation over and waits for the
agent's action. Only one side runs at a time, so a run is as deterministic as without a thread.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from ateks.behavior import Observation
from ateks.learned.stand_in import LegStandIn


@dataclass(frozen=True)
class Message:
    """What the runner's side says: ``step`` (an observation that waits for an action),
    ``done`` (the leg is accomplished), ``left`` (the chart left the leg's state otherwise),
    ``end`` (the run is over: ``result`` is its RunResult) or ``error`` (``result`` is what it
    raised)."""

    kind: str
    seen: dict | None = None
    observation: Observation | None = None
    clearance: float = float("inf")
    result: Any = None


class Bridge:
    """Two one-slot mailboxes between the environment and the runner's thread."""

    def __init__(self):
        self._to_env: queue.SimpleQueue[Message] = queue.SimpleQueue()
        self._to_agent: queue.SimpleQueue[tuple[float, float] | None] = queue.SimpleQueue()
        self.thread: threading.Thread | None = None
        #: The stand-in of the leg under way (its target is the leg's).
        self.agent: AgentStandIn | None = None

    def ask(self, message: Message) -> tuple[float, float] | None:
        """The runner's side: hand ``message`` over and wait for the action (None: stop)."""
        self._to_env.put(message)
        return self._to_agent.get()

    def tell(self, message: Message) -> None:
        """The runner's side: say ``message`` and carry on."""
        self._to_env.put(message)

    def receive(self) -> Message:
        """The environment's side: the next message; RuntimeError if the runner's thread ended
        without one (it always says ``end`` or ``error`` last, so this is a bug, not a hang)."""
        while True:
            try:
                return self._to_env.get(timeout=0.5)
            except queue.Empty:
                if self.thread is None or not self.thread.is_alive():
                    if not self._to_env.empty():
                        continue
                    raise RuntimeError("the runner's thread ended without its last word") from None

    def answer(self, action: tuple[float, float] | None) -> None:
        """The environment's side: the action the waiting stand-in drives (None: stop)."""
        self._to_agent.put(action)

    def start(self, fly: Callable[[], Any]) -> None:
        """Run ``fly`` (a Runner's ``run``) in the runner's thread; its end is an ``end`` message."""

        def body() -> None:
            try:
                self.tell(Message("end", result=fly()))
            except BaseException as exc:  # noqa: BLE001 (handed to the environment, raised there)
                self.tell(Message("error", result=exc))

        self.agent = None
        self.thread = threading.Thread(target=body, name="ateks-gym-runner", daemon=True)
        self.thread.start()


class AgentStandIn(LegStandIn):
    """The stand-in the environment's chart runs: its actions come over ``bridge``."""

    name = "gym_agent"
    bridge: ClassVar[Bridge]

    def start(self, context) -> None:
        super().start(context)
        self.bridge.agent = self

    def act(self, seen, observation: Observation) -> tuple[float, float]:
        action = self.bridge.ask(Message("step", seen, observation, self._clearance(observation)))
        return (0.0, 0.0) if action is None else action

    def done(self, seen, observation: Observation):
        self.bridge.tell(Message("done", seen, observation, self._clearance(observation)))
        return super().done(seen, observation)

    def stop(self, reason: str = "done") -> None:
        if reason != "done":
            self.bridge.tell(Message("left", result=reason))

    def _clearance(self, observation: Observation) -> float:
        return float(observation.perceive(self.perception).clearance)


def agent_class(bridge: Bridge) -> type[AgentStandIn]:
    """An :class:`AgentStandIn` bound to ``bridge`` (one per environment)."""
    return type("BoundAgentStandIn", (AgentStandIn,), {"bridge": bridge})

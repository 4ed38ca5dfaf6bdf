"""``LegEnv``: one leg kind of generated worlds as a Gymnasium environment.

Each episode draws a world of the family, one of its mission's legs of the kind and a start pose
(:mod:`ateks.gym.episodes`), and flies the whole ATEKS chart on the simulator, with the leg's
state run by the agent (:mod:`ateks.gym.bridge`): the chart's safety and people regions watch the
agent as they watch a built-in behavior, and may take the wheel from it. A step is one control
period (0.1 s). The episode ends (``terminated``) when the leg is accomplished
(``info["success"]``, and ``is_success`` for Stable-Baselines3's logs), on a contact
(``info["cost"]`` = 1 on that step, the safety-gymnasium convention), or when the chart fails
the leg; it is truncated after ``max_seconds``.

Reward per step (all in :data:`REWARD`): ``progress`` times the metres the chair's true pose
gained along the leg's way (its control points, then its goal), ``alignment`` times what it
gained in alignment with the leg's axis (a door's, a corridor's: the metres off it plus half the
heading error in radians), less ``time`` per step, less
``clearance`` times how far the sensed clearance is inside ``near`` (as a share of ``near``);
``success`` at the leg's end, ``-contact`` on a contact and ``-failure`` where the chart fails it.
"""

from __future__ import annotations

import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from ateks.behavior import registry
from ateks.files.diagnostics import InputError
from ateks.gym.bridge import Bridge, Message, agent_class
from ateks.gym.chart import write_stand_in_chart
from ateks.gym.episodes import Episode, draw_episode, with_start
from ateks.learned.layout import KEYS, action_bounds, bounds
from ateks.learned.legs import LEG_KINDS, LegTarget
from ateks.perception import PerceptionParams

#: The reward's terms (see the module's docstring).
REWARD = {"progress": 3.0, "alignment": 1.0, "time": 0.01, "clearance": 0.05, "near": 0.1,
          "success": 10.0, "contact": 10.0, "failure": 2.0}  # fmt: skip
#: The default episode length by leg kind [s].
MAX_SECONDS = {"doorway_passing": 60.0, "follow_corridor": 120.0, "move_in_room": 120.0}
#: The default world family by leg kind.
FAMILY = {"doorway_passing": "office", "follow_corridor": "office", "move_in_room": "clutter"}
#: Starts drawn for an episode before its world is drawn again (a start inside furniture), and
#: worlds drawn before a reset gives up.
START_TRIES, WORLD_TRIES = 5, 20


class LegEnv(gymnasium.Env):
    """One leg of ``leg`` kind per episode; see the module's docstring. ``reset(options=
    {"world_seed": N})`` flies a leg of the family's world N (its start still drawn by the seed).

    ``family`` and ``options`` choose the world generator (``ateks generate`` families and their
    ``key=value`` options), ``kinect`` the depth image's (width, height), ``profile`` the
    implementation of the chart's other behaviors, ``threads`` numba's thread count (one per
    environment in a vector of them), ``max_seconds`` the episode's length; ``safety=False``
    flies the chart without its safety region (collision avoidance), for a policy that must keep
    clear on its own.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, leg: str = "doorway_passing", family: str | None = None, options: tuple[str, ...] = (),
                 kinect: tuple[int, int] = (160, 120), profile: str = "default", max_seconds: float | None = None,
                 threads: int | None = None, safety: bool = True, render_mode: str | None = None):  # fmt: skip
        if leg not in LEG_KINDS:
            raise ValueError(f"leg must be one of {', '.join(LEG_KINDS)}, got {leg!r}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if threads is not None:
            import numba

            numba.set_num_threads(threads)
        self.leg, self.family, self.options = leg, family or FAMILY[leg], tuple(options)
        self.kinect, self.profile, self.render_mode = tuple(kinect), profile, render_mode
        self.max_seconds = MAX_SECONDS[leg] if max_seconds is None else float(max_seconds)
        self._folder = tempfile.TemporaryDirectory(prefix="ateks-gym-")
        self._chart = write_stand_in_chart(Path(self._folder.name) / "chart.yaml", leg, "gym_agent", {},
                                           timeout=self.max_seconds + 5.0, safety=safety)  # fmt: skip
        self._bridge = Bridge()
        self._behaviors = {**registry(), "gym_agent": agent_class(self._bridge)}
        perception, sonars = self._layout()
        self.observation_space = spaces.Dict({key: spaces.Box(*bounds(perception, sonars)[key], dtype=np.float32)
                                              for key in KEYS})  # fmt: skip
        self.action_space = spaces.Box(*action_bounds(perception), dtype=np.float32)
        self._running = self._stopping = self._awaiting = False
        self._last: Message | None = None
        self.episode: Episode | None = None

    def _layout(self) -> tuple[PerceptionParams, int]:
        """The perception params and sonar count of this family's chair (its scenario's)."""
        episode = draw_episode(self.leg, self.family, self.options, np.random.default_rng(0), self.max_seconds)
        scenario = self._load(episode)
        return scenario.perception, len(scenario.spec.sim.sonar.mounts)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._finish()
        world_seed = (options or {}).get("world_seed")
        scenario, problem = None, None
        for _ in range(WORLD_TRIES if world_seed is None else 1):
            self.episode = draw_episode(self.leg, self.family, self.options, self.np_random, self.max_seconds + 1.0,
                                        world_seed)  # fmt: skip
            for _ in range(START_TRIES):
                try:
                    scenario = self._load(self.episode)
                    break
                except InputError as error:  # the jittered start lies in something: draw another
                    problem = error
                    self.episode = with_start(self.episode, self.leg, self.np_random, self.max_seconds + 1.0)
            if scenario is not None:
                break
        else:
            raise RuntimeError(f"no episode of {WORLD_TRIES} {self.family} worlds loads; the last said: {problem}")
        self._fly(scenario, int(self.np_random.integers(0, 2**31 - 1)))
        message = self._bridge.receive()
        if message.kind != "step":
            raise RuntimeError(f"the {self.leg} leg of {self.episode.generated.scenario['name']} ended before "
                               f"its first step ({message.kind}: {message.result})")  # fmt: skip
        self._last, self._started = message, message.observation.time
        self._way, self._off = self._way_left(), self._misalignment()
        self._awaiting = True
        return message.seen, self._info(success=False, cost=0.0)

    def step(self, action):
        if not self._running:
            raise RuntimeError("call reset() before step(), and again after an episode ends")
        v, w = (float(x) for x in np.clip(np.asarray(action, float).reshape(2), self.action_space.low,
                                          self.action_space.high))  # fmt: skip
        self._bridge.answer((v, w))
        message = self._bridge.receive()
        self._awaiting = message.kind == "step"
        if message.kind == "error":
            self._running = False
            raise message.result
        reward, terminated, success, cost = -REWARD["time"], False, False, 0.0
        if message.kind in ("step", "done"):
            self._last = message
            way, off = self._way_left(), self._misalignment()
            reward += REWARD["progress"] * (self._way - way) + REWARD["alignment"] * (self._off - off)
            reward -= REWARD["clearance"] * max(0.0, REWARD["near"] - message.clearance) / REWARD["near"]
            self._way, self._off = way, off
        contact = self._contact()
        if contact is not None:
            reward, terminated, cost = reward - REWARD["contact"], True, 1.0
        elif message.kind == "done":
            reward, terminated, success = reward + REWARD["success"], True, True
        elif message.kind in ("left", "end"):
            reward, terminated = reward - REWARD["failure"], True
        elapsed = self._last.observation.time - self._started
        truncated = not terminated and elapsed >= self.max_seconds - 1e-9
        if message.kind == "end":
            self._running = False
            self._bridge.thread.join()
        elif terminated or truncated:
            self._finish()
        info = self._info(success=success, cost=cost)
        if contact is not None:
            info["reason"] = f"collision with {contact.obstacle} at ({contact.x:.2f}, {contact.y:.2f})"
        elif message.kind in ("left", "end"):
            info["reason"] = message.result if message.kind == "left" else message.result.reason
        return self._last.seen, float(reward), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array" or self._last is None:
            return None
        from ateks.gym.render import top_down

        observation = self._last.observation
        sensed = observation.pose.to_parent(observation.sensed_points(self._scenario.perception))
        return top_down(self._scenario.world, self._simulation.pose, self._scenario.perception, sensed,
                        self._target())  # fmt: skip

    def close(self):
        self._finish()
        self._folder.cleanup()

    def _load(self, episode: Episode):
        from ateks.scenario import load_scenario

        _, path = episode.generated.write(Path(self._folder.name) / "episode", chart=self._chart)
        return load_scenario(path, behaviors=self._behaviors)

    def _fly(self, scenario, seed: int) -> None:
        from ateks.plant import SimulatedPlant
        from ateks.runner import Runner
        from ateks.session import sim_spec
        from ateks.sim.simulation import Simulation

        self._scenario = scenario
        self._simulation = Simulation(scenario.world, sim_spec(scenario, self.kinect), seed=seed,
                                      people=scenario.people)  # fmt: skip
        self._plant = SimulatedPlant(self._simulation)
        plan = scenario.plan and replace(scenario.plan, nodes=dict(scenario.plan.nodes))
        runner = Runner(scenario.chart, self._plant, scenario.mission, scenario.start, world=scenario.world,
                        perception=scenario.perception, time_limit=scenario.spec.time_limit,
                        stop_request=lambda: "the episode's end" if self._stopping else None,
                        profile=self.profile, plan=plan)  # fmt: skip
        self._stopping, self._running, self._contacts_seen = False, True, 0
        self._bridge.start(runner.run)

    def _finish(self) -> None:
        """Stop the run under way (the stand-in is told to stop), wait for its thread."""
        if not self._running:
            return
        self._stopping = True
        if self._awaiting:  # the stand-in waits for an answer
            self._bridge.answer(None)
        while True:
            message = self._bridge.receive()
            if message.kind == "step":
                self._bridge.answer(None)
            elif message.kind in ("end", "error"):
                break
        self._bridge.thread.join()
        self._running = False
        if message.kind == "error":
            raise message.result

    def _contact(self):
        """The first contact the chair made since the last step (``ateks.sim.physics.Contact``),
        or None."""
        contacts = self._plant.contacts
        new = [c for c in contacts[self._contacts_seen:] if c.by == "chair"]
        self._contacts_seen = len(contacts)
        return new[0] if new else None

    def _target(self) -> LegTarget | None:
        return self._bridge.agent.target if self._bridge.agent is not None else None

    def _way_left(self) -> float:
        """The true pose's way left along the leg."""
        target = self._target()
        return target.way_left(self._simulation.pose) if target is not None else 0.0

    def _misalignment(self) -> float:
        """The true pose's misalignment with the leg's axis."""
        target = self._target()
        return target.misalignment(self._simulation.pose) if target is not None else 0.0

    def _info(self, *, success: bool, cost: float) -> dict[str, Any]:
        episode = self.episode
        return {"success": success, "is_success": success, "cost": cost, "time": self._last.observation.time if self._last else 0.0,
                "world_seed": episode.world_seed, "leg_index": episode.leg_index,
                "scenario": episode.generated.scenario["name"]}  # fmt: skip


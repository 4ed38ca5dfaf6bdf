"""Fly one built-in behavior on its own: a tiny chart around it, a small world, the real simulator."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from ateks.behavior import Behavior, BehaviorContext, Observation, PerceptionCache, registry
from ateks.chart.loader import load_chart
from ateks.faults import with_faults
from ateks.files.resources import DEFAULT_WORLD
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionCursor, MissionPlan
from ateks.plan import BuildingPlan
from ateks.plant import SimulatedPlant
from ateks.readings import Readings
from ateks.runner import Runner, RunResult
from ateks.sim import SimSpec, Simulation, SonarSpec
from ateks.sim.world import WorldFile, load_world

SONAR = SonarSpec()
#: The teknopark floor's plan, for behaviors stepped by hand on its doors, corridors and nodes.
TEKNOPARK_PLAN = BuildingPlan.from_world(load_world(DEFAULT_WORLD))

SAFETY = {
    "initial": "watching",
    "states": {
        "watching": {"behavior": "collision_avoidance", "params": {"mode": "watch"},
                     "outcomes": {"collision_imminent": "avoiding"}},
        "avoiding": {"behavior": "collision_avoidance", "params": {"mode": "avoid"},
                     "outcomes": {"path_clear": "watching"}},
    },
}  # fmt: skip


def solo_chart(behavior: str, kind: str, *, safety: bool) -> dict:
    outcomes = {o: "decide" for o in registry()[behavior].outcomes}
    mission = {
        "initial": "start",
        "states": {
            "start": {"behavior": "start_mission", "outcomes": {"mission_started": "decide"}},
            "decide": {"behavior": "decide", "params": {"kinds": [kind]},
                       "outcomes": {f"start_{kind}": "act", "target_reached": "done"}},
            "act": {"behavior": behavior, "outcomes": outcomes},
            "done": {"final": True},
        },
    }  # fmt: skip
    states = {"mission": mission}
    if safety:
        states["safety"] = SAFETY
    return {"chart": f"solo_{behavior}", "parallel": True, "states": states}


def fly(world: dict, legs: list[dict], start: Pose2D, behavior: str | None = None, *,
        safety: bool = False, chart: Path | None = None, seed: int = 0, time_limit: float = 60.0,
        spec: SimSpec | None = None, on_tick=None,
        faults: tuple = ()) -> tuple[RunResult, Simulation]:  # fmt: skip
    """Run ``legs`` in ``world`` from ``start``: with ``behavior``, in a tiny chart around it (all
    legs of its kind); with ``chart``, in that chart file (the shipped one, say); ``faults``
    injected (ateks.faults)."""
    if chart is not None:
        loaded = load_chart(chart)
    else:
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "chart.yaml"
            path.write_text(json.dumps(solo_chart(behavior, legs[0]["kind"], safety=safety)))
            loaded = load_chart(path)
    chart = loaded
    world_file = WorldFile.model_validate({"name": "test", **world})
    simulation = Simulation(world_file, spec or SimSpec(), seed=seed)
    recorders = (on_tick,) if on_tick is not None else ()
    plant = with_faults(SimulatedPlant(simulation), faults, world_file, seed)
    runner = Runner(chart, plant, MissionPlan(legs=[Leg(**leg) for leg in legs]),
                    start, world=world_file, time_limit=time_limit, recorders=recorders)  # fmt: skip
    return runner.run(), simulation


def ticks_in(result: RunResult, state: str) -> np.ndarray:
    """Boolean mask of the ticks during which ``state`` was active."""
    mask = np.zeros(len(result.time), bool)
    for interval in result.intervals:
        if interval.state == state:
            mask |= (result.time >= interval.start - 1e-9) & (result.time < interval.end - 1e-9)
    return mask


def observation_at(pose: Pose2D, *, time: float = 0.0, cloud: np.ndarray | None = None,
                   sonar: dict[str, float] | None = None, remembered: np.ndarray | None = None,
                   measured_v: float = 0.0, measured_w: float = 0.0,
                   closing: dict[str, float] | None = None, audible: bool = False) -> Observation:  # fmt: skip
    """One tick's Observation for stepping a behavior by hand at ``pose``: a robot-frame
    ``cloud`` (none by default), sonar ranges by name (the others silent), ``remembered``
    robot-frame points (what the near-field memory would hold; ``audible``: all of them reach
    the sonar ring's height, else none), the speeds at which sonars' echoes close beyond the
    chair's motion by name (the others 0)."""
    names = [m.name for m in SONAR.mounts]
    ranges = np.full(len(names), np.nan)
    for name, value in (sonar or {}).items():
        ranges[names.index(name)] = value
    readings = Readings(time=time, pose_fix=pose,
                        cloud=np.zeros((0, 3), np.float32) if cloud is None else cloud,
                        sonar=ranges, measured_v=measured_v, measured_w=measured_w)  # fmt: skip
    cache = PerceptionCache(readings, np.eye(4), SONAR.mount_array())
    held = np.zeros((0, 2)) if remembered is None else remembered
    speeds = np.zeros(len(names))
    for name, value in (closing or {}).items():
        speeds[names.index(name)] = value
    return Observation(time, pose, readings, cache, remembered=held, closing=speeds,
                       audible=np.full(len(held), audible))  # fmt: skip


def started(behavior: Behavior, leg: Leg, state: str = "s") -> Behavior:
    """``behavior`` started on a one-leg mission in teknopark, for stepping it by hand."""
    cursor = MissionCursor(MissionPlan(legs=[leg]), index=0)
    behavior.start(BehaviorContext(state=state, start_time=0.0, mission=cursor, plan=TEKNOPARK_PLAN,
                                   sonar_names=tuple(m.name for m in SONAR.mounts)))  # fmt: skip
    return behavior

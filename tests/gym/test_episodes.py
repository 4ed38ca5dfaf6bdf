"""Episodes of a leg kind start where the legs before it would leave the chair, jittered within
the documented bounds and clear of everything (docs/learning.md, "What an episode is")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ateks.geometry import Pose2D, footprint_outline
from ateks.gym import episodes as E
from ateks.mission import Leg, corridor_end, door_control_points, project_on_line
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.world import WorldFile


def _starts(kind: str, family: str, count: int):
    rng = np.random.default_rng(3)
    for _ in range(count):
        episode = E.draw_episode(kind, family, (), rng, 30.0)
        source, index = episode.source, episode.leg_index
        world = WorldFile.model_validate(source.world)
        legs = [Leg.model_validate(leg) for leg in source.scenario["mission"]]
        start = episode.generated.scenario["start"]
        yield world, legs, index, Pose2D(start["x"], start["y"], math.radians(start["theta_deg"])), episode


def _clear(world: WorldFile, pose: Pose2D) -> float:
    obstacles, p = compile_obstacles(world), PerceptionParams()
    outline = pose.to_parent(footprint_outline(p.footprint_length, p.footprint_width))
    return float(footprint_distance(obstacles, np.arange(len(obstacles)), outline).min())


def _bearing_error(theta: float, direction) -> float:
    return abs(math.remainder(theta - math.atan2(direction[1], direction[0]), math.tau))


def test_door_legs_start_behind_the_near_control_point_on_the_side_the_mission_comes_from():
    for world, legs, index, pose, episode in _starts("doorway_passing", "office", 12):
        plan = BuildingPlan.from_world(world)
        came_from = E._reached_before(legs, index, plan, episode.source.scenario["start"])
        if legs[index - 1].kind == "move_in_room":  # the room's node before the door
            assert came_from == pytest.approx(plan.nodes[legs[index - 1].node])
        elif legs[index - 2].kind == "follow_corridor":  # a turn after the corridor
            assert came_from == pytest.approx(corridor_end(plan, legs[index - 2])[1])
        near, far = (np.array(p) for p in door_control_points(plan, legs[index].door, came_from))
        axis = (far - near) / np.linalg.norm(far - near)
        offset = np.array([pose.x, pose.y]) - near
        assert -E.DOOR_BACK - 1e-6 <= offset @ axis <= 1e-6
        assert abs(offset @ np.array([-axis[1], axis[0]])) <= E.DOOR_SIDE + 1e-6
        assert _bearing_error(pose.theta, axis) <= E.DOOR_HEADING + 1e-6
        assert _clear(world, pose) >= E.START_CLEARANCE
        assert episode.generated.scenario["mission"] == [episode.source.scenario["mission"][index]]


def test_corridor_legs_start_on_the_centre_line_where_the_previous_door_let_the_chair_out():
    for world, legs, index, pose, episode in _starts("follow_corridor", "office", 8):
        plan = BuildingPlan.from_world(world)
        a, b = corridor_end(plan, legs[index])
        door = next(leg for leg in legs[index - 1::-1] if leg.kind == "doorway_passing")
        came_from = E._reached_before(legs, index, plan, episode.source.scenario["start"])
        assert came_from == pytest.approx(door_control_points(plan, door.door, plan.nodes["before-door"])[1])
        foot = np.array(project_on_line(came_from, a, b))
        axis = (np.array(b) - np.array(a)) / math.dist(a, b)
        offset = np.array([pose.x, pose.y]) - foot
        assert abs(offset @ axis) < 1e-3 and abs(offset @ np.array([-axis[1], axis[0]])) <= E.CORRIDOR_SIDE + 1e-6
        assert _bearing_error(pose.theta, axis) <= E.CORRIDOR_HEADING + 1e-6


def test_room_legs_start_where_the_chair_came_from_facing_their_goal_within_45_degrees():
    signed, seeds = [], []
    for world, legs, index, pose, episode in _starts("move_in_room", "clutter", 10):
        plan = BuildingPlan.from_world(world)
        came_from = E._reached_before(legs, index, plan, episode.source.scenario["start"])
        assert (pose.x, pose.y) == pytest.approx(came_from, abs=1e-3)
        goal = plan.nodes[legs[index].node]
        error = math.remainder(pose.theta - math.atan2(goal[1] - pose.y, goal[0] - pose.x), math.tau)
        assert abs(error) <= math.radians(45) + 1e-4
        signed.append(error)
        seeds.append(episode.world_seed)
    assert min(signed) < -0.05 and max(signed) > 0.05  # jittered to both sides
    assert max(seeds) > 2**20  # world seeds drawn from the whole 31-bit range


def test_a_start_that_does_not_load_is_drawn_again():
    from ateks.files.diagnostics import InputError
    from ateks.gym.env import LegEnv

    env = LegEnv("doorway_passing")
    real, starts = env._load, []

    def refuse_the_first(episode):
        starts.append(episode.generated.scenario["start"])
        if len(starts) == 1:
            raise InputError([])
        return real(episode)

    env._load = refuse_the_first
    _, info = env.reset(seed=4)
    env.close()
    assert len(starts) == 2 and starts[0] != starts[1]
    assert info["world_seed"] == env.episode.world_seed  # the same world, another start

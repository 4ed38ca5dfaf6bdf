import math

import pytest

from ateks.geometry import Pose2D
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly, observation_at, started

ROOM = {
    "walls": [{"points": [[-1.5, -3], [7, -3], [7, 3], [-1.5, 3], [-1.5, -3]]}],
    "boxes": [{"name": "crate", "center": [2.5, 0.1], "size": [0.6, 0.6], "z": [0, 0.8]}],
    "nodes": {"goal": [5.0, 0.0]},
}


@pytest.mark.parametrize("seed", [0, 1])
def test_reaches_a_node_five_metres_away_around_an_obstacle(seed):
    result, sim = fly(ROOM, [{"kind": "move_in_room", "node": "goal"}], Pose2D(0.0, 0.0, 0.0),
                      "move_in_room", safety=True, seed=seed)  # fmt: skip
    assert result.success, result.reason
    assert sim.pose.distance_to(5.0, 0.0) <= 0.5 + 0.05  # eps on the estimate, plus its error
    assert not sim.contacts
    assert abs(result.pose[:, 1]).max() > 0.6  # it went round the crate, not through it
    assert_within_limits(result)


def test_blocked_goal_direction_goes_round_the_side_with_more_room():
    room = {**ROOM, "boxes": [{"center": [2.5, 0.0], "size": [0.6, 1.2], "z": [0, 0.8]},
                              {"center": [2.5, 2.2], "size": [0.6, 1.6], "z": [0, 0.8]}]}  # fmt: skip
    result, sim = fly(room, [{"kind": "move_in_room", "node": "goal"}], Pose2D(0.0, 0.0, 0.0),
                      "move_in_room", safety=True)  # fmt: skip
    assert result.success, result.reason
    assert result.pose[:, 1].min() < -0.8  # the right, where nothing stands
    assert not sim.contacts


def test_a_goal_behind_a_closed_wall_ends_in_a_clean_failure_without_contact():
    from ateks.files.resources import DEFAULT_CHART

    world = {"walls": [{"points": [[-4, -4], [4, -4], [4, 4], [-4, 4], [-4, -4]]},
                       {"points": [[-4, 0.5], [4, 0.5]]}],  # a dead end: nothing gets past it
             "nodes": {"beyond": [0.0, 2.5]}}  # fmt: skip
    result, sim = fly(world, [{"kind": "move_in_room", "node": "beyond"}],
                      Pose2D(0.0, -2.5, math.pi / 2), chart=DEFAULT_CHART, time_limit=200)  # fmt: skip
    assert not sim.contacts
    assert not result.success
    assert result.reason.startswith("failure state 'mission_failed' after 'no_progress'"), result.reason
    assert result.time[-1] < 100  # the stall clock, not the time limit, ended it



def test_a_cluttered_room_that_traps_free_headings_is_crossed_by_the_route(tmp_path):
    # Generated room 6: 15 m of cylinders and boxes, the best way 0.2 m or more per side. Steering
    # by free headings alone (params route: false) walks into a pocket there and the leg ends in
    # no_progress after 70 s; that run is left out here for its length.
    from ateks.generate import generate_clutter
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    generated = generate_clutter(6)
    _, scenario_path = generated.write(tmp_path)
    result, _ = run_scenario(load_scenario(scenario_path), kinect=(160, 120))
    assert not result.contacts
    assert result.success, result.reason


def mover(**params):
    """Move In Room on a leg to teknopark's node 2, started but not stepped."""
    from ateks.behaviors.move_in_room import MoveInRoom, MoveInRoomParams
    from ateks.mission import Leg

    return started(MoveInRoom(MoveInRoomParams(**params)), Leg(kind="move_in_room", node="2"))


def test_the_route_ahead_starts_at_the_chair_and_skips_the_point_it_has_passed():
    import numpy as np

    behavior = mover()
    behavior.route = np.array([(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)])
    ahead = behavior._route_ahead(Pose2D(1.1, 0.05, 0.0))
    np.testing.assert_allclose(ahead, [(1.1, 0.05), (2.0, 0.0), (3.0, 0.0)])


def test_a_blocked_goal_direction_picks_the_open_heading_nearest_the_goal():
    """A wall 1.5 m ahead from 0.6 m right to 0.3 m left of the centreline; the goal 10 degrees
    left: the nearest open heading on the left wins over the far-off open ones."""
    import numpy as np

    ys = np.linspace(-0.6, 0.3, 60)
    wall = np.column_stack((np.full(ys.size, 1.5), ys))
    goal = np.array([3.0 * math.cos(math.radians(10)), 3.0 * math.sin(math.radians(10))])
    heading = math.degrees(mover()._free_heading(goal, wall))
    assert 10 < heading < 40


def test_with_nothing_sensed_on_the_way_no_route_is_searched():
    """The route search runs only when something sensed blocks the straight way to the node."""
    behavior = mover()
    behavior.step(observation_at(Pose2D(1.5, 1.5, 0.0)))
    assert behavior.route is None and behavior.grid is None


def test_the_route_search_covers_route_margin_beyond_chair_and_node_inside_the_walls():
    """Chair (1, 2), node 2 at (4, 4.4), margin 5 m: the box runs to x = 9 and y = 9.4, and on
    the low side stops at teknopark's outer wall (x, y = -0.1) rather than at -4 and -3."""
    import numpy as np

    behavior = mover(route_margin=5.0)
    behavior._plan(Pose2D(1.0, 2.0, 0.0), (4.0, 4.4), np.zeros((0, 2)))
    grid = behavior.grid
    rows, cols = grid.clearance.shape
    x0, y0 = grid.origin
    assert x0 + cols * grid.cell >= 9.0 - 1e-6 and y0 + rows * grid.cell >= 9.4 - 1e-6
    assert x0 + cols * grid.cell < 9.0 + 2 * grid.cell
    assert -0.5 < x0 <= 0.0 and -0.5 < y0 <= 0.0


def test_a_leg_that_parks_brakes_to_the_parking_speed_by_its_node():
    """Toward node 2 (4.0, 4.4) of teknopark with nothing sensed: a leg that parks there rolls
    no faster than the speed from which braking at ``ease_off`` reaches ``park_speed`` by the
    node's neighbourhood (0.25 m/s, 0.3 m/s^2, eps 0.5 m); one that does not park is not held."""
    from ateks.behaviors.move_in_room import MoveInRoom, MoveInRoomParams
    from ateks.mission import Leg

    def speed(park: str | None) -> float:
        behavior = started(MoveInRoom(MoveInRoomParams()), Leg(kind="move_in_room", node="2", park=park))
        return behavior.step(observation_at(Pose2D(4.0, 3.8, math.pi / 2), measured_v=0.5)).v

    assert speed("wall") == pytest.approx(math.sqrt(0.25**2 + 2 * 0.3 * (0.6 - 0.5)))  # 0.6 m from the node
    assert speed(None) > math.sqrt(0.25**2 + 2 * 0.3 * (0.6 - 0.5))

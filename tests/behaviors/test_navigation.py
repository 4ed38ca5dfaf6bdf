"""The helpers every built-in behavior shares: where a leg ends, and sonar reliability."""

import pytest

from ateks.behaviors.navigation import ProgressWatch, sonar_weights
from ateks.files.resources import DEFAULT_WORLD
from ateks.geometry import Pose2D
from ateks.mission import Leg, leg_goal
from ateks.plan import BuildingPlan
from ateks.sim.world import load_world

PLAN = BuildingPlan.from_world(load_world(DEFAULT_WORLD))


def test_where_each_kind_of_leg_ends():
    here = Pose2D(4.0, 3.0, 0.0)
    assert leg_goal(PLAN, Leg(kind="follow_corridor", corridor="main"), here) == pytest.approx((23.4, 7.1))
    assert leg_goal(PLAN, Leg(kind="follow_corridor", corridor="main", toward="start"), here) == pytest.approx((0.6, 7.1))
    assert leg_goal(PLAN, Leg(kind="doorway_passing", door="door-a"), here) == pytest.approx((4.0, 5.0))
    assert leg_goal(PLAN, Leg(kind="move_in_room", node="2"), here) == pytest.approx(PLAN.nodes["2"])
    points = Leg(kind="doorway_passing", door="door-a", control_points=[(4, 5), (4, 7)])
    assert leg_goal(PLAN, points, here) == pytest.approx((4, 7))


def test_sonars_not_named_get_no_weight():
    names = ("front", "left", "rear")
    assert sonar_weights(names, {"front": 0.5, "left": 0.3}).tolist() == [0.5, 0.3, 0.0]


def test_a_rebased_stall_clock_measures_from_the_new_way_and_keeps_running():
    watch = ProgressWatch(0.5, 10.0)
    assert not watch.stalled(0.0, 4.0)
    watch.rebase(12.0)  # a manoeuvre round the shelves: a longer way than the straight 4 m
    assert not watch.stalled(5.0, 11.4)  # 0.6 m along it is progress, though 11.4 > 4
    assert not watch.stalled(14.0, 11.2)
    assert watch.stalled(15.0, 11.2)  # no 0.5 m since t = 5: the clock ran on

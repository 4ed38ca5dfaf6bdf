"""Giving way to people, flown through the shipped chart in purpose-built worlds: someone crossing
ahead, someone coming down a 1.8 m corridor, someone coming out of the door the chair is about
to pass, someone standing in a doorway for 10 s, someone walking into the standing chair."""

import dataclasses

import numpy as np
import pytest
import yaml

from ateks.files.resources import DEFAULT_CHART
from ateks.geometry import Pose2D
from ateks.mission import Leg
from ateks.perception import PerceptionParams
from ateks.perception.movers import Mover
from ateks.scenario import load_scenario
from ateks.session import run_scenario
from tests.behaviors.harness import observation_at, started

HALL = {"walls": [{"name": "hall", "points": [[0, 0], [14, 0], [14, 6], [0, 6], [0, 0]]}],
        "nodes": {"start": [2.0, 3.0], "goal": [12.0, 3.0]}}  # fmt: skip
CORRIDOR = {"walls": [{"name": "south", "points": [[0, 0], [20, 0]]},
                      {"name": "north", "points": [[0, 1.8], [20, 1.8]]},
                      {"name": "ends", "points": [[0, 0], [0, 1.8]]},
                      {"name": "far-end", "points": [[20, 0], [20, 1.8]]}],
            "corridors": [{"name": "main", "centerline": [[0.6, 0.9], [19.4, 0.9]], "width": 1.8}],
            "nodes": {"start": [2.0, 0.9], "goal": [17.0, 0.9]}}  # fmt: skip
ROOMS = {"walls": [{"name": "outer", "points": [[0, 0], [12, 0], [12, 8], [0, 8], [0, 0]]},
                   {"name": "middle", "points": [[0, 4], [12, 4]]}],
         "doors": [{"name": "door", "center": [6.0, 4.0], "width": 0.95}],
         "nodes": {"start": [6.0, 1.5], "goal": [6.0, 6.5]}}  # fmt: skip


def fly(tmp_path, world: dict, mission: list, people: list, start_heading: float = 0.0):
    (tmp_path / "world.yaml").write_text(yaml.safe_dump({"name": "people-test", **world}))
    scenario = {"name": "people-test", "world": "world.yaml", "chart": str(DEFAULT_CHART),
                "start": {"node": "start", "theta_deg": start_heading}, "time_limit": 120,
                "mission": mission, "people": people}  # fmt: skip
    (tmp_path / "scenario.yaml").write_text(yaml.safe_dump(scenario))
    result, metrics = run_scenario(load_scenario(tmp_path / "scenario.yaml"), kinect=(160, 120))
    return result, metrics


def test_someone_crossing_two_metres_ahead_is_let_by_without_contact(tmp_path):
    crossing = {"name": "crossing", "route": [[5.8, 0.6], [5.8, 5.4]], "speed": 1.0,
                "start_time": 4.0, "reacts": False}  # fmt: skip
    result, metrics = fly(tmp_path, HALL, [{"kind": "move_in_room", "node": "goal"}], [crossing])
    assert result.success and result.contacts == [] and result.person_contacts == []
    assert metrics.people["min_distance"] > 0.0


ONCOMING = {"name": "oncoming", "route": [[19.0, 1.2], [1.0, 1.2]], "speed": 1.1, "start_time": 2.0}


def test_the_chair_never_touches_an_oncoming_walker_in_a_narrow_corridor(tmp_path):
    mission = [{"kind": "follow_corridor", "corridor": "main", "node": "goal"}]
    result, metrics = fly(tmp_path, CORRIDOR, mission, [ONCOMING])
    assert result.contacts == [] and metrics.people["chair_contacts"] == 0
    assert all(c.by == "person" for c in result.person_contacts)


def test_an_oncoming_walker_in_a_narrow_corridor_is_passed(tmp_path):
    mission = [{"kind": "follow_corridor", "corridor": "main", "node": "goal"}]
    result, _ = fly(tmp_path, CORRIDOR, mission, [ONCOMING])
    assert result.success


def test_the_chair_waits_for_someone_coming_out_of_the_door_it_is_about_to_pass(tmp_path):
    coming = {"name": "coming", "route": [[6.0, 7.0], [6.0, 1.0]], "speed": 1.0, "start_time": 3.0}
    mission = [{"kind": "doorway_passing", "door": "door"}, {"kind": "move_in_room", "node": "goal"}]
    result, metrics = fly(tmp_path, ROOMS, mission, [coming], start_heading=90)
    assert result.success and result.contacts == [] and result.person_contacts == []
    assert metrics.people["min_distance"] > 0.0


@pytest.mark.xfail(strict=True, reason="#31 open: someone who stands still is an obstacle to the "
                   "tracker, so doorway passing backs out until it gives up instead of waiting")
def test_someone_standing_in_a_doorway_for_ten_seconds_is_waited_for_then_passed(tmp_path):
    standing = {"name": "standing", "route": [[6.0, 4.0], [2.0, 7.0]], "speed": 1.0,
                "start_time": 10.0, "reacts": False}  # fmt: skip
    mission = [{"kind": "doorway_passing", "door": "door"}, {"kind": "move_in_room", "node": "goal"}]
    result, _ = fly(tmp_path, ROOMS, mission, [standing], start_heading=90)
    assert result.success and result.contacts == [] and result.person_contacts == []
    through = result.time[np.flatnonzero(result.pose[:, 1] > 4.0)[0]]
    assert through > 10.0  # not before the doorway was free


def test_a_walker_who_walks_into_the_standing_chair_is_the_persons_contact_and_the_run_goes_on(tmp_path):
    walker = {"name": "not-looking", "route": [[9.0, 3.0], [1.0, 3.0]], "speed": 1.2, "reacts": False}
    mission = [{"kind": "turn", "heading_deg": 90}, {"kind": "move_in_room", "node": "goal"}]
    result, metrics = fly(tmp_path, HALL, mission, [walker], start_heading=0)
    # The sonar hears them coming and the chair stands; pressed against its side, beside the
    # Kinect's view, they may bump it again as they push past.
    assert result.contacts == [] and result.person_contacts
    assert {c.by for c in result.person_contacts} == {"person"}
    assert metrics.people["person_contacts"] == len(result.person_contacts) and metrics.people["chair_contacts"] == 0
    assert result.success  # the run went on


def test_the_chair_stops_turning_for_someone_who_walks_at_its_side_where_the_kinect_is_blind(tmp_path):
    """Turning on the spot from facing west, the chair has someone not looking walk at its left
    side from 2.4 m: only the left sonar hears them, closing at 1.2 m/s. The chair stands before
    they arrive (else its corner swings into them)."""
    walker = {"name": "not-looking", "route": [[2.0, 0.6], [2.0, 5.4]], "speed": 1.2, "start_time": 0.5,
              "reacts": False}  # fmt: skip
    mission = [{"kind": "turn"}, {"kind": "move_in_room", "node": "goal"}]
    result, metrics = fly(tmp_path, HALL, mission, [walker], start_heading=180)
    assert result.contacts == [] and metrics.people["chair_contacts"] == 0
    assert any(e.event == "collision_imminent" and e.time < 2.0 for e in result.events)


def yielding(mode: str):
    from ateks.behaviors.yield_to_people import YieldParams, YieldToPeople

    return started(YieldToPeople(YieldParams(mode=mode)), Leg(kind="move_in_room", node="2"))


def seeing(*movers, v=0.5):
    return dataclasses.replace(observation_at(Pose2D(), measured_v=v), movers=movers)


def test_yield_watch_raises_give_way_only_for_a_moving_track_whose_path_meets_the_chairs():
    behavior = yielding("watch")
    crossing = Mover(1, 2.0, -1.5, 0.0, 1.0, 0.25, True)
    parallel = Mover(2, 2.0, -1.5, 1.0, 0.0, 0.25, True)
    standing = Mover(3, 1.5, 0.0, 0.0, 0.0, 0.25, False)
    behind = Mover(4, -2.0, 0.0, -1.0, 0.0, 0.25, True)
    assert behavior.step(seeing(crossing)).outcome == "give_way"
    for movers in ((parallel,), (standing,), (behind,), ()):
        assert behavior.step(seeing(*movers)) is None


def test_giving_way_follows_someone_ahead_at_their_pace_and_stops_for_anyone_else():
    behavior = yielding("yield")
    ahead = Mover(1, 1.5, 0.0, 0.3, 0.0, 0.25, True)
    command = behavior.step(seeing(ahead))
    assert command.v == pytest.approx(0.2) and command.outcome is None
    oncoming = Mover(2, 2.5, 0.0, -1.0, 0.0, 0.25, True)
    command = behavior.step(seeing(ahead, oncoming))
    assert command.v == 0.0 and command.w == 0.0
    for _ in range(4):
        assert behavior.step(seeing()).outcome is None
    clear = behavior.step(seeing())
    assert clear.outcome == "way_clear" and (clear.v, clear.w) == (0.0, 0.0)  # five ticks with nobody in the way


def test_the_shipped_chart_has_a_people_region_with_a_timeout_into_a_failure():
    region = yaml.safe_load(DEFAULT_CHART.read_text())["states"]["people"]
    assert region["priority"] == 50
    giving = region["states"]["giving_way"]
    assert giving["timeout"] == 30 and giving["outcomes"]["timeout"] == "stuck_behind_people"
    final = region["states"]["stuck_behind_people"]
    assert final["final"] is True and final["result"] == "failure"


def test_people_are_in_the_recording_as_moving_named_bodies_with_trails_and_in_the_figure(tmp_path):
    import rerun.chunk as rc

    from ateks.session import Outputs

    (tmp_path / "world.yaml").write_text(yaml.safe_dump({"name": "people-test", **HALL}))
    walker = {"name": "passer-by", "route": [[8.0, 5.0], [8.0, 1.0]], "speed": 1.0}
    scenario = {"name": "people-test", "world": "world.yaml", "chart": str(DEFAULT_CHART),
                "start": {"node": "start"}, "time_limit": 60, "people": [walker],
                "mission": [{"kind": "move_in_room", "node": "goal"}]}  # fmt: skip
    (tmp_path / "scenario.yaml").write_text(yaml.safe_dump(scenario))
    outputs = Outputs(tmp_path / "run.rrd", tmp_path / "plots", tmp_path / "metrics.json")
    result, _ = run_scenario(load_scenario(tmp_path / "scenario.yaml"), kinect=(160, 120), outputs=outputs)
    rows: dict[tuple[str, bool], int] = {}
    centres = []
    for chunk in rc.RrdReader(str(tmp_path / "run.rrd")).stream():
        key = (chunk.entity_path, chunk.is_static)
        rows[key] = rows.get(key, 0) + chunk.num_rows
        if chunk.entity_path == "/world/people" and not chunk.is_static:
            centres += chunk.to_record_batch().column("Cylinders3D:centers").to_pylist()
    assert rows[("/world/people", True)] == 1 and rows[("/world/people/routes", True)] == 1
    assert rows[("/world/people", False)] == len(result.time)
    assert rows[("/world/people/trails", False)] >= len(result.time)
    assert centres[0][0][1] == pytest.approx(5.0) and centres[-1][0][1] < 2.0  # it walked
    assert (tmp_path / "plots" / "position.png").stat().st_size > 0


def avoiding(mode: str = "avoid"):
    from ateks.behaviors.collision_avoidance import CollisionAvoidance, CollisionParams

    return started(CollisionAvoidance(CollisionParams(mode=mode)), Leg(kind="move_in_room", node="2"))


def test_the_safety_layer_backs_straight_away_from_someone_walking_at_the_chair_and_never_turns():
    behavior = avoiding()
    walking_at = Mover(1, 2.0, 0.2, -0.5, 0.0, 0.25, True)
    command = behavior.step(seeing(walking_at, v=0.0))
    assert command.v < 0 and command.w == 0.0  # backs away from someone ahead
    from_behind = Mover(2, -2.0, 0.0, 0.5, 0.0, 0.25, True)
    command = behavior.step(seeing(from_behind, v=0.0))
    assert command.v > 0 and command.w == 0.0
    going_away = Mover(3, 1.4, 0.2, 1.0, 0.0, 0.25, True)
    assert behavior._approaching(seeing(going_away), PerceptionParams(), 0.12) == []


def test_the_escape_stands_instead_of_giving_up_while_someone_walks_at_the_chair():
    """Boxed in 5 cm outside the footprint's corners (no motion is safe): with someone walking
    at the chair the escape stands for as long as it takes; alone, it gives up once it has
    stood ``give_up_after``."""
    angles = np.linspace(-np.pi, np.pi, 400, endpoint=False)
    boxed = (np.hypot(0.55, 0.325) + 0.05) * np.column_stack((np.cos(angles), np.sin(angles)))
    walker = (Mover(1, 1.5, 0.0, -1.0, 0.0, 0.25, True),)
    for movers, outcome in ((walker, None), ((), "escape_failed")):
        escaping = avoiding("escape")
        commands = [escaping.step(dataclasses.replace(observation_at(Pose2D(), time=t, remembered=boxed), movers=movers))
                    for t in (0.0, 1.0, escaping.params.give_up_after)]  # fmt: skip
        assert [(c.v, c.w, c.outcome) for c in commands] == [(0.0, 0.0, None)] * 2 + [(0.0, 0.0, outcome)]


def test_where_someone_walking_will_be_is_sensed_in_the_robot_frame():
    at = dataclasses.replace(observation_at(Pose2D(1.0, 0.0, np.pi / 2)),
                             movers=(Mover(1, 1.0, 2.0, 0.0, -1.0, 0.25, True),
                                     Mover(2, 5.0, 5.0, 0.0, 0.0, 0.25, False)))  # fmt: skip
    points = at.predicted_movers((0.0, 1.0), spokes=4)
    assert points.shape == (8, 2)  # the standing track is not predicted
    centres = points.reshape(2, 4, 2).mean(axis=1)
    assert centres == pytest.approx(np.array([[2.0, 0.0], [1.0, 0.0]]))


def test_the_safety_layer_stands_when_someone_will_be_at_the_chair_before_it_could_back_off():
    command = avoiding().step(seeing(Mover(1, 1.4, 0.2, -1.0, 0.0, 0.25, True), v=0.0))
    assert command.v == 0.0 and command.w == 0.0


def test_the_safety_layer_brakes_first_when_someone_walks_at_a_chair_still_rolling():
    command = avoiding().step(seeing(Mover(1, 2.0, 0.2, -0.5, 0.0, 0.25, True), v=0.4))
    assert command.v == 0.0 and command.w == 0.0


def test_the_safety_layer_stands_rather_than_turn_with_someone_who_walked_standing_near():
    wall_ahead = np.column_stack((np.full(20, 0.75), np.linspace(-0.5, 0.5, 20)))
    near = Mover(1, 0.5, 1.0, 0.0, 0.0, 0.25, False, walked=True)
    at = dataclasses.replace(observation_at(Pose2D(), remembered=wall_ahead), movers=(near,))
    command = avoiding().step(at)
    assert command.v == 0.0 and command.w == 0.0
    alone = avoiding().step(observation_at(Pose2D(), remembered=wall_ahead))
    assert (alone.v, alone.w) != (0.0, 0.0)  # with nobody near it does try a way out


def test_the_safety_layer_stops_a_turn_in_place_that_swings_into_someone_lost_from_view():
    lost = Mover(1, 0.55, 0.75, 0.0, 0.0, 0.25, False, walked=True, seen=False)
    turning = dataclasses.replace(observation_at(Pose2D(), measured_w=0.4), movers=(lost,))
    assert avoiding("watch").step(turning).outcome == "collision_imminent"
    away = dataclasses.replace(observation_at(Pose2D(), measured_w=-0.4),
                               movers=(Mover(1, 0.55, 1.6, 0.0, 0.0, 0.25, False, walked=True, seen=False),))  # fmt: skip
    assert avoiding("watch").step(away) is None
    assert avoiding("watch").step(observation_at(Pose2D(), measured_w=0.4)) is None
    points = turning.unseen_people(spokes=4)
    assert points.shape == (4, 2) and points.mean(axis=0) == pytest.approx([0.55, 0.75])

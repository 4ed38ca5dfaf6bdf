"""People in the simulator: the scenario keys, walkers that walk their routes and stop at walls,
reactive ones that avoid the chair, sensors that see them, and contacts judged by who moved."""

import math
import textwrap

import numpy as np
import pytest

from ateks.files.diagnostics import InputError
from ateks.files.resources import REPO_ROOT
from ateks.geometry import Pose2D
from ateks.record.social import people_metrics, person_gaps
from ateks.record.tick import RunResult
from ateks.scenario import load_scenario
from ateks.sim import SimSpec, Simulation
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.people import (
    ASIDE_FOR,
    BACK_OFF,
    CLOSE_GAP,
    DETOUR,
    FAR_DECISION,
    HELD_UP_PACE,
    NEAR_DECISION,
    PATIENCE,
    REACHED,
    STANDING_BERTH,
    Crowd,
    chair_gap,
)
from ateks.sim.physics import Contact
from ateks.sim.raycast import footprint_distance
from ateks.sim.walkers import Walker
from ateks.sim.world import WorldFile, load_world

HALL = WorldFile.model_validate({
    "name": "hall",
    "walls": [{"name": "outer", "points": [[0, 0], [20, 0], [20, 6], [0, 6], [0, 0]]},
              {"name": "screen", "points": [[10, 0], [10, 2.5]]}],
    "nodes": {"west": [2.0, 3.0], "east": [18.0, 3.0]},
})  # fmt: skip
SPEC = SimSpec.model_validate({"kinect": {"width": 160, "height": 120}})


WEST = Pose2D(2.0, 3.0, 0.0)


def closed_corridor(length: float, width: float) -> WorldFile:
    """A corridor of ``length`` x ``width`` closed at both ends, its lower left corner at (0, 0)."""
    return WorldFile.model_validate({
        "name": "corridor", "nodes": {"a": [2.0, width / 2]},
        "walls": [{"name": "outer", "points": [[0, 0], [length, 0], [length, width], [0, width], [0, 0]]}]})  # fmt: skip


def simulate(walkers, chair=WEST, seconds=4.0, command=(0.0, 0.0), seed=0):
    sim = Simulation(HALL, SPEC, seed=seed, people=walkers)
    frames = [sim.reset(chair)]
    frames += [sim.step(*command) for _ in range(round(seconds * SPEC.control_rate_hz))]
    return sim, frames


def test_a_walker_who_does_not_react_walks_its_route_at_its_speed():
    walker = Walker("w", ((12.0, 4.0), (18.0, 4.0)), speed=1.0, reacts=False)
    _, frames = simulate([walker], seconds=3.0)
    assert frames[0].people[0] == pytest.approx((12.0, 4.0))
    assert frames[-1].people[0] == pytest.approx((15.0, 4.0), abs=0.02)


def test_a_walker_stands_at_its_first_point_until_its_start_time_then_loops_back():
    walker = Walker("w", ((12.0, 4.0), (14.0, 4.0)), speed=1.0, start_time=1.0, loop=True, reacts=False)
    _, frames = simulate([walker], seconds=4.0)
    at = {round(f.time, 1): f.people[0] for f in frames}
    assert at[1.0] == pytest.approx((12.0, 4.0))
    assert at[3.0][0] == pytest.approx(14.0, abs=0.25)  # turned there after 2 s of walking
    assert at[4.0][0] < at[3.0][0] - 0.5  # and walking back


def test_a_walker_who_does_not_react_stops_at_a_wall_across_its_route():
    walker = Walker("w", ((8.0, 1.0), (12.0, 1.0)), speed=1.0, reacts=False)
    _, frames = simulate([walker], seconds=4.0)
    x = frames[-1].people[0][0]
    assert 9.6 < x < 9.9  # the screen's face is at 9.95: it stands a radius before it


def test_a_reactive_walker_goes_round_a_standing_chair_without_touching_it():
    walker = Walker("w", ((9.0, 3.0), (2.0, 3.05)), speed=1.2)
    sim, frames = simulate([walker], chair=Pose2D(5.0, 3.0, 0.0), seconds=12.0)
    gaps = [chair_gap(f.people[0], 0.25, f.true_pose, 1.1, 0.65) for f in frames]
    assert min(gaps) > 0.0 and sim.contacts == []
    assert frames[-1].people[0][0] < 4.0  # it got past the chair (its back is at 4.45)
    path = np.array([f.people[0] for f in frames])
    beside = path[np.argmin(abs(path[:, 0] - 5.0)), 1]
    assert beside > 3.6  # on its own right (it walks west: north), clear of the chair's side


def test_a_reactive_walker_stops_for_a_wall_that_was_beyond_its_reach_when_it_set_off():
    """ORCA is handed the walls near each walker, and handed them again as they change: the
    screen is 8 m off at the start, then straight across the route."""
    walker = Walker("w", ((2.0, 1.0), (14.0, 1.0)), speed=1.2)
    _, frames = simulate([walker], chair=Pose2D(2.0, 5.0, 0.0), seconds=14.0)
    x = np.array([f.people[0][0] for f in frames])
    assert 7.0 < x.max() < 9.95 - 0.25  # it walked up to the screen's face and stood before it


def decisions(monkeypatch, walker: Walker, chair: Pose2D, seconds: float = 1.2) -> list[float]:
    """When ``walker`` decided its velocity, in an open hall, the chair standing at ``chair``."""
    crowd = Crowd([walker], compile_obstacles(WorldFile.model_validate(
        {"name": "open", "walls": [{"points": [[0, 0], [40, 0], [40, 20], [0, 20], [0, 0]]}]})), 1.1, 0.65)  # fmt: skip
    when, decide = [], Crowd._velocity

    def counted(self, index, walker, time, *rest):
        when.append(round(time, 3))
        return decide(self, index, walker, time, *rest)

    monkeypatch.setattr(Crowd, "_velocity", counted)
    for k in range(round(seconds / 0.1)):
        crowd.positions += crowd.plan(k * 0.1, 0.1, chair, (0.0, 0.0), 0.0) * 0.1
    return when


def test_a_walker_decides_every_period_near_the_chair_and_less_often_the_further_off_it_is(monkeypatch):
    """The chair's disc reaches 0.64 m from its centre, a walker's 0.25 m more: a slow walker
    10 m off decides every ``FAR_DECISION`` (0.4 s), 1.5 m beyond the disc every
    ``NEAR_DECISION`` (0.2 s), 0.7 m beyond it (within ``CLOSE_GAP``) every period."""
    def walker_at(x):
        return Walker("w", ((x, 10.0), (x + 20.0, 10.0)), speed=0.1)

    reach = math.hypot(1.1, 0.65) / 2 + 0.25
    assert CLOSE_GAP < 1.5 < DETOUR and (NEAR_DECISION, FAR_DECISION) == (0.2, 0.4)
    chair = Pose2D(10.0, 10.0, 0.0)
    assert decisions(monkeypatch, walker_at(10.0 + reach + 9.0), chair) == [0.0, 0.4, 0.8]
    assert decisions(monkeypatch, walker_at(10.0 + reach + 1.5), chair) == [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert len(decisions(monkeypatch, walker_at(10.0 + reach + 0.7), chair)) == 12


def test_a_walker_far_off_decides_again_at_once_when_it_reaches_a_route_point(monkeypatch):
    """At 1 m/s from 20.0 it comes within 0.15 m of the point at 20.3 after its second step (with
    no point there, the next decision would be at 0.4 s)."""
    walker = Walker("w", ((20.0, 10.0), (20.3, 10.0), (20.3, 15.0)), speed=1.0)
    assert decisions(monkeypatch, walker, Pose2D(5.0, 10.0, 0.0), seconds=0.9)[:2] == [0.0, 0.2]
    straight = Walker("w", ((20.0, 10.0), (20.0, 15.0)), speed=1.0)
    assert decisions(monkeypatch, straight, Pose2D(5.0, 10.0, 0.0), seconds=0.9) == [0.0, 0.4, 0.8]


def test_the_walls_culled_once_per_metre_are_exactly_those_within_orcas_reach_at_every_step():
    """Teknopark's walls and furniture, a walker stepped 0.07 m at a time across the building:
    the edges and discs handed to ORCA are those whose piece's centre lies within its 4 m
    neighbourhood plus the piece's reach, as if every piece were tested every period."""
    world = load_world(REPO_ROOT / "worlds/teknopark/world.yaml")
    crowd = Crowd([Walker("w", ((1.0, 7.0), (23.0, 7.0)))], compile_obstacles(world), 1.1, 0.65)
    path = np.column_stack((np.linspace(1.0, 23.0, 320), 7.0 + 3.0 * np.sin(np.linspace(0.0, 6.0, 320))))
    rebuilt = 0
    for point in path:
        crowd.positions[0] = point
        before = crowd._around[0]
        edges, discs, _ = crowd._near(0)
        rebuilt += crowd._around[0] is not before
        for found, (centres, reach, _) in zip((edges, discs), (crowd._lines, crowd._discs), strict=True):
            assert found == tuple(np.flatnonzero(np.hypot(*(centres - point).T) < 4.0 + reach).tolist())
    assert 10 < rebuilt < 60  # once per metre or so of a 30 m walk, not every step


def test_whether_a_walker_fits_beside_the_chair_is_what_testing_every_wall_would_say():
    """Teknopark, the chair at points across the building, points round it out to 2 m: the walls
    and furniture culled by their distance beyond the chair's centre never change the answer that
    testing every piece of the world gives (ORCA's margin at the point, no wall across the line
    from the chair's centre to it), and both answers come up."""
    world = load_world(REPO_ROOT / "worlds/teknopark/world.yaml")
    static = compile_obstacles(world)
    walker = Walker("w", ((1.0, 7.0), (23.0, 7.0)))
    crowd = Crowd([walker], static, 1.1, 0.65)
    every = np.flatnonzero(static.z[:, 0] < walker.height)
    rng = np.random.default_rng(5)
    answers = []
    for chair in np.column_stack((rng.uniform(0.5, 23.5, 40), rng.uniform(0.5, 14.0, 40))):
        crowd.plan(0.0, 0.1, Pose2D(*chair, 0.0), (0.0, 0.0), 0.0)
        for point in chair + rng.uniform(-2.0, 2.0, (25, 2)):
            line = chair + np.linspace(0.0, 1.0, max(2, math.ceil(math.dist(point, chair) / 0.05) + 1))[:, None] * (point - chair)
            expected = bool(footprint_distance(static, every, point).min() >= walker.radius + 0.05
                            and footprint_distance(static, every, line).min() >= 0.025)  # fmt: skip
            assert crowd._fits(walker, crowd._blocking[0], point, chair) == expected
            answers.append(expected)
    assert 0.2 < np.mean(answers) < 0.8


def test_reactive_walkers_coming_head_on_pass_each_other_without_touching():
    """Each walker's ORCA is handed the others near it: two head-on, a third across their way."""
    walkers = [Walker("a", ((11.0, 4.0), (19.0, 4.0))), Walker("b", ((19.0, 4.0), (11.0, 4.0))),
               Walker("c", ((15.0, 5.5), (15.0, 1.0)), speed=0.6)]  # fmt: skip
    _, frames = simulate(walkers, seconds=12.0)
    path = np.array([f.people for f in frames])  # (T, 3, 2)
    for i, j in ((0, 1), (0, 2), (1, 2)):
        assert np.hypot(*(path[:, i] - path[:, j]).T).min() > 0.5 + 0.02  # ORCA's safety margin kept
    assert path[-1, 0, 0] > 16.5 and path[-1, 1, 0] < 12.0  # both got through (ORCA slows near the end)


def walk_past(crowd: Crowd, chair: Pose2D, seconds: float, turn: float = 0.0) -> np.ndarray:
    """The crowd's walkers stepped by their own velocities round a chair held at ``chair``
    (standing, or turning on the spot at ``turn``): their positions (T, P, 2)."""
    path = []
    for k in range(round(seconds / 0.1)):
        crowd.positions += crowd.plan(k * 0.1, 0.1, chair, (0.0, 0.0), turn) * 0.1
        path.append(crowd.positions.copy())
    return np.array(path)


def test_a_walker_squeezes_past_a_standing_chair_in_a_corridor_the_disc_round_it_walls_off():
    """1.9 m corridor, the chair standing 0.2 m off its middle: beside the disc round its corners
    0.46 m are left, beside its footprint 0.78 m. Turning on the spot, it walls the way off."""
    corridor = compile_obstacles(closed_corridor(20, 1.9))
    chair = Pose2D(10.0, 1.15, 0.0)

    def walker():
        return Crowd([Walker("w", ((6.0, 0.95), (14.0, 0.95)))], corridor, 1.1, 0.65)

    path = walk_past(walker(), chair, 15.0)[:, 0]
    gaps = [chair_gap(p, 0.25, chair, 1.1, 0.65) for p in path]
    assert path[-1, 0] > 13.0  # got past
    assert min(gaps) > STANDING_BERTH  # and never nearer than the berth it leaves it
    assert walk_past(walker(), chair, 15.0, turn=0.3)[:, 0, 0].max() < chair.x - 0.64


def test_the_point_a_walker_heads_for_beside_a_standing_chair_is_never_beyond_a_wall():
    """Beside the chair, 0.75 m off the corridor's upper wall, the point beside its disc on that
    side lies beyond the wall, clear of it: the walker squeezes past on the open side instead."""
    corridor = compile_obstacles(closed_corridor(20, 1.9))
    chair = Pose2D(10.0, 1.15, 0.0)
    crowd = Crowd([Walker("w", ((9.96, 0.424), (14.0, 0.95)))], corridor, 1.1, 0.65)
    crowd.plan(0.0, 0.1, chair, (0.0, 0.0), 0.0)
    point, squeezing = crowd._keep_right(0, np.array([9.96, 0.424]), np.array([14.0, 0.95]), chair)
    assert 0.3 <= point[1] < chair.y and squeezing


def test_orca_sees_a_standing_chair_as_its_footprint_grown_by_the_berth():
    crowd = Crowd([Walker("w", ((6.0, 0.95), (14.0, 0.95)))], compile_obstacles(closed_corridor(20, 1.9)), 1.1, 0.65)
    chair = Pose2D(10.0, 1.15, math.radians(30))
    crowd.plan(0.0, 0.1, chair, (0.0, 0.0), 0.0)
    corners = np.array([chair.to_local(np.array([edge.p1]))[0] for edge in crowd._footprint_edges(chair)])
    half = np.array([1.1, 0.65]) / 2 + STANDING_BERTH
    assert np.abs(corners) == pytest.approx(np.tile(half, (4, 1)))
    assert sorted(map(tuple, np.sign(corners))) == [(-1, -1), (-1, 1), (1, -1), (1, 1)]


@pytest.mark.parametrize(("local", "out"), [
    ((1.0, 0.1), (1.0, 0.0)),     # before its front: out through the front
    ((0.2, -0.6), (0.0, -1.0)),   # beside its right: out to the right
    ((0.5, 0.05), (1.0, 0.0)),    # a centre inside, nearer the front (0.05) than a side (0.275)
    ((-0.1, 0.25), (0.0, 1.0)),   # inside, nearer the left side (0.075) than the rear (0.45)
])  # fmt: skip
def test_a_walker_touching_the_chair_steps_off_it_through_the_nearest_side(local, out):
    """The way off the footprint a walker that touches it slides or steps, for a chair turned
    120 degrees: a walker's centre inside it (a step from touching) leaves through the nearer side."""
    crowd = Crowd([Walker("w", ((6.0, 3.0), (14.0, 3.0)))], compile_obstacles(HALL), 1.1, 0.65)
    chair = Pose2D(10.0, 4.0, math.radians(120))
    point = chair.to_parent(np.array([local]))[0]
    expected = chair.to_parent(np.array([out]))[0] - (chair.x, chair.y)
    assert crowd._away_from_chair(point, chair) == pytest.approx(expected)


def test_in_a_hall_a_walker_keeps_the_disc_round_a_standing_chair():
    """With room to pass, a standing chair is the disc round its corners, as a moving one is."""
    hall = compile_obstacles(closed_corridor(20, 6.0))
    chair = Pose2D(10.0, 3.0, 0.0)
    path = walk_past(Crowd([Walker("w", ((6.0, 3.0), (14.0, 3.0)))], hall, 1.1, 0.65), chair, 12.0)[:, 0]
    assert path[-1, 0] > 13.0
    assert np.hypot(*(path - (chair.x, chair.y)).T).min() > math.hypot(1.1, 0.65) / 2 + 0.25


def test_a_walker_squeezed_between_a_wall_and_the_chair_steps_no_nearer_the_chairs_centre():
    """Inside the disc ORCA keeps round the chair (a wall left it no way round), ORCA alone sends
    the walker 0.13 m/s toward the chair's centre; it only slides along or steps away."""
    corridor = closed_corridor(20, 2.1)
    chair = Pose2D(12.55, 1.36, -2.74)  # turning across the corridor
    crowd = Crowd([Walker("w", ((12.1, 0.6), (14.8, 0.52)))], compile_obstacles(corridor), 1.1, 0.65)
    crowd.velocities[0] = (0.5, 0.0)
    velocity = crowd.plan(0.0, 0.1, chair, (0.0, 0.0), 0.3)[0]
    inward = -(np.array([12.1, 0.6]) - (chair.x, chair.y)) / np.hypot(12.1 - chair.x, 0.6 - chair.y)
    assert velocity @ inward < 1e-6 and velocity[0] > 0.1  # on along the wall, none toward the centre


def test_the_kinect_and_the_sonar_see_a_person():
    walker = Walker("w", ((4.5, 3.0), (4.6, 3.0)), speed=0.1, start_time=100, reacts=False)
    _, (first, *_) = simulate([walker], seconds=0.1)
    _, (empty, *_) = simulate([], seconds=0.1)
    assert first.sonar[0] == pytest.approx(4.5 - 0.25 - 2.0 - SPEC.sonar.mounts[0].x, abs=0.02)
    cam = SPEC.kinect.mount.camera_to_robot_matrix()
    robot = first.cloud @ cam[:3, :3].T + cam[:3, 3]
    on_person = np.hypot(robot[:, 0] + 2.0 - 4.5, robot[:, 1]) < 0.3
    high = robot[on_person, 2]
    assert on_person.sum() > 50 and high.max() > 1.0  # a body, up to head height
    assert len(first.cloud) != len(empty.cloud)


def test_a_walker_who_walks_into_a_standing_chair_is_the_persons_contact_then_walks_round_it():
    walker = Walker("w", ((7.0, 3.0), (2.0, 3.0)), speed=1.0, reacts=False)
    sim, frames = simulate([walker], chair=Pose2D(4.0, 3.0, 0.0), seconds=10.0)
    assert [c.by for c in sim.contacts] == ["person"] and sim.contacts[0].obstacle == "person 'w'"
    assert frames[-1].people[0][0] < 3.5  # then it looked, and walked round the chair
    assert frames[-1].true_pose.x == pytest.approx(4.0, abs=0.02)  # the chair was not shoved


def test_a_chair_that_drives_into_a_standing_person_makes_the_chairs_contact():
    walker = Walker("w", ((5.5, 3.0), (5.6, 3.0)), speed=0.1, start_time=100, reacts=False)
    sim, _ = simulate([walker], chair=Pose2D(3.0, 3.0, 0.0), seconds=6.0, command=(0.5, 0.0))
    assert sim.contacts and sim.contacts[0].by == "chair"


def test_a_crowd_run_is_the_same_twice_for_a_seed():
    walkers = [Walker(f"w{i}", ((12.0 + i, 1.0 + i), (3.0, 5.0 - i)), speed=1.0 + 0.1 * i)
               for i in range(4)]  # fmt: skip
    runs = [np.array([f.people for f in simulate(walkers, seconds=5.0, command=(0.3, 0.1))[1]])
            for _ in range(2)]  # fmt: skip
    assert np.array_equal(*runs)


def scenario(tmp_path, people: str):
    (tmp_path / "world.yaml").write_text((REPO_ROOT / "worlds" / "teknopark" / "world.yaml").read_text())
    text = textwrap.dedent(f"""\
        name: people
        world: world.yaml
        chart: {REPO_ROOT / "statecharts" / "ateks.yaml"}
        start: {{node: 3}}
        mission: [{{kind: follow_corridor, corridor: main, node: 4}}]
        people:
        """) + textwrap.indent(textwrap.dedent(people), "  ")  # fmt: skip
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(("person", "where", "message"), [
    ("- {route: [[2.0, 7.0], 99]}", "people.0.route.1", "no node '99'"),
    ("- {route: [[2.0, 7.0], [8.0, 6.0]]}", "people.0.route.1", "inside wall 'corridor-south'"),
    ("- {route: [[2.0, 7.0], [6.5, 1.2]]}", "people.0.route.1", "table 'desk-a' top"),
    ("- {route: [[2.0, 7.0]]}", "people.0.route", "at least 2"),
    ("- {route: [[2.0, 7.0], 4], speed: 3.0}", "people.0.speed", "less than or equal to 2.5"),
    ("- {route: [[2.0, 7.0], 4], pace: 1.0}", "people.0.pace", "unknown key"),
    ("- {route: [[2.0, 7.0], 4], radius: 0.09}", "people.0.radius", "greater than or equal to 0.1"),
    ("- {route: [[2.0, 7.0], 4], radius: 1.01}", "people.0.radius", "less than or equal to 1"),
    ("- {route: [[2.0, 7.0], 4], height: 0.29}", "people.0.height", "greater than or equal to 0.3"),
    ("- {route: [[2.0, 7.0], 4], height: 2.51}", "people.0.height", "less than or equal to 2.5"),
    ("- {name: a, route: [3, 4]}\n- {name: a, route: [4, 3]}", "people.1.name", "two people"),
])  # fmt: skip
def test_a_bad_person_is_a_located_error(tmp_path, person, where, message):
    path = scenario(tmp_path, person)
    with pytest.raises(InputError) as caught:
        load_scenario(path)
    found = [str(d) for d in caught.value.diagnostics if d.path == where]
    assert found and message in found[0], [str(d) for d in caught.value.diagnostics]
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if "route" in text)
    assert found[0].startswith(f"{path}:")
    assert int(found[0].split(":")[1]) >= line


def test_a_person_and_a_walker_are_values_nobody_changes_after_loading():
    """The scenario's people and the simulator's walkers are frozen: a run cannot change the
    scenario it was loaded from, nor one walker another's route."""
    import dataclasses

    import pydantic

    from ateks.sim.walkers import PersonSpec

    person = PersonSpec(route=[[2.0, 7.0], [3.0, 7.0]], height=2.5)
    with pytest.raises(pydantic.ValidationError):
        person.speed = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        Walker("w", ((0.0, 0.0), (1.0, 0.0))).speed = 2.0


def test_people_keys_resolve_node_names_and_take_their_defaults(tmp_path):
    loaded = load_scenario(scenario(tmp_path, "- {route: [3, [8.0, 7.4], 4]}\n- {name: x, route: [4, 3], reacts: false}"))
    first, second = loaded.people
    assert first == Walker("person-1", ((4.0, 7.1), (8.0, 7.4), (12.0, 7.1)))
    assert (second.name, second.reacts, second.speed, second.radius, second.height) == ("x", False, 1.2, 0.25, 1.75)


def test_the_social_figures_count_time_near_people_only_while_the_chair_moves():
    time = np.arange(0, 5.0, 0.5)
    pose = np.column_stack((time * 0.2, np.zeros_like(time), np.zeros_like(time)))
    people = np.zeros((len(time), 1, 2))
    people[:, 0, 0] = 0.55 + 0.25 + np.array([2.0, 1.5, 1.0, 0.8, 0.3, 0.1, 0.1, 0.5, 1.0, 3.0]) + pose[:, 0]
    measured = np.column_stack((np.where(time < 3.0, 0.2, 0.0), np.zeros_like(time)))
    result = RunResult(True, "", time, pose, pose, measured, measured, [], [], [], [
        Contact(1.0, 0, 0, "person 'p'"), Contact(1.5, 0, 0, "wall 'w'")], people=people,
        person_contacts=[Contact(2.0, 0, 0, "person 'p'", "person")])  # fmt: skip
    figures = people_metrics(result, ["p"], [0.25], (1.1, 0.65))
    assert figures["min_distance"] == pytest.approx(0.1)
    assert figures["intimate_s"] == pytest.approx(1.0)  # 0.3 and 0.1 while moving; not at 3.0 s
    assert figures["personal_s"] == pytest.approx(2.0)  # 1.0, 0.8, 0.3, 0.1 while moving
    assert (figures["chair_contacts"], figures["person_contacts"]) == (1, 1)
    assert figures["nearest"][0]["time"] == 2.5
    gaps = person_gaps(pose, people, np.array([0.25]), (1.1, 0.65))
    assert gaps[0, 0] == pytest.approx(2.0)


def test_a_world_with_nobody_in_it_says_so_in_the_figures():
    time = np.arange(3) * 0.1
    pose = np.zeros((3, 3))
    result = RunResult(True, "", time, pose, pose, pose[:, :2], pose[:, :2], [], [], [], [])
    figures = people_metrics(result, [], [], (1.1, 0.65))
    assert figures == {"count": 0, "min_distance": None, "intimate_s": 0.0, "personal_s": 0.0,
                       "chair_contacts": 0, "person_contacts": 0, "nearest": []}  # fmt: skip


def test_a_looping_route_whose_points_all_lie_within_reach_makes_its_walker_stand():
    walker = Walker("w", ((12.0, 4.0), (12.05, 4.0)), speed=1.0, loop=True, reacts=False)
    _, frames = simulate([walker], seconds=1.0)
    assert frames[-1].people[0] == pytest.approx((12.0, 4.0))


def test_a_looping_walker_goes_back_to_its_first_point_and_out_again():
    walker = Walker("w", ((12.0, 4.0), (14.0, 4.0)), speed=1.0, loop=True, reacts=False)
    _, frames = simulate([walker], seconds=6.0)
    xs = np.array([f.people[0][0] for f in frames])
    back = int(np.argmin(xs[20:])) + 20  # after its first arrival at 14, the turn at 12
    assert xs[back] == pytest.approx(12.15, abs=0.1) and xs[-1] > xs[back] + 1.0


def test_a_looping_walker_walks_every_point_of_its_route_back_to_the_first():
    """Out 12 -> 14 (east), then 1.5 m north; back the same way to its first point, and out again."""
    walker = Walker("w", ((12.0, 4.0), (14.0, 4.0), (14.0, 5.5)), speed=1.0, loop=True, reacts=False)
    _, frames = simulate([walker], seconds=10.0)
    path = np.array([f.people[0] for f in frames])
    top = int(np.argmax(path[:50, 1]))  # the first time up north
    assert path[top, 1] == pytest.approx(5.35, abs=0.1)
    back = top + int(np.argmin(path[top:, 0]))
    assert path[back] == pytest.approx((12.15, 4.0), abs=0.1) and path[-1, 0] > path[back, 0] + 1.0


def test_two_walkers_who_do_not_react_stop_before_walking_into_each_other():
    walkers = [Walker("a", ((12.0, 4.0), (18.0, 4.0)), speed=1.0, reacts=False),
               Walker("b", ((16.0, 4.0), (11.0, 4.0)), speed=1.0, reacts=False)]  # fmt: skip
    _, frames = simulate(walkers, seconds=4.0)
    gaps = [np.hypot(*(f.people[0] - f.people[1])) for f in frames]
    assert min(gaps) >= 0.5 - 1e-9 and gaps[-1] < 0.7  # they met and stood, a body's width apart


def test_a_walker_the_standing_chair_holds_up_in_a_corridor_turns_back_then_walks_its_route_again():
    """A 1.4 m corridor leaves no way past a chair standing in it. The walker waits before it
    for PATIENCE seconds (ORCA alone would wait for good), turns back to the point it set out
    from, and from there takes its route on again, toward the chair."""
    corridor = closed_corridor(14, 1.4)
    sim = Simulation(corridor, SPEC, seed=0, people=[Walker("w", ((9.0, 0.7), (1.0, 0.7)), speed=1.0)])
    frames = [sim.reset(Pose2D(4.0, 0.7, 0.0))]
    frames += [sim.step(0.0, 0.0) for _ in range(round(22.0 * SPEC.control_rate_hz))]
    x = np.array([f.people[0][0] for f in frames])
    time = np.array([f.time for f in frames])
    assert sim.contacts == [] and x.min() > 4.55 + 0.25  # never past (nor into) the chair's front
    turned = int(np.argmin(x))
    slow = np.flatnonzero(np.diff(x) / np.diff(time) > -HELD_UP_PACE)[0]  # slower than 0.2 m/s
    assert time[turned] - time[slow] >= PATIENCE - 0.2  # it waited
    back = turned + int(np.argmax(x[turned:]))
    assert x[back] > 8.8 and x[turned + 1] > x[turned]  # then went back to its start
    assert x[-1] < x[back] - 2.0  # and set off along its route again


def test_a_held_up_walker_goes_back_out_of_the_chairs_way_not_to_a_point_a_step_behind_it():
    """Its route turns a corner 0.3 m before the chair blocks it (someone stepping out of a door
    into a corridor): held up, it goes back past that point to one at least BACK_OFF away (here
    its first point), not to the corner a step behind, where it would stand in the chair's way."""
    corridor = closed_corridor(14, 1.4)
    route = ((9.0, 0.7), (6.3, 0.7), (6.0, 0.7), (1.0, 0.7))
    sim = Simulation(corridor, SPEC, seed=0, people=[Walker("w", route, speed=1.0)])
    frames = [sim.reset(Pose2D(4.0, 0.7, 0.0))]
    frames += [sim.step(0.0, 0.0) for _ in range(round(14.0 * SPEC.control_rate_hz))]
    x = np.array([f.people[0][0] for f in frames])
    turned = int(np.argmin(x))
    assert x[turned] < 6.0 - 0.3  # it was held up past the corner
    assert x[turned:].max() >= x[turned] + BACK_OFF - REACHED  # and went back at least BACK_OFF


def test_a_walker_held_up_where_there_is_room_steps_against_the_wall_until_the_chair_has_passed():
    """A 3 m corridor, the chair creeping along its middle at 0.1 m/s toward someone coming the
    other way (a moving chair's disc leaves no way past it): held up, the walker steps to its
    right against the wall, far enough from the chair's line for the chair to drive by, waits
    there until the chair has passed, then walks on to the end of its route."""
    corridor = closed_corridor(20, 3.0)
    sim = Simulation(corridor, SPEC, seed=0, people=[Walker("w", ((12.0, 1.5), (1.0, 1.5)), speed=1.0)])
    frames = [sim.reset(Pose2D(4.0, 1.5, 0.0))]
    aside = []
    for _ in range(400):
        frames.append(sim.step(0.1, 0.0))
        aside.append(sim.crowd._aside[0] is not None)
    where = np.array([f.people[0] for f in frames[1:]])
    chair_x = np.array([f.true_pose.x for f in frames[1:]])
    standing = np.flatnonzero(aside)
    assert sim.contacts == [] and len(standing) > 30
    last = standing[-1]
    assert where[last, 1] - 1.5 - 0.25 > 0.325 + 0.3  # on its right, clear of the chair's line
    assert abs(where[last, 0] - chair_x[last]) < 0.05  # it stood until the chair's centre came level
    assert where[-1, 0] < 2.0  # then walked on


def test_the_step_aside_goes_as_far_as_testing_every_wall_of_the_world_says():
    """Teknopark, walkers at points across the building heading east or north, the chair 2 m
    ahead of them: the point stepped to is the last probe, 5 cm apart out to ASIDE_REACH, that
    keeps ORCA's margin to every wall and piece of furniture (culling the far ones changes
    nothing), or none where the first probe already fails or that leaves the chair too little
    room; in the open it is the full ASIDE_REACH away."""
    from ateks.sim.stepping_aside import ASIDE_REACH, PASSING_ROOM, aside_point

    static = compile_obstacles(load_world(REPO_ROOT / "worlds/teknopark/world.yaml"))
    every = np.arange(len(static))
    rng = np.random.default_rng(11)
    reached = 0
    for position in np.column_stack((rng.uniform(0.5, 23.5, 150), rng.uniform(0.5, 14.0, 150))):
        for heading in (np.array([1.0, 0.0]), np.array([0.0, 1.0])):
            chair = Pose2D(*(position + 2.0 * heading), math.atan2(heading[1], heading[0]))
            found = aside_point(static, every, position, 0.25, heading, chair, 0.65)
            side = np.array([heading[1], -heading[0]])  # the chair is straight ahead: the right
            probes = position + np.arange(0.0, ASIDE_REACH + 1e-9, 0.05)[:, None] * side
            clear = footprint_distance(static, every, probes).min(axis=1) >= 0.25 + 0.05
            kept = probes[: int(np.argmin(clear))] if not clear.all() else probes
            if not len(kept) or abs(float((kept[-1] - position) @ side)) - 0.25 < 0.325 + PASSING_ROOM:
                assert found is None
                continue
            assert found is not None and np.allclose(found, kept[-1])
            reached += bool(clear.all())
    assert reached > 5  # some steps aside reach ASIDE_REACH in the open


def test_a_walker_stands_aside_no_longer_than_aside_for_when_the_chair_never_comes():
    """The chair creeps up until the walker has stepped aside, then stands for good: the walker
    waits ASIDE_FOR seconds, then walks on (past the standing chair)."""
    corridor = closed_corridor(20, 3.0)
    sim = Simulation(corridor, SPEC, seed=0, people=[Walker("w", ((12.0, 1.5), (1.0, 1.5)), speed=1.0)])
    sim.reset(Pose2D(4.0, 1.5, 0.0))
    aside = []
    for _ in range(500):
        sim.step(0.0 if any(aside) else 0.1, 0.0)
        aside.append(sim.crowd._aside[0] is not None)
    standing = np.flatnonzero(aside)
    assert ASIDE_FOR - 0.15 <= (standing[-1] - standing[0] + 1) / SPEC.control_rate_hz <= ASIDE_FOR + 0.15
    assert sim.contacts == [] and sim.crowd.positions[0][0] < 2.0  # then it went its way


def test_no_room_beside_the_way_means_no_step_aside_and_the_side_away_from_the_chair():
    """The point to step aside to: none in a 2.4 m corridor (the chair would pass less than
    PASSING_ROOM from the walker), nor where the chair is not driving along the walker's way (it
    heads across it, 40 degrees off); in a 3 m one, against the wall on the walker's right, or on
    its left when the chair is to its right."""
    from ateks.sim.stepping_aside import aside_point

    def point(width, chair_y, walker_y=None, theta=0.0):
        static = compile_obstacles(closed_corridor(20, width))
        walker_y = width / 2 if walker_y is None else walker_y
        found = aside_point(static, np.arange(len(static)), np.array([8.0, walker_y]), 0.25,
                            np.array([-1.0, 0.0]), Pose2D(6.0, chair_y, theta), 0.65)  # fmt: skip
        wall = None if found is None else float(footprint_distance(static, np.arange(len(static)), found).min())
        return found, wall

    assert point(2.4, 1.2) == (None, None)
    assert point(3.0, 1.5, theta=math.radians(40)) == (None, None)
    static = compile_obstacles(closed_corridor(20, 6.0))
    diagonal = np.array([0.6, 0.8])  # a chair driving 20 degrees off a diagonal way, then 40 and 35
    for off, expected in ((20, True), (40, False), (-35, False)):
        theta = math.atan2(0.8, 0.6) + math.radians(off)
        found = aside_point(static, np.arange(len(static)), np.array([8.0, 2.0]), 0.25, diagonal,
                            Pose2D(8.0 + 1.2, 2.0 + 1.6, theta), 0.65)  # fmt: skip
        assert (found is not None) == expected
    assert point(3.0, 1.5, theta=math.radians(180 - 25))[0] is not None
    (right, wall) = point(3.0, 1.5)
    assert right[0] == 8.0 and right[1] > 1.5 and 0.3 <= wall <= 0.35 + 1e-9  # against the wall, to a probe
    (left, wall) = point(3.0, 1.9, walker_y=1.2)
    assert left[0] == 8.0 and left[1] < 1.2 and 0.3 <= wall <= 0.35 + 1e-9


def test_a_walker_slowed_by_the_end_wall_of_its_route_is_not_held_up_by_the_chair_behind_it():
    """ORCA slows a walker to a crawl before the wall its route ends at (navground's 10 s horizon
    for walls); the chair standing just behind it is not in its way, so it walks on toward its
    last point instead of turning back, at the chair."""
    corridor = closed_corridor(14, 1.8)
    sim = Simulation(corridor, SPEC, seed=0, people=[Walker("w", ((11.8, 0.9), (13.5, 0.9)), speed=1.0)])
    frames = [sim.reset(Pose2D(10.8, 0.9, 0.0))]
    frames += [sim.step(0.0, 0.0) for _ in range(round(20.0 * SPEC.control_rate_hz))]
    x = np.array([f.people[0][0] for f in frames])
    assert x[-1] > 13.3 and np.all(np.diff(x) > -1e-6)  # on toward the end, never back


def test_held_up_means_slower_than_a_fifth_of_its_pace_for_patience_seconds():
    """The chair 1 m ahead in the way of a walker whose pace is 2 m/s: walking at 0.3 of its
    pace it is not held up, at 0.15 it turns back after PATIENCE seconds (and not before)."""
    corridor = compile_obstacles(closed_corridor(20, 1.9))
    chair = Pose2D(10.0, 0.95, 0.0)
    for pace, held in ((0.3, False), (0.15, True)):
        crowd = Crowd([Walker("w", ((6.0, 0.95), (14.0, 0.95)), speed=2.0)], corridor, 1.1, 0.65)
        crowd.positions[0] = (8.2, 0.95)
        crowd.velocities[0] = (pace * 2.0, 0.0)
        target = np.array([14.0, 0.95])
        turned = [crowd._turn_back_if_held_up(0, crowd.walkers[0], t, target, chair)
                  for t in (0.0, PATIENCE - 0.1, PATIENCE + 0.1)]  # fmt: skip
        assert turned == [False, False, held], pace


def test_a_walker_held_up_again_on_its_way_back_turns_round_again():
    """Held up by the chair in a 1.4 m corridor, the walker turns back east; the chair then stands
    in its way there too: after PATIENCE seconds it turns round again and walks its route west,
    rather than stand before the chair for good."""
    corridor = closed_corridor(14, 1.4)
    crowd = Crowd([Walker("w", ((9.0, 0.7), (1.0, 0.7)), speed=1.0)], compile_obstacles(corridor), 1.1, 0.65)
    chair, x = Pose2D(4.0, 0.7, 0.0), []
    for k in range(300):
        if k == 110:  # on its way back east: the chair ahead of it again
            chair = Pose2D(float(crowd.positions[0, 0]) + 1.2, 0.7, 0.0)
        crowd.positions += crowd.plan(0.1 * k, 0.1, chair, (0.0, 0.0), 0.0) * 0.1
        x.append(float(crowd.positions[0, 0]))
    assert max(x[100:110]) > 6.5 and x[110] > x[100]  # it had turned back east
    assert x[-1] < 2.5  # and, held up again, turned round and walked its route west


@pytest.mark.parametrize(("chair_leaves", "heading"), [(None, 0.0), (12.0, 0.0), (None, math.pi / 2)])
def test_a_walker_that_went_back_for_the_chair_waits_there_until_it_has_gone(chair_leaves, heading):
    """Held up in a 1.4 m corridor by a chair standing 3 m from its first point, the walker goes
    back there and waits (walking on at once, it met the chair again seconds later): for good
    ASIDE_FOR seconds while the chair stands, and only until the chair drives off when it does.
    A chair across its way (as in a hall the chair crosses) it does not wait for."""
    corridor = closed_corridor(14, 1.4)
    crowd = Crowd([Walker("w", ((7.0, 0.7), (1.0, 0.7)), speed=1.0)], compile_obstacles(corridor), 1.1, 0.65)
    chair, x = Pose2D(4.0, 0.7, heading), []
    for k in range(400):
        if chair_leaves is not None and 0.1 * k >= chair_leaves:
            chair = Pose2D(-4.0, 0.7, 0.0)  # gone off down the corridor
        crowd.positions += crowd.plan(0.1 * k, 0.1, chair, (0.0, 0.0), 0.0) * 0.1
        x.append(float(crowd.positions[0, 0]))
    x = np.array(x)
    turned = int(np.argmin(x[:100]))  # the first 10 s
    assert x[turned] < 5.6  # held up before the chair
    back = turned + int(np.argmax(x[turned:] > 6.8))  # and back at its first point
    set_off = back + int(np.argmax(x[back:] < 6.7))
    waited = 0.1 * (set_off - back)
    if heading:
        assert waited < 2.0  # turning round only
    elif chair_leaves is None:
        assert ASIDE_FOR - 0.5 <= waited <= ASIDE_FOR + 1.5
    else:
        assert 0.1 * set_off == pytest.approx(chair_leaves, abs=1.0) and waited < ASIDE_FOR - 3

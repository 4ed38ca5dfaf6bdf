import dataclasses
import math

import numpy as np
import pytest

from ateks.behavior import BehaviorContext, Command
from ateks.behaviors.collision_avoidance import CollisionAvoidance, CollisionParams
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionCursor, MissionPlan
from ateks.perception import PerceptionParams, swept_clearances
from ateks.perception.movers import Mover
from ateks.sim.world import WorldFile
from tests.behaviors import harness
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly, ticks_in

OPEN = {"walls": [{"points": [[-2, -3], [14, -3], [14, 3], [-2, 3], [-2, -3]]}],
        "nodes": {"far": [12.0, 0.0]}}  # fmt: skip


class BoxAhead:
    """Recorder that drops a box 0.6 m ahead of the chair's front once it rolls at 0.5 m/s."""

    def __init__(self):
        self.simulation = None
        self.spawned_at = None

    def record(self, tick):
        if self.spawned_at is None and tick.measured_v >= 0.48:
            pose = tick.true_pose
            front = pose.x + 0.55
            box = {"name": "box", "boxes": [{"name": "dropped", "center": [front + 0.6 + 0.25, pose.y],
                                             "size": [0.5, 0.8], "z": [0, 0.9]}]}  # fmt: skip
            self.simulation.add_obstacles(WorldFile.model_validate(box))
            self.spawned_at = (tick.time, tick.measured_v)

    def close(self, result):
        pass


def test_box_appearing_ahead_of_a_chair_at_speed_causes_no_contact(monkeypatch):
    spawner = BoxAhead()

    class Tracked(harness.Simulation):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            spawner.simulation = self

    monkeypatch.setattr(harness, "Simulation", Tracked)
    result, sim = fly(OPEN, [{"kind": "move_in_room", "node": "far"}], Pose2D(0.0, 0.0, 0.0),
                      "move_in_room", safety=True, time_limit=40, on_tick=spawner)  # fmt: skip
    assert spawner.spawned_at is not None and spawner.spawned_at[1] >= 0.48
    assert not sim.contacts
    avoiding = ticks_in(result, "avoiding")
    first = np.argmax(avoiding)
    # move_in_room legs watch 0.12 m plus the stopping distance: it takes over within 0.5 s
    assert avoiding.any() and result.time[first] - spawner.spawned_at[0] <= 0.5
    assert set(np.array(result.drivers, dtype=object)[avoiding]) == {"avoiding"}  # it preempts
    assert result.success, result.reason  # and hands control back: the mission still ends
    assert_within_limits(result)


def wall(x0, y0, x1, y1, step=0.02):
    """Robot-frame points along a segment, as the near field would hold them."""
    count = int(math.hypot(x1 - x0, y1 - y0) / step) + 1
    return np.column_stack((np.linspace(x0, x1, count), np.linspace(y0, y1, count)))


#: A chair standing at the origin, seeing nothing: what an escape is judged from by hand.
STANDING = harness.observation_at(Pose2D())
#: Points all round the chair, 5 cm outside the footprint's corners: no motion gains clearance.
RING_ANGLES = np.linspace(-math.pi, math.pi, 400, endpoint=False)
RING = (math.hypot(0.55, 0.325) + 0.05) * np.column_stack((np.cos(RING_ANGLES), np.sin(RING_ANGLES)))


def avoider(kind: str) -> CollisionAvoidance:
    leg = Leg(kind=kind, door="d") if kind == "doorway_passing" else Leg(kind=kind, node="n")
    cursor = MissionCursor(MissionPlan(legs=[leg]))
    cursor.advance()
    behavior = CollisionAvoidance(CollisionParams(mode="avoid"))
    behavior.start(BehaviorContext(state="avoiding", start_time=0.0, mission=cursor))
    return behavior


def test_in_a_dead_end_pocket_the_escape_backs_out_straight():
    # Walls 0.12 m beside the chair and 0.1 m ahead of its front (0.55 m): creeping forward or any
    # turn would come closer than the leg's 0.12 m; only reversing keeps it.
    pocket = np.concatenate((wall(-1, 0.445, 0.65, 0.445), wall(-1, -0.445, 0.65, -0.445),
                             wall(0.65, -0.445, 0.65, 0.445)))  # fmt: skip
    for kind in ("move_in_room", "doorway_passing"):  # a door frame's escape may reverse too
        behavior = avoider(kind)
        v, w = behavior._escape(pocket, PerceptionParams(), STANDING, 0.12)
        assert (v, w) == (-behavior.params.creep_speed, 0.0), kind


def test_with_room_to_the_left_the_escape_keeps_moving_forward_where_it_is_safe():
    # A wall across the way 0.4 m ahead of the front, open on the left: creeping straight on is
    # safe for the next second and ranks first (forward first); the choice is always a safe one.
    ahead = wall(0.95, -1.5, 0.95, 0.2)
    behavior = avoider("move_in_room")
    v, w = behavior._escape(ahead, PerceptionParams(), STANDING, 0.12)
    assert v > 0
    swept = swept_clearances(ahead, np.array([(v, w)]), behavior.params.horizon, PerceptionParams())
    assert swept[0] >= 0.12


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_too_near_something_before_a_front_corner_the_escape_backs_off_turning_toward_it(side):
    """0.08 m from a post just ahead of the front-left corner (the leg wants 0.25 m), nothing
    keeps the minimum, so it takes the motion that ends furthest off without coming closer:
    backing off while turning toward that side swings the corner back and away (0.25 m after
    1 s, against 0.18 m backing straight); mirrored, toward the right."""
    post = np.array([[0.63, 0.32 * side]])
    behavior = avoider("move_in_room")
    v, w = behavior._escape(post, PerceptionParams(), STANDING, 0.25)
    assert (v, w) == (-behavior.params.creep_speed, side * behavior.params.turn_rate)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_between_something_ahead_and_something_behind_the_escape_turns_on_the_spot(side):
    """A post 0.12 m before the front, left of its middle, and one behind the rear right corner:
    every move along the way comes closer, only turning left on the spot gains (0.09 -> 0.14 m
    in 1 s); mirrored, turning right."""
    posts = np.array([[0.67, 0.16 * side], [-0.63, -0.36 * side]])
    behavior = avoider("move_in_room")
    v, w = behavior._escape(posts, PerceptionParams(), STANDING, 0.25)
    assert (v, w) == (0.0, side * behavior.params.turn_rate)


def test_in_a_doorway_leg_the_escape_only_moves_along_the_axis():
    """In a door frame a turn would sweep the corners into jambs no sensor sees from so close: over
    random clutter around the chair, a doorway leg's escape never turns, nor a room leg's whose
    chair still stands in teknopark's door A (its rear 0.25 m past the door's line), while a room
    leg's does in the room."""
    rng = np.random.default_rng(0)
    turned = {"doorway_passing": 0, "move_in_room": 0, "in_frame": 0, "in_room": 0}
    room_leg = Leg(kind="move_in_room", node="n")
    poses = {"in_frame": Pose2D(4.0, 6.3, math.pi / 2), "in_room": Pose2D(4.0, 3.0, math.pi / 2)}
    for _ in range(40):
        segments = []
        for _ in range(3):
            x, y = rng.uniform(-1.2, 1.2, 2)
            angle = rng.uniform(0, math.pi)
            dx, dy = 0.3 * math.cos(angle), 0.3 * math.sin(angle)
            segments.append(wall(x - dx, y - dy, x + dx, y + dy))
        clutter = np.concatenate(segments)
        for kind in turned:
            pose = poses.get(kind, Pose2D())
            behavior = avoider(kind) if kind not in poses else harness.started(
                CollisionAvoidance(CollisionParams(mode="avoid")), room_leg)  # fmt: skip
            _, w = behavior._escape(clutter, PerceptionParams(), harness.observation_at(pose), 0.03)
            turned[kind] += w != 0.0
    assert turned["doorway_passing"] == turned["in_frame"] == 0
    assert turned["move_in_room"] > 0 and turned["in_room"] > 0  # the same clutter makes a room leg turn


def test_a_legs_min_distance_overrides_the_kind_default_for_the_safety_check():
    beside = {"walls": [{"points": [[-2, 0.75], [14, 0.75]]},
                        {"points": [[-2, -3], [14, -3], [14, 3], [-2, 3], [-2, -3]]}],
              "nodes": {"far": [6.0, 0.0]}}  # fmt: skip
    leg = {"kind": "move_in_room", "node": "far"}
    default, _ = fly(beside, [leg], Pose2D(0.0, 0.0, 0.0), "move_in_room", safety=True,
                     time_limit=6)  # fmt: skip
    assert not ticks_in(default, "avoiding").any()  # 0.43 m beside the wall: 0.12 m is kept
    wider, _ = fly(beside, [{**leg, "min_distance": 0.6}], Pose2D(0.0, 0.0, 0.0), "move_in_room",
                   safety=True, time_limit=6)  # fmt: skip
    assert ticks_in(wider, "avoiding").any()


def observe(behavior, remembered=None, time=0.0):
    """One tick for ``behavior`` at the origin with nothing in view but ``remembered`` points."""
    return behavior.step(harness.observation_at(Pose2D(), time=time, remembered=remembered))


def moded(mode: str) -> CollisionAvoidance:
    behavior = avoider("move_in_room")  # the leg keeps 0.12 m
    behavior.params = CollisionParams(mode=mode)
    return behavior


def test_avoid_holds_still_in_the_open_and_hands_back_after_clear_ticks_clear_ticks():
    behavior = moded("avoid")
    commands = [observe(behavior, time=0.1 * k) for k in range(3)]
    assert [(c.v, c.w) for c in commands] == [(0.0, 0.0)] * 3
    assert [c.outcome for c in commands] == [None, None, "path_clear"]


def test_avoid_hands_back_only_with_the_side_margin_kept_all_round():
    """A wall beside the chair 1 cm beyond the leg's 0.12 m is not clear (side_margin 2 cm);
    3 cm beyond it is."""
    for gap, handed_back in ((0.13, False), (0.15, True)):
        behavior = moded("avoid")
        beside = wall(-0.5, 0.325 + gap, 0.5, 0.325 + gap)
        outcomes = [observe(behavior, beside, time=0.1 * k).outcome for k in range(5)]
        assert ("path_clear" in outcomes) is handed_back, (gap, outcomes)


def test_watch_counts_a_remembered_obstacle_beside_the_chair():
    """Nothing in view, but the memory holds a post 5 cm from the chair's side: imminent."""
    command = observe(moded("watch"), np.array([[0.0, -0.325 - 0.05]]))
    assert command is not None and command.outcome == "collision_imminent"
    assert observe(moded("watch"), np.array([[0.0, -0.325 - 0.5]])) is None


def test_avoid_backs_off_until_the_kinect_can_look_again_at_what_only_its_memory_holds_ahead():
    """Remembered cells 0.3 m ahead of the front on the axis (the leg keeps 0.12 m, so in the
    open the chair would hand back): where they reach the sonar ring's height, the Kinect sees
    nothing there and the front sonar hears nothing, they may be where someone stood and left,
    so avoid backs straight off and never hands back; a front sonar hearing them there, cells
    that do not reach the ring (a table top), the Kinect seeing them now, or a wall 0.15 m behind
    the rear (backing off would come within half the minimum of it) leave the usual hand-back
    after three clear ticks."""
    ahead = np.array([[0.85, y] for y in (-0.05, 0.0, 0.05)])
    behind = wall(-0.55 - 0.15, -0.5, -0.55 - 0.15, 0.5)
    seen = np.column_stack((np.full(200, 0.85), np.linspace(-0.06, 0.06, 200), np.full(200, 0.5)))

    def avoid(sonar=None, audible=True, cloud=None, also=None):
        behavior = moded("avoid")
        held = ahead if also is None else np.concatenate((ahead, also))
        return [behavior.step(harness.observation_at(Pose2D(), time=0.1 * k, remembered=held, sonar=sonar,
                                                     audible=audible, cloud=cloud)) for k in range(5)]  # fmt: skip

    blind = avoid()
    assert [(c.v, c.w) for c in blind] == [(-0.1, 0.0)] * 5
    assert not any(c.outcome for c in blind)
    for commands in (avoid(sonar={"front": 0.3}), avoid(audible=False), avoid(cloud=seen.astype(np.float32)),
                     avoid(also=behind)):
        assert all(c.v >= 0.0 for c in commands)
        assert commands[2].outcome == "path_clear"


def test_too_close_all_round_the_escape_stands_rather_than_turn_in_place_for_nothing():
    """A ring of points 5 cm outside the footprint's corners: nothing is safe, and spinning keeps
    the gap but gains nothing, so the chair stands (it only takes a motion that ends further away)."""
    assert avoider("move_in_room")._escape(RING, PerceptionParams(), STANDING, 0.12) == (0.0, 0.0)


def test_escape_mode_backs_out_straight_and_creeps_forward_where_reversing_comes_too_close():
    """Open behind: reverse at creep speed. A wall 0.15 m behind the rear: a second of
    reversing at 0.1 m/s leaves 0.05 m, under half the leg's 0.12 m, so with nobody about it
    creeps forward out of the pinch, and keeps to that once reversing would be safe again (it
    rocked back and forth in the pinch). With 0.3 m behind it reverses."""
    open_behind = observe(moded("escape"))
    assert (open_behind.v, open_behind.w, open_behind.outcome) == (-0.1, 0.0, None)
    escaping = moded("escape")
    pinched = observe(escaping, wall(-0.55 - 0.15, -0.5, -0.55 - 0.15, 0.5))
    assert (pinched.v, pinched.w, pinched.outcome) == (0.1, 0.0, None)
    roomier = wall(-0.55 - 0.3, -0.5, -0.55 - 0.3, 0.5)
    out = observe(escaping, roomier, time=0.1)
    assert (out.v, out.outcome) == (0.1, None)
    assert observe(moded("escape"), roomier).v == -0.1


def test_boxed_in_the_escape_stands_and_gives_up_after_give_up_after():
    """Something 5 cm outside the footprint's corners all round: no motion gains clearance, so
    the escape stands, and fails once that has lasted ``give_up_after`` (2 s)."""
    for last, outcome in ((1.9, None), (2.0, "escape_failed")):
        escaping = moded("escape")
        blocked = [observe(escaping, RING, time=t) for t in (0.0, last)]
        assert [(c.v, c.w, c.outcome) for c in blocked] == [(0.0, 0.0, None), (0.0, 0.0, outcome)]


def test_watch_sweeps_a_turn_on_the_spot_against_what_only_the_sonar_hears():
    """An echo 0.17 m off the left side (the leg keeps 0.12 m): standing, or turning away from
    it, is safe; turning toward it at 0.4 rad/s swings the front-left corner to 0.11 m of it
    before the turn could stop (0.2 s reaction, then 0.4 / 1.6 s braking): imminent."""
    def watch(turn_rate, speed=0.0, sonar="left"):
        observation = harness.observation_at(Pose2D(), sonar={sonar: 0.17}, measured_w=turn_rate,
                                             measured_v=speed)  # fmt: skip
        return moded("watch").step(observation)

    assert watch(0.0) is None
    assert watch(-0.4) is None
    command = watch(0.4)
    assert command is not None and command.outcome == "collision_imminent"
    assert (command.v, command.w) == (0.0, 0.0)
    # An arc at speed is judged as before, by what the Kinect and the memories hold ahead: an
    # echo on a cone's axis says how near, not where, and sweeping arcs against it stalls the
    # chair in clutter.
    assert watch(0.4, speed=0.3, sonar="front_left") is None


def test_a_turn_on_the_spot_keeps_the_berth_from_what_no_plan_wall_explains():
    """A turn leg keeps 0.04 m. Something remembered 0.15 m off the rear-right side is swept to
    0.06 m by a left turn at 0.4 rad/s before it could stop: off every plan wall (it may be
    someone standing by) that is under the 0.1 m ``turn_berth``, imminent; the same spot on a
    plan wall, or a cell that does not reach the sonar ring (a table top: nobody's legs), keeps
    the leg's 0.04 m, and a right turn swings the corner away."""
    def watch(pose, turn_rate, audible=True):
        behavior = avoider("turn")
        behavior.params = CollisionParams(mode="watch")
        behavior.context = dataclasses.replace(behavior.context, plan=harness.TEKNOPARK_PLAN)
        observation = harness.observation_at(pose, measured_w=turn_rate, audible=audible,
                                             remembered=np.array([[-0.45, -0.325 - 0.15]]))  # fmt: skip
        return behavior.step(observation)

    in_room = Pose2D(4.0, 3.0, 0.0)  # room A of teknopark: no wall within 2 m
    command = watch(in_room, 0.4)
    assert command is not None and command.outcome == "collision_imminent"
    assert watch(in_room, -0.4) is None
    assert watch(in_room, 0.4, audible=False) is None
    # Facing north 0.475 m west of wall-ab's west face (x 7.95): the point lies on that wall.
    by_wall = Pose2D(7.95 - 0.475, 3.0, math.pi / 2)
    assert watch(by_wall, 0.4) is None


def test_without_a_building_plan_a_turn_on_the_spot_is_judged_by_what_is_sensed():
    """No plan (a world without one): a table-top cell 0.15 m off the rear-right side, swept to
    0.06 m by a left turn at 0.4 rad/s, keeps the turn leg's 4 cm; it is no plan wall, and a
    right turn swings the corner away."""
    behavior = avoider("turn")
    behavior.params = CollisionParams(mode="watch")
    for turn_rate in (0.4, -0.4):
        observation = harness.observation_at(Pose2D(), measured_w=turn_rate, remembered=np.array([[-0.45, -0.325 - 0.15]]))
        assert behavior.step(observation) is None, turn_rate


def test_reversing_the_chair_stops_for_an_echo_behind_it_that_only_the_sonar_hears():
    """Backing out at 0.25 m/s, an echo 0.18 m behind the rear on the rear sonar's axis (the
    leg keeps 0.12 m, and stopping takes 0.09 m more): only the sonar ring looks behind, so its
    echo is in the sweep, and the chair stops; rolling forward away from it, or standing, it
    is no reason."""
    def watch(speed):
        observation = harness.observation_at(Pose2D(), sonar={"rear": 0.18}, measured_v=speed)
        return moded("watch").step(observation)

    command = watch(-0.25)
    assert command is not None and command.outcome == "collision_imminent"
    assert watch(0.25) is None
    assert watch(0.0) is None


def test_reversing_keeps_the_berth_from_an_echo_anywhere_across_its_cone():
    """A doorway leg keeps 0.03 m (for its jambs). Backing at 0.15 m/s, the rear-left sonar
    (looking 145 degrees round) hears something 0.15 m off: on its axis that is 0.12 m behind
    the rear-left corner, but the echo may come from anywhere across the cone, and what no plan
    wall explains (someone standing behind) keeps the 0.1 m ``turn_berth``: the chair stops.
    At 0.2 m it is clear; rolling forward, away from it, it is no reason."""
    def watch(echo, speed):
        behavior = avoider("doorway_passing")
        behavior.params = CollisionParams(mode="watch")
        return behavior.step(harness.observation_at(Pose2D(), sonar={"rear_left": echo}, measured_v=speed))

    command = watch(0.15, -0.15)
    assert command is not None and command.outcome == "collision_imminent"
    assert watch(0.2, -0.15) is None
    assert watch(0.15, 0.15) is None


def test_a_chair_gaining_speed_is_judged_by_the_speed_it_will_have_when_a_stop_acts():
    """An echo 0.2 m ahead of the front: at a steady 0.15 m/s the chair needs the leg's 0.12 m
    and 0.04 m to stop. Gaining 0.8 m/s^2 it goes on gaining for the reaction time (0.31 m/s
    when a stop acts, 0.12 m to stop), so the same echo is imminent; slowing down, it is not."""
    def watch(before, now):
        behavior = moded("watch")
        for time, speed in ((0.0, before), (0.1, now)):
            observation = harness.observation_at(Pose2D(), time=time, sonar={"front": 0.2}, measured_v=speed)
            command = behavior.step(observation)
        return command

    assert watch(0.15, 0.15) is None
    assert watch(0.23, 0.15) is None
    command = watch(0.07, 0.15)
    assert command is not None and command.outcome == "collision_imminent"


def test_a_sonar_looking_ahead_says_what_lies_in_the_path_where_the_kinect_is_blind():
    """Nearer than 0.8 m the Kinect sees nothing. An echo 0.18 m ahead of the front, on the front
    sonar's axis, is in the path: at 0.25 m/s the chair needs the leg's 0.12 m and 0.09 m to stop,
    so it is imminent; standing, 0.18 m is enough. The front-left sonar's echo 0.16 m out lies
    just beside the path (0.34 m left of the axis, 0.13 m ahead of the front), and counts only
    all round, where 0.13 m is enough."""
    def watch(sonar, echo, speed):
        observation = harness.observation_at(Pose2D(), sonar={sonar: echo}, measured_v=speed)
        return moded("watch").step(observation)

    command = watch("front", 0.18, 0.25)
    assert command is not None and command.outcome == "collision_imminent"
    assert watch("front", 0.18, 0.0) is None
    assert watch("front_left", 0.16, 0.25) is None


def test_avoid_backs_straight_away_from_someone_walking_at_the_chair_or_stands_where_it_cannot():
    """Someone walking at the chair: it never turns and never moves toward them. It reverses
    from one coming at its front and creeps forward from one coming up behind, while a second
    of that keeps half the leg's 0.12 m; with a wall 0.12 m behind it stands, 0.2 m behind it
    still backs off. Someone walking away is only someone near: it stands."""
    def avoid(mover, behind=None):
        remembered = None if behind is None else wall(-0.55 - behind, -0.5, -0.55 - behind, 0.5)
        observation = dataclasses.replace(harness.observation_at(Pose2D(), remembered=remembered),
                                          movers=(mover,))  # fmt: skip
        command = moded("avoid").step(observation)
        return command.v, command.w

    coming = Mover(1, 2.0, 0.0, -1.0, 0.0, 0.25, True, True)
    assert avoid(coming) == (-0.1, 0.0)
    assert avoid(Mover(2, -2.0, 0.0, 1.0, 0.0, 0.25, True, True)) == (0.1, 0.0)
    assert avoid(coming, behind=0.2) == (-0.1, 0.0)
    assert avoid(coming, behind=0.12) == (0.0, 0.0)
    assert avoid(Mover(3, 2.0, 0.0, 1.0, 0.0, 0.25, True, True)) == (0.0, 0.0)


def test_avoid_stands_for_someone_walking_past_and_backs_away_only_from_one_whose_way_meets_it():
    """Someone 2 m ahead walking at 1 m/s along a line 0.7 m beside the chair's axis passes its
    side 0.13 m off (more than the leg's 0.12 m): it stands for them. On a line 0.6 m off they
    would come 0.03 m from its side within 3 s: it backs away."""
    def avoid(mover):
        observation = dataclasses.replace(harness.observation_at(Pose2D()), movers=(mover,))
        command = moded("avoid").step(observation)
        return command.v, command.w

    assert avoid(Mover(1, 2.0, 0.7, -1.0, 0.0, 0.25, True, True)) == (0.0, 0.0)
    assert avoid(Mover(1, 2.0, 0.6, -1.0, 0.0, 0.25, True, True)) == (-0.1, 0.0)


def test_a_standing_chair_answers_only_for_where_someone_walking_is_a_rolling_one_for_where_they_will_be():
    """Someone 0.65 m ahead of the front coming at 1 m/s will reach it within the next second:
    a chair rolling at 0.2 m/s stops for that; a standing chair waits until the person is too
    near (walking into a standing chair is the person's contact)."""
    def watch(speed):
        observation = dataclasses.replace(harness.observation_at(Pose2D(), measured_v=speed),
                                          movers=(Mover(1, 1.45, 0.0, -1.0, 0.0, 0.25, True, True),))  # fmt: skip
        return moded("watch").step(observation)

    command = watch(0.2)
    assert command is not None and command.outcome == "collision_imminent"
    assert watch(0.0) is None


def test_in_a_doorway_leg_the_chair_keeps_people_distance_from_someone_who_walked_not_3_cm():
    """A doorway leg keeps 3 cm from what it senses (the jambs). Someone who walked, standing
    0.15 m before the front, is no jamb: watching, the chair stops for them (`people_distance`,
    0.25 m), and avoiding, it does not hand back; a track that never moved, or a person 0.3 m
    off, is no reason."""
    def step(mode, mover, **params):
        behavior = avoider("doorway_passing")
        behavior.params = CollisionParams(mode=mode, **params)
        observation = dataclasses.replace(harness.observation_at(Pose2D()), movers=(mover,))
        return [behavior.step(dataclasses.replace(observation, time=0.1 * k)) for k in range(4)][-1]

    standing = Mover(1, 0.55 + 0.15 + 0.25, 0.0, 0.0, 0.0, 0.25, False, True)
    command = step("watch", standing)
    assert command is not None and command.outcome == "collision_imminent"
    assert step("watch", standing, people_distance=0.1) is None
    assert step("watch", dataclasses.replace(standing, walked=False)) is None
    assert step("watch", dataclasses.replace(standing, x=0.55 + 0.3 + 0.25)) is None
    assert step("avoid", standing).outcome is None
    assert step("avoid", dataclasses.replace(standing, x=0.55 + 0.3 + 0.25)).outcome == "path_clear"


def test_someone_lost_from_view_ahead_stops_a_chair_rolling_at_them_within_a_second():
    """Rolling at 0.3 m/s, someone who walked and was lost from view 0.45 m before the front: the
    chair could stop 0.33 m short of them (its stopping sweep), but within a second it would be
    0.15 m off, inside the leg's 0.25 m, so it stops now; standing, the same person is no reason."""
    leg = Leg(kind="move_in_room", node="n", min_distance=0.25)
    cursor = MissionCursor(MissionPlan(legs=[leg]))
    cursor.advance()
    watcher = CollisionAvoidance(CollisionParams(mode="watch"))
    watcher.start(BehaviorContext(state="watching", start_time=0.0, mission=cursor))
    lost = Mover(1, 0.55 + 0.45 + 0.25, 0.0, 0.0, 0.0, 0.25, False, walked=True, seen=False)

    def tick(v):
        observation = harness.observation_at(Pose2D(0.0, 0.0, 0.0), measured_v=v)
        return watcher.step(dataclasses.replace(observation, movers=(lost,)))

    assert tick(0.3).outcome == "collision_imminent"
    assert tick(0.0) is None


def watch_echo(sonar, echo, closing, pose, mode="watch", v=0.0, w=0.3):
    """The collision avoidance's answer in teknopark to one echo from ``sonar`` closing at
    ``closing`` m/s beyond the chair's motion (the chair turning left on the spot)."""
    behavior = harness.started(CollisionAvoidance(CollisionParams(mode=mode)), Leg(kind="move_in_room", node="n"))
    return behavior.step(harness.observation_at(pose, sonar={sonar: echo}, closing={sonar: closing},
                                                measured_v=v, measured_w=w))  # fmt: skip


#: In teknopark's corridor facing south: the left sonar looks east along it, open for metres.
ALONG = Pose2D(12.0, 7.1, -math.pi / 2)
#: Facing east: the left sonar looks north at the corridor's wall, 0.73 m off.
AT_WALL = Pose2D(12.0, 7.1, 0.0)


def test_someone_walking_at_the_chairs_side_where_the_kinect_is_blind_stops_it_in_time():
    """An echo closing at 1.5 m/s on the left sonar of a chair turning at 0.3 rad/s: at 0.6 m
    it would reach the leg's 0.12 m within the 0.7 s the chair needs to stand (reaction, turn
    braking, margin); at 1.7 m not yet; closing at 0.25 m/s (below ``closing_speed``)
    nobody is coming. At 1 m the turning chair must stand (it needs 0.7 s), the standing one not
    yet (0.5 s). Ahead is the Kinect tracker's."""
    for echo, w in ((0.6, 0.3), (1.0, 0.3), (0.6, 0.0)):
        command = watch_echo("left", echo, 1.5, ALONG, w=w)
        assert command is not None and command.outcome == "collision_imminent", (echo, w)
    assert watch_echo("left", 1.0, 1.5, ALONG, w=0.0) is None
    assert watch_echo("left", 1.7, 1.5, ALONG) is None
    assert watch_echo("left", 0.2, 0.25, ALONG) is None
    assert watch_echo("front", 0.6, 1.5, ALONG) is None


def test_an_echo_that_closes_onto_a_wall_of_the_plan_is_the_wall():
    """The cone's edge grazing a wall closes as fast as someone walking: an echo where the plan
    has the corridor's wall is that wall; one short of it is not."""
    assert watch_echo("left", 0.73, 1.5, AT_WALL) is None
    command = watch_echo("left", 0.45, 1.5, AT_WALL)
    assert command is not None and command.outcome == "collision_imminent"


@pytest.mark.parametrize("mode", ["avoid", "escape"])
def test_avoiding_or_escaping_the_chair_stands_while_someone_comes_at_its_side(mode):
    assert watch_echo("left", 0.6, 1.5, ALONG, mode) == Command(0.0, 0.0)
    assert watch_echo("left", 0.6, 0.0, ALONG, mode) != Command(0.0, 0.0)


@pytest.mark.parametrize(("sonar", "away"), [("front", -0.1), ("rear", 0.1)])
def test_avoiding_the_chair_creeps_straight_away_from_someone_it_hears_coming_from_ahead_or_behind(sonar, away):
    """Avoiding, every sonar counts: someone heard coming from ahead (not yet tracked) is backed
    away from, never crept at, and someone from behind crept away from."""
    assert watch_echo(sonar, 0.3, 1.5, ALONG, "avoid") == Command(away, 0.0)  # the walls are 0.5-0.6 m off


def test_avoid_hands_back_only_once_nobody_comes_at_the_chairs_side():
    behavior = harness.started(CollisionAvoidance(CollisionParams(mode="avoid")), Leg(kind="move_in_room", node="n"))
    outcomes = [behavior.step(harness.observation_at(ALONG, time=0.1 * k, sonar={"left": 0.6},
                                                     closing={"left": 1.5 if k < 4 else 0.0})).outcome
                for k in range(7)]  # fmt: skip
    assert outcomes == [None] * 6 + ["path_clear"]


@pytest.mark.parametrize(("x", "y", "inside"), [(4.3, 6.3, True), (4.3, 5.4, True), (3.6, 6.6, True),
                                                (4.6, 6.3, False), (3.4, 6.3, False), (4.3, 6.75, False),
                                                (4.3, 5.2, False), (10.2, 6.5, True)])  # fmt: skip
def test_a_chair_is_in_a_doors_frame_within_half_its_length_and_a_wall_of_the_doors_line(x, y, inside):
    """Teknopark's doors A (x 4) and B (x 10) are 0.95 m wide in the wall at y 6: the 1.1 m chair's
    jambs may be beside it within 0.55 + 0.15 m of that line, inside 0.475 m of the centre."""
    behavior = harness.started(CollisionAvoidance(CollisionParams(mode="avoid")), Leg(kind="move_in_room", node="n"))
    assert behavior._in_door_frame(Pose2D(x, y, 1.0), PerceptionParams()) is inside


def escaping_with(pose: Pose2D, sonar: dict[str, float], remembered: np.ndarray) -> str | None:
    """The escape's outcome in teknopark at ``pose``, ``give_up_after`` seconds after it found
    itself with something remembered all round the chair (no motion is safe, ``RING``) and the
    echoes ``sonar``."""
    behavior = harness.started(CollisionAvoidance(CollisionParams(mode="escape")), Leg(kind="move_in_room", node="n"))
    for time in (0.0, CollisionParams().give_up_after):
        observation = harness.observation_at(pose, time=time, sonar=sonar,
                                             remembered=np.concatenate((RING, remembered)))  # fmt: skip
        outcome = behavior.step(observation).outcome
    return outcome


def test_the_escape_waits_for_an_echo_beside_the_chair_that_nothing_static_explains():
    """Lost to the Kinect beside the chair, a person is only an echo: while nothing static
    explains it, the escape stands for them to go instead of giving up. An echo that the
    Kinect's cells across its cone explain, the plan's wall, or one beyond ``people_reach`` is
    no reason to wait."""
    nothing = np.zeros((0, 2))
    assert escaping_with(ALONG, {"right": 0.6}, nothing) is None
    right = harness.SONAR.mounts[[m.name for m in harness.SONAR.mounts].index("right")]
    seen_there = np.column_stack((right.x + np.linspace(-0.3, 0.3, 13), np.full(13, right.y - 0.6)))
    assert escaping_with(ALONG, {"right": 0.6}, seen_there) == "escape_failed"
    assert escaping_with(AT_WALL, {"left": 0.73}, nothing) == "escape_failed"  # the corridor's wall
    assert escaping_with(ALONG, {"right": 3.0}, nothing) == "escape_failed"


def test_watch_brakes_a_chair_whose_kinect_frame_is_stale_without_raising_anything():
    """In the open, rolling at 0.5 m/s: a Kinect frame older than ``kinect_stale`` (0.3 s) makes
    watch brake (the chair never drives blind) without leaving the mission; a fresh one leaves
    the chair to it."""
    fresh = harness.observation_at(Pose2D(), measured_v=0.5)
    assert moded("watch").step(fresh) is None
    late = dataclasses.replace(fresh, readings=dataclasses.replace(fresh.readings, cloud_time=-0.31))
    assert moded("watch").step(late) == Command(0.0, 0.0)


@pytest.mark.parametrize(("sonar", "bearing_deg", "heard"), [
    ("front", 8.0, True), ("front", -8.0, True), ("front", 12.0, False),
    ("rear", 8.0, True), ("rear", -8.0, True), ("rear", -12.0, False),
])  # fmt: skip
def test_a_sonar_hears_a_point_inside_its_cone_no_nearer_than_its_echo(sonar, bearing_deg, heard):
    """``_heard_at``: 0.5 m from the mount, 8 degrees off its axis is inside the 20 degree cone
    (either side, behind the chair as well as ahead, where the bearings wrap round), 12 off is
    not; an echo from further away than the point means the sonar looks past it."""
    mount = harness.SONAR.mounts[[m.name for m in harness.SONAR.mounts].index(sonar)]
    angle = math.radians(mount.yaw_deg + bearing_deg)
    point = np.array([[mount.x + 0.5 * math.cos(angle), mount.y + 0.5 * math.sin(angle)]])
    behavior = moded("avoid")
    for echo, expected in ((0.5, heard), (1.0, False)):
        observation = harness.observation_at(Pose2D(), sonar={sonar: echo})
        assert bool(behavior._heard_at(observation, point)[0]) is expected, echo


def test_watch_stops_a_turn_that_swings_a_corner_at_a_jamb_of_the_door_the_chair_is_still_in():
    """Just through teknopark's door A (0.95 m in the wall at y 6), facing north with the rear
    still in the frame and nothing sensed (no sensor sees the jambs behind it): a room leg's turn
    either way swings a rear corner within its 0.12 m of a jamb, imminent. Not turning, in a
    doorway leg (which never turns in the frame), clear of the frame or in the room, no stop."""
    def watch(pose, turn_rate, leg=None):
        leg = leg or Leg(kind="move_in_room", node="n")
        behavior = harness.started(CollisionAvoidance(CollisionParams(mode="watch")), leg)
        return behavior.step(harness.observation_at(pose, measured_w=turn_rate))

    in_frame = Pose2D(4.0, 6.45, math.pi / 2)
    for rate in (0.3, -0.3):
        command = watch(in_frame, rate)
        assert command is not None and command.outcome == "collision_imminent", rate
    assert watch(in_frame, 0.0) is None
    assert watch(in_frame, 0.3, Leg(kind="doorway_passing", door="door-a")) is None
    assert watch(Pose2D(4.0, 6.9, math.pi / 2), 0.3) is None
    assert watch(Pose2D(4.0, 3.0, math.pi / 2), 0.3) is None


#: wall-ab's west face in teknopark, x = 7.95 m, runs north-south past y = 3 m with no door.
WEST_FACE = 7.95


def on_the_plan(kind: str, mode: str = "watch") -> CollisionAvoidance:
    """A behavior of ``kind``'s leg in teknopark, whose plan holds the walls."""
    behavior = avoider(kind)
    behavior.params = CollisionParams(mode=mode)
    behavior.context = dataclasses.replace(behavior.context, plan=harness.TEKNOPARK_PLAN)
    return behavior


def by_the_plan(pose: Pose2D, v: float = 0.0, w: float = 0.0, *, kind: str = "move_in_room",
                mode: str = "watch", walls: np.ndarray | None = None, **readings) -> Command | None:  # fmt: skip
    """One step at ``pose`` with nothing sensed but ``readings`` (see ``observation_at``):
    only the plan's walls (or ``walls``, as the runner's evidence hands them) can stop it."""
    observation = dataclasses.replace(harness.observation_at(pose, measured_v=v, measured_w=w, **readings),
                                      walls=walls)  # fmt: skip
    return on_the_plan(kind, mode).step(observation)


def test_rolling_at_a_wall_that_nothing_senses_stops_by_the_plan():
    """Facing wall-ab 0.15 m from its front at 0.3 m/s, nothing sensed (nearer than the Kinect
    sees, and no sonar hears it): stopping takes 0.116 m, so the move_in_room leg's 0.12 m is
    lost on the plan's wall, and the chair stops; facing away, or 0.4 m off, it rolls on."""
    facing = Pose2D(WEST_FACE - 0.55 - 0.15, 3.0, 0.0)
    command = by_the_plan(facing, 0.3)
    assert command is not None and command.outcome == "collision_imminent"
    assert by_the_plan(Pose2D(facing.x, 3.0, math.pi), 0.3) is None
    assert by_the_plan(Pose2D(WEST_FACE - 0.55 - 0.4, 3.0, 0.0), 0.3) is None


def test_a_slow_creep_at_a_shallow_angle_into_a_wall_stops_short_of_it():
    """A door leg keeps 3 cm. Alongside wall-ab, 2 cm off it, creeping at 0.05 m/s turned 5
    degrees toward it: its stopping distance (12 mm) brings it 1 mm nearer, which rounding would
    let by tick after tick until it touched; swept 5 cm on, it comes 4 mm nearer, and stops.
    Parallel to the wall, or turned away, it creeps on."""
    half_width, tilt = 0.325, math.radians(5.0)
    # The front-right corner is the nearest: 2 cm off the face when turned toward it.
    corner_off = 0.55 * math.sin(tilt) + half_width * math.cos(tilt)
    toward = Pose2D(WEST_FACE - corner_off - 0.02, 3.0, math.pi / 2 - tilt)
    command = by_the_plan(toward, 0.05, kind="doorway_passing")
    assert command is not None and command.outcome == "collision_imminent"
    assert by_the_plan(Pose2D(WEST_FACE - half_width - 0.02, 3.0, math.pi / 2), 0.05, kind="doorway_passing") is None
    assert by_the_plan(Pose2D(toward.x, 3.0, math.pi / 2 + tilt), 0.05, kind="doorway_passing") is None


def test_turning_away_from_a_wall_at_speed_still_stops_for_it_on_the_straight():
    """Heading 50 degrees into wall-ab 0.13 m off it at 0.3 m/s, turning away at 0.6 rad/s: on
    that arc the footprint keeps 0.125 m of the leg's 0.12 m, but braking, the turn rate dies
    first (twice the deceleration) and the chair may stop on the straight, 0.055 m off it."""
    pose = Pose2D(WEST_FACE - 0.732, 3.0, math.radians(50.0))
    command = by_the_plan(pose, 0.3, 0.6)
    assert command is not None and command.outcome == "collision_imminent"


def test_a_slow_creep_is_swept_along_its_arc_only_while_it_could_go_on_turning():
    """Creeping north at 5 mm/s beside wall-ab, turning toward it: the arc is swept for as long
    as the chair could go on turning (0.2 s reaction, then the turn rate's braking), not for the
    whole ``WALL_LOOK`` of way (10 s, a full radian, which swung the corner into every wall
    near and stalled the shop's parking). At 0.1 rad/s 0.12 m off, the front corner keeps the
    0.1 m berth; at 0.15 rad/s 0.105 m off, it swings to 0.08 m: imminent."""
    def creep(gap, w):
        return by_the_plan(Pose2D(WEST_FACE - 0.325 - gap, 3.0, math.pi / 2), 0.005, w)

    assert creep(0.12, -0.1) is None
    for gap in (0.105, 0.115):  # at 0.115 m only the last 0.19 s of the turn's braking brings it within
        command = creep(gap, -0.15)
        assert command is not None and command.outcome == "collision_imminent", gap


def test_a_plan_wall_a_sonar_hears_past_stops_nothing():
    """A fix that is off puts a jamb of the plan where the chair's sonar hears the opening: a
    wall point 0.15 m before the front, on the front sonar's axis, stops a chair rolling at 0.3
    m/s while the sonar says nothing, or hears something at it; heard 2 m past, it is not there.
    A point the runner's evidence leaves out (the Kinect saw through it) stops nothing either."""
    point = np.array([[0.55 + 0.15, 0.0]])
    for echo in ({}, {"front": 0.14}):
        command = by_the_plan(Pose2D(), 0.3, walls=point, sonar=echo)
        assert command is not None and command.outcome == "collision_imminent", echo
    assert by_the_plan(Pose2D(), 0.3, walls=point, sonar={"front": 2.0}) is None
    assert by_the_plan(Pose2D(WEST_FACE - 0.55 - 0.15, 3.0, 0.0), 0.3, walls=np.zeros((0, 2))) is None


def test_the_escape_never_creeps_into_a_wall_that_nothing_senses():
    """In a door leg, avoiding something remembered behind the chair's left, with wall-ab 0.06 m
    before its front that nothing senses: creeping forward would be its first choice, but it
    sweeps the footprint within the leg's 3 cm of the plan's wall, so the escape backs off."""
    pose = Pose2D(WEST_FACE - 0.55 - 0.06, 3.0, 0.0)
    behavior = on_the_plan("doorway_passing", "avoid")
    observation = dataclasses.replace(harness.observation_at(pose, remembered=np.array([[-0.7, 0.45]])), walls=None)
    command = behavior.step(observation)
    assert command is not None and command.v < 0 and command.w == 0.0


def test_avoiding_hands_back_only_once_a_plan_wall_ahead_is_clear_of_the_way():
    """Nothing sensed, wall-ab 0.08 m ahead of the front: a door leg's 3 cm and 0.1 m of room to
    spare are not there, so avoiding holds on (a doorway leg keeps no memory of the wall across
    the corridor it comes out into); 0.5 m off, it hands back after its three clear ticks."""
    def outcomes(gap):
        behavior = on_the_plan("doorway_passing", "avoid")
        pose = Pose2D(WEST_FACE - 0.55 - gap, 3.0, 0.0)
        return [behavior.step(dataclasses.replace(harness.observation_at(pose, time=0.1 * k))).outcome
                for k in range(3)]  # fmt: skip

    assert outcomes(0.08) == [None, None, None]
    assert outcomes(0.5) == [None, None, "path_clear"]


def test_a_chair_gaining_speed_is_judged_at_the_speed_it_may_reach():
    """0.25 m before wall-ab, rolling at 0.3 m/s and gaining 1 m/s^2: stopping from 0.3 m/s
    keeps the leg's 0.12 m (0.116 m), but the ramp has a faster command in hand for the 0.2 s
    reaction time, and from the 0.5 m/s it may reach the chair needs 0.256 m."""
    def watch(first_speed):
        behavior = on_the_plan("move_in_room")
        pose = Pose2D(WEST_FACE - 0.55 - 0.25, 3.0, 0.0)
        commands = [behavior.step(harness.observation_at(pose, time=0.1 * k, measured_v=v))
                    for k, v in enumerate((first_speed, 0.3))]  # fmt: skip
        return commands[-1]

    assert watch(0.3) is None
    command = watch(0.2)
    assert command is not None and command.outcome == "collision_imminent"


def test_only_a_sonar_that_hears_past_a_plan_wall_point_sets_it_aside():
    """A wall point on the front sonar's axis 0.15 m off it is set aside from what stops a motion
    when the sonar hears something more than ``WALL_HEARD`` (5 cm) past it, not when it hears
    something at it, nearer than that past it, or nothing at all (a lost echo says nothing)."""
    point = np.array([[0.55 + 0.15, 0.0]])

    def blocking(sonar):
        behavior = on_the_plan("move_in_room")
        behavior.step(dataclasses.replace(harness.observation_at(Pose2D(), sonar=sonar), walls=point))
        return len(behavior.guard.blocking(Pose2D(), 2.0))

    assert [blocking(s) for s in ({}, {"front": 0.15}, {"front": 0.19}, {"front": 0.21})] == [1, 1, 1, 0]


def test_an_escape_from_a_corridor_pinch_may_edge_nearer_a_wall_than_the_leg_keeps():
    """A corridor leg keeps 0.25 m from what it senses; 0.2 m before something sensed ahead and
    0.19 m before wall-ab behind, the escape backs away: the plan's wall is a backstop for what
    the sensors miss (``wall_berth``, 0.1 m), not the leg's 0.25 m, which would hold it in the
    pinch."""
    behavior = on_the_plan("follow_corridor", "avoid")
    pose = Pose2D(WEST_FACE - 0.55 - 0.19, 3.0, math.pi)
    ahead = wall(0.75, -0.5, 0.75, 0.5)
    command = behavior.step(harness.observation_at(pose, remembered=ahead))
    assert command is not None and command.v < 0


#: Facing north alongside wall-ab, its right side 2 cm off the west face: within a door leg's 3 cm.
ALONGSIDE = Pose2D(WEST_FACE - 0.325 - 0.02, 3.0, math.pi / 2)


def test_avoiding_does_not_hand_back_beside_a_plan_wall_nearer_than_the_leg_keeps():
    """Nothing sensed, wall-ab 2 cm off the chair's side in a door leg (3 cm, and ``side_margin``
    more to hand back): an agent handed back there gets one tick of a turn at the wall before
    the watch stops it again, and tick by tick it edged in (``ateks bench learned --set office
    --seed 66``); 6 cm off, it hands back after its three clear ticks."""
    def outcomes(pose):
        behavior = on_the_plan("doorway_passing", "avoid")
        return [behavior.step(harness.observation_at(pose, time=0.1 * k)).outcome for k in range(3)]

    assert outcomes(ALONGSIDE) == [None, None, None]
    assert outcomes(Pose2D(ALONGSIDE.x - 0.04, 3.0, math.pi / 2)) == [None, None, "path_clear"]


def test_an_escape_still_turning_into_a_wall_does_not_creep_along_it():
    """2 cm off wall-ab, something remembered behind: creeping forward along the wall is the
    escape's first choice, unless the chair is still turning into the wall (the wheels take half
    a second to lose a turn), when the creep would carry its front corner in."""
    def escape(turn_rate):
        behavior = on_the_plan("doorway_passing", "avoid")
        observation = harness.observation_at(ALONGSIDE, measured_w=turn_rate, remembered=np.array([[-0.9, 0.6]]))
        return behavior.step(observation)

    assert escape(0.0).v > 0
    assert escape(-0.05).v <= 0


def test_the_speed_a_chair_may_reach_counts_only_a_gain_of_speed_either_way():
    """Over the reaction time a chair goes on gaining speed (its ramp has the faster command in
    hand), forward or in reverse; one that is losing speed is judged at the speed it has."""
    def reachable(first: float, then: float) -> float:
        behavior = avoider("move_in_room")
        behavior._reachable_speed(harness.observation_at(Pose2D(), time=0.0, measured_v=first))
        return behavior._reachable_speed(harness.observation_at(Pose2D(), time=0.1, measured_v=then))

    assert reachable(0.2, 0.3) == pytest.approx(0.3 + 1.0 * 0.2)
    assert reachable(0.3, 0.2) == pytest.approx(0.2)
    assert reachable(-0.2, -0.3) == pytest.approx(-0.3 - 1.0 * 0.2)
    assert reachable(-0.3, -0.25) == pytest.approx(-0.25)

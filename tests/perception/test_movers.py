"""Moving tracks from sensed points: a person walking is tracked with its velocity and called
moving; a box the chair drives past, a wall sliding through the view and a jittering fix are not."""

import math

import numpy as np
import pytest

from ateks.geometry import Pose2D
from ateks.perception.movers import MoverParams, MoverTracker, blobs, near_segments


def disc(centre, radius=0.25, cell=0.05):
    """The near-field cells a person of ``radius`` at ``centre`` leaves (its front half)."""
    angles = np.linspace(math.pi / 2, 3 * math.pi / 2, 12)
    ring = np.column_stack((np.cos(angles), np.sin(angles))) * radius + np.asarray(centre)
    return np.unique(np.floor(ring / cell), axis=0) * cell + cell / 2


def track(frames, tracker=None, pose_of=lambda t: Pose2D()):
    tracker = tracker or MoverTracker()
    masks = []
    for t, points in frames:
        pose = pose_of(t)
        masks.append(tracker.update(t, pose, pose.to_local(points) if len(points) else points))
    return tracker, masks


def test_a_person_walking_toward_the_chair_is_tracked_with_its_velocity():
    frames = [(t, disc((3.0 - 1.2 * t, 0.2))) for t in np.arange(0, 1.5, 0.1)]
    tracker, masks = track(frames)
    (mover,) = tracker.movers
    assert mover.moving and mover.vx == pytest.approx(-1.2, abs=0.15) and abs(mover.vy) < 0.1
    assert mover.at(1.0)[0] == pytest.approx(mover.x - 1.2, abs=0.15)
    assert masks[-1].all() and not masks[0].any()  # its points are left out once it moves


def test_one_standing_still_or_barely_moving_is_never_moving():
    standing = [(t, disc((2.0, 0.5))) for t in np.arange(0, 3, 0.1)]
    tracker, masks = track(standing)
    assert len(tracker.movers) == 1 and not tracker.movers[0].moving and not any(m.any() for m in masks)
    creeping = [(t, disc((2.0 + 0.15 * t, 0.5))) for t in np.arange(0, 3, 0.1)]
    tracker, _ = track(creeping)
    assert not tracker.movers[0].moving  # 0.15 m/s is below min_speed


def test_a_box_seen_from_a_chair_driving_past_it_does_not_move():
    box = np.array([(x, y) for x in np.arange(2.0, 2.6, 0.05) for y in np.arange(1.0, 1.6, 0.05)])
    rng = np.random.default_rng(0)
    frames, poses = [], {}
    for step in range(40):
        t = step * 0.1
        pose = Pose2D(0.5 * t + rng.normal(0, 0.02), rng.normal(0, 0.02), rng.normal(0, 0.02))
        poses[t] = pose
        local = pose.to_local(box)
        visible = box[(local[:, 0] > 0.5) & (np.abs(np.arctan2(local[:, 1], local[:, 0])) < 0.5)]
        frames.append((t, visible))
    tracker, masks = track(frames, pose_of=lambda t: poses[t])
    assert not any(m.any() for m in masks)


def test_points_on_a_plan_wall_are_no_blob_and_a_wall_is_never_a_mover():
    wall = np.column_stack((np.arange(0.5, 3.0, 0.05), np.full(50, 1.0)))
    tracker = MoverTracker(walls=np.array([[0.0, 1.0, 10.0, 1.0]]))
    for t in np.arange(0, 2, 0.1):  # the part in view slides along as if it moved
        tracker.update(t, Pose2D(), wall[(wall[:, 0] > 0.5 + t) & (wall[:, 0] < 1.2 + t)])
    assert tracker.movers == ()


def test_two_people_crossing_keep_their_own_tracks():
    frames = [(t, np.vstack((disc((1.5 + 1.0 * t, -1.0)), disc((3.5 - 1.0 * t, 1.0)))))
              for t in np.arange(0, 1.6, 0.1)]  # fmt: skip
    tracker, _ = track(frames)
    velocities = sorted(round(m.vx) for m in tracker.movers)
    assert velocities == [-1, 1] and all(m.moving for m in tracker.movers)


def test_a_track_lost_for_longer_than_lost_after_starts_again():
    params = MoverParams(lost_after=0.3)
    frames = [(t, disc((3.0 - t, 0.0))) for t in np.arange(0, 1.0, 0.1)]
    frames += [(t, np.zeros((0, 2))) for t in np.arange(1.0, 1.5, 0.1)]
    frames += [(1.5, disc((1.5, 0.0)))]
    tracker, _ = track(frames, MoverTracker(params))
    (mover,) = tracker.movers
    assert not mover.moving and mover.speed == 0.0


def test_blobs_join_touching_cells_and_nothing_else():
    rng = np.random.default_rng(3)
    for _ in range(100):
        points = rng.uniform(-2, 2, (int(rng.integers(1, 60)), 2))
        cells = np.floor(points / 0.3).astype(int)
        found = blobs(points, 0.3)
        assert sorted(np.concatenate(found).tolist()) == list(range(len(points)))
        label = np.empty(len(points), int)
        for index, members in enumerate(found):
            label[members] = index
        touching = np.abs(cells[:, None, :] - cells[None, :, :]).max(axis=2) <= 1
        assert not (touching & (label[:, None] != label[None, :])).any()  # touching: one blob
        for members in found:  # and each blob is connected
            reached, frontier = {members[0]}, [members[0]]
            while frontier:
                here = frontier.pop()
                for other in members[touching[here, members]]:
                    if other not in reached:
                        reached.add(other)
                        frontier.append(other)
            assert reached == set(members.tolist())


def test_near_segments_is_the_distance_to_the_nearest_segment_within_the_band():
    points = np.array([[0.0, 0.1], [1.0, -0.14], [2.2, 0.0], [3.0, 2.95], [-0.1, 0.0]])
    segments = np.array([[0.0, 0.0, 2.0, 0.0], [3.0, 3.0, 5.0, 3.0]])
    assert near_segments(points, segments, 0.15).tolist() == [True, True, False, True, True]
    assert near_segments(points, segments, 0.05).tolist() == [False, False, False, True, False]


def test_someone_who_walked_stays_a_person_standing_and_stays_where_last_seen_when_lost():
    walking = [(t, disc((3.0 - 1.0 * t, 1.0))) for t in np.arange(0, 1.0, 0.1)]
    standing = [(t, disc((2.1, 1.0))) for t in np.arange(1.0, 4.0, 0.1)]
    tracker, _ = track(walking + standing)
    (mover,) = tracker.movers
    assert not mover.moving and mover.walked and mover.seen  # stopped, still a person
    params = MoverParams(lost_after=0.3, remember=2.0)
    tracker, _ = track(walking + [(t, np.zeros((0, 2))) for t in np.arange(1.0, 2.0, 0.1)],
                       MoverTracker(params))  # fmt: skip
    (lost,) = tracker.movers
    assert not lost.seen and lost.walked and lost.speed == 0.0
    assert (lost.x, lost.y) == pytest.approx((2.0, 1.0), abs=0.1)  # where it was last seen
    tracker.update(3.5, Pose2D(), np.zeros((0, 2)))
    assert tracker.movers == ()  # forgotten after lost_after + remember
    boxes = [(t, disc((2.0, 0.5))) for t in np.arange(0, 1.0, 0.1)]
    tracker, _ = track(boxes + [(t, np.zeros((0, 2))) for t in np.arange(1.0, 2.0, 0.1)],
                       MoverTracker(params))  # fmt: skip
    assert tracker.movers == ()  # what never walked is not remembered


def test_the_people_in_view_are_those_that_walk_or_walked_and_stand_in_view_now():
    """What the memory must not keep: someone walking, or standing having walked, where the view
    has them; never a box, nor someone lost to the view (only the tracker keeps them)."""
    walking = [(t, disc((3.0 - 1.0 * t, 1.0))) for t in np.arange(0, 1.0, 0.1)]
    tracker, _ = track(walking)
    assert [m.moving for m in tracker.people_in_view()] == [True]
    tracker, _ = track(walking + [(t, disc((2.1, 1.0))) for t in np.arange(1.0, 3.0, 0.1)])
    (standing,) = tracker.people_in_view()
    assert not standing.moving and (standing.x, standing.y) == pytest.approx((2.1, 1.0), abs=0.2)
    tracker, _ = track([(t, disc((2.0, 0.5))) for t in np.arange(0, 3.0, 0.1)])
    assert len(tracker.movers) == 1 and tracker.people_in_view() == []  # a box
    tracker, _ = track(walking + [(t, np.zeros((0, 2))) for t in np.arange(1.0, 2.0, 0.1)])
    assert len(tracker.movers) == 1 and tracker.people_in_view() == []  # lost


def lost_and_heard(walls=None, heard_at=((2.0, 1.0),), until=3.5, **params):
    """Someone walks toward (2, 1) and the view loses them there; from then on, every 0.1 s to
    ``until``, one sonar at the chair's centre for each point of ``heard_at`` hears something
    there. The movers at ``until``."""
    tracker = MoverTracker(MoverParams(lost_after=0.3, remember=2.0, **params), walls)
    walking = [(t, disc((3.0 - 1.0 * t, 1.0))) for t in np.arange(0, 1.0, 0.1)]
    track(walking, tracker)
    mounts = np.array([[0.0, 0.0, math.atan2(y, x)] for x, y in heard_at])
    ranges = np.array([math.hypot(x, y) - 0.25 for x, y in heard_at])
    for t in np.arange(1.0, until + 0.05, 0.1):
        tracker.update(float(t), Pose2D(), np.zeros((0, 2)))
        tracker.hear(float(t), Pose2D(), ranges, mounts, 20.0)
    return tracker.movers


def test_someone_lost_where_a_sonar_still_hears_something_is_kept_until_it_has_not_for_remember():
    """Beside the chair the Kinect is blind: while a sonar hears something where someone who
    walked was lost, they still stand there (a chair that stood for them at its corner turned
    into them once they were forgotten); not when what it hears is a plan wall or a metre beyond,
    nor for longer than ``remember_heard`` after they were last seen. Each echo is judged whole:
    a wall behind the chair heard by another sonar neither keeps them nor lets them go."""
    (kept,) = lost_and_heard()
    assert not kept.seen and (kept.x, kept.y) == pytest.approx((2.0, 1.0), abs=0.1)
    assert lost_and_heard(until=12.0, remember_heard=5.0) == ()  # heard, but lost 11 s ago
    through = np.array([[1.0, 1.5, 3.0, 0.5]])  # through (2, 1): the echo is the wall's
    assert lost_and_heard(walls=through) == ()
    assert lost_and_heard(heard_at=((3.0, 1.5),)) == ()  # a metre beyond them: they have gone
    behind = np.array([[-1.5, -2.0, -1.5, 2.0]])
    (kept,) = lost_and_heard(walls=behind, heard_at=((2.0, 1.0), (-1.75, 0.0)))
    assert not kept.seen
    assert lost_and_heard(walls=np.concatenate((through, behind)), heard_at=((2.0, 1.0), (-1.75, 0.0))) == ()


def test_a_new_blob_where_someone_who_walked_was_lost_has_walked_but_not_one_further_off():
    """Someone walks, is lost for longer than ``lost_after`` and shows up again, standing, where
    they were: a new track, of someone who walked. A blob 1 m off is someone else."""
    params = MoverParams(lost_after=0.3, remember=2.0)
    walking = [(t, disc((3.0 - 1.0 * t, 1.0))) for t in np.arange(0, 1.0, 0.1)]
    gone = [(t, np.zeros((0, 2))) for t in np.arange(1.0, 1.5, 0.1)]
    for where, walked in (((2.2, 1.0), True), ((2.0, 2.0), False)):
        tracker, _ = track(walking + gone + [(1.5, disc(where))], MoverTracker(params))
        (again,) = [m for m in tracker.movers if m.seen]
        assert again.walked is walked and not again.moving


def tracked_while_turning(centre_at, turn_rate):
    tracker = MoverTracker()
    for t in np.arange(0, 1.5, 0.1):
        tracker.update(t, Pose2D(), disc(centre_at(t)), turn_rate)
    return tracker.movers


def across(t):
    """0.8 m/s across the line of sight, 2.5 m ahead."""
    return 2.5, -0.6 + 0.8 * t


def test_while_the_chair_turns_a_blob_sliding_across_the_view_never_starts_moving():
    (swept,) = tracked_while_turning(across, turn_rate=0.4)
    assert not swept.moving  # the view sweeping over a box moves its visible part like this
    (walking,) = tracked_while_turning(across, turn_rate=0.0)
    assert walking.moving  # the same with the chair not turning is someone walking


def test_while_the_chair_turns_someone_coming_straight_at_it_moves():
    (coming,) = tracked_while_turning(lambda t: (3.0 - 1.2 * t, 0.2), turn_rate=0.4)
    assert coming.moving and coming.vx < -0.9
    (slow,) = tracked_while_turning(lambda t: (3.0 - 0.5 * t, 0.2), turn_rate=0.4)
    assert not slow.moving  # slower than turning_approach: it may be the sweep

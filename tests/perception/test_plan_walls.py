"""The plan's walls as far as the Kinect has not seen them missing (``PlanWallEvidence``)."""

import math

import numpy as np

from ateks.geometry import MountPose, Pose2D
from ateks.perception import PerceptionParams
from ateks.perception.plan_walls import PlanWallEvidence

PARAMS = PerceptionParams()
MOUNT = MountPose()  # 0.35 m ahead of the chair's centre, looking straight ahead
HFOV = math.radians(57.0)


def evidence(points, glass=None) -> PlanWallEvidence:
    points = np.asarray(points, float)
    return PlanWallEvidence(points, np.zeros(len(points), bool) if glass is None else np.asarray(glass),
                            PARAMS, MOUNT, HFOV)  # fmt: skip


def standing(walls: PlanWallEvidence) -> set[tuple[float, float]]:
    return {tuple(point) for point in np.round(walls.standing_near(Pose2D()), 3)}


def test_a_wall_point_the_kinect_looks_through_is_set_aside_until_it_sees_something_there():
    """A plan point 1.5 m ahead with nothing sensed on its ray (a fix that is off put it in a
    real opening) is set aside; a point it has never looked at (behind the chair) stands; seen
    again with a cell on it, the point stands again."""
    walls = evidence([[1.5, 0.0], [-1.5, 0.0]])
    walls.update(Pose2D(), np.zeros((0, 2)))
    assert standing(walls) == {(-1.5, 0.0)}
    walls.update(Pose2D(), np.array([[1.52, 0.02]]))  # a cell 2 cm off the point
    assert standing(walls) == {(1.5, 0.0), (-1.5, 0.0)}


def test_what_the_kinect_sees_at_a_wall_point_keeps_it():
    """A cell on the ray within a cell's size of the point's range is the wall."""
    walls = evidence([[1.5, 0.0]])
    walls.update(Pose2D(), np.array([[1.54, 0.0]]))  # 4 cm behind it: noise, a cell's centre
    assert standing(walls) == {(1.5, 0.0)}


def test_a_wall_point_behind_something_sensed_or_behind_another_wall_of_the_plan_stands():
    """Behind a box 1 m ahead the Kinect cannot see whether the wall is there, nor behind the
    near face of a 0.6 m shelf (a ray that grazes its corner passes between the sensed cells)."""
    behind_box = evidence([[2.0, 0.0]])
    behind_box.update(Pose2D(), np.array([[1.2, 0.01]]))
    assert standing(behind_box) == {(2.0, 0.0)}
    shelf = evidence([[1.6, 0.0], [2.2, 0.0]])  # its near and far faces
    shelf.update(Pose2D(), np.zeros((0, 2)))
    assert standing(shelf) == {(2.2, 0.0)}


def test_a_wall_point_out_of_view_keeps_what_was_last_seen_of_it():
    """Set aside 1.5 m ahead, the point stays set aside once the chair has come so near that the
    Kinect no longer sees it (nearer than 1 m from the mount), and once it is outside the view."""
    walls = evidence([[1.5, 0.0]])
    walls.update(Pose2D(), np.zeros((0, 2)))
    walls.update(Pose2D(0.8, 0.0, 0.0), np.array([[0.3, 0.0]]))  # 0.35 m from the mount
    walls.update(Pose2D(0.0, 0.0, math.pi / 2), np.array([[1.5, 1.5]]))
    assert standing(walls) == set()


def test_glass_always_stands_the_kinect_sees_through_it():
    walls = evidence([[1.5, 0.0], [1.5, 0.3]], glass=[True, False])
    walls.update(Pose2D(), np.zeros((0, 2)))
    assert standing(walls) == {(1.5, 0.0)}


def test_the_standing_points_follow_every_change():
    """``standing_near`` is kept between updates: it must follow a point set aside and restored."""
    walls = evidence([[1.5, 0.0]])
    assert len(walls.standing_near(Pose2D())) == 1
    walls.update(Pose2D(), np.zeros((0, 2)))
    assert len(walls.standing_near(Pose2D())) == 0
    walls.update(Pose2D(), np.array([[1.5, 0.0]]))
    assert len(walls.standing_near(Pose2D())) == 1


def test_the_points_handed_on_follow_the_chair_across_a_large_floor():
    """Every standing point within 6 m of the chair is handed on, wherever it has driven: the
    points at hand are drawn again once it has come 3 m from where they were drawn."""
    line = np.column_stack((np.arange(0.0, 40.0, 0.5), np.full(80, 2.0)))
    walls = evidence(line)
    for x in (0.0, 2.9, 3.2, 10.0, 25.0, 39.0):
        pose = Pose2D(x, 0.0, 0.0)
        handed = {tuple(point) for point in np.round(walls.standing_near(pose), 3)}
        near = {tuple(p) for p in np.round(line[np.hypot(*(line - (x, 0.0)).T) <= 6.0], 3)}
        assert near <= handed, x


def test_a_wall_point_behind_another_at_a_slant_stands():
    """The near face hides the far one along any ray, not only straight ahead: 20 degrees off
    the mount's axis, 1.3 m and 2.0 m from it."""
    bearing = math.radians(20.0)
    ray = np.array([math.cos(bearing), math.sin(bearing)])
    near, far = (MOUNT.x, MOUNT.y) + 1.3 * ray, (MOUNT.x, MOUNT.y) + 2.0 * ray
    walls = evidence([near, far])
    walls.update(Pose2D(), np.zeros((0, 2)))
    assert standing(walls) == {tuple(np.round(far, 3))}


def test_among_many_cells_the_one_at_the_point_keeps_it_and_wins_over_one_in_front():
    """Cells off the ray say nothing; the one at the point keeps it (or brings it back) even
    where another on the ray, nearer, would hide it: the Kinect saw something there."""
    walls = evidence([[1.5, 0.0]])
    walls.update(Pose2D(), np.zeros((0, 2)))
    assert standing(walls) == set()
    beside = [[1.0, 0.5], [1.2, -0.6], [0.9, 0.4], [1.4, 0.3]]
    walls.update(Pose2D(), np.array(beside))
    assert standing(walls) == set()  # nothing on the ray: still seen through
    walls.update(Pose2D(), np.array([*beside, [1.5, 0.01], [1.1, 0.0]]))
    assert standing(walls) == {(1.5, 0.0)}

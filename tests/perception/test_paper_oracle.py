"""Both profiles' force code against eq. 3-5 and the ratio law as the paper writes them
(tests/oracles/paper_fields.py, which imports nothing from ateks).

The paper profile's command is the oracle's, tick for tick, on random clouds, sonar ranges and
poses. The default profile shares eq. 3-5 (the same repulsion and attraction) and the ratio law's
v; it departs on purpose in w (a bearing law) and in capping the repulsion: the tests pin both."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ateks.behaviors.paper.fields import ROOM_TRUST
from ateks.behaviors.paper.move_in_room import PaperMoveInRoom
from ateks.geometry import Pose2D
from ateks.mission import Leg
from ateks.perception import (
    PerceptionParams,
    attraction,
    field_resultant,
    goal_in_robot_frame,
    perceive,
    ratio_velocities,
    resultant,
    velocity_command,
)
from ateks.perception.oracle import grid_matrix, sector_matrix
from tests.behaviors.harness import SONAR, TEKNOPARK_PLAN, observation_at, started
from tests.oracles import paper_fields as paper

PARAMS = PerceptionParams()
NAMES = [m.name for m in SONAR.mounts]
cells = st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=10, unique=True)
ranges = st.dictionaries(st.sampled_from(sorted(ROOM_TRUST)), st.floats(0.05, 4.0), max_size=4)


def cloud_in(occupied: list[tuple[int, int]], count: int = 120) -> np.ndarray:
    """``count`` points at the centre of each (i, j) cell of eq. 6, 0.5 m high."""
    points = []
    for i, j in occupied:
        x = PARAMS.grid_ry - (j + 0.5) * PARAMS.cell_uy
        y = PARAMS.grid_rx - (i + 0.5) * PARAMS.cell_ux
        points.append(np.tile((x, y, 0.5), (count, 1)))
    return np.concatenate(points).astype(np.float32) if points else np.zeros((0, 3), np.float32)


def oracle_obstacles(cloud: np.ndarray, sonar: dict[str, float], reach: float) -> list:
    """(range, bearing, factor) of every sector (Table II's loop) and of every sonar echo."""
    found = []
    for k, row in enumerate(sector_matrix(grid_matrix(cloud, PARAMS), PARAMS, reach)):
        if row[0]:
            found.append((sum(row[1:]) / row[0], -math.pi / 2 + (k + 0.5) * PARAMS.sector_angle, 1.0))
    for name, r in sonar.items():
        mount = SONAR.mounts[NAMES.index(name)]
        yaw = math.radians(mount.yaw_deg)
        x, y = mount.x + r * math.cos(yaw), mount.y + r * math.sin(yaw)
        found.append((math.hypot(x, y), math.atan2(y, x), ROOM_TRUST[name]))
    return found


@settings(max_examples=150, deadline=None)
@given(occupied=cells, sonar=ranges, x=st.floats(2.0, 12.0), y=st.floats(9.0, 13.0),
       theta=st.floats(-math.pi, math.pi), reach=st.floats(1.0, 2.5))  # fmt: skip
def test_the_paper_profiles_command_is_the_papers_law(occupied, sonar, x, y, theta, reach):
    node = TEKNOPARK_PLAN.nodes["6"]
    if math.dist((x, y), node) <= PARAMS.epsilon:
        return
    behavior = started(PaperMoveInRoom(), Leg(kind="move_in_room", node="6", max_distance=reach))
    cloud = cloud_in(occupied)
    pose = Pose2D(x, y, theta)
    command = behavior.step(observation_at(pose, cloud=cloud, sonar=sonar))
    expected = paper.paper_command((x, y, theta), node, oracle_obstacles(cloud, sonar, reach),
                                   reach, PARAMS.v_max, PARAMS.w_max)  # fmt: skip
    assert np.allclose((command.v, command.w), expected, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(occupied=cells, sonar=ranges, gx=st.floats(-5, 5), gy=st.floats(-5, 5),
       theta=st.floats(-math.pi, math.pi), reach=st.floats(0.5, 4.0))  # fmt: skip
def test_both_profiles_share_eq_3_to_5(occupied, sonar, gx, gy, theta, reach):
    """The repulsion every behavior reads and the attraction toward a goal are the oracle's."""
    cloud = cloud_in(occupied)
    mounts = SONAR.mount_array()
    sonar_ranges = np.array([sonar.get(name, np.nan) for name in NAMES])
    weights = np.array([ROOM_TRUST.get(name, 0.0) for name in NAMES])
    percept = perceive(cloud, PARAMS, sonar_ranges=sonar_ranges, sonar_mounts=mounts,
                       sonar_reliability=weights, reach=reach)  # fmt: skip
    expected = [0.0, 0.0]
    for r, bearing, factor in oracle_obstacles(cloud, sonar, reach):
        px, py = paper.push(r, bearing, reach, factor)
        expected[0] += px
        expected[1] += py
    assert np.allclose(percept.repulsion, expected, atol=1e-9)
    pose = Pose2D(0.3, -0.2, theta)
    assert np.allclose(attraction(goal_in_robot_frame(pose, gx, gy)),
                       paper.pull((0.3, -0.2, theta), (gx, gy)), atol=1e-9)  # fmt: skip


@given(fx=st.floats(-3, 3), fy=st.floats(-3, 3))
def test_the_ratio_law_and_where_the_default_departs_from_it(fx, fy):
    force = np.array([fx, fy])
    assert np.allclose(ratio_velocities(field_resultant(np.zeros(2), force), PARAMS),
                       paper.command((fx, fy), PARAMS.v_max, PARAMS.w_max), atol=1e-12)  # fmt: skip
    # The default keeps the ratio law's v and caps nothing a unit repulsion does not reach ...
    v, w = velocity_command(force, PARAMS)
    assert math.isclose(v, paper.command((fx, fy), PARAMS.v_max, PARAMS.w_max)[0], abs_tol=1e-12)
    small = force / max(1.0, float(np.hypot(fx, fy)))
    assert np.allclose(resultant(np.zeros(2), small, PARAMS), field_resultant(np.zeros(2), small))
    # ... and turns by the resultant's bearing, not its lateral share.
    if abs(fy) > 1e-6:
        bearing = math.atan2(fy, fx)
        assert math.isclose(w, PARAMS.w_max * max(-1.0, min(1.0, bearing / math.radians(45))),
                            abs_tol=1e-12)  # fmt: skip

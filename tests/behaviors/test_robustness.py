"""Every built-in behavior gives finite, bounded commands on empty and broken sensor data."""

import numpy as np
import pytest

from ateks.behavior import BehaviorContext, Command, Observation, PerceptionCache, registry
from ateks.files.resources import DEFAULT_WORLD
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionCursor, MissionPlan
from ateks.perception import PerceptionParams
from ateks.plan import BuildingPlan
from ateks.readings import Readings
from ateks.sim import SonarSpec
from ateks.sim.world import load_world

PLAN = BuildingPlan.from_world(load_world(DEFAULT_WORLD))
SONAR = SonarSpec()
LIMITS = PerceptionParams()
LEGS = {
    "turn": Leg(kind="turn", turn_by_deg=120),
    "move_in_room": Leg(kind="move_in_room", node="2"),
    "parking": Leg(kind="parking", node="13", park="outer"),
    "doorway_passing": Leg(kind="doorway_passing", door="door-a"),
    "follow_corridor": Leg(kind="follow_corridor", corridor="main", node="4"),
    "collision_avoidance": Leg(kind="move_in_room", node="2"),
    "decide": Leg(kind="turn", heading_deg=0),
    "start_mission": Leg(kind="turn", heading_deg=0),
}
CLOUDS = {
    "empty": np.zeros((0, 3), np.float32),
    "nan": np.full((500, 3), np.nan, np.float32),
    "wall": np.column_stack(
        (
            np.random.default_rng(0).uniform(-1, 1, 5000),
            np.random.default_rng(1).uniform(-0.5, 0.5, 5000),
            np.full(5000, 0.9),
        )
    ).astype(np.float32),  # fmt: skip
}


def frame(pose, cloud, sonar):
    return Readings(time=0.0, pose_fix=pose, cloud=cloud, sonar=sonar, measured_v=0.0,
                    measured_w=0.0)  # fmt: skip


#: Every mode or phase a chart state can pick for a behavior.
MODES = {
    "collision_avoidance": [{"mode": m} for m in ("watch", "avoid", "escape")],
    "doorway_passing": [{"phase": p} for p in ("approach", "align", "pass", "back_out")],
}


@pytest.mark.parametrize("name", sorted(LEGS))
@pytest.mark.parametrize("cloud", sorted(CLOUDS))
def test_commands_stay_finite_and_bounded_without_sensors(name, cloud):
    cls = registry()[name]
    for params in MODES.get(name, [{}]):
        plan = MissionPlan(legs=[LEGS[name], Leg(kind="move_in_room", node="3")])
        cursor = MissionCursor(plan, index=0)
        behavior = cls(cls.Params(**params))
        behavior.start(BehaviorContext(state="s", start_time=0.0, mission=cursor, plan=PLAN,
                                       sonar_names=tuple(m.name for m in SONAR.mounts)))  # fmt: skip
        for i, pose in enumerate(
            [Pose2D(1.5, 1.5, 0.8), Pose2D(4.0, 4.4, 1.5), Pose2D(4.0, 7.1, 0.0)]
        ):
            sonar = np.full(len(SONAR.mounts), np.nan)
            data = frame(pose, CLOUDS[cloud], sonar)
            cache = PerceptionCache(data, np.eye(4), SONAR.mount_array())
            command = behavior.step(Observation(float(i), pose, data, cache))
            if command is None:
                continue
            assert isinstance(command, Command)
            assert np.isfinite([command.v, command.w]).all()
            assert abs(command.v) <= LIMITS.v_max + 1e-9 and abs(command.w) <= LIMITS.w_max + 1e-9
        behavior.stop()


def test_a_nan_command_is_refused_at_the_source():
    with pytest.raises(ValueError, match="finite"):
        Command(float("nan"), 0.0)

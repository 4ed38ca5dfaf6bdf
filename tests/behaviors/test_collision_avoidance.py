import numpy as np

from ateks.geometry import Pose2D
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

"""Hazards the second navigation pass names (#32), each flown through the shipped user chart in a
purpose-built world: here, a chair that stands beside a table top for longer than the memory's
retention time and then turns into it."""

import pytest
import yaml

from ateks.files.resources import REPO_ROOT
from ateks.perception.movers import MoverTracker
from ateks.scenario import load_scenario
from ateks.session import run_scenario

#: A long table whose top (0.70-0.75 m) the chair drives up beside: its edge 0.23 m from the
#: chair's left side at the node, its legs a metre either way, where no sonar hears them.
TABLE_HALL = {"name": "table-top", "walls": [{"name": "hall", "points": [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]]}],
              "tables": [{"name": "long-table", "center": [2.6, 4.05], "size": [2.0, 1.0]}],
              "nodes": {"start": [0.7, 3.0], "beside": [2.0, 3.0]}}  # fmt: skip


def test_a_chair_that_stood_ten_seconds_beside_a_table_top_turns_without_touching_it(tmp_path):
    """The Kinect saw the top on the way in, more than ``memory_seconds`` before the turn goes
    on after the user's 10 s stop, and cannot see it again that close: the memory keeps it while
    it lies within ``memory_reach`` of the chair, so the turn manoeuvres round it instead of
    swinging the front corner into it (it did: ``collision with table 'long-table' top``)."""
    (tmp_path / "world.yaml").write_text(yaml.safe_dump(TABLE_HALL))
    scenario = {"name": "table-top", "world": "world.yaml",
                "chart": str(REPO_ROOT / "statecharts" / "ateks_user.yaml"),
                "start": {"node": "start", "theta_deg": 0}, "time_limit": 60,
                "mission": [{"kind": "move_in_room", "node": "beside", "perception": {"epsilon": 0.1}},
                            {"kind": "turn", "turn_by_deg": 60}],
                "events": [{"at": 5.3, "event": "user_stop"}, {"at": 15.3, "event": "resume"}]}  # fmt: skip
    (tmp_path / "scenario.yaml").write_text(yaml.safe_dump(scenario))
    result, _ = run_scenario(load_scenario(tmp_path / "scenario.yaml"), kinect=(160, 120))
    paused = [i for i in result.intervals if i.state == "paused"]
    assert paused and paused[0].end - paused[0].start >= 10.0
    assert any(i.state == "turn" and i.start < paused[0].start for i in result.intervals)  # stopped mid-turn
    assert result.contacts == [] and result.success, result.reason


@pytest.mark.xfail(strict=True, reason="#31 open: the visible part of the table top's edge slides "
                   "along it as the chair drives up, at about the chair's speed, and the tracker "
                   "calls it someone who walked (2.5 s in): what the memory forgets of a mover is "
                   "then forgotten of the table")
def test_the_edge_of_a_table_top_the_chair_drives_along_is_never_someone_who_walked(tmp_path, monkeypatch):
    walked = []
    update = MoverTracker.update

    def watched(self, *args, **kwargs):
        moving = update(self, *args, **kwargs)
        walked.extend(m for m in self.movers if m.walked)
        return moving

    monkeypatch.setattr(MoverTracker, "update", watched)
    (tmp_path / "world.yaml").write_text(yaml.safe_dump(TABLE_HALL))
    scenario = {"name": "table-top", "world": "world.yaml", "start": {"node": "start", "theta_deg": 0},
                "chart": str(REPO_ROOT / "statecharts" / "ateks.yaml"), "time_limit": 30,
                "mission": [{"kind": "move_in_room", "node": "beside"}]}  # fmt: skip
    (tmp_path / "scenario.yaml").write_text(yaml.safe_dump(scenario))
    result, _ = run_scenario(load_scenario(tmp_path / "scenario.yaml"), kinect=(160, 120))
    assert result.success, result.reason
    assert walked == []

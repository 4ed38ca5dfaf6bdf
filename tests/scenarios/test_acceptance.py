"""The paper's two scenarios on seeds 0 and 1 at the full 640x480 Kinect resolution.

Rates over 20 seeds, with and without pose noise, are `ateks bench teknopark`; these few seeds keep
the suite within its time budget and still fly both missions end to end. That a seed repeats its
run exactly is `tests/scenarios/test_run_outputs.py`."""


import numpy as np
import pytest

from ateks.files.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import run_scenario

SEEDS = range(2)
SCENARIOS = {name: load_scenario(REPO_ROOT / "worlds" / "teknopark" / f"{name}.yaml")
             for name in ("scenario1", "scenario2")}  # fmt: skip
_runs: dict = {}


def flown(name, seed, profile="default"):
    """Each scenario, seed and profile is flown once per session; the tests share the result."""
    if (name, seed, profile) not in _runs:
        _runs[name, seed, profile] = run_scenario(SCENARIOS[name], seed=seed, profile=profile)
    return _runs[name, seed, profile]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_accomplished_without_contact_within_limits(name, seed):
    result, metrics = flown(name, seed)
    assert result.success, result.reason
    assert not result.contacts and metrics.contacts["count"] == 0
    assert np.abs(result.command[:, 0]).max() <= 0.5 + 1e-9
    assert np.abs(result.command[:, 1]).max() <= 0.4 + 1e-9
    last = SCENARIOS[name].mission.legs[-1].node
    assert last in metrics.nodes_reached


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_metrics_report_every_hand_over_made_on_the_move(name):
    """Fig. 10 and 13 claim no speed is lost at state changes; the metrics say where it is, the
    hand-overs into a Turn (which stops the chair first) included, and only the plan's stops
    (scenario 2's parking: no leg of theirs says ``stop``) are left out of the lowest ratio."""
    result, metrics = flown(name, 0)
    reported = {(t["time"], t["to"]) for t in metrics.transitions}
    turns = [i for i in result.intervals if i.state == "turn"]
    assert len(turns) == 2
    for turn in turns:
        k = int(np.searchsorted(result.time, turn.start - 1e-9))
        if result.command[k - 1, 0] >= 0.1:
            assert (round(turn.start, 2), "turn") in reported
    for transition in metrics.transitions:
        assert transition["speed_ratio"] >= 0.0
        assert transition["stop"] is (transition["to"] == "parking")
    kept = [t["speed_ratio"] for t in metrics.transitions if not t["stop"]]
    assert metrics.lowest_speed_ratio == pytest.approx(min(kept), abs=1e-4)


@pytest.mark.parametrize("seed", SEEDS)
def test_scenario2_avoids_the_table_leg_and_parks(seed):
    result, metrics = flown("scenario2", seed)
    world = SCENARIOS["scenario2"].world
    (x11, y11), (x12, y12) = world.nodes["11"], world.nodes["12"]
    t11, t12 = metrics.nodes_reached["11"], metrics.nodes_reached["12"]
    between = [a for a in metrics.collision_avoidance if t11 - 1e-6 <= a["time"] <= t12 + 1e-6]
    assert between, f"no collision avoidance between nodes 11 and 12: {metrics.collision_avoidance}"
    for activation in between:
        x, y = activation["place"]
        assert min(x11, x12) - 0.6 <= x <= max(x11, x12) + 0.6
        assert min(y11, y12) - 0.6 <= y <= max(y11, y12) + 0.6
    assert metrics.parking_heading_error_deg is not None
    assert metrics.parking_heading_error_deg <= 5.0
    assert any(i.state == "parking" for i in result.intervals)


@pytest.mark.xfail(strict=True, reason="#32 open: judged at every hand-over the plan does not stop at, "
                   "a door's hand-over to the turn after it keeps none of its speed and the corridor's about 0.4")
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_the_default_profile_keeps_speed_at_every_hand_over_that_is_not_a_stop(name, seed):
    """Fig. 10 and 13: no velocity loss at the transitions; a Turn arcs where it has room, a door
    approach slows gently, Move In Room slows to the parking speed before parking."""
    _, metrics = flown(name, seed)
    moving = [t for t in metrics.transitions if not t["stop"]]
    assert moving, metrics.transitions
    assert all(t["speed_ratio"] >= 0.8 for t in moving), moving


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_the_paper_profile_flies_both_scenarios_steadily_in_the_corridor(name):
    """The paper's method itself (rates over ten seeds: `ateks compare`, docs/behaviors.md)."""
    result, metrics = flown(name, 0, "paper")
    assert result.success, result.reason
    assert not result.contacts
    assert metrics.corridor["lateral_std_settled"] <= 0.05
    assert metrics.corridor["w_swings_in_2m"] <= 1
    if name == "scenario2":
        assert any(i.state == "parking" for i in result.intervals)
        assert metrics.parking_heading_error_deg <= 5.0

"""The paper's two scenarios on seeds 0 to 9 at the full 640x480 Kinect resolution."""

import math

import numpy as np
import pytest

from ateks.resources import REPO_ROOT
from ateks.scenario import load_scenario
from ateks.session import run_scenario

SEEDS = range(10)
RECOVERY_STATES = {"door_back_out", "door_align", "avoiding", "escaping", "watching"}
SCENARIOS = {name: load_scenario(REPO_ROOT / "worlds" / "teknopark" / f"{name}.yaml")
             for name in ("scenario1", "scenario2")}  # fmt: skip
_runs: dict = {}


def flown(name, seed):
    """Each scenario and seed is flown once per session; the tests share the result."""
    if (name, seed) not in _runs:
        _runs[name, seed] = run_scenario(SCENARIOS[name], seed=seed)
    return _runs[name, seed]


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


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_no_velocity_loss_at_transitions_between_moving_behaviors(name, seed):
    _, metrics = flown(name, seed)
    assert metrics.transitions, "the scenario hands over between moving behaviors"
    # A recovery (backing out of a door, a safety takeover and its hand-back) stops on purpose:
    # it is not a hand-over between the mission's moving behaviors.
    lost = [t for t in metrics.transitions
            if not t["kept_speed"]
            and not {t["source"], t["target"]} & RECOVERY_STATES]  # fmt: skip
    assert not lost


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


def test_same_seed_same_trajectory():
    first, _ = flown("scenario1", 0)
    again, _ = run_scenario(SCENARIOS["scenario1"], seed=0)
    np.testing.assert_array_equal(first.pose, again.pose)
    np.testing.assert_array_equal(first.command, again.command)
    other, _ = flown("scenario1", 1)
    assert not math.isclose(float(first.pose[-1, 0]), float(other.pose[-1, 0]), abs_tol=1e-12)

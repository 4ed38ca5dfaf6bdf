"""When the chair cannot turn where it stands and its route, open for the chair's centre, leads
behind it, it gets a manoeuvre (out of an aisle it faces the dead end of); one it gets no such
manoeuvre for is left to the fields, not boxed in."""

import math

import numpy as np

from ateks.generate import generate_shop
from ateks.geometry import Pose2D
from ateks.navigation.lattice import REVERSE, FootprintLattice
from ateks.navigation.manoeuvring import ManoeuvreSettings, Manoeuvring
from ateks.navigation.routing import ClearanceGrid
from ateks.scenario import load_scenario
from ateks.session import run_scenario

AISLE = 1.25  #: wider than a tight aisle (0.625 m of centre clearance), narrower than a turn


def outline(x0: float, y0: float, x1: float, y1: float, step: float = 0.05) -> np.ndarray:
    xs, ys = np.arange(x0, x1 + 1e-9, step), np.arange(y0, y1 + 1e-9, step)
    return np.vstack([np.c_[xs, np.full_like(xs, y0)], np.c_[xs, np.full_like(xs, y1)],
                      np.c_[np.full_like(ys, x0), ys], np.c_[np.full_like(ys, x1), ys]])  # fmt: skip


#: Two shelves 4 m deep with the aisle between (a dead end at y = 0), a 1.5 m lobby above them.
SHOP = np.vstack([outline(-1.0, 0.0, 2.0, 4.0), outline(2.0 + AISLE, 0.0, 5.0 + AISLE, 4.0),
                  outline(-1.0, 0.0, 5.0 + AISLE, 5.5)])  # fmt: skip
CENTRE = 2.0 + AISLE / 2
OUT_OF_THE_AISLE = np.array([(CENTRE, 0.8 + 0.1 * i) for i in range(40)]
                            + [(CENTRE + 0.1 * i, 4.75) for i in range(1, 20)])  # fmt: skip
ALONG_THE_LOBBY = np.array([(CENTRE + 0.1 * i, 4.75) for i in range(30)])


def manoeuvring_after(pose: Pose2D, route: np.ndarray, turn_blocked: bool) -> Manoeuvring:
    grid = ClearanceGrid.build(SHOP, (-1.5, -0.5), (7.0, 6.5), 0.1)
    manoeuvring = Manoeuvring(ManoeuvreSettings(1.1, 0.65, 0.06))
    assert manoeuvring.tight_stretch(grid, route) is None  # open for the chair's centre
    manoeuvring.update(pose, route, grid, SHOP, turn_blocked=turn_blocked)
    return manoeuvring


def test_a_chair_facing_the_dead_end_of_an_aisle_it_cannot_turn_in_backs_out():
    facing_the_end = Pose2D(CENTRE, 0.8, -math.pi / 2)
    assert not manoeuvring_after(facing_the_end, OUT_OF_THE_AISLE, turn_blocked=False).active
    manoeuvring = manoeuvring_after(facing_the_end, OUT_OF_THE_AISLE, turn_blocked=True)
    assert manoeuvring.active and not manoeuvring.boxed_in
    assert REVERSE in manoeuvring.manoeuvre.moves


def test_without_a_manoeuvre_a_chair_on_an_open_route_is_not_boxed_in(monkeypatch):
    """Boxed in (stand still) is for a tight route; on an open one the fields may still get out."""
    monkeypatch.setattr(FootprintLattice, "plan", lambda self, *args, **kwargs: None)
    manoeuvring = manoeuvring_after(Pose2D(CENTRE, 0.8, -math.pi / 2), OUT_OF_THE_AISLE, True)
    assert not manoeuvring.active and not manoeuvring.boxed_in


def test_a_route_ahead_or_to_the_side_needs_no_manoeuvre_where_the_chair_cannot_turn():
    """The fields drive a chair onto a way ahead of it along an arc, as before."""
    assert not manoeuvring_after(Pose2D(CENTRE, 4.75, 0.0), ALONG_THE_LOBBY, turn_blocked=True).active
    assert not manoeuvring_after(Pose2D(CENTRE, 4.75, 1.2), ALONG_THE_LOBBY, turn_blocked=True).active


def test_a_shop_mission_out_of_an_aisle_facing_its_dead_end_arrives(tmp_path):
    """Generated shop 13: the chair stood turning to and fro against the collision
    avoidance until its stall clock ended the leg."""
    _, path = generate_shop(13).write(tmp_path)
    result, _ = run_scenario(load_scenario(path))  # at 640x480, as `ateks bench nav` flies it
    assert result.success, result.reason
    assert not result.contacts

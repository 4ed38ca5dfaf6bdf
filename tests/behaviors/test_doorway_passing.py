"""Doorway passing in the shipped chart: approach, align, pass, back out, each a chart state."""

import math

import numpy as np
import pytest
from pydantic import TypeAdapter

from ateks.faults import Fault
from ateks.files.resources import DEFAULT_CHART
from ateks.geometry import Pose2D
from ateks.sim import SimSpec
from tests.behaviors.conftest import assert_within_limits
from tests.behaviors.harness import fly, ticks_in


def door_world(width: float = 0.90, door_x: float = 0.0, **extra) -> dict:
    return {
        "walls": [{"points": [[-4, 0], [4, 0]], "thickness": 0.1},
                  {"points": [[-4, -4], [4, -4], [4, 4], [-4, 4], [-4, -4]]}],
        "doors": [{"name": "d", "center": [door_x, 0.0], "width": width}],
        **extra,
    }  # fmt: skip


LEG = [{"kind": "doorway_passing", "door": "d"}]


def pass_door(world, start, **options):
    return fly(world, LEG, start, chart=DEFAULT_CHART, **options)


@pytest.mark.parametrize(
    "start",
    [Pose2D(0.0, -2.5, math.pi / 2),  # straight on
     Pose2D(-1.5, -2.5, math.radians(45)),  # 45 degrees off the axis, from the left
     Pose2D(1.6, -2.2, math.radians(135)),  # 45 degrees off the axis, from the right
     Pose2D(-1.8, -1.5, 0.0)],  # alongside the wall
)  # fmt: skip
def test_passes_a_90_cm_door_without_contact(start):
    result, sim = pass_door(door_world(), start)
    assert result.success, result.reason
    assert not sim.contacts
    assert sim.pose.y - 0.55 > 0.05  # the whole chair is through
    in_door = np.abs(result.pose[:, 1]) < 0.6
    assert np.abs(result.pose[in_door, 0]).max() < 0.45 - 0.325  # centred in the frame
    assert_within_limits(result)


def test_aligns_outside_the_frame_and_never_turns_in_place_inside_it():
    result, _ = pass_door(door_world(), Pose2D(-1.5, -2.5, math.radians(45)))
    assert result.success, result.reason
    align = ticks_in(result, "door_align")
    assert align.any()
    assert result.pose[align, 1].max() < -0.8  # the chair's front is outside the frame
    frame = (result.pose[:, 1] > -0.6) & (result.pose[:, 1] < 0.6)
    spinning = frame & (np.abs(result.command[:, 0]) < 1e-9) & (np.abs(result.command[:, 1]) > 0.05)
    assert not spinning.any()


@pytest.mark.parametrize(
    "start, seed",
    [(Pose2D(0.3, -2.5, math.pi / 2), 4),
     (Pose2D(-1.5, -2.5, math.radians(45)), 6),
     (Pose2D(1.6, -2.2, math.radians(135)), 4)],
)  # fmt: skip
def test_a_pose_estimate_10_cm_off_still_passes_an_85_cm_door(start, seed):
    """Seeds where the opening, held in the estimate's frame, moved with the next fixes and the
    chair gave up at the jambs; held in the odometry frame, it stays put."""
    spec = SimSpec.model_validate({"positioning": {"sigma_xy": 0.1, "sigma_theta_deg": 3.0}})
    result, sim = pass_door(door_world(0.85), start, spec=spec, seed=seed, time_limit=120)
    assert not sim.contacts, result.reason
    assert result.success, result.reason


def test_a_door_next_to_the_end_wall_is_passed_without_contact():
    world = door_world(0.9)
    world["walls"].append({"points": [[0.6, 0], [0.6, 4]]})  # a wall 0.55 m beside the door centre
    result, sim = pass_door(world, Pose2D(0.0, -2.5, math.pi / 2))
    assert not sim.contacts
    assert result.success, result.reason


def test_a_blocked_door_backs_out_and_fails_cleanly():
    world = door_world(0.9, cylinders=[{"center": [0.0, 0.45], "radius": 0.2, "z": [0, 1.0]}])
    result, sim = pass_door(world, Pose2D(0.0, -2.5, math.pi / 2), time_limit=200)
    assert not sim.contacts
    assert not result.success
    assert "door_back_out" in result.reason and "door d" in result.reason, result.reason
    assert ticks_in(result, "door_back_out").any()
    assert (result.command[ticks_in(result, "door_back_out"), 0] < 0).any()  # it reversed


def test_a_door_narrower_than_the_chair_fails_within_the_leg_timeout():
    result, sim = pass_door(door_world(0.6), Pose2D(0.0, -2.5, math.pi / 2), time_limit=400)
    assert not sim.contacts
    assert not result.success
    assert result.reason.startswith("failure state"), result.reason
    assert result.time[-1] < 180 + 1  # the doorway_passing state's own timeout bounds it


def test_a_fix_10_cm_off_from_the_start_still_passes_an_85_cm_door():
    """The plan's jamb sits 10 cm into the real opening all the way: the safety layer counts the
    plan's walls where no sensor sees, and would stop the chair at the jamb it steers clear of,
    but the Kinect saw through that part of the plan on the way in (``PlanWallEvidence``)."""
    bias = TypeAdapter(Fault).validate_python({"kind": "fix_bias", "dx": 0.1})
    result, sim = pass_door(door_world(0.85), Pose2D(0.0, -2.5, math.pi / 2), faults=(bias,),
                            time_limit=120)  # fmt: skip
    assert not sim.contacts, result.reason
    assert result.success, result.reason


@pytest.mark.parametrize("dx", [0.1, -0.1])
def test_a_fix_that_turns_10_cm_off_near_the_door_still_passes_an_85_cm_door(dx):
    """From 1.5 m before the door every fix is 10 cm off sideways: steered by the plan's door in
    the estimate's frame, the chair would meet a jamb; steered by the jambs it senses, it passes."""
    bias = TypeAdapter(Fault).validate_python({"kind": "fix_bias", "dx": dx, "door": "d"})
    result, sim = pass_door(door_world(0.85), Pose2D(0.0, -2.5, math.pi / 2), faults=(bias,),
                            time_limit=120)  # fmt: skip
    assert not sim.contacts, result.reason
    assert result.success, result.reason
    in_door = np.abs(result.pose[:, 1]) < 0.3
    assert np.abs(result.pose[in_door, 0]).max() < 0.05  # centred on the real opening

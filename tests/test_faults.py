"""Faults a real chair has, injected between the plant and the runner: what they do to the
readings, and that none of them makes the chair touch anything."""

import math

import numpy as np
import pytest
from pydantic import TypeAdapter

from ateks.faults import Fault, FaultyPlant
from ateks.files.resources import DEFAULT_CHART
from ateks.geometry import Pose2D
from ateks.plant import KinematicPlant
from ateks.sim.world import WorldFile
from tests.behaviors.harness import fly

ROOM = {"walls": [{"points": [[-1, -2], [11, -2], [11, 2], [-1, 2], [-1, -2]]}],
        "nodes": {"far": [8.0, 0.0], "mid": [3.0, 0.0]}}  # fmt: skip
LEG = [{"kind": "move_in_room", "node": "far"}]


def fault(**fields):
    return TypeAdapter(Fault).validate_python(fields)


def ticks(plant, seconds, v=0.5, w=0.0):
    frames = [plant.reset(Pose2D())]
    frames += [plant.step(v, w) for _ in range(round(seconds / plant.control_period))]
    return frames


def test_each_fault_changes_only_what_it_names_and_only_while_active():
    world = WorldFile.model_validate({"name": "room", **ROOM})
    plant = FaultyPlant(KinematicPlant(), [
        fault(kind="sonar_stuck", sonar="front", range=0.7, at=1.0),
        fault(kind="fix_freeze", at=1.0, duration=1.0),
        fault(kind="wheel_slip", factor=2.0, node="mid", radius=0.5),
        fault(kind="kinect_blackout", at=0.5),
    ], world)  # fmt: skip
    frames = ticks(plant, 6.0)
    front = plant.sonar_names.index("front")
    at = {round(f.readings.time, 1): f for f in frames}
    assert math.isnan(at[0.9].readings.sonar[front]) and at[1.0].readings.sonar[front] == np.float32(0.7)
    frozen = at[0.9].readings.pose_fix  # the last fix before the freeze, repeated from 1.0 s on
    assert at[1.0].readings.pose_fix == at[1.9].readings.pose_fix == frozen
    assert at[2.0].readings.pose_fix.x == pytest.approx(1.0)  # the freeze lasted 1 s
    assert at[0.4].readings.cloud_age == 0 and at[2.0].readings.cloud_age == pytest.approx(1.6)
    slipping = [f.readings.measured_v for f in frames if abs(f.truth.x - 3.0) <= 0.5]
    assert slipping[0] == pytest.approx(1.0) and at[1.0].readings.measured_v == pytest.approx(0.5)
    assert frames[-1].readings.measured_v == pytest.approx(1.0)  # no duration: to the end


def test_a_fix_bias_offsets_every_fix_while_active_and_a_frozen_fix_does_not_drift():
    plant = FaultyPlant(KinematicPlant(), [
        fault(kind="fix_bias", dx=0.1, dy=-0.2, dtheta_deg=5.0, at=1.0, duration=2.0),
        fault(kind="fix_freeze", at=2.0, duration=0.5),
    ])  # fmt: skip
    at = {round(f.readings.time, 1): f for f in ticks(plant, 4.0)}
    for time in (1.0, 1.5):
        fix, truth = at[time].readings.pose_fix, at[time].truth
        assert (fix.x - truth.x, fix.y - truth.y) == (pytest.approx(0.1), pytest.approx(-0.2))
        assert fix.theta - truth.theta == pytest.approx(math.radians(5.0))
    assert at[2.0].readings.pose_fix == at[2.4].readings.pose_fix  # frozen, bias not piled up
    assert at[0.9].readings.pose_fix.x == pytest.approx(at[0.9].truth.x)
    assert at[3.0].readings.pose_fix.x == pytest.approx(at[3.0].truth.x)  # 2 s, then gone


def test_an_actuator_delay_holds_each_command_back_by_its_ticks():
    plant = FaultyPlant(KinematicPlant(), [fault(kind="actuator_delay", seconds=0.3)])
    frames = ticks(plant, 1.0)
    moved = [f.truth.x for f in frames]
    assert moved[3] == 0.0 and moved[4] == pytest.approx(0.05)


def test_a_nan_fix_and_sonar_dropout_are_seeded():
    def run(seed):
        plant = FaultyPlant(KinematicPlant(), [fault(kind="sonar_dropout", probability=0.5),
                                               fault(kind="fix_nan", at=0.2)], seed=seed)  # fmt: skip
        return [f.readings for f in ticks(plant, 0.5)]
    first, again = run(3), run(3)
    assert all(math.isnan(r.pose_fix.x) for r in first[2:])
    assert [np.isnan(r.sonar).tolist() for r in first] == [np.isnan(r.sonar).tolist() for r in again]


def test_a_kinect_blackout_brakes_the_chair_to_a_stop_and_it_drives_on_when_frames_return():
    blackout = fault(kind="kinect_blackout", at=3.0, duration=5.0)
    result, sim = fly(ROOM, LEG, Pose2D(0.0, 0.0, 0.0), chart=DEFAULT_CHART, faults=(blackout,))
    assert result.success, result.reason
    assert not sim.contacts
    speed = result.measured[:, 0]
    assert speed[(result.time > 2.0) & (result.time < 3.0)].min() > 0.2
    assert np.abs(speed[(result.time > 5.0) & (result.time < 8.0)]).max() < 0.02
    assert speed[result.time > 9.0].max() > 0.2


def test_a_positioning_fix_lost_for_20_s_does_not_stop_the_mission():
    lost = fault(kind="fix_nan", at=1.0, duration=20.0)
    result, sim = fly(ROOM, LEG, Pose2D(0.0, 0.0, 0.0), chart=DEFAULT_CHART, faults=(lost,))
    assert result.success, result.reason
    assert not sim.contacts and np.isfinite(result.estimate).all()

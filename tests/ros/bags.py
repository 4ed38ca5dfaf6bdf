"""Bags for the ROS tests: one scenario 1 run written by ``ateks run --bag``, and bags rewritten from
it with rosbags alone, as another program (a real chair's recorder) would write them."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from ateks.files.resources import REPO_ROOT
from ateks.record.tick import RunResult
from ateks.ros.bag_out import BagRecorder
from ateks.scenario import load_scenario
from ateks.session import run_scenario, sim_spec

STORE = get_typestore(Stores.ROS2_HUMBLE)
SCENARIO1 = REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml"
KINECT = (160, 120)


@dataclass(frozen=True)
class RecordedRun:
    bag: Path
    result: RunResult


def record_scenario1(folder: Path, *, points: bool = False) -> RecordedRun:
    """Scenario 1 at 160x120, flown with a bag recorder, as ``ateks run --bag`` flies it."""
    scenario = load_scenario(SCENARIO1)
    bag = folder / "scenario1-bag"
    recorder = BagRecorder(bag, sim_spec(scenario, KINECT), scenario.world, points=points)
    result, _ = run_scenario(scenario, kinect=KINECT, recorders=[recorder])
    return RecordedRun(bag, result)


#: (topic, message type, log time [ns], message) -> what to write instead: none, one or several.
Rewrite = Callable[[str, str, int, object], list[tuple[str, str, int, object]]]


def rewrite(source: Path, target: Path, change: Rewrite, *, until_ns: int | None = None,
            storage: StoragePlugin = StoragePlugin.MCAP) -> Path:  # fmt: skip
    """``source``'s messages through ``change`` into a new bag written by rosbags itself."""
    if target.exists():
        shutil.rmtree(target)
    connections: dict[str, object] = {}
    with AnyReader([source]) as reader, Writer(target, version=8, storage_plugin=storage) as writer:
        for connection, logged, raw in reader.messages():
            if until_ns is not None and logged > until_ns:
                break
            message = reader.deserialize(raw, connection.msgtype)
            for topic, kind, at, out in change(connection.topic, connection.msgtype, logged, message):
                if topic not in connections:
                    connections[topic] = writer.add_connection(topic, kind, typestore=STORE)
                writer.write(connections[topic], at, STORE.serialize_cdr(out, kind))
    return target


def same(topic: str, kind: str, logged: int, message: object) -> list:
    return [(topic, kind, logged, message)]

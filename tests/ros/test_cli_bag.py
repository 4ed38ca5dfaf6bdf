"""``ateks run --bag``: the bag is written next to the run's outputs; a bag folder that exists, or
--bag-points without --bag, is refused before anything flies."""

from __future__ import annotations

import json

from rosbags.highlevel import AnyReader
from typer.testing import CliRunner

from ateks.cli import app
from tests.ros.bags import SCENARIO1


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_run_with_bag_writes_a_bag_of_every_tick(tmp_path):
    done = invoke("run", SCENARIO1, "--kinect", "160x120", "--bag", tmp_path / "bag",
                  "--json", tmp_path / "metrics.json")  # fmt: skip
    assert done.exit_code == 0, done.output
    assert f"wrote {tmp_path / 'bag'}" in done.output
    ticks = round(json.loads((tmp_path / "metrics.json").read_text())["sim_time"] / 0.1) + 1
    with AnyReader([tmp_path / "bag"]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts["/odom"] == counts["/camera/depth/image_raw"] == ticks
    assert "/camera/depth/points" not in counts


def test_an_existing_bag_folder_or_points_without_a_bag_is_refused(tmp_path):
    (tmp_path / "old").mkdir()
    done = invoke("run", SCENARIO1, "--bag", tmp_path / "old", "--out", tmp_path / "runs")
    assert done.exit_code == 2 and "exists" in done.output and not (tmp_path / "runs").exists()
    done = invoke("run", SCENARIO1, "--bag-points", "--out", tmp_path / "runs")
    assert done.exit_code == 2 and "--bag" in done.output and not (tmp_path / "runs").exists()
    done = invoke("replay", tmp_path / "old", "--scenario", SCENARIO1, "--bag-out", tmp_path / "old")
    assert done.exit_code == 2 and "exists" in done.output

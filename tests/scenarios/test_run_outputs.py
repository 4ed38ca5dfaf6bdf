"""`ateks run`: outputs, exit codes, and what survives a failure or an interrupt."""

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import rerun.chunk as rc
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.resources import REPO_ROOT
from ateks.record.rerun_recorder import PER_TICK
from ateks.scenario import load_scenario
from ateks.session import Outputs, run_scenario

SCENARIO1 = REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml"
RERUN = Path(sys.executable).with_name("rerun")


def relocated(tmp_path, name, old, new):
    """Scenario 1 copied to ``tmp_path`` with its files named absolutely and ``old`` -> ``new``."""
    text = (SCENARIO1.read_text().replace(old, new)
            .replace("world: world.yaml", f"world: {SCENARIO1.parent / 'world.yaml'}")
            .replace("chart: ../../statecharts/ateks.yaml",
                     f"chart: {REPO_ROOT / 'statecharts' / 'ateks.yaml'}"))  # fmt: skip
    path = tmp_path / name
    path.write_text(text)
    return path


def rows_per_entity(path):
    rows = {}
    for chunk in rc.RrdReader(str(path)).stream():
        if "sim" in chunk.timeline_names:
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    return rows


def series(path, entity, column):
    """``(sim seconds, value)`` of one column of an entity, in time order."""
    rows = []
    for chunk in rc.RrdReader(str(path)).stream():
        if chunk.entity_path == entity and not chunk.is_static:
            batch = chunk.to_record_batch()
            rows += zip((t.total_seconds() for t in batch.column("sim").to_pylist()),
                        batch.column(column).to_pylist(), strict=True)  # fmt: skip
    return sorted(rows, key=lambda row: row[0])


def verify(path):
    done = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    result = CliRunner().invoke(app, ["run", str(SCENARIO1), "--out", str(out),
                                      "--kinect", "160x120"])  # fmt: skip
    return result, out / "scenario1-0"


def test_cli_run_writes_recording_figures_and_metrics(cli_run):
    result, folder = cli_run
    assert result.exit_code == 0, result.output
    assert "mission accomplished" in result.output
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["success"] and metrics["contacts"]["count"] == 0
    scenario = load_scenario(SCENARIO1)
    legs = [leg.node for leg in scenario.mission.legs if leg.node is not None]
    reached = metrics["nodes_reached"]
    assert [n for n in reached if n in legs] == legs  # every leg's node, in the mission's order
    assert list(reached.values()) == sorted(reached.values())
    assert 0 < reached[legs[-1]] <= metrics["sim_time"] < scenario.spec.time_limit
    assert metrics["real_time_factor"] == pytest.approx(metrics["sim_time"] / metrics["wall_time"],
                                                        rel=0.01)  # fmt: skip
    hops = [(scenario.start.x, scenario.start.y)] + [scenario.world.nodes[n] for n in reached]
    straight = sum(math.dist(a, b) for a, b in zip(hops, hops[1:], strict=False))
    assert 0.9 * straight <= metrics["path_length"] <= 1.5 * straight  # nodes pass within 0.3 m
    assert 0.05 < metrics["min_clearance"] < 1.0
    assert 0 <= metrics["rms_tracking_error_v"] < 0.2
    for figure in ("position.png", "behavior_outputs.png", "measured_velocities.png"):
        image = plt.imread(folder / "plots" / figure)
        assert image.shape[0] > 300 and image.shape[1] > 300
        assert len(np.unique(image.reshape(-1, image.shape[-1]), axis=0)) > 20  # drawn, not blank


def test_recording_has_every_entity_one_row_per_tick(cli_run):
    _, folder = cli_run
    metrics = json.loads((folder / "metrics.json").read_text())
    ticks = round(metrics["sim_time"] / 0.1) + 1
    rows = rows_per_entity(folder / "run.rrd")
    for entity in (*PER_TICK, "/chart/mission", "/chart/safety"):
        path = entity if entity.startswith("/") else f"/{entity}"
        assert rows.get(path) == ticks, f"{path}: {rows.get(path)} rows for {ticks} ticks"
    assert rows.get("/events", 0) >= 10  # one per chart event
    static = {c.entity_path for c in rc.RrdReader(str(folder / "run.rrd")).stream() if c.is_static}
    assert {
        "/world/map/boxes",
        "/world/map/nodes",
        "/world/path",
        "/world/chair/footprint",
    } <= static
    code, output = verify(folder / "run.rrd")
    assert code == 0, output


def test_recording_holds_the_run_tick_by_tick(tmp_path):
    """What a replay shows is what the run did: pose, commanded and measured speeds, chart state."""
    scenario = load_scenario(relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 4"))
    outputs = Outputs(tmp_path / "run.rrd", None, None)
    result, _ = run_scenario(scenario, outputs=outputs, kinect=(160, 120))
    recording = tmp_path / "run.rrd"
    ticks = len(result.time)
    for entity, column, expected in (
        ("/plots/v/command", "Scalars:scalars", result.command[:, 0]),
        ("/plots/v/measured", "Scalars:scalars", result.measured[:, 0]),
        ("/plots/w/command", "Scalars:scalars", result.command[:, 1]),
        ("/plots/w/measured", "Scalars:scalars", result.measured[:, 1]),
    ):
        rows = series(recording, entity, column)
        np.testing.assert_allclose([t for t, _ in rows], result.time, atol=1e-6)
        np.testing.assert_allclose([v[0] for _, v in rows], expected, atol=1e-6, err_msg=entity)
    assert not np.allclose(result.command[:, 0], result.measured[:, 0])  # the two can be told apart
    chair = series(recording, "/world/chair", "Transform3D:translation")
    np.testing.assert_allclose([v[0][:2] for _, v in chair], result.pose[:, :2], atol=1e-5)
    states = [v[0] for _, v in series(recording, "/chart/mission", "StateChange:state")]
    assert len(states) == ticks and states[0].startswith("move_in_room")


def test_same_seed_same_run_and_recording_across_processes(tmp_path):
    """Sensor noise, positioning noise and physics repeat exactly for a seed in a fresh process."""
    short = relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 5")
    ateks = str(Path(sys.executable).with_name("ateks"))

    def fly(seed, folder):
        done = subprocess.run([ateks, "run", str(short), "--seed", str(seed), "--kinect", "160x120",
                               "--out", str(tmp_path / folder)], capture_output=True, text=True)  # fmt: skip
        assert done.returncode == 1 and "mission failed: timeout" in done.stderr, done.stderr
        run = tmp_path / folder / f"scenario1-{seed}"
        metrics = json.loads((run / "metrics.json").read_text())
        for clock in ("wall_time", "real_time_factor"):
            metrics.pop(clock)
        recorded = [series(run / "run.rrd", entity, column) for entity, column in (
            ("/world/chair", "Transform3D:translation"), ("/plots/v/measured", "Scalars:scalars"),
            ("/world/chair/sonar", "LineStrips3D:strips"))]  # fmt: skip
        return metrics, recorded

    first, again, other = fly(3, "a"), fly(3, "b"), fly(4, "c")
    assert first == again
    assert first[1][0] != other[1][0]


def test_bad_scenario_exits_2_with_its_line(tmp_path):
    bad = relocated(
        tmp_path, "bad.yaml", "kind: move_in_room, node: 2", "kind: move_in_room, node: 99"
    )
    line = next(n for n, text in enumerate(bad.read_text().splitlines(), 1) if "node: 99" in text)
    column = bad.read_text().splitlines()[line - 1].index("99") + 1
    result = CliRunner().invoke(app, ["run", str(bad), "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert f"{bad}:{line}:{column}:" in result.output and "no node '99'" in result.output
    assert "Traceback" not in result.output


def test_failed_mission_exits_1_and_keeps_its_outputs(tmp_path):
    short = relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 3")
    result = CliRunner().invoke(
        app, ["run", str(short), "--out", str(tmp_path), "--kinect", "160x120"]
    )
    assert result.exit_code == 1
    assert "mission failed: timeout" in result.output
    folder = tmp_path / "scenario1-0"
    assert json.loads((folder / "metrics.json").read_text())["reason"].startswith("timeout")
    assert verify(folder / "run.rrd")[0] == 0


def test_interrupted_run_still_leaves_a_valid_recording_and_metrics(tmp_path):
    scenario = load_scenario(SCENARIO1)
    outputs = Outputs(tmp_path / "run.rrd", None, tmp_path / "metrics.json")

    def interrupt(tick):
        if tick.time >= 2.0:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_scenario(scenario, outputs=outputs, progress=interrupt, kinect=(160, 120))
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["reason"] == "interrupted" and metrics["sim_time"] == pytest.approx(2.0)
    assert metrics["interrupted"] is True
    assert verify(tmp_path / "run.rrd")[0] == 0
    assert rows_per_entity(tmp_path / "run.rrd")["/world/chair"] == 21


@pytest.mark.parametrize("signal_number, exit_code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_mid_run_exits_128_plus_it_and_leaves_outputs_marked_interrupted(
        tmp_path, signal_number, exit_code):  # fmt: skip
    process = subprocess.Popen(
        [str(Path(sys.executable).with_name("ateks")), "run", str(SCENARIO1), "--kinect", "160x120", "--out",
         str(tmp_path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    recording = tmp_path / "scenario1-0" / "run.rrd"
    deadline = time.monotonic() + 120
    while not (recording.exists() and recording.stat().st_size > 200_000):
        assert time.monotonic() < deadline and process.poll() is None, process.communicate()
        time.sleep(0.2)
    process.send_signal(signal_number)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == exit_code, stderr
    assert "Traceback" not in stderr and f"interrupted by {signal_number.name}" in stderr
    assert f"wrote {recording}" in stdout and f"wrote {tmp_path / 'scenario1-0' / 'metrics.json'}" in stdout
    metrics = json.loads((tmp_path / "scenario1-0" / "metrics.json").read_text())
    assert metrics["interrupted"] is True and not metrics["success"]
    assert 0 < metrics["sim_time"] < 60
    assert verify(recording)[0] == 0


def test_the_recording_shows_each_wish_the_driver_the_leg_the_sonar_and_a_growing_path(tmp_path):
    scenario = load_scenario(relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 9"))
    recording = tmp_path / "run.rrd"
    result, _ = run_scenario(scenario, outputs=Outputs(recording, None, None), kinect=(160, 120))
    drivers = dict(zip(np.round(result.time, 3), result.drivers, strict=True))
    command = dict(zip(np.round(result.time, 3), result.command[:, 0], strict=True))
    approach = series(recording, "/plots/v/wish/approach", "Scalars:scalars")
    assert len(approach) > 20
    for time_s, value in approach:  # the winner's wish is the command
        if drivers[round(time_s, 3)] == "approach":
            assert value[0] == pytest.approx(command[round(time_s, 3)])
    driven = [v[0] for _, v in series(recording, "/chart/driver", "StateChange:state")]
    assert driven == [d or "-" for d in result.drivers]
    legs = [v[0] for _, v in series(recording, "/chart/leg", "StateChange:state")]
    assert legs[0] == "1/7 move_in_room" and "2/7 doorway_passing" in legs
    front = [v[0] for _, v in series(recording, "/plots/sonar/front", "Scalars:scalars")]
    assert len(front) == len(result.time) and all(math.isnan(r) or 0 < r <= 6.5 for r in front)
    path = series(recording, "/world/path", "LineStrips3D:strips")
    lengths = [len(strips[0]) for _, strips in path]
    assert lengths == sorted(lengths) and lengths[0] < lengths[-1]  # it grows with time
    assert path[-1][0] == pytest.approx(result.time[-1])
    np.testing.assert_allclose(np.array(path[-1][1][0])[:, :2], result.pose[:, :2], atol=1e-5)


def test_rerun_points_thins_the_recorded_cloud(tmp_path):
    short = relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 1")
    sizes = {}
    for stride in (50, 500):
        recording = tmp_path / f"run{stride}.rrd"
        done = CliRunner().invoke(app, ["run", str(short), "--kinect", "160x120", "--rerun", str(recording),
                                        "--rerun-points", str(stride)])  # fmt: skip
        assert done.exit_code == 1, done.output  # the 1 s time limit
        points = series(recording, "/world/chair/kinect/points", "Points3D:positions")
        sizes[stride] = sum(len(cloud) for _, cloud in points)
    assert sizes[50] == pytest.approx(10 * sizes[500], rel=0.05)


def test_the_recording_shows_the_legs_goal_its_control_points_and_the_three_forces(tmp_path):
    from ateks.perception import PerceptionParams

    scenario = load_scenario(relocated(tmp_path, "short.yaml", "time_limit: 300", "time_limit: 9"))
    recording = tmp_path / "run.rrd"
    result, _ = run_scenario(scenario, outputs=Outputs(recording, None, None), kinect=(160, 120))
    goals = series(recording, "/world/goal", "Points3D:positions")
    first_leg = [g for t, g in goals if t < 7.0 and g]
    assert first_leg and all(np.allclose(g[0][:2], (4.0, 4.4)) for g in first_leg)  # node 2
    controls = [c for t, c in series(recording, "/world/control_points", "Points3D:positions") if c]
    door = [c for c in controls if len(c) == 2]
    assert door and np.allclose(sorted(p[1] for p in door[0]), (5.0, 7.0), atol=1e-6)  # 1 m off door-a
    forces = series(recording, "/world/chair/forces", "Arrows3D:vectors")
    labels = series(recording, "/world/chair/forces", "Arrows3D:labels")
    assert labels[0][1] == ["attraction", "repulsion", "resultant"] and len(forces) == len(result.time)
    weights = PerceptionParams()
    for _, (pull, push, total) in forces:
        assert np.hypot(*pull[:2]) == pytest.approx(1.0, abs=1e-6) or not any(pull)
        bounded = np.array(push[:2]) / max(1.0, float(np.hypot(*push[:2])))
        expected = weights.attraction_weight * np.array(pull[:2]) + weights.repulsion_weight * bounded
        np.testing.assert_allclose(total[:2], expected, atol=1e-5)

"""`ateks run`: outputs, exit codes, and what survives a failure or an interrupt."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rerun.chunk as rc
from typer.testing import CliRunner

from ateks.cli import app
from ateks.record.rerun_recorder import PER_TICK
from ateks.resources import REPO_ROOT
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


def verify(path):
    done = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    result = CliRunner().invoke(app, ["run", str(SCENARIO1), "--out", str(out)])
    return result, out / "scenario1-0"


def test_cli_run_writes_recording_figures_and_metrics(cli_run):
    result, folder = cli_run
    assert result.exit_code == 0, result.output
    assert "mission accomplished" in result.output
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["success"] and metrics["contacts"]["count"] == 0
    for key in ("sim_time", "wall_time", "real_time_factor", "path_length", "nodes_reached",
                "min_clearance", "rms_tracking_error_v", "transitions", "corridor"):  # fmt: skip
        assert key in metrics
    for figure in ("position.png", "behavior_outputs.png", "measured_velocities.png"):
        assert (folder / "plots" / figure).read_bytes()[:4] == b"\x89PNG"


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


def test_bad_scenario_exits_2_with_its_line(tmp_path):
    bad = relocated(
        tmp_path, "bad.yaml", "kind: move_in_room, node: 2", "kind: move_in_room, node: 99"
    )
    result = CliRunner().invoke(app, ["run", str(bad), "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert f"{bad}:" in result.output and "no node '99'" in result.output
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

    def interrupt(t):
        if t >= 2.0:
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
    metrics = json.loads((tmp_path / "scenario1-0" / "metrics.json").read_text())
    assert metrics["interrupted"] is True and not metrics["success"]
    assert 0 < metrics["sim_time"] < 60
    assert verify(recording)[0] == 0

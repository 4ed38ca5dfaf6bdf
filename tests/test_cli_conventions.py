"""The CLI behaves like the tools a robotics user runs daily: `--version`, `-h` everywhere,
`--quiet`/`--verbose`, `--json`, a word per leg in a log, completion, files named by their kind."""

import json
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.resources import REPO_ROOT


def test_version_prints_the_installed_version():
    done = CliRunner().invoke(app, ["--version"])
    assert done.exit_code == 0 and done.output == f"ateks {version('ateks')}\n"


@pytest.mark.parametrize("command", [[], ["run"], ["import", "rosmap"], ["bench", "nav"]])
def test_h_is_help_for_every_command(command):
    short, long = (CliRunner().invoke(app, [*command, flag]) for flag in ("-h", "--help"))
    assert short.exit_code == long.exit_code == 0
    assert short.output == long.output and "Usage: " in short.output


SCENARIO1 = REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml"
CHART = REPO_ROOT / "statecharts" / "ateks.yaml"


def invoke(*args):
    done = CliRunner().invoke(app, list(map(str, args)))
    return done.exit_code, done.stdout, done.stderr


def test_a_file_of_the_wrong_kind_is_named_by_its_kind():
    code, _, err = invoke("chart", "diagram", SCENARIO1)
    assert code == 2 and "this is a scenario file, not a chart; its chart is '../../statecharts/ateks.yaml'" in err
    code, _, err = invoke("run", CHART)
    assert code == 2 and "this is a chart file, not a scenario" in err
    code, _, err = invoke("draw", CHART)
    assert code == 2 and "this is a chart file, not a world" in err


def test_check_json_reports_each_file_and_exits_2_on_a_problem(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("chart: t\nstates:\n  go: {behavior: trun}\n")
    code, out, _ = invoke("check", "--json", SCENARIO1, bad)
    report = json.loads(out)
    assert code == 2 and [entry["ok"] for entry in report] == [True, False]
    assert report[0]["kind"] == "scenario"
    problem = report[1]["problems"][0]
    assert (problem["line"], problem["path"]) == (3, "states.go.behavior")
    assert "unknown behavior 'trun'" in problem["message"]


def test_bench_json_prints_the_figures_as_one_object():
    code, out, _ = invoke("bench", "--json", "sensors", "--repeats", "5")
    figures = json.loads(out)
    assert code == 0 and figures["kinect_160x120_ms"] > 0


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """scenario 1 at 160x120 without a terminal: quiet, normal and with the metrics on stdout."""
    folder = tmp_path_factory.mktemp("runs")
    base = [sys.executable, "-c", "from ateks.cli import app; app()"]
    fly = [str(SCENARIO1), "--kinect", "160x120", "--out", str(folder)]
    return {name: subprocess.run([*base, *flags, "run", *fly, *tail], capture_output=True, text=True)
            for name, flags, tail in (("normal", [], []), ("quiet", ["-q"], []),
                                      ("json", [], ["--json", "-"]), ("verbose", ["-v"], []))}  # fmt: skip


def test_a_run_without_a_terminal_says_each_leg_as_it_starts(runs):
    done = runs["normal"]
    assert done.returncode == 0
    legs = [line for line in done.stderr.splitlines() if ": leg " in line]
    assert legs[0] == "scenario1 seed 0: leg 1/7 move_in_room at 0.0 s"
    assert len(legs) == 7 and legs[-1].startswith("scenario1 seed 0: leg 7/7 move_in_room at ")
    assert done.stdout.splitlines()[-1] == "mission accomplished"


def test_quiet_says_nothing_when_all_is_well_and_verbose_says_each_event(runs):
    assert runs["quiet"].returncode == 0 and runs["quiet"].stdout == "" and runs["quiet"].stderr == ""
    events = [line for line in runs["verbose"].stderr.splitlines() if line.endswith("(decide)")]
    assert events[0].split() == ["0.00", "s", "start_move_in_room", "(decide)"]


def test_json_dash_puts_the_metrics_and_only_them_on_stdout(runs):
    done = runs["json"]
    metrics = json.loads(done.stdout)
    assert done.returncode == 0 and metrics["success"] is True and metrics["scenario"] == "scenario1"
    assert "mission accomplished" in done.stderr


def test_help_shows_no_paths_of_the_checkout_and_no_rst_markup():
    for command in (["figure"], ["run"], ["check"], ["bench", "scenario"], ["chart", "diagram"]):
        code, out, _ = invoke(*command, "--help")
        assert code == 0 and str(REPO_ROOT) not in out and "``" not in out, command


def test_shell_completion_can_be_installed():
    code, out, _ = invoke("--help")
    assert "--install-completion" in out and "--show-completion" in out


def test_a_built_in_file_is_named_by_its_short_name(tmp_path, monkeypatch):
    """`ateks run teknopark/scenario1` from any folder, as a wheel install is used."""
    from ateks.files.resources import WORLDS, builtin

    assert builtin(Path("teknopark/scenario1")) == WORLDS / "teknopark" / "scenario1.yaml"
    assert builtin(Path("teknopark/world.yaml")) == WORLDS / "teknopark" / "world.yaml"
    mine = tmp_path / "teknopark" / "scenario1.yaml"
    mine.parent.mkdir()
    mine.write_text("name: mine\n")
    monkeypatch.chdir(tmp_path)
    assert builtin(Path("teknopark/scenario1.yaml")) == Path("teknopark/scenario1.yaml")  # a file there wins
    assert builtin(Path("teknopark/nothing")) == Path("teknopark/nothing")  # reported as given
    code, out, err = invoke("check", "teknopark/scenario2")
    assert code == 0, err

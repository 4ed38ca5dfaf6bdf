"""`ateks sweep` on the local pool: a row per run, resumable, error rows for runs that fail to fly
or take their worker down, and a summary with Wilson intervals."""

import csv
import json
import os

import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.resources import REPO_ROOT
from ateks.sweep.local import fly_local, load_rows
from ateks.sweep.plan import Config, Run, grid, parse_seeds
from ateks.sweep.table import save_success_figure, summarise, wilson

SCENARIO1 = REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml"
WALL = ("wall_time", "real_time_factor")


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    done = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--seeds", "0-1", "--kinect", "160x120",
                                    "--jobs", "2", "--out", str(out)])
    return done, out


def test_a_sweep_writes_a_row_per_run_a_summary_and_a_figure(swept):
    done, out = swept
    assert done.exit_code == 0, done.output
    table = pq.read_table(out / "runs.parquet").to_pylist()
    assert [row["seed"] for row in table] == [0, 1]
    assert all(row["success"] and row["contacts"] == 0 and row["status"] == "flown" for row in table)
    assert table[0]["refly"] == f"ateks run {SCENARIO1} --seed 0 --kinect 160x120"
    assert table[0]["sim_time"] > 30 and table[0]["min_clearance"] > 0
    (summary,) = list(csv.DictReader((out / "summary.csv").open()))
    assert (summary["runs"], summary["successes"], summary["success_rate"]) == ("2", "2", "1.0000")
    assert float(summary["success_low95"]) == pytest.approx(wilson(2, 2)[0], abs=1e-4)
    assert (out / "success.png").stat().st_size > 5000
    assert "scenario1 160x120: 2/2 accomplished (0.34-1.00), contacts in 0, errors 0" in done.stdout


def test_resume_flies_only_the_missing_rows_and_gets_the_same_row(swept):
    _, out = swept
    rows = out / "rows"
    before = json.loads((rows / next(p.name for p in rows.glob("*seed1.json"))).read_text())
    (rows / f"{before['key']}.json").unlink()
    again = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--seeds", "0-1", "--kinect", "160x120",
                                     "--jobs", "1", "--out", str(out)])
    assert again.exit_code == 2 and "holds rows of a sweep already: add --resume" in again.output
    resumed = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--seeds", "0-1", "--kinect", "160x120",
                                       "--jobs", "1", "--out", str(out), "--resume"])
    assert resumed.exit_code == 0, resumed.output
    assert "2 runs, 1 to fly on 1 worker(s)" in resumed.output
    after = load_rows(rows)[before["key"]]
    assert {k: v for k, v in after.items() if k not in WALL} == {k: v for k, v in before.items() if k not in WALL}


def raise_for_seed_one(run):
    """A flyer for the pool test: seed 1 raises, seed 2 kills its worker, others give a row."""
    from ateks.sweep.fly import base_row

    if run.seed == 1:
        raise RuntimeError("boom")
    if run.seed == 2:
        os._exit(9)
    return {**base_row(run), "status": "flown", "success": True, "contacts": 0, "reason": "ok"}


def test_a_run_that_raises_or_kills_its_worker_is_an_error_row_and_the_sweep_goes_on(tmp_path):
    runs = [Run(Config("somewhere.yaml"), seed) for seed in range(5)]
    rows = []
    fly_local(runs, tmp_path, 2, rows.append, flyer=raise_for_seed_one)
    saved = load_rows(tmp_path)
    assert sorted(saved) == sorted(run.key for run in runs) and len(rows) == 5
    by_seed = {row["seed"]: row for row in saved.values()}
    assert by_seed[1]["status"] == "error" and "RuntimeError: boom" in by_seed[1]["reason"]
    assert by_seed[2]["status"] == "error" and "its worker died" in by_seed[2]["reason"]
    assert all(by_seed[seed]["success"] for seed in (0, 3, 4))


def test_a_run_that_fails_to_load_is_an_error_row_with_the_command_to_fly_it_again(tmp_path):
    from ateks.sweep.fly import fly

    row = fly(Run(Config(str(tmp_path / "gone.yaml"), (160, 120)), 3))
    assert row["status"] == "error" and row["reason"].startswith("error: InputError: ")
    assert row["refly"] == f"ateks run {tmp_path / 'gone.yaml'} --seed 3 --kinect 160x120"


def test_seeds_configs_and_intervals():
    assert parse_seeds("0-3,7,5-5") == [0, 1, 2, 3, 5, 7]
    for bad in ("3-1", "a", "0-200000", ""):
        with pytest.raises(ValueError):
            parse_seeds(bad)
    runs = grid(["a.yaml", "b.yaml"], [0, 1], [None, (160, 120)], [("sonar_dropout:probability=0.3",)])
    assert len(runs) == 8 and len({run.key for run in runs}) == 8
    assert runs[2].config.label == "a 160x120 sonar_dropout:probability=0.3"
    assert runs[2].config.refly(1).endswith("--kinect 160x120 --fault sonar_dropout:probability=0.3")
    assert wilson(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson(10, 10) == pytest.approx((0.7225, 1.0), abs=1e-4)
    summary = summarise([{"config": "c", "label": "c", "success": True, "contacts": 0},
                         {"config": "c", "label": "c", "success": False, "contacts": 2, "status": "error"}])
    assert summary[0]["contact_rate"] == 0.5 and summary[0]["errors"] == 1


def test_a_profile_axis_names_its_runs_and_leaves_older_ids_alone():
    plain = grid(["a.yaml"], [0], [None], [()])
    both = grid(["a.yaml"], [0], [None], [()], ["paper", None])
    assert both[1].key == plain[0].key  # the scenario's own profile: the id of a sweep without one
    assert both[0].key != plain[0].key
    assert both[0].config.label == "a profile=paper"
    assert both[0].config.refly(3) == "ateks run a.yaml --seed 3 --profile paper"


def test_a_sweep_where_every_run_succeeds_draws_its_figure(tmp_path):
    """Wilson's upper bound at 10 of 10 is 1 - 1e-16: the error bar must not go negative."""
    rows = [{"config": "c", "label": "c", "success": True, "contacts": 0} for _ in range(10)]
    assert save_success_figure(summarise(rows), tmp_path / "s.png").stat().st_size > 0


def test_bad_input_is_refused_before_anything_flies(tmp_path):
    done = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--seeds", "9-1", "--out", str(tmp_path)])
    assert done.exit_code == 2 and "ends before it starts" in done.output
    chart = REPO_ROOT / "statecharts" / "ateks.yaml"
    done = CliRunner().invoke(app, ["sweep", str(chart), "--out", str(tmp_path)])
    assert done.exit_code == 2 and "this is a chart file, not a scenario" in done.output
    done = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--fault", "sonar_stuck:sonar=nose",
                                    "--out", str(tmp_path)])
    assert done.exit_code == 2 and "--fault 1: sonar" in done.output
    assert not (tmp_path / "rows").exists()


SPEC = """\
sweep: small
scenarios: [SCENARIO]
seeds: 0-3
kinect: [160x120, 640x480]
faults: [[], ["sonar_dropout:probability=0.3"]]
"""


def write_spec(tmp_path, text=SPEC):
    path = tmp_path / "sweep.yaml"
    path.write_text(text.replace("SCENARIO", str(SCENARIO1)))
    return path


def test_a_sweep_file_is_a_grid_or_a_seeded_sample_of_one(tmp_path):
    from ateks.sweep.spec import load_sweep

    plan = load_sweep(write_spec(tmp_path))
    assert len(plan.runs) == 16 and len({run.config for run in plan.runs}) == 4
    sampled = load_sweep(write_spec(tmp_path, SPEC + "sample: {count: 5, seed: 3}\n")).runs
    assert len(sampled) == 5 and sampled == load_sweep(write_spec(tmp_path, SPEC + "sample: {count: 5, seed: 3}\n")).runs
    assert sampled != load_sweep(write_spec(tmp_path, SPEC + "sample: {count: 5, seed: 4}\n")).runs


@pytest.mark.parametrize("change, where", [
    (("kinect: [160x120, 640x480]", "kinect: [160x120, big]"), "4:9: kinect: a resolution is WIDTHxHEIGHT"),
    (("seeds: 0-3", "seeds: 3-0"), "3:8: seeds: seed range '3-0' ends before it starts"),
    (("probability=0.3", "probabilty=0.3"), "5:15: faults.1.0: 'sonar_dropout:probabilty=0.3': probability: "
                                              "Field required; probabilty: Extra inputs are not permitted"),
    (("[SCENARIO]", "[nowhere.yaml]"), "2:13: scenarios.0: no such file"),
])  # fmt: skip
def test_a_bad_sweep_file_is_located(tmp_path, change, where):
    path = write_spec(tmp_path, SPEC.replace(*change))
    done = CliRunner().invoke(app, ["check", str(path)])
    assert done.exit_code == 2 and f"{path}:{where}" in done.output, done.output


def test_the_cli_flies_a_sweep_file_and_refuses_axes_given_twice(tmp_path):
    spec = write_spec(tmp_path, SPEC.replace("kinect: [160x120, 640x480]", "kinect: [160x120]")
                      + "sample: {count: 1, seed: 0}\n")
    twice = CliRunner().invoke(app, ["sweep", str(spec), "--seeds", "0-1", "--out", str(tmp_path / "a")])
    assert twice.exit_code == 2 and "is a sweep file: write --seeds in it" in twice.output
    done = CliRunner().invoke(app, ["sweep", str(spec), "--jobs", "1", "--out", str(tmp_path / "b")])
    assert done.exit_code == 0, done.output
    assert "1 runs, 1 to fly on 1 worker(s)" in done.output
    assert len(pq.read_table(tmp_path / "b" / "runs.parquet")) == 1


def test_the_profile_comparison_groups_by_scenario_and_profile_and_reads_accomplished_runs():
    from ateks.sweep.compare import comparison, markdown

    def row(profile, success, time, ratio, stops=1, lateral=0.01):
        return {"scenario": "w/scenario1.yaml", "profile": profile, "success": success,
                "contacts": 0 if success else 1, "sim_time": time, "path_length": 20.0,
                "min_clearance": 0.1 if success else 0.0, "corridor_lateral_std": lateral,
                "oscillation_per_m": 0.5, "stopping_hand_overs": stops, "lowest_speed_ratio": ratio}  # fmt: skip

    rows = [row("paper", True, 90.0, 0.8), row("paper", False, 300.0, 0.3),
            row("default", True, 70.0, 0.9, stops=2), row("default", True, 72.0, None, stops=1)]
    paper, default = comparison(rows)
    assert (paper["scenario"], paper["profile"], paper["runs"], paper["successes"]) == ("scenario1", "paper", 2, 1)
    assert paper["time"] == 90.0  # the failed run's 300 s is not a mission time
    assert paper["contacts"] == 1 and paper["min_clearance"] == 0.0 and paper["lowest_speed_ratio"] == 0.3
    assert default["stopping_hand_overs"] == 1.5 and default["lowest_speed_ratio"] == 0.9
    table = markdown([paper, default]).splitlines()
    assert len(table) == 4 and table[2].startswith("| scenario1 | paper | 2 | 0.50 (")
    assert table[3].split(" | ")[-1] == "0.90 |"


def test_compare_refuses_an_unknown_profile(tmp_path):
    done = CliRunner().invoke(app, ["compare", str(SCENARIO1), "--profiles", "paper,papier",
                                    "--out", str(tmp_path / "c")])  # fmt: skip
    assert done.exit_code == 2 and "known profiles" in done.output


def test_the_cli_refuses_an_unknown_backend(tmp_path):
    done = CliRunner().invoke(app, ["sweep", str(SCENARIO1), "--backend", "slurm", "--out", str(tmp_path / "s")])
    assert done.exit_code == 2 and "choose local or ray" in done.output
    assert not (tmp_path / "s").exists()

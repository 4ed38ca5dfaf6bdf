"""Sweeps over generated worlds: each world of a family flown over the seeds, one summary per
family, and a row's command that draws the same world and flies the same run again."""

import shlex

import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from ateks.cli import app
from ateks.generate.families import family_params, generate_world, option_text
from ateks.sweep.fly import fly
from ateks.sweep.plan import Config, GeneratedWorlds, Run, grid


def test_a_family_is_a_configuration_whose_runs_are_worlds_times_seeds():
    wide = GeneratedWorlds("office", (3, 4), ("door_width=0.9,1.0",))
    runs = grid(["a.yaml"], [0, 1], [(160, 120)], [()], generated=[wide, GeneratedWorlds("office", (3,))])
    assert [(run.config.stem, run.world, run.seed) for run in runs] == [
        ("a", None, 0), ("a", None, 1),
        ("office", 3, 0), ("office", 3, 1), ("office", 4, 0), ("office", 4, 1),
        ("office", 3, 0), ("office", 3, 1)]  # fmt: skip
    assert len({run.key for run in runs}) == 8
    assert len({run.config.id for run in runs}) == 3  # the options are part of what a config is
    assert runs[2].config.label == "office door_width=0.9,1.0 160x120"
    assert runs[5].refly == ("ateks generate office --seed 4 -o office-4 --door-width 0.9,1.0 && "
                             "ateks run office-4/scenario.yaml --seed 1 --kinect 160x120")  # fmt: skip
    assert runs[0].key == grid(["a.yaml"], [0], [(160, 120)], [()])[0].key  # file runs keep their keys


def test_options_are_the_ones_ateks_generate_takes_and_keep_every_digit():
    assert option_text("door_width", [0.8123456789, 1]) == "door_width=0.8123456789,1.0"
    assert family_params("office", ["door_width=0.8123456789,1.0"]).door_width == (0.8123456789, 1.0)
    assert family_params("clutter", ["density=0.3"]).density == 0.3
    with pytest.raises(ValueError, match="shop takes no option 'density' \\(options: none\\)"):
        family_params("shop", ["density=0.3"])
    with pytest.raises(ValueError, match="door_width: low 1.0 above high 0.8"):
        family_params("office", ["door_width=1.0,0.8"])
    with pytest.raises(ValueError, match="unknown world generator 'mall'"):
        generate_world("mall", 0)


def test_a_fault_naming_what_a_generated_world_lacks_is_an_error_row():
    row = fly(Run(Config("", (160, 120), ("kinect_blackout:door=nowhere",), generator="clutter"), 0, 2))
    assert row["status"] == "error" and "no door 'nowhere'" in row["reason"]
    assert (row["world"], row["generator"], row["scenario"]) == (2, "clutter", "")


def test_a_generated_sweep_flies_each_world_and_its_row_command_flies_it_again(tmp_path, monkeypatch):
    out = tmp_path / "sweep"
    done = CliRunner().invoke(app, ["sweep", "--generate", "clutter:4-5", "--seeds", "1",
                                    "--kinect", "160x120", "--jobs", "2", "--out", str(out)])
    assert done.exit_code == 0, done.output
    assert "clutter 160x120 world 5 seed 1" in done.output
    assert "clutter 160x120: 2/2 accomplished" in done.output
    rows = pq.read_table(out / "runs.parquet").to_pylist()
    assert [(row["world"], row["seed"], row["status"]) for row in rows] == [(4, 1, "flown"), (5, 1, "flown")]
    assert len({row["config"] for row in rows}) == 1
    generate, run = (shlex.split(part) for part in rows[1]["refly"].split(" && "))
    monkeypatch.chdir(tmp_path)
    assert CliRunner().invoke(app, generate[1:]).exit_code == 0
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    scenario_file, seed, kinect = run[2], int(run[run.index("--seed") + 1]), run[run.index("--kinect") + 1]
    result, metrics = run_scenario(load_scenario(tmp_path / scenario_file), seed=seed,
                                   kinect=tuple(int(part) for part in kinect.split("x")))  # fmt: skip
    assert result.success == rows[1]["success"]
    assert float(result.time[-1]) == rows[1]["sim_time"]
    assert metrics.path_length == rows[1]["path_length"]


def test_bad_generated_worlds_are_refused_with_where_they_are_written(tmp_path):
    done = CliRunner().invoke(app, ["sweep", "--generate", "mall:0-3", "--out", str(tmp_path / "a")])
    assert done.exit_code == 2 and "FAMILY one of office, clutter, shop" in done.output
    done = CliRunner().invoke(app, ["sweep", "--generate", "shop:3-1", "--out", str(tmp_path / "a")])
    assert done.exit_code == 2 and "ends before it starts" in done.output
    done = CliRunner().invoke(app, ["sweep", "--out", str(tmp_path / "a")])
    assert done.exit_code == 2 and "--generate FAMILY:WORLDS" in done.output
    spec = tmp_path / "sweep.yaml"
    spec.write_text("sweep: gen\ngenerated:\n  - {family: office, worlds: 0-2, options: {door_with: 0.8}}\n"
                    "  - {family: offise}\n")
    done = CliRunner().invoke(app, ["check", str(spec)])
    assert done.exit_code == 2
    assert f"{spec}:3:5: generated.0: office takes no option 'door_with'" in done.output
    assert f"{spec}:4:14: generated.1.family: unknown world generator 'offise'" in done.output
    assert not (tmp_path / "a").exists()

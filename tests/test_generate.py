"""World generators: ordinary files that pass `ateks check`, deterministic, as wide as promised."""

import math

import pytest

from ateks.bench.nav import NavCase, summarise
from ateks.generate import (
    ClutterParams,
    NotPassable,
    OfficeParams,
    ShopParams,
    generate_clutter,
    generate_office,
    generate_shop,
)
from ateks.generate.route import clearance_map, widest_route
from ateks.scenario import load_scenario
from ateks.sim.world import WorldFile


@pytest.mark.parametrize("seed", range(6))
def test_office_files_load_and_doors_stay_in_the_range(tmp_path, seed):
    generated = generate_office(seed, OfficeParams(door_width=(0.80, 0.85)))
    _, scenario_path = generated.write(tmp_path)
    scenario = load_scenario(scenario_path)
    assert all(0.80 <= d.width <= 0.85 for d in scenario.world.doors)
    kinds = [leg.kind for leg in scenario.mission.legs]
    assert kinds[:2] == ["move_in_room", "doorway_passing"]
    assert kinds[-2:] == ["doorway_passing", "move_in_room"]


def test_generators_are_deterministic():
    assert generate_office(3).world == generate_office(3).world
    assert generate_clutter(3).world == generate_clutter(3).world
    assert generate_office(3).world != generate_office(4).world


@pytest.mark.parametrize("seed", range(4))
def test_clutter_rooms_leave_the_margin_they_report(tmp_path, seed):
    params = ClutterParams(density=0.35, min_side_margin=0.2)
    generated = generate_clutter(seed, params)
    _, scenario_path = generated.write(tmp_path)
    scenario = load_scenario(scenario_path)
    assert generated.stats["side_margin"] >= 0.2
    assert math.isclose(generated.stats["narrowest_gap"], 2 * generated.stats["side_margin"] + 0.65,
                        abs_tol=0.002)
    start, goal = scenario.world.nodes["start"], scenario.world.nodes["goal"]
    assert math.dist(start, goal) == pytest.approx(params.leg_length, abs=1e-3)


@pytest.mark.parametrize("seed", range(4))
def test_shop_aisles_stay_in_the_range_and_the_goal_mission_plans_narrow_legs(tmp_path, seed):
    generated = generate_shop(seed, ShopParams(aisle_width=(1.0, 1.1)))
    _, scenario_path = generated.write(tmp_path)
    scenario = load_scenario(scenario_path)
    shelves = sorted((wall for wall in scenario.world.walls if wall.name.startswith("shelf-")),
                     key=lambda wall: wall.points[0][0])  # fmt: skip
    faces = [(w.points[0][0] - w.thickness / 2, w.points[0][0] + w.thickness / 2) for w in shelves]
    gaps = [right[0] - left[1] for left, right in zip(faces, faces[1:], strict=False)]
    assert all(1.0 - 1e-3 <= gap <= 1.1 + 1e-3 for gap in gaps)
    assert generated.stats["narrowest_aisle"] >= 1.0 - 1e-3
    legs = scenario.mission.legs
    assert [leg.kind for leg in legs] == ["move_in_room"] and legs[0].min_distance == 0.06
    assert generate_shop(seed).world == generate_shop(seed).world


def test_widest_route_finds_the_gap_between_two_pillars():
    world = WorldFile.model_validate({"name": "gap", "cylinders": [
        {"center": [2.0, -0.75], "radius": 0.25}, {"center": [2.0, 0.75], "radius": 0.25}],
        "walls": [{"points": [[0, -1.5], [4, -1.5]]}, {"points": [[0, 1.5], [4, 1.5]]}]})  # fmt: skip
    clearance = clearance_map(world, (0.0, -1.4), (4.0, 1.4))
    bottleneck, route = widest_route(clearance, (0.3, 0.0), (3.7, 0.0))
    assert bottleneck == pytest.approx(0.5, abs=0.04)  # half the 1.0 m gap between the pillars
    assert abs(route[len(route) // 2][1]) < 0.1  # through the middle of the gap


def test_an_impassable_density_is_a_clear_error():
    with pytest.raises(NotPassable, match="min_side_margin"):
        generate_clutter(0, ClutterParams(density=3.0, attempts=3))


def test_bench_command_refiles_one_case_and_rates_add_up():
    case = NavCase("clutter", 7, pose_noise=True, kinect=(160, 120), density=0.3)
    assert case.command() == ("ateks bench nav --set clutter --count 1 --seed 7 --pose-noise "
                              "--kinect 160x120 --density 0.3")  # fmt: skip
    from ateks.bench.nav import NavOutcome

    outcomes = [NavOutcome(case, True, False, "ok", 10.0, {}),
                NavOutcome(case, False, True, "collision", 5.0, {}),
                NavOutcome(case, False, False, "failure state", 7.0, {})]  # fmt: skip
    rates = summarise(outcomes)
    assert rates["success_rate"] + rates["contact_rate"] + rates["stuck_rate"] == pytest.approx(1)
    assert rates["mean_time_s"] == 10.0


def test_bench_nav_prints_each_failures_reason_as_it_lands(monkeypatch):
    """A bench stopped half way keeps the reasons it has printed: each progress line carries it."""
    from typer.testing import CliRunner

    import ateks.bench.nav
    from ateks.bench.nav import NavOutcome
    from ateks.cli import app

    def canned(cases, jobs, report):
        outcomes = [NavOutcome(cases[0], True, False, "mission accomplished", 30.0, {}),
                    NavOutcome(cases[1], False, False, "no_progress on leg 0", 40.0, {})]  # fmt: skip
        for outcome in outcomes:
            report(outcome)
        return outcomes

    monkeypatch.setattr(ateks.bench.nav, "run_bench", canned)
    done = CliRunner().invoke(app, ["bench", "nav", "--set", "clutter", "--count", "2"])
    assert done.exit_code == 0, done.output
    assert "[1/2] seed 0: ok 30.0 s\n" in done.output
    assert "[2/2] seed 1: failed 40.0 s: no_progress on leg 0\n" in done.output

"""Generated worlds with people: ordinary scenario files whose people: entries pass `ateks check`,
the same for a seed, as wide as promised; and the people bench's figures."""

import math

import pytest
from typer.testing import CliRunner

from ateks.bench.people import PeopleCase, PeopleOutcome, summarise
from ateks.cli import app
from ateks.generate import generate_office
from ateks.generate.families import generate_world
from ateks.generate.traffic import CHAIR_ROOM, OfficePeopleParams, generate_office_floor
from ateks.scenario import load_scenario


@pytest.mark.parametrize(("family", "options"), [("corridor-traffic", []), ("crowd", []),
                                                 ("office", ["people=8.0"])])  # fmt: skip
def test_generated_people_pass_the_scenario_checks_and_repeat_for_a_seed(tmp_path, family, options):
    counts = []
    for seed in range(6):
        generated = generate_world(family, seed, options)
        assert generate_world(family, seed, options) == generated
        _, path = generated.write(tmp_path / f"{family}-{seed}")
        loaded = load_scenario(path)
        counts.append(len(loaded.people))
        assert len({w.name for w in loaded.people}) == len(loaded.people)
    if family == "crowd":
        assert min(counts) >= 6 and max(counts) <= 12 and len(set(counts)) > 1
    elif family == "office":
        assert counts == [8] * 6
    else:
        assert min(counts) >= 1 and max(counts) <= 6


def test_corridor_traffic_has_people_coming_toward_the_chair_and_one_out_of_a_door():
    kinds = set()
    for seed in range(10):
        for person in generate_world("corridor-traffic", seed).scenario["people"]:
            kinds.add(person["name"].split("-")[0])
            assert person["loop"] is True  # nobody ends up standing in the corridor
    assert {"oncoming", "ahead", "out"} <= kinds


def test_an_office_without_people_is_the_floor_it_always_was():
    for seed in range(5):
        assert generate_office_floor(seed, OfficePeopleParams()) == generate_office(seed)
        with_people = generate_office_floor(seed, OfficePeopleParams(people=3))
        assert with_people.world == generate_office(seed).world


@pytest.mark.parametrize("family", ["corridor-traffic", "office"])
def test_nobody_waits_or_ends_their_walk_where_the_chair_starts_passes_or_parks(family):
    """Office seed 27 had a walker's first point 0.5 m from the chair's start (a contact at t=0),
    seed 11 one 0.75 m from the point before its door, setting off as the chair came by."""
    for seed in range(40):
        generated = generate_world(family, seed, ["people=8.0"] if family == "office" else [])
        nodes = generated.world["nodes"]
        for person in generated.scenario["people"]:
            # Corridor traffic walks to and fro to the corridor's ends, and only turns there.
            lane = family == "corridor-traffic" and person["name"] != "out-of-door"
            for end in (person["route"][0],) * (not lane) + (person["route"][-1],) * (not person["loop"]):
                gap = min(math.dist(end, node) for node in nodes.values())
                assert gap >= CHAIR_ROOM - 1e-3, (seed, person)  # routes are written in mm


def test_the_crowd_hall_puts_its_people_across_the_chairs_way():
    generated = generate_world("crowd", 3)
    start, goal = generated.world["nodes"]["start"], generated.world["nodes"]["goal"]
    for person in generated.scenario["people"]:
        (ax, ay), (bx, by) = person["route"]
        assert min(ay, by) < start[1] < max(ay, by) and start[0] < ax < goal[0]


def test_ateks_generate_writes_people_into_the_scenario(tmp_path):
    runner = CliRunner()
    for words in (["corridor-traffic", "--seed", "2"], ["crowd", "--seed", "2"],
                  ["office", "--seed", "2", "--people", "4"]):  # fmt: skip
        folder = tmp_path / words[0]
        done = runner.invoke(app, ["generate", *words, "-o", str(folder)])
        assert done.exit_code == 0, done.output
        assert "people: " in done.output and load_scenario(folder / "scenario.yaml").people


def outcome(seed, success=True, contact=False, sim=100.0, intimate=1.0, gap=0.3, people_set="crowd"):
    return PeopleOutcome(PeopleCase(people_set, seed), success, contact, 0, "ok" if success else "why",
                         sim, intimate, gap)  # fmt: skip


def test_the_people_bench_figures():
    figures = summarise([outcome(0), outcome(1, success=False, contact=True, sim=50.0, intimate=4.0, gap=0.0),
                         outcome(2, intimate=0.0, gap=None)])  # fmt: skip
    assert figures["success_rate"] == pytest.approx(2 / 3)
    assert figures["chair_contact_rate"] == pytest.approx(1 / 3)
    assert figures["intimate_fraction"] == pytest.approx(5.0 / 250.0)
    assert figures["mean_time_s"] == pytest.approx(100.0) and figures["least_distance_m"] == 0.0


def test_a_failed_people_mission_names_the_command_that_flies_it_again(monkeypatch):
    import ateks.bench.nav

    def canned(cases, jobs, report, flyer):
        outcomes = [outcome(c.seed, success=c.seed != 5, people_set=c.set) for c in cases]
        for o in outcomes:
            report(o)
        return outcomes

    monkeypatch.setattr(ateks.bench.nav, "run_bench", canned)
    done = CliRunner().invoke(app, ["bench", "people", "--set", "crowd", "--count", "3", "--seed", "4"])
    assert done.exit_code == 0, done.output
    assert "success_rate: 0.6667" in done.output
    assert "re-fly: ateks bench people --set crowd --count 1 --seed 5" in done.output
    assert PeopleCase("office", 7, True, (160, 120), 9).command() == (
        "ateks bench people --set office --count 1 --seed 7 --pose-noise --kinect 160x120 --people 9")
    bad = CliRunner().invoke(app, ["bench", "people", "--set", "mall"])
    assert bad.exit_code == 2 and "corridor, crowd, office, scenario5" in bad.output


def test_the_scenario5_set_flies_teknoparks_scenario5_with_its_people_and_the_fix_asked_for():
    """``--set scenario5`` flies worlds/teknopark/scenario5.yaml (Scenario 1 with three people),
    seed by seed, with the 10 cm / 3 degree fix under ``--pose-noise``."""
    from ateks.bench.people import _scenario5

    plain, noisy = _scenario5(False), _scenario5(True)
    assert plain.file.endswith("teknopark/scenario5.yaml") and len(plain.people) == 3
    assert (noisy.spec.sim.positioning.sigma_xy, noisy.spec.sim.positioning.sigma_theta_deg) == (0.1, 3.0)
    assert noisy.people == plain.people and noisy.spec.mission == plain.spec.mission
    assert PeopleCase("scenario5", 3, True).command() == "ateks bench people --set scenario5 --count 1 --seed 3 --pose-noise"

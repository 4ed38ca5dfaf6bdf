"""Speed work keeps the bits: three seeded runs give, tick for tick, the cloud, grid counts, sector
table and trajectory recorded in ``tests/golden_runs.json`` (see ``tests/golden.py``)."""

import json

import pytest

from tests.golden import GOLDEN_FILE, PARTS, RUNS, machine, tick_digests

GOLDEN = json.loads(GOLDEN_FILE.read_text())


@pytest.mark.parametrize(("name", "scenario_file", "kinect"), RUNS, ids=[run[0] for run in RUNS])
def test_a_run_gives_the_recorded_bits_tick_for_tick(name, scenario_file, kinect):
    if machine() != GOLDEN["machine"]:
        pytest.skip("the golden bits were recorded with other CPU features or library versions: "
                    f"{GOLDEN['machine']}; write them on this machine with python -m tests.golden")  # fmt: skip
    expected, got = GOLDEN["runs"][name], tick_digests(scenario_file, kinect)
    for tick, parts in enumerate(zip(*(got[part] for part in PARTS), strict=False)):
        for part, digest in zip(PARTS, parts, strict=True):
            assert tick < len(expected[part]), f"{name}: the run goes on past tick {tick}"
            assert digest == expected[part][tick], f"{name}: tick {tick}'s {part} differs"
    assert len(got["trajectory"]) == len(expected["trajectory"]), f"{name}: the run ends early"

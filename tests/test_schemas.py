"""The JSON Schemas in schemas/ are true: they accept every shipped file, reject what `ateks check`
rejects at the schema level, and are what `ateks schema` writes for the built-in behaviors."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from ateks.behavior import registry
from ateks.files.resources import REPO_ROOT
from ateks.files.schemas import FILES, write_schemas

SCHEMAS = REPO_ROOT / "schemas"
CHECK = Path(sys.executable).with_name("check-jsonschema")
SHIPPED = {
    "chart": sorted((REPO_ROOT / "statecharts").glob("*.yaml")),
    "world": sorted((REPO_ROOT / "worlds").glob("*/world.yaml")),
    "scenario": sorted((REPO_ROOT / "worlds").glob("*/scenario*.yaml")),
    "annotations": sorted((REPO_ROOT / "worlds").glob("*/annotations.yaml")),
}


def builtin_behaviors():
    return {name: cls for name, cls in registry().items() if cls.__module__.startswith("ateks.behaviors.")}


def check_jsonschema(kind: str, *files: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(CHECK), "--schemafile", str(SCHEMAS / f"{kind}.schema.json"),
                           *map(str, files)], capture_output=True, text=True)  # fmt: skip


def test_the_shipped_schemas_are_what_ateks_schema_writes(tmp_path):
    write_schemas(tmp_path, builtin_behaviors())
    for kind in FILES:
        assert (tmp_path / f"{kind}.schema.json").read_text() == (
            SCHEMAS / f"{kind}.schema.json").read_text(), f"run: ateks schema -o schemas ({kind})"


@pytest.mark.parametrize("kind", sorted(SHIPPED))
def test_every_shipped_file_validates_and_names_its_schema_in_a_modeline(kind):
    done = check_jsonschema(kind, *SHIPPED[kind])
    assert done.returncode == 0, done.stdout + done.stderr
    for path in SHIPPED[kind]:
        first = path.read_text().splitlines()[0]
        assert first.startswith("# yaml-language-server: $schema="), path
        target = (path.parent / first.split("=", 1)[1]).resolve()
        assert target == (SCHEMAS / f"{kind}.schema.json").resolve(), path


@pytest.mark.parametrize("change, fragment", [
    (("behavior: turn\n", "behavior: trun\n"), "'trun' is not one of"),
    (("        description: Turn\n", "        descripton: Turn\n"), "'descripton' was unexpected"),
    (("params: {phase: pass}", "params: {phase: pass, speed: 3}"), "'speed' was unexpected"),
    (("params: {phase: pass}", "params: {phase: fly}"), "'fly' is not one of"),
])  # fmt: skip
def test_a_bad_chart_is_rejected(tmp_path, change, fragment):
    text = (REPO_ROOT / "statecharts" / "ateks.yaml").read_text()
    assert change[0] in text
    bad = tmp_path / "chart.yaml"
    bad.write_text(text.replace(change[0], change[1], 1))
    done = check_jsonschema("chart", bad)
    assert done.returncode == 1 and fragment in done.stdout, done.stdout


def test_a_bad_scenario_and_a_bad_world_are_rejected(tmp_path):
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text((REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml").read_text()
                        .replace("time_limit: 300", "time_limit: -3\nmisson: []"))
    done = check_jsonschema("scenario", scenario)
    assert done.returncode == 1 and "'misson' was unexpected" in done.stdout
    assert "-3 is less than or equal to the minimum of 0" in done.stdout
    leg = tmp_path / "leg.yaml"
    leg.write_text((REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml").read_text().replace(
        "{kind: move_in_room, node: 2}", "{kind: move_in_room, node: 2, params: {turn: {spin: 1}}}"))
    assert "'spin' was unexpected" in check_jsonschema("scenario", leg).stdout
    world = tmp_path / "world.yaml"
    world.write_text("name: w\nwalls: []\nboxes:\n  - {center: [0, 0], size: [1, 1], z: [0, 1, 2]}\n")
    assert check_jsonschema("world", world).returncode == 1


def test_descriptions_are_plain_text():
    for kind in FILES:
        text = (SCHEMAS / f"{kind}.schema.json").read_text()
        assert "``" not in text, kind
        json.loads(text)

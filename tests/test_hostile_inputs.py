"""Whatever a file throws at `ateks check`, the answer is exit 0, or exit 2 with every line
`file:line:column: ...`; never a traceback, a hang or gigabytes."""

import re
import shutil
import time
import tracemalloc
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from ateks.cli import app
from ateks.files.diagnostics import InputError
from ateks.files.inputs import check_file
from ateks.files.resources import REPO_ROOT
from ateks.files.yamlsource import MAX_DEPTH, MAX_VALUES

LOCATED = re.compile(r"^.+:\d+:\d+: \S")
TEKNOPARK = REPO_ROOT / "worlds" / "teknopark"


def alias_bomb(levels: int = 9, fan: int = 9) -> str:
    """A 'billion laughs' file: a few hundred bytes that expand to fan ** levels values."""
    lines = [f"a0: &a0 [{', '.join(['x'] * fan)}]"]
    for level in range(1, levels):
        lines.append(f"a{level}: &a{level} [{', '.join([f'*a{level - 1}'] * fan)}]")
    return "\n".join(lines) + "\n"


HOSTILE = {
    "alias_bomb": alias_bomb().encode(),
    "recursive_alias": b"a: &r [*r]\n",
    "deep_nesting": b"a: " + b"[" * (MAX_DEPTH + 5) + b"]" * (MAX_DEPTH + 5) + b"\n",
    "very_deep_nesting": b"a: " + b"[" * 1000 + b"]" * 1000 + b"\n",
    "many_values": ("mission: [" + "1," * (MAX_VALUES + 10) + "]\n").encode(),
    "nul_byte": b"name: a\x00b\n",
    "control_byte": b"name: x\nworld: \x07\n",
    "bad_utf8": b"name: x\ndescription: \xff\xfe\n",
    "python_tag": b"name: !!python/name:os.system x\n",
    "python_object": b"walls: !!python/object:os.X {a: 1}\n",
    "bad_int": b'walls: !!int "abc"\n',
    "bad_bool": b'walls: [{thickness: !!bool "maybe"}]\n',
    "bad_timestamp": b'walls: !!timestamp "x"\n',
    "undefined_alias": b"walls: *nope\n",
    "empty": b"",
    "only_a_comment": b"# nothing\n",
    "a_list": b"- 1\n- 2\n",
    "a_scalar": b"hello\n",
    "complex_key": b"? [a, b]\n: 1\n",
    "bad_merge": b"walls:\n  <<: 3\n",
    "syntax": b"walls: [\n",
    "world_is_passwd": b"name: x\nworld: ../../../../etc/passwd\nchart: c.yaml\n"
                       b"start: {node: 1}\nmission: [{kind: turn}]\n",
    "escaping_name": b"name: ../../escaped\nworld: w.yaml\nchart: c.yaml\n"
                     b"start: {node: 1}\nmission: [{kind: turn}]\n",
    "nan_and_inf": b"name: x\nwalls: [{points: [[.nan, 0], [.inf, 1]]}]\n",
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_file_is_a_located_error_quickly_and_in_little_memory(tmp_path, name):
    path = tmp_path / f"{name}.yaml"
    path.write_bytes(HOSTILE[name])
    started = time.perf_counter()
    result = CliRunner().invoke(app, ["check", str(path)])
    elapsed = time.perf_counter() - started
    tracemalloc.start()  # a second pass for the memory: tracing slows allocation several-fold
    CliRunner().invoke(app, ["check", str(path)])
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert lines and all(LOCATED.match(line) for line in lines), result.output
    assert "Traceback" not in result.output
    assert elapsed < 5.0 and peak < 200e6, (elapsed, peak)


def test_the_alias_bomb_is_refused_at_the_alias_that_passes_the_limit(tmp_path):
    path = tmp_path / "bomb.yaml"
    path.write_text(alias_bomb())
    with pytest.raises(InputError) as error:
        check_file(path)
    (diagnostic,) = error.value.diagnostics
    assert diagnostic.line == 5  # a4: nine a3 of 7,381 values each pass the limit
    assert diagnostic.message == f"more than {MAX_VALUES} values with aliases expanded"


def test_a_merge_key_merges_and_what_the_mapping_says_itself_wins(tmp_path):
    path = tmp_path / "merge.yaml"
    world = (TEKNOPARK / "world.yaml").read_text()
    world = world.replace("doors:\n", "base: &door {center: [4.0, 6.0], width: 0.95}\n", 1)
    world = world.replace("  - {name: door-a, center: [4.0, 6.0], width: 0.95}",
                          "doors:\n  - {<<: *door, name: door-a, width: 0.9}")  # fmt: skip
    path.write_text(world)
    with pytest.raises(InputError) as error:  # `base` is no world key: the merge itself parsed
        check_file(path)
    assert [d.path for d in error.value.diagnostics] == ["base"]
    from ateks.files.yamlsource import load_yaml

    door = load_yaml(path).data["doors"][0]
    assert door == {"center": [4.0, 6.0], "width": 0.9, "name": "door-a"}


def test_a_scenario_names_only_yaml_files_and_its_folder_stays_inside_out(tmp_path):
    shutil.copy(TEKNOPARK / "world.yaml", tmp_path / "world.yaml")
    shutil.copy(REPO_ROOT / "statecharts" / "ateks.yaml", tmp_path / "chart.yaml")
    scenario = (TEKNOPARK / "scenario1.yaml").read_text()
    scenario = re.sub(r"(?m)^world: .*$", "world: /etc/passwd", scenario)
    scenario = re.sub(r"(?m)^chart: .*$", "chart: chart.yaml", scenario)
    scenario = re.sub(r"(?m)^name: .*$", "name: ../../escaped", scenario)
    (tmp_path / "s.yaml").write_text(scenario)
    result = CliRunner().invoke(app, ["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "'/etc/passwd' is not a .yaml or .yml file" in result.output
    assert "root:" not in result.output
    assert "name: the name is a run's folder name" in result.output
    assert not (tmp_path / "escaped").exists() and not (tmp_path.parent / "escaped").exists()


def test_legs_without_their_target_are_found_by_check(tmp_path):
    shutil.copy(TEKNOPARK / "world.yaml", tmp_path / "world.yaml")
    shutil.copy(REPO_ROOT / "statecharts" / "ateks.yaml", tmp_path / "chart.yaml")
    (tmp_path / "s.yaml").write_text(
        "name: legs\nworld: world.yaml\nchart: chart.yaml\nstart: {node: 1}\nmission:\n"
        "  - {kind: move_in_room}\n  - {kind: doorway_passing}\n  - {kind: follow_corridor}\n"
        "  - {kind: turn}\n  - {kind: move_in_room, node: 2, park: cabinet-a}\n"
    )
    with pytest.raises(InputError) as error:
        check_file(tmp_path / "s.yaml")
    found = [(d.line, d.message) for d in error.value.diagnostics]
    assert found == [
        (6, "a 'move_in_room' leg needs node (for behavior 'move_in_room')"),
        (7, "a 'doorway_passing' leg needs door (for behavior 'doorway_passing')"),
        (8, "a 'follow_corridor' leg needs corridor (for behavior 'follow_corridor')"),
    ]


def _mutations():
    """Edits a careless or hostile user makes to a good file: cut, paste, type junk."""
    junk = st.sampled_from(["", "*", "&a", "*a", "!!python/name:os.system", ".nan", "-.inf",
                            "1e400", "99999999999999999999", "[", "{", "}", ":", "- ", "\x00",
                            "\t", "é", "🚀", "~", "null", "<<: *a", "? ", "'", '"', "\\",
                            '!!bool "maybe" ', "!!timestamp ", "!!int "])  # fmt: skip
    return st.lists(st.tuples(st.integers(0, 10_000), st.integers(0, 40), junk), min_size=1,
                    max_size=4)  # fmt: skip


def _mutate(text: str, edits) -> str:
    for position, cut, insert in edits:
        at = position % (len(text) + 1)
        text = text[:at] + insert + text[at + cut:]
    return text


@settings(derandomize=True, max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(which=st.sampled_from(["world.yaml", "scenario1.yaml", "chart"]), edits=_mutations())
def test_mutated_shipped_files_are_accepted_or_located_errors(tmp_path_factory, which, edits):
    folder = tmp_path_factory.mktemp("mutant")
    shutil.copy(TEKNOPARK / "world.yaml", folder / "world.yaml")
    source = REPO_ROOT / "statecharts" / "ateks.yaml" if which == "chart" else TEKNOPARK / which
    text = source.read_text().replace("../../statecharts/ateks.yaml", "chart.yaml")
    shutil.copy(REPO_ROOT / "statecharts" / "ateks.yaml", folder / "chart.yaml")
    path = folder / "mutant.yaml"
    path.write_text(_mutate(text, edits), encoding="utf-8", errors="surrogatepass")
    try:
        check_file(path)
    except InputError as error:
        assert error.diagnostics
        for diagnostic in error.diagnostics:
            assert LOCATED.match(str(diagnostic)) and diagnostic.line >= 1, str(diagnostic)
            assert Path(diagnostic.file).name in {"mutant.yaml", "world.yaml", "chart.yaml"}


def test_the_value_bound_is_exact_and_counts_an_aliased_scalar_once_per_use(tmp_path):
    """MAX_VALUES values load; one more is refused. The root list counts as a value, and each
    alias of an anchored scalar counts one."""
    from ateks.files.yamlsource import MAX_VALUES, parse_yaml

    at_bound = "- " + "\n- ".join(["1"] * (MAX_VALUES - 1))
    assert len(parse_yaml(at_bound, "f.yaml").data) == MAX_VALUES - 1
    with pytest.raises(InputError, match="more than 20000 values"):
        parse_yaml(at_bound + "\n- 1", "f.yaml")
    aliased = "- &a 1\n" + "- *a\n" * (MAX_VALUES - 2)
    assert len(parse_yaml(aliased, "f.yaml").data) == MAX_VALUES - 1
    with pytest.raises(InputError, match="more than 20000 values"):
        parse_yaml(aliased + "- *a\n", "f.yaml")


def test_an_empty_file_and_a_control_character_after_a_blank_first_line_are_located():
    from ateks.files.yamlsource import parse_yaml

    for text, where in (("", (1, 1)), ("\n\x07", (2, 1))):
        with pytest.raises(InputError) as caught:
            parse_yaml(text, "f.yaml")
        assert (caught.value.diagnostics[0].line, caught.value.diagnostics[0].column) == where


def test_world_files_may_hold_more_values_than_charts_and_scenarios(tmp_path):
    """An imported building is mostly wall points: a world of 30,000 values loads, a chart of the
    same size is refused, by `ateks check` too."""
    from ateks.chart.loader import load_chart
    from ateks.sim.world import load_world

    points = ", ".join(f"[{k * 0.01:.2f}, 0]" for k in range(10_000))
    world = tmp_path / "world.yaml"
    world.write_text(f"name: big\nwalls:\n  - {{points: [{points}]}}\n")
    assert len(load_world(world).walls[0].points) == 10_000
    chart = tmp_path / "chart.yaml"
    chart.write_text(f"chart: big\nstates:\n  s: {{final: true, description: x}}\npadding: [{points}]\n")
    with pytest.raises(InputError, match="more than 20000 values"):
        load_chart(chart)
    runner = CliRunner()
    assert runner.invoke(app, ["check", str(world)]).exit_code == 0
    refused = runner.invoke(app, ["check", str(chart)])
    assert refused.exit_code == 2 and "more than 20000 values" in refused.output

"""``include:`` sub-charts: namespaced ids, parameters, and problems located in the included file."""

import textwrap

import pytest

from ateks.chart.loader import load_chart
from ateks.files.diagnostics import InputError
from ateks.geometry import Pose2D
from ateks.plant import KinematicPlant
from ateks.runner import Runner
from tests.chart.scripted import paper_registry
from tests.chart.test_events_and_data import MISSION

PASS_DOOR = """\
subchart: pass_door
description: approach, then pass, with a give-up target
parameters: {seconds: 0.2, fail: null}
states:
  approach:
    behavior: doorway_passing
    params: {phase: approach, seconds: "${seconds}"}
    outcomes: {at_control_point: through}
  through:
    behavior: doorway_passing
    params: {phase: pass, seconds: "${seconds}"}
    timeout: 5
    outcomes:
      doorway_passing_accomplished: passed
      misaligned: ${fail}
      blocked: ${fail}
      timeout: ${fail}
  passed: {final: true}
"""

CHART = """\
chart: two_doors
states:
  door_a:
    include: pass_door.yaml
    with: {fail: failed}
    outcomes: {done: door_b}
  door_b:
    include: pass_door.yaml
    with: {seconds: 0.5, fail: failed}
    outcomes: {done: arrived}
  arrived: {final: true}
  failed: {final: true, result: failure}
"""


def write(tmp_path, chart=CHART, subchart=PASS_DOOR, name="pass_door.yaml"):
    (tmp_path / name).write_text(textwrap.dedent(subchart))
    path = tmp_path / "chart.yaml"
    path.write_text(textwrap.dedent(chart))
    return path


def problems(path):
    with pytest.raises(InputError) as caught:
        load_chart(path, paper_registry())
    return [(d.file.rsplit("/", 1)[-1], d.line, d.column, d.path, d.message)
            for d in caught.value.diagnostics]  # fmt: skip


def test_one_sub_chart_included_twice_with_its_own_parameters(tmp_path):
    chart = load_chart(write(tmp_path), paper_registry())
    assert [s for s in chart.nodes if s.startswith("door_")] == [
        "door_a", "door_a.approach", "door_a.through", "door_a.passed",
        "door_b", "door_b.approach", "door_b.through", "door_b.passed"]
    assert chart.behaviors["door_b.through"][1].seconds == 0.5
    assert chart.behaviors["door_a.through"][1].seconds == 0.2
    assert chart.nodes["door_a.through"].spec.outcomes["misaligned"] == "failed"
    assert chart.nodes["door_a.approach"].spec.outcomes["at_control_point"] == "door_a.through"
    result = Runner(chart, KinematicPlant(), MISSION, Pose2D(), time_limit=10).run()
    assert result.success, result.reason
    spans = [(i.state, round(i.start, 2)) for i in result.intervals if "." in i.state]
    assert spans == [("door_a.approach", 0.0), ("door_a.through", 0.2), ("door_a.passed", 0.4),
                     ("door_b.approach", 0.4), ("door_b.through", 0.9), ("door_b.passed", 1.4)]


def test_a_problem_inside_the_sub_chart_is_located_in_its_own_file(tmp_path):
    broken = PASS_DOOR.replace("outcomes: {at_control_point: through}",
                               "outcomes: {at_control_point: thru}")
    found = problems(write(tmp_path, subchart=broken))
    assert ("pass_door.yaml", 8, 34, "states.approach.outcomes.at_control_point",
            "unknown target 'thru'") in found  # fmt: skip


def test_bad_parameters_are_located_at_the_include_or_in_the_file(tmp_path):
    chart = CHART.replace("with: {fail: failed}", "with: {fial: failed}")
    found = problems(write(tmp_path, chart=chart))
    assert ("chart.yaml", 5, 12, "states.door_a.with.fial",
            "sub-chart 'pass_door.yaml' has no parameter 'fial' (parameters: fail, seconds)") in found
    assert any(f[3] == "states.door_a.with" and "needs parameter 'fail'" in f[4] for f in found)
    typo = PASS_DOOR.replace('seconds: "${seconds}"}\n    outcomes: {at', 'seconds: "${secs}"}\n    outcomes: {at')
    found = problems(write(tmp_path, subchart=typo))
    assert [f for f in found if f[0] == "pass_door.yaml"] == [(
        "pass_door.yaml", 7, 41, "states.approach.params.seconds",
        "unknown parameter 'secs' (parameters: fail, seconds)")]  # once, though included twice


def test_an_include_cycle_is_an_error_at_the_include_that_closes_it(tmp_path):
    (tmp_path / "b.yaml").write_text("subchart: b\nstates:\n  inner:\n    include: a.yaml\n"
                                     "    outcomes: {done: end}\n  end: {final: true}\n")
    (tmp_path / "a.yaml").write_text("subchart: a\nstates:\n  inner:\n    include: b.yaml\n"
                                     "    outcomes: {done: end}\n  end: {final: true}\n")
    chart = tmp_path / "chart.yaml"
    chart.write_text("chart: c\nstates:\n  top:\n    include: a.yaml\n    outcomes: {done: end}\n"
                     "  end: {final: true}\n")
    found = problems(chart)
    assert found == [("b.yaml", 4, 14, "states.inner.include", "include cycle: a.yaml -> b.yaml -> a.yaml")]


@pytest.mark.parametrize("state, fragment", [
    ("    include: missing.yaml\n", "no such file"),
    ("    include: pass_door.txt\n", "is not a .yaml or .yml file"),
    ("    include: pass_door.yaml\n    behavior: turn\n", "an included state takes its children"),
])  # fmt: skip
def test_a_bad_include_site_is_located(tmp_path, state, fragment):
    chart = CHART.replace("    include: pass_door.yaml\n    with: {fail: failed}\n",
                          state + "    with: {fail: failed}\n", 1)
    found = problems(write(tmp_path, chart=chart))
    assert any(f[0] == "chart.yaml" and f[1] == 4 and fragment in f[4] for f in found), found


def test_a_sub_chart_file_is_validated_like_a_chart(tmp_path):
    found = problems(write(tmp_path, subchart=PASS_DOOR.replace("subchart: pass_door\n", "")
                           .replace("  passed: {final: true}", "  passed: {final: true, colour: red}")))
    assert ("pass_door.yaml", 1, 1, "subchart", "required key is missing") in found
    assert any(f[0] == "pass_door.yaml" and f[3] == "states.passed.colour" for f in found)


def test_included_states_are_drawn_with_ids_diagrams_accept(tmp_path):
    from ateks.chart.diagram import dot, mermaid

    chart = load_chart(write(tmp_path), paper_registry())
    text = mermaid(chart)
    assert 'state "through" as door_a__through' in text
    assert "door_a__approach --> door_a__through : at_control_point" in text
    assert "door_a --> door_b : done" in text
    assert "." not in "".join(line.split(":")[0] for line in text.splitlines() if "-->" in line)
    assert 'door_b__approach -> door_b__through [label="at_control_point"];' in dot(chart)


def test_ateks_check_accepts_a_sub_chart_file_on_its_own(tmp_path):
    from typer.testing import CliRunner

    from ateks.cli import app

    write(tmp_path)
    result = CliRunner().invoke(app, ["check", str(tmp_path / "pass_door.yaml")])
    assert result.exit_code == 0, result.output
    assert "pass_door.yaml: ok (subchart)" in result.output
    (tmp_path / "bad.yaml").write_text("subchart: bad\nstates: {}\n")
    result = CliRunner().invoke(app, ["check", str(tmp_path / "bad.yaml")])
    assert result.exit_code == 2 and "bad.yaml:2:9: states: " in result.output


def test_a_whole_parameter_keeps_its_type_and_one_inside_a_string_is_written_as_yaml(tmp_path):
    from ateks.chart.include import load_included
    from ateks.files.yamlsource import load_yaml

    (tmp_path / "sub.yaml").write_text(
        "subchart: sub\nparameters: {seconds: 5, flag: true, name: x}\nstates:\n"
        "  wait:\n    description: 'wait ${seconds} s, loud ${flag}, ${name}'\n"
        "    timeout: ${seconds}\n    final: ${flag}\n")
    site = tmp_path / "chart.yaml"
    site.write_text("chart: c\nstates:\n  top: {include: sub.yaml, with: {seconds: 2.5}}\n")
    included, problems = load_included(load_yaml(site), ("states", "top"), "sub.yaml",
                                       {"seconds": 2.5}, ())  # fmt: skip
    assert problems == []
    raw = included.doc.data["states"]["wait"]
    assert raw["timeout"] == 2.5 and raw["final"] is True
    assert raw["description"] == "wait 2.5 s, loud true, x"


def test_a_failed_include_does_not_hide_the_problems_of_the_states_after_it(tmp_path):
    chart = CHART.replace("  door_a:\n    include: pass_door.yaml", "  door_a:\n    include: nowhere.yaml")
    chart = chart.replace("  arrived: {final: true}", "  arrived: {final: true}\n  Late: {final: true}")
    found = problems(write(tmp_path, chart=chart))
    assert any("no such file" in f[4] for f in found)
    assert any(f[3] == "states.Late" and "lower-case identifiers" in f[4] for f in found), found
    assert len(found) == 2, found  # nothing that follows from the include's failure


def test_a_failed_include_is_no_reason_for_its_parents_initial_to_be_wrong(tmp_path):
    (tmp_path / "chart.yaml").write_text(
        "chart: c\nstates:\n  outer:\n    initial: inner\n    states:\n      inner:\n"
        "        include: missing.yaml\n        outcomes: {done: end}\n      end: {final: true}\n"
        "    outcomes: {done: fin}\n  fin: {final: true}\n")
    found = problems(tmp_path / "chart.yaml")
    assert [f[4].split(":")[0] for f in found] == ["no such file"], found


def test_includes_nested_deeper_than_the_bound_are_refused(tmp_path):
    from ateks.chart.include import MAX_INCLUDE_DEPTH

    for level in range(MAX_INCLUDE_DEPTH + 2):
        body = (f"  inner:\n    include: level{level + 1}.yaml\n    outcomes: {{done: end}}\n"
                "  end: {final: true}\n") if level <= MAX_INCLUDE_DEPTH else "  end: {final: true}\n"
        (tmp_path / f"level{level}.yaml").write_text(f"subchart: level{level}\nstates:\n{body}")
    chart = tmp_path / "chart.yaml"
    chart.write_text("chart: deep\nstates:\n  top:\n    include: level0.yaml\n    outcomes: {done: end}\n"
                     "  end: {final: true}\n")
    found = problems(chart)
    assert [f[4] for f in found] == [f"includes nest more than {MAX_INCLUDE_DEPTH} deep"]
    assert found[0][0] == f"level{MAX_INCLUDE_DEPTH - 1}.yaml"

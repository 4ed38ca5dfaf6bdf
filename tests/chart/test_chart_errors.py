"""Every class of chart error is reported at its line and column, all at once."""

import textwrap

import pytest
from typer.testing import CliRunner

from ateks.chart.loader import load_chart
from ateks.cli import app
from ateks.files.diagnostics import InputError
from tests.chart.scripted import paper_registry

REGISTRY = paper_registry()


def problems(tmp_path, text):
    path = tmp_path / "chart.yaml"
    path.write_text(textwrap.dedent(text).lstrip())
    with pytest.raises(InputError) as caught:
        load_chart(path, REGISTRY)
    return [(d.line, d.column, d.path, d.message) for d in caught.value.diagnostics]


def only(found, fragment):
    matches = [f for f in found if fragment in f[3]]
    assert matches, f"no problem mentions {fragment!r}: {found}"
    return matches[0]


MINIMAL = """\
chart: t
states:
  go:
    behavior: turn
    outcomes: {turn_accomplished: end}
  end: {final: true}
"""


def test_minimal_chart_loads(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text(MINIMAL)
    chart = load_chart(path, REGISTRY)
    assert list(chart.nodes) == ["go", "end"]


def test_yaml_syntax_error(tmp_path):
    found = problems(tmp_path, "chart: t\nstates:\n  go: {behavior: turn\n")
    assert found[0][0] == 4 and "YAML syntax" in found[0][3]


def test_unknown_key(tmp_path):
    found = problems(
        tmp_path,
        """
        chart: t
        states:
          go:
            behaviour: turn
    """,
    )
    line, column, path, message = only(found, "unknown key")
    assert (line, column, path) == (4, 5, "states.go.behaviour")
    assert "behavior" in message  # the expected keys are listed


def test_unknown_target(tmp_path):
    found = problems(tmp_path, MINIMAL.replace("turn_accomplished: end", "turn_accomplished: ned"))
    assert only(found, "unknown target 'ned'")[:3] == (
        5,
        35,
        "states.go.outcomes.turn_accomplished",
    )


def test_unknown_behavior_lists_the_known_ones(tmp_path):
    found = problems(tmp_path, MINIMAL.replace("behavior: turn", "behavior: trun"))
    line, column, path, message = only(found, "unknown behavior 'trun'")
    assert (line, column, path) == (4, 15, "states.go.behavior")
    assert "collision_avoidance, decide, doorway_passing" in message


def test_bad_behavior_params(tmp_path):
    found = problems(
        tmp_path,
        MINIMAL.replace("behavior: turn", "behavior: turn\n    params: {seconds: fast, spin: 1}"),
    )
    assert only(found, "valid number")[:3] == (5, 23, "states.go.params.seconds")
    assert only(found, "unknown key")[:3] == (5, 29, "states.go.params.spin")


def test_outcome_the_behavior_does_not_declare(tmp_path):
    found = problems(tmp_path, MINIMAL.replace("{turn_accomplished: end}",
                                               "{turn_accomplished: end, spun: end}"))  # fmt: skip
    line, column, path, message = only(found, "no outcome 'spun'")
    assert (line, column, path) == (5, 40, "states.go.outcomes.spun")
    assert "declared: turn_accomplished" in message


def test_declared_outcome_without_route(tmp_path):
    found = problems(
        tmp_path,
        """
        chart: t
        states:
          go:
            behavior: move_in_room
            outcomes: {move_in_room_accomplished: end}
          end: {final: true}
    """,
    )
    assert only(found, "'start_parking' of behavior 'move_in_room' has no route")[:3] == (
        5, 15, "states.go.outcomes")  # fmt: skip


def test_unreachable_state(tmp_path):
    found = problems(
        tmp_path,
        MINIMAL + "  island:\n    behavior: turn\n    outcomes: {turn_accomplished: end}\n",
    )
    assert only(found, "unreachable")[:3] == (7, 3, "states.island")


def test_no_reachable_final_state(tmp_path):
    found = problems(
        tmp_path,
        """
        chart: t
        states:
          a:
            behavior: turn
            outcomes: {turn_accomplished: b}
          b:
            behavior: turn
            outcomes: {turn_accomplished: a}
    """,
    )
    assert only(found, "no final state is reachable")[:2] == (2, 1)


def test_a_chart_that_can_only_fail_is_caught(tmp_path):
    found = problems(
        tmp_path,
        """
        chart: t
        parallel: true
        states:
          mission:
            states:
              a:
                behavior: turn
                outcomes: {turn_accomplished: a}
          safety:
            states:
              watch:
                behavior: turn
                outcomes: {turn_accomplished: failed}
              failed: {final: true, result: failure}
    """,
    )
    assert only(found, "no final state with result success is reachable")[:2] == (3, 1)


def test_timeout_needs_a_route_and_duplicate_ids_are_caught(tmp_path):
    found = problems(
        tmp_path,
        """
        chart: t
        states:
          go:
            behavior: turn
            timeout: 5
            outcomes: {turn_accomplished: box}
          box:
            initial: go
            states:
              go: {final: true}
            outcomes: {done: end}
          end: {final: true}
    """,
    )
    assert only(found, "a timeout needs a route")[:3] == (5, 14, "states.go.timeout")
    assert only(found, "duplicate state id")[:3] == (10, 7, "states.box.states.go")


def test_all_problems_are_reported_at_once(tmp_path):
    """Problems of different kinds, in different states and at different depths, in one report."""
    found = problems(
        tmp_path,
        """
        chart: t
        states:
          go:
            behavior: trun
            outcomes: {turn_accomplished: box}
          box:
            initial: inner
            states:
              inner:
                behavior: turn
                outcomes: {turn_accomplished: nowhere}
              done_here: {final: true}
            outcomes: {done: end}
          end: {final: true}
    """,
    )
    assert only(found, "unknown behavior 'trun'")[:3] == (4, 15, "states.go.behavior")
    assert only(found, "unknown target 'nowhere'")[:2] == (11, 39)
    assert len(found) == 2, found


# Each static check docs/charts.md lists, with the line and column where it is reported.
DOCUMENTED_CHECKS = {
    "initial naming a state that is not a child": ("""
        chart: t
        states:
          box:
            initial: end
            states:
              go: {behavior: turn, outcomes: {turn_accomplished: fin}}
              fin: {final: true}
            outcomes: {done: end}
          end: {final: true}
    """, "initial 'end' is not a child of 'box'", (4, 14)),
    "a timeout route without timeout": ("""
        chart: t
        states:
          go:
            behavior: turn
            outcomes: {turn_accomplished: end, timeout: end}
          end: {final: true}
    """, "a timeout route needs timeout: SECONDS", (5, 40)),
    "a timeout routed under on:": ("""
        chart: t
        states:
          go:
            behavior: turn
            timeout: 5.0
            outcomes: {turn_accomplished: end, timeout: end}
            on: {timeout: end}
          end: {final: true}
    """, "route timeouts under outcomes:", (7, 10)),
    "done on a leaf": ("""
        chart: t
        states:
          go:
            behavior: turn
            outcomes: {turn_accomplished: end, done: end}
          end: {final: true}
    """, "only compound states complete (done)", (5, 40)),
    "done on a compound without a final child": ("""
        chart: t
        states:
          box:
            states:
              go: {behavior: turn, outcomes: {turn_accomplished: go}}
            outcomes: {done: end}
          end: {final: true}
    """, "'box' has no final child to complete", (6, 16)),
    "a malformed state id": ("""
        chart: t
        states:
          Go-Now:
            behavior: turn
            outcomes: {turn_accomplished: end}
          end: {final: true}
    """, "state ids are lower-case identifiers", (3, 3)),
    "a reserved state id": ("""
        chart: t
        states:
          send:
            behavior: turn
            outcomes: {turn_accomplished: end}
          end: {final: true}
    """, "'send' is reserved", (3, 3)),
    "a duplicate key": ("""
        chart: t
        states:
          go:
            behavior: turn
            behavior: decide
            outcomes: {turn_accomplished: end}
          end: {final: true}
    """, "duplicate key", (5, 5)),
}


@pytest.mark.parametrize("name", DOCUMENTED_CHECKS)
def test_each_documented_check_is_located(tmp_path, name):
    text, message, (line, column) = DOCUMENTED_CHECKS[name]
    found = problems(tmp_path, text)
    assert only(found, message)[:2] == (line, column), found


def test_cli_check_reports_chart_errors_with_exit_code_2(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("chart: t\nstates:\n  go:\n    behavior: no_such_behavior\n")
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert f"{path}:4:15: states.go.behavior: unknown behavior 'no_such_behavior'" in result.output
    assert "Traceback" not in result.output


def test_every_unknown_behavior_is_reported_not_only_the_first(tmp_path):
    found = problems(tmp_path, """
        chart: t
        states:
          one:
            behavior: hover
            outcomes: {x: two}
          two:
            behavior: levitate
            outcomes: {y: end}
          end: {final: true}
    """)
    unknown = [(line, column) for line, column, _, message in found if "unknown behavior" in message]
    assert unknown == [(4, 15), (7, 15)], found

"""Misuse of the chart language's v2 keys (on:, when:, set:, data:, emit:, reserved names) is a
located ``ateks check`` error, never a run-time surprise."""

import pytest
from typer.testing import CliRunner

from ateks.cli import app
from tests.chart.test_chart_errors import only, problems

BASE = """\
chart: t
data:
  tries: 0
  mode: {type: enum, values: [calm, hurry], default: calm}
states:
  go:
    behavior: turn
    outcomes:
      turn_accomplished: ROUTE
    on: {ONKEY: end}
    EXTRA
  end: {final: true}
"""


def chart(route="end", on_key="user_stop", extra="", head=""):
    text = BASE.replace("ROUTE", route).replace("ONKEY", on_key).replace("EXTRA", extra)
    return text.replace("data:\n", head + "data:\n") if head else text


def test_the_base_chart_is_fine(tmp_path):
    from ateks.chart.loader import load_chart
    from tests.chart.test_chart_errors import REGISTRY

    path = tmp_path / "chart.yaml"
    path.write_text(chart(route='{target: end, when: "data.tries < 3", set: {tries: 1}}'))
    assert load_chart(path, REGISTRY).spec.states["go"].routes("outcomes")[0][2].when


@pytest.mark.parametrize("route, column, fragment", [
    ('{target: end, when: "data.trys < 3"}', 47, "unknown name 'data.trys' (did you mean 'data.tries'?)"),
    ('{target: end, when: "data.tries < 3 and"}', 65, "the expression ends too soon"),
    ('{target: end, when: "data.tries"}', 47, "when needs a condition, but 'data.tries' is a number"),
    ('{target: end, when: "data.mode == 3"}', 60, "'==' compares one of calm, hurry with a number"),
    ('{target: end, when: "data.mode == \'fast\'"}', 60, "'fast' is not one of calm, hurry"),
    ('{target: end, when: "leg.park < 2"}', 47, "'<' orders numbers, not a string (may be unset)"),
    ('{target: end, when: "1 < 2 < 3"}', 53, "a second comparison needs and/or"),
    ("{target: end, when: 'data.tries @ 1'}", 58, "unexpected character '@'"),
])  # fmt: skip
def test_a_bad_guard_is_located_at_its_column_inside_the_expression(tmp_path, route, column,
                                                                   fragment):  # fmt: skip
    line, col, path, _ = only(problems(tmp_path, chart(route=route)), fragment)
    assert (line, col, path) == (9, column, "states.go.outcomes.turn_accomplished.when")


@pytest.mark.parametrize("assign, fragment, path", [
    ("{speed: 1}", "no data key 'speed' (keys: mode, tries)", "set.speed"),
    ("{mode: fast}", "data.mode: 'fast' is not one of calm, hurry", "set.mode"),
    ("{tries: true}", "data.tries: True is not a number", "set.tries"),
    ('{tries: "leg.park_gap"}', "data.tries is a number; this is a number (may be unset)", "set.tries"),
    ('{tries: "data.tries +"}', "the expression ends too soon", "set.tries"),
])  # fmt: skip
def test_a_bad_set_is_located(tmp_path, assign, fragment, path):
    found = problems(tmp_path, chart(route="{target: end, set: " + assign + "}"))
    line, _, where, _ = only(found, fragment)
    assert (line, where) == (9, f"states.go.outcomes.turn_accomplished.{path}")


def test_a_list_of_routes_is_located_by_index(tmp_path):
    route = '\n        - {target: end, when: "data.tries > 1"}\n        - {target: nowhere}'
    line, col, path, _ = only(problems(tmp_path, chart(route=route)), "unknown target 'nowhere'")
    assert (line, path) == (11, "states.go.outcomes.turn_accomplished.1.target")


@pytest.mark.parametrize("on_key", ["configuration", "states", "send", "and", "root"])
def test_an_event_that_shadows_a_statemachine_attribute_or_a_keyword_is_refused(tmp_path, on_key):
    line, col, path, message = only(problems(tmp_path, chart(on_key=on_key)), "is reserved")
    assert (line, col, path) == (10, 10, f"states.go.on.{on_key}")


def test_an_outcome_that_shadows_a_statemachine_attribute_is_refused(tmp_path):
    text = chart().replace("turn_accomplished: end", "turn_accomplished: end\n      events: end")
    found = problems(tmp_path, text)
    assert only(found, "'events' is reserved")[:3] == (10, 7, "states.go.outcomes.events")


def test_done_under_on_is_refused(tmp_path):
    line, _, path, _ = only(problems(tmp_path, chart(on_key="done")), "route completion under outcomes")
    assert (line, path) == (10, "states.go.on.done")


def test_emit_of_an_event_no_state_routes_is_refused(tmp_path):
    found = problems(tmp_path, chart(extra="emit: [user_stop, user_stpo]"))
    line, col, path, message = only(found, "no state routes 'user_stpo' under on:")
    assert (line, col, path) == (11, 23, "states.go.emit.1")
    assert "(routed: user_stop)" in message


@pytest.mark.parametrize("data, fragment, path", [
    ("  send: 0\n", "'send' is reserved", "data.send"),
    ("  Bad: 0\n", "data keys are lower-case identifiers", "data.Bad"),
    ("  level: {type: number, default: low}\n", "default 'low': is not a number", "data.level"),
    ("  level: {type: enum, default: low}\n", "values: belongs to (and is needed by) type enum", "data.level"),
    ("  level: {type: enum, values: [a, b], default: c}\n", "default 'c': is not one of a, b", "data.level"),
    ("  level: [1, 2]\n", "", "data.level"),
])  # fmt: skip
def test_a_bad_data_key_is_located(tmp_path, data, fragment, path):
    found = problems(tmp_path, chart().replace("data:\n", "data:\n" + data))
    assert any(p[2].startswith(path) and fragment in p[3] and p[0] == 3 for p in found), found


def test_cli_check_exits_2_with_the_guards_column(tmp_path):
    path = tmp_path / "chart.yaml"
    path.write_text(chart(route='{target: end, when: "data.trys < 3"}'))
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 2
    assert f"{path}:9:47: states.go.outcomes.turn_accomplished.when: unknown name" in result.output


RETRY = """\
chart: t
data: {}
states:
  go:
    behavior: turn
    timeout: 5
    retry: RETRY
    outcomes: {turn_accomplished: end}
  end: {final: true}
"""


@pytest.mark.parametrize("retry, path, fragment", [
    ("{max: 2, on: [timeout], then: nowhere}", "states.go.retry.then", "unknown target 'nowhere'"),
    ("{max: 2, on: [turn_accomplished, timeout], then: end}", "states.go.retry.on.0",
     "'turn_accomplished' is routed under outcomes: too"),
    ("{max: 2, on: [timeout, spun], then: end}", "states.go.retry.on.1",
     "behavior 'turn' has no outcome 'spun'"),
    ("{max: 0, on: [timeout], then: end}", "states.go.retry.max", "greater than or equal to 1"),
    ("{max: 2, on: [], then: end}", "states.go.retry.on", "at least 1 item"),
])  # fmt: skip
def test_a_bad_retry_is_located(tmp_path, retry, path, fragment):
    found = problems(tmp_path, RETRY.replace("RETRY", retry))
    assert any(p[2] == path and fragment in p[3] and p[0] == 7 for p in found), found


def test_retry_on_timeout_needs_a_timeout_and_its_counter_is_a_reserved_data_key(tmp_path):
    text = RETRY.replace("RETRY", "{max: 2, on: [timeout], then: end}")
    no_timeout = problems(tmp_path, text.replace("    timeout: 5\n", ""))
    assert only(no_timeout, "retrying on timeout needs timeout: SECONDS")[:3] == (6, 26, "states.go.retry.on.0")
    taken = problems(tmp_path, text.replace("data: {}", "data: {go_retries: 0}"))
    assert only(taken, "'go_retries' is the retry counter of state 'go'")[:3] == (2, 8, "data.go_retries")


def test_a_retry_counter_can_be_read_by_a_guard(tmp_path):
    from ateks.chart.loader import load_chart
    from tests.chart.test_chart_errors import REGISTRY

    text = RETRY.replace("RETRY", "{max: 2, on: [timeout], then: end}").replace(
        "turn_accomplished: end", 'turn_accomplished: {target: end, when: "data.go_retries > 0"}')
    path = tmp_path / "chart.yaml"
    path.write_text(text)
    assert "go_retries" in load_chart(path, REGISTRY).data


@pytest.mark.parametrize("extra, path, fragment", [
    ("done_when: any", "states.go.done_when", "done_when is for parallel states"),
    ("done_when: some", "states.go.done_when", "'all' or 'any'"),
    ("priority: 5000", "states.go.priority", "less than or equal to 1000"),
    ("history: deep", "states.go.history", "history needs child states"),
])  # fmt: skip
def test_misplaced_priority_done_when_and_history_are_located(tmp_path, extra, path, fragment):
    found = problems(tmp_path, chart(extra=extra))
    assert any(p[2] == path and fragment in p[3] and p[0] == 11 for p in found), found


def test_priority_on_a_final_state_and_done_when_on_a_chart_that_is_not_parallel(tmp_path):
    text = chart().replace("  end: {final: true}", "  end: {final: true, priority: 2}")
    assert only(problems(tmp_path, text), "a final state runs no behavior")[2] == "states.end.priority"
    text = chart().replace("chart: t\n", "chart: t\ndone_when: any\n")
    assert only(problems(tmp_path, text), "done_when is for parallel charts")[:3] == (2, 12, "done_when")


@pytest.mark.parametrize("extra", ["timeout: 5", "retry: {max: 1, on: [timeout], then: go}",
                                   "behavior: turn", "on: {poke: go}"])
def test_a_final_state_takes_no_behavior_routes_timeout_or_retry(tmp_path, extra):
    text = chart().replace("  end: {final: true}", f"  end:\n    final: true\n    {extra}")
    assert only(problems(tmp_path, text), "a final state takes no")[:3] == (13, 5, "states.end")


def test_an_empty_list_of_routes_is_refused(tmp_path):
    found = problems(tmp_path, chart(route="[]"))
    assert any(p[2] == "states.go.outcomes.turn_accomplished" and "at least 1 item" in p[3] for p in found), found


def test_an_unknown_key_in_a_route_lists_the_keys_as_written(tmp_path):
    found = problems(tmp_path, chart(route="{targte: end}"))
    assert only(found, "unknown key")[2:] == ("states.go.outcomes.turn_accomplished.targte",
                                             "unknown key (expected one of: target, when, set)")
    assert only(found, "required key is missing")[2] == "states.go.outcomes.turn_accomplished.target"


def test_a_mapping_where_a_value_belongs_is_one_clear_error(tmp_path):
    found = problems(tmp_path, chart(route="{target: end, set: {tries: {n: 1}}}"))
    assert [p[3] for p in found if p[2].endswith("set.tries")] == [
        "a value here is a number, a string, true or false"]

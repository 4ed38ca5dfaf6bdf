"""`ateks chart diagram`: the structure the author wrote, in Mermaid and DOT, for every shipped chart."""

import re

import pytest
from typer.testing import CliRunner

from ateks.chart.diagram import dot, edges, mermaid
from ateks.chart.loader import load_chart
from ateks.cli import app
from ateks.files.resources import REPO_ROOT
from tests.chart.test_events_and_data import COUNTING
from tests.chart.test_runner import chart_of

SHIPPED = sorted((REPO_ROOT / "statecharts").glob("*.yaml"))


@pytest.mark.parametrize("fmt", ["mermaid", "dot"])
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_chart_renders_with_one_edge_per_route(path, fmt):
    result = CliRunner().invoke(app, ["chart", "diagram", str(path), "--format", fmt])
    assert result.exit_code == 0, result.output
    chart = load_chart(path)
    arrow = " --> " if fmt == "mermaid" else " -> "
    drawn = [line for line in result.output.splitlines()
             if arrow in line and "[*]" not in line and "init_" not in line]  # fmt: skip
    assert len(drawn) == len(edges(chart)) > 0
    assert "from_origin" not in result.output and "active" not in result.output


def test_a_compounds_routes_leave_the_compound_not_its_child():
    text = mermaid(load_chart(REPO_ROOT / "statecharts" / "ateks.yaml"))
    assert "move_in_room --> decide : done" in text
    assert "approach --> decide" not in text
    assert "turn --> mission_failed : timeout (60 s)" in text
    assert "class mission_failed failure" in text and "class mission_accomplished final" in text


def test_history_is_drawn_as_h_star_and_resume_enters_it():
    chart = load_chart(REPO_ROOT / "statecharts" / "ateks_user.yaml")
    text = mermaid(chart)
    assert 'state "H*" as H_flying' in text
    assert "paused --> H_flying : resume" in text
    assert "flying --> paused : user_stop" in text
    graph = dot(chart)
    assert 'H_flying [label="H*", shape=circle];' in graph
    assert re.search(r"paused -> H_flying \[label=\"resume\"\];", graph)


def test_guards_are_shown_in_brackets(tmp_path):
    text = mermaid(chart_of(tmp_path, COUNTING))
    assert "go --> go : turn_accomplished [data.tries < 2 and state.elapsed >= 0.2]" in text
    assert "go --> done : turn_accomplished\n" in text


def test_dot_is_well_formed_clusters_with_declared_endpoints():
    graph = dot(load_chart(REPO_ROOT / "statecharts" / "ateks.yaml"))
    assert graph.count("{") == graph.count("}")
    declared = set(re.findall(r"^\s*(\w+) \[", graph, re.MULTILINE))
    for source, target in re.findall(r"^\s*(\w+) -> (\w+)", graph, re.MULTILINE):
        assert source in declared and target in declared, (source, target)
    assert 'approach -> decide [label="done", ltail=cluster_move_in_room];' in graph
    assert "subgraph cluster_safety {" in graph and "style=dashed" not in graph.split("cluster_mission")[0]


def test_an_unknown_format_is_refused():
    result = CliRunner().invoke(app, ["chart", "diagram", str(SHIPPED[0]), "--format", "svg"])
    assert result.exit_code == 2 and "unknown format 'svg'; use mermaid or dot" in result.output


def test_an_edge_is_written_inside_the_innermost_compound_holding_both_ends():
    text = mermaid(load_chart(REPO_ROOT / "statecharts" / "ateks.yaml"))
    lines = text.splitlines()
    opened = next(i for i, line in enumerate(lines) if line.endswith(" as move_in_room {"))
    indent = lines[opened][: len(lines[opened]) - len(lines[opened].lstrip())]
    closed = lines.index(indent + "}", opened)
    inside = lines[opened:closed]
    assert indent + "    approach --> room_done : move_in_room_accomplished" in inside
    assert not any("approach --> mission_failed" in line for line in inside)  # leaves the compound
    mission = next(line for line in lines if line.endswith(" as mission {"))
    mission_indent = mission[: len(mission) - len(mission.lstrip())]
    assert mission_indent + "    approach --> mission_failed : no_progress" in lines


def test_a_route_from_inside_a_history_compound_to_it_is_drawn_to_the_compound(tmp_path):
    from tests.chart.test_scxml import RESTART

    text = mermaid(chart_of(tmp_path, RESTART))
    assert "first --> job : turn_accomplished" in text
    assert "paused --> H_job : resume" in text


def test_parallel_regions_are_separated():
    text = mermaid(load_chart(REPO_ROOT / "statecharts" / "ateks_user.yaml"))
    lines = [line.strip() for line in text.splitlines()]
    assert lines.count("--") == 2  # mission -- user -- safety
    first = lines.index("--")
    assert lines[first + 1] == 'state "User commands" as user {'

"""The guard language on its own: precedence, unset values, types, bounds; and the names it reads."""

import pytest

from ateks.chart.data import ChartData
from ateks.chart.expr import MAX_DEPTH, MAX_LENGTH, ExprError, parse, parse_condition, truth
from ateks.chart.schema import DataKey
from ateks.chart.scope import Scope, guard_names
from ateks.mission import Leg, MissionCursor, MissionPlan

VALUES = {"data.n": 2.0, "data.s": "calm", "data.b": True, "leg.park": None, "leg.node": "13"}
NAMES = guard_names({"n": DataKey.model_validate(0), "s": DataKey.model_validate("calm"),
                     "b": DataKey.model_validate(False)})  # fmt: skip


def value(text):
    expr = parse(text)
    expr.check(NAMES)
    return expr.evaluate(VALUES.__getitem__)


@pytest.mark.parametrize("text, expected", [
    ("1 + 2 - 4 < 0", True),
    ("data.n - 1 == 1", True),
    ("-data.n == -2", True),
    ("not data.b or data.n > 1 and data.s == 'calm'", True),   # and binds tighter than or
    ("(not data.b or data.n > 1) and data.s != \"calm\"", False),
    ("not not data.b", True),
    ("leg.park", False),                 # unset is false as a condition
    ("not leg.park and leg.node", True),  # a set optional value is true
    ("leg.park == 'wall'", False),
    ("leg.park != 'wall'", True),         # == and != compare unset like None
    ("leg.node == '13'", True),
    ("1.5e1 >= 15", True),
    (".5 < 1", True),
    ("true and not false", True),
])  # fmt: skip
def test_evaluation(text, expected):
    assert truth(value(text)) is expected


def test_unset_values_make_ordering_false_and_arithmetic_unset():
    names = guard_names({})
    expr = parse_condition("leg.park_gap + 1 > 0", names)
    assert expr.evaluate(lambda name: None) is False
    assert parse("leg.park_gap + 1").evaluate(lambda name: None) is None
    assert parse_condition("leg.park_gap + 1 > 0", names).evaluate(lambda name: 0.2) is True


@pytest.mark.parametrize("text, offset, fragment", [
    ("", 0, "an empty expression"),
    ("(data.n > 1", 11, "missing ')'"),
    ("data.n > 1)", 10, "unexpected ')'"),
    ("'open", 0, "unterminated string"),
    ("data.s + 1 > 0", 0, "'+' needs numbers, not a string"),
    ("-data.s == 1", 1, "'-' needs a number"),
    ("data.n and data.b", 0, "and needs a condition"),
    ("data.b == 1", 10, "'==' compares a bool with a number"),
    ("nothing.here", 0, "unknown name 'nothing.here'"),
])  # fmt: skip
def test_errors_carry_their_offset(text, offset, fragment):
    with pytest.raises(ExprError) as caught:
        parse_condition(text, NAMES)
    assert fragment in str(caught.value) and caught.value.offset == offset


def test_hostile_expressions_are_bounded():
    with pytest.raises(ExprError, match=f"at most {MAX_LENGTH} characters"):
        parse("1 < " + "1" * MAX_LENGTH)
    with pytest.raises(ExprError, match=f"nested more than {MAX_DEPTH} deep"):
        parse("(" * (MAX_DEPTH + 1) + "true" + ")" * (MAX_DEPTH + 1))
    with pytest.raises(ExprError, match="nested more than"):
        parse("not " * (MAX_DEPTH + 1) + "true")
    assert parse("(" * MAX_DEPTH + "true" + ")" * MAX_DEPTH).evaluate(lambda n: None) is True


def test_leg_names_follow_the_leg_model_with_its_enums():
    names = guard_names({})
    assert names["leg.toward"].values == ("start", "end")
    assert names["leg.park_gap"].kind == "number" and names["leg.park_gap"].optional
    assert "leg.control_points" not in names and "leg.params" not in names
    with pytest.raises(ExprError, match="'sideways' is not one of start, end"):
        parse_condition("leg.toward == 'sideways'", names)


def test_the_scope_reads_data_the_current_leg_and_the_mission():
    plan = MissionPlan(legs=[Leg(kind="turn", heading_deg=90), Leg(kind="move_in_room", node="2",
                                                                 park="wall")])  # fmt: skip
    cursor = MissionCursor(plan)
    scope = Scope(ChartData({"n": DataKey.model_validate(3)}), cursor, lambda state: 1.0)
    assert scope.value("leg.kind") is None and scope.value("mission.remaining") == 2.0
    assert scope.value("mission.index") == -1.0 and scope.value("obs.time") is None
    cursor.advance()
    cursor.advance()
    assert scope.value("leg.park") == "wall" and scope.value("mission.remaining") == 0.0
    assert scope.value("data.n") == 3.0 and scope.value("state.elapsed", "go") is None
    cursor.advance()
    assert scope.value("mission.index") == 2.0 and scope.value("mission.remaining") == 0.0


def test_an_unknown_name_lists_the_groups_of_names():
    with pytest.raises(ExprError, match=r"names are data\.\*, leg\.\*, mission\.\*, obs\.\*, "
                                        r"state\.\* \(docs/charts\.md\)"):
        parse_condition("speed > 1", NAMES)


def test_the_negation_of_an_unset_number_is_unset():
    assert parse("-leg.park_gap").evaluate(lambda name: None) is None
    assert parse("-leg.park_gap").evaluate(lambda name: 0.3) == -0.3


def test_the_scope_reads_the_observation_and_the_states_time():
    from types import SimpleNamespace

    import numpy as np

    from ateks.geometry import Pose2D

    scope = Scope(ChartData({}), None, {"go": 2.0}.get)
    seen = SimpleNamespace(time=5.5, pose=Pose2D(1.0, 2.0, np.pi / 2), measured_v=0.3,
                           measured_w=-0.1, readings=SimpleNamespace(sonar=np.array([np.inf, 1.2, 0.8])))  # fmt: skip
    assert scope.value("obs.sonar_min") is None  # no observation yet
    scope.observation = seen
    values = {name: scope.value(f"obs.{name}") for name in ("time", "x", "y", "heading_deg", "v", "w")}
    assert values == {"time": 5.5, "x": 1.0, "y": 2.0, "heading_deg": pytest.approx(90.0), "v": 0.3,
                      "w": -0.1}  # fmt: skip
    assert scope.value("obs.sonar_min") == 0.8
    seen.readings.sonar = np.array([np.inf, np.inf])
    assert scope.value("obs.sonar_min") is None  # nothing in range
    assert scope.value("state.elapsed", "go") == 3.5
    assert scope.value("state.elapsed", "elsewhere") is None
    assert Scope(ChartData({})).value("state.elapsed", "go") is None  # no entry times given
    with pytest.raises(KeyError):
        scope.value("nothing.here")

"""The chart language: what a ``statecharts/*.yaml`` file may say (validated by pydantic).

A state is a leaf (``behavior:`` and ``params:``), a compound (nested ``states:`` with an
``initial:``), a parallel state (``parallel: true``: every child region runs at once) or ``final``.
``outcomes:`` routes the behavior's outcomes (plus ``timeout`` and, on compounds, ``done``) to
targets; ``on:`` routes events sent from outside the chart (a scenario's timeline, the API, the
CLI, a state's ``emit:``). A route is a target, or ``{target, when, set}``, or a list of those
tried in order. ``data:`` declares the chart's typed keys. State ids are global in a chart.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    model_validator,
)

from ateks.chart.expr import BOOL, NUMBER, STRING, Type

IDENTIFIER = r"^[a-z][a-z0-9_]*$"
#: Outcomes every chart understands without a behavior declaring them.
TIMEOUT, DONE = "timeout", "done"


def _scalar(value: Any) -> Any:
    """One clear error for a mapping or a list where a value belongs (not one per scalar type)."""
    if isinstance(value, bool | int | float | str):
        return value
    raise ValueError("a value here is a number, a string, true or false")


DataValue = Annotated[bool | float | str, BeforeValidator(_scalar)]


class DataKey(BaseModel):
    """One typed key of a chart's ``data:`` block. ``retries: 0`` is short for
    ``retries: {type: number, default: 0}`` (numbers, strings and booleans; enums need the long form)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    type: Literal["number", "string", "bool", "enum"]
    default: DataValue
    values: tuple[str, ...] | None = Field(None, min_length=1, description="an enum's values")
    description: str = ""

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema: Any, handler: Any) -> dict[str, Any]:
        """Editors accept the shorthand (a bare default) as well as the mapping."""
        mapping = handler(core_schema)
        return {"anyOf": [{"type": ["number", "string", "boolean"]}, mapping]}

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, value: Any) -> Any:
        if isinstance(value, bool):
            return {"type": "bool", "default": value}
        if isinstance(value, int | float):
            return {"type": "number", "default": value}
        if isinstance(value, str):
            return {"type": "string", "default": value}
        return value

    @model_validator(mode="after")
    def _default_fits(self) -> DataKey:
        if (self.type == "enum") != (self.values is not None):
            raise ValueError("values: belongs to (and is needed by) type enum")
        problem = self.problem(self.default)
        if problem:
            raise ValueError(f"default {self.default!r}: {problem}")
        return self

    @property
    def kind(self) -> Type:
        """The key's type in guard expressions."""
        if self.type == "enum":
            return Type("string", values=self.values)
        return {"number": NUMBER, "string": STRING, "bool": BOOL}[self.type]

    def is_expression(self, value: Any) -> bool:
        """A ``set:`` value for this key is an expression: a string for a number or bool key."""
        return isinstance(value, str) and self.type in ("number", "bool")

    def problem(self, value: Any) -> str | None:
        """Why ``value`` cannot be stored in this key (None when it can)."""
        if self.type == "number":
            ok = isinstance(value, int | float) and not isinstance(value, bool)
        elif self.type == "bool":
            ok = isinstance(value, bool)
        else:
            ok = isinstance(value, str)
        if not ok:
            return f"is not a {'string' if self.type == 'enum' else self.type}"
        if self.values is not None and value not in self.values:
            return f"is not one of {', '.join(self.values)}"
        return None


class Route(BaseModel):
    """One way out of a state for an event: where to, on what condition, setting which data."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)

    target: str = Field(description="state to go to")
    when: str | None = Field(None, description="guard expression (docs/charts.md, Guards)")
    assign: dict[str, DataValue] = Field(
        default_factory=dict, alias="set", description="data key -> value, set on the way"
    )


def _route_form(value: Any) -> str:
    """Which form a route is written in, so a mistake is reported for that form only."""
    if isinstance(value, str):
        return "target"
    return "routes" if isinstance(value, list) else "route"


RouteSpec = Annotated[
    Annotated[str, Tag("target")] | Annotated[Route, Tag("route")]
    | Annotated[list[Route], Field(min_length=1), Tag("routes")],
    Discriminator(_route_form),
]


class RetrySpec(BaseModel):
    """Enter the state again when one of ``on`` happens, at most ``max`` times, then go ``then``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    max: int = Field(ge=1, le=1000, description="retries before giving up")
    on: list[str] = Field(min_length=1, description="outcomes (or timeout) that retry")
    then: str = Field(description="state to go to when the retries are used up")


def retry_counter(state_id: str) -> str:
    """The data key that counts a state's retries (``data.door_pass_retries``; an included
    state ``doorway_a.align`` counts in ``data.doorway_a_align_retries``)."""
    return f"{state_id.replace('.', '_')}_retries"


class StateSpec(BaseModel):
    """One state of a chart."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    description: str = ""
    behavior: str | None = Field(None, description="behavior plugin run while this leaf is active")
    params: dict[str, Any] = Field(default_factory=dict, description="the behavior's Params")
    outcomes: dict[str, RouteSpec] = Field(default_factory=dict, description="outcome -> route")
    on: dict[str, RouteSpec] = Field(default_factory=dict, description="outside event -> route")
    emit: list[str] = Field(default_factory=list, description="outside events sent on entry")
    timeout: float | None = Field(None, gt=0, description="simulated seconds; route `timeout`")
    retry: RetrySpec | None = Field(None, description="re-enter on these outcomes, at most max times")
    initial: str | None = Field(None, description="first child of a compound (default: the first)")
    parallel: bool = Field(False, description="children are regions that run together")
    history: Literal["shallow", "deep"] | None = Field(
        None, description="re-entering resumes the remembered child (deep: and its descendants)"
    )
    done_when: Literal["all", "any"] = Field(
        "all", description="a parallel state completes when all (or any) of its regions do"
    )
    priority: int | None = Field(None, ge=-1000, le=1000, description=(
        "arbitration priority of the behaviors in this state or region (default: the behavior's)"))
    final: bool = Field(False, description="reaching it completes the enclosing state")
    result: Literal["success", "failure"] = Field(
        "success", description="of a top-level final state: how a run that ends there counts"
    )
    states: dict[str, StateSpec] = Field(default_factory=dict, description="children")
    include: str | None = Field(None, description="sub-chart file whose states are the children")
    with_: dict[str, DataValue] = Field(
        default_factory=dict, alias="with", description="the included sub-chart's parameters"
    )

    @property
    def is_compound(self) -> bool:
        return bool(self.states)

    def routes(self, section: str) -> list[tuple[str, tuple[int, ...], Route]]:
        """Every route of ``outcomes`` or ``on`` as (event, index path inside the event, route),
        in the order they are tried."""
        found = []
        for event, spec in getattr(self, section).items():
            if isinstance(spec, str):
                found.append((event, (), Route(target=spec)))
            elif isinstance(spec, Route):
                found.append((event, (), spec))
            else:
                found.extend((event, (index,), route) for index, route in enumerate(spec))
        return found


class ChartFile(BaseModel):
    """A whole chart file."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    chart: str = Field(description="the chart's name")
    description: str = ""
    initial: str | None = Field(None, description="first top-level state (default: the first)")
    parallel: bool = Field(False, description="top-level states are regions that run together")
    done_when: Literal["all", "any"] = Field(
        "all", description="of a parallel chart: the run ends when all (or any) regions are done"
    )
    data: dict[str, DataKey] = Field(default_factory=dict, description="typed keys with defaults")
    states: dict[str, StateSpec] = Field(min_length=1)


class TimedEvent(BaseModel):
    """An outside event sent at a simulated time (a scenario's ``events:``, ``ateks run --event``);
    ``data`` sets chart data keys just before the event is processed."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    at: float = Field(ge=0, le=86_400, description="simulated seconds")
    event: str = Field(description="an event some state routes under on:")
    data: dict[str, DataValue] = Field(default_factory=dict, description="data key -> value")

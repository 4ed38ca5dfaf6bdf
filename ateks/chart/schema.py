"""The chart language: what a ``statecharts/*.yaml`` file may say (validated by pydantic).

A state is a leaf (``behavior:`` and ``params:``), a compound (nested ``states:`` with an
``initial:``), a parallel state (``parallel: true``: every child region runs at once) or ``final``.
``outcomes:`` routes the behavior's outcomes (plus ``timeout`` and, on compounds, ``done``) to
targets; ``on:`` routes chart events raised from outside. State ids are global in a chart.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

IDENTIFIER = r"^[a-z][a-z0-9_]*$"
#: Outcomes every chart understands without a behavior declaring them.
TIMEOUT, DONE = "timeout", "done"


class StateSpec(BaseModel):
    """One state of a chart."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    description: str = ""
    behavior: str | None = Field(None, description="behavior plugin run while this leaf is active")
    params: dict[str, Any] = Field(default_factory=dict, description="the behavior's Params")
    outcomes: dict[str, str] = Field(default_factory=dict, description="outcome -> target state")
    on: dict[str, str] = Field(default_factory=dict, description="chart event -> target state")
    timeout: float | None = Field(None, gt=0, description="simulated seconds; route `timeout`")
    initial: str | None = Field(None, description="first child of a compound (default: the first)")
    parallel: bool = Field(False, description="children are regions that run together")
    final: bool = Field(False, description="reaching it completes the enclosing state")
    result: Literal["success", "failure"] = Field(
        "success", description="of a top-level final state: how a run that ends there counts"
    )
    states: dict[str, StateSpec] = Field(default_factory=dict, description="children")

    @property
    def is_compound(self) -> bool:
        return bool(self.states)


class ChartFile(BaseModel):
    """A whole chart file."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    chart: str = Field(description="the chart's name")
    description: str = ""
    initial: str | None = Field(None, description="first top-level state (default: the first)")
    parallel: bool = Field(False, description="top-level states are regions that run together")
    states: dict[str, StateSpec] = Field(min_length=1)

"""Profiles: which implementation of each behavior a run uses, chosen per run, scenario or leg.

A chart names behaviors (``turn``, ``move_in_room``); a profile picks the class that runs there.
``default`` is the class registered under that name; ``paper`` is the paper's method exactly
(``behaviors/paper/``), registered as ``paper_<name>`` with ``variant_of = "<name>"``. A behavior
with no variant for a profile (Start Mission, Decide) is the same under every profile, so a
profile changes control laws and never the chart.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, get_args

from pydantic import BaseModel

from ateks.behavior import Behavior, registry
from ateks.mission import Profile

if TYPE_CHECKING:
    from ateks.chart.loader import Chart

PROFILES: tuple[str, ...] = get_args(Profile)
DEFAULT_PROFILE = "default"


def variants(profile: str,
             behaviors: Mapping[str, type[Behavior]] | None = None) -> dict[str, type[Behavior]]:  # fmt: skip
    """The classes ``profile`` swaps in, by the name of the behavior each stands in for."""
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r} (known: {', '.join(PROFILES)})")
    known = registry() if behaviors is None else behaviors
    return {cls.variant_of: cls for cls in known.values()
            if cls.profile == profile and cls.variant_of is not None}  # fmt: skip


def rebind(cls: type[Behavior], params: BaseModel,
           overrides: Mapping[str, object] | None = None) -> BaseModel:  # fmt: skip
    """A chart state's params for the class that runs there, with a leg's ``overrides``: only the
    keys the chart gave, so a variant gets its own defaults; a key the class does not take is a
    ValueError."""
    return cls.Params.model_validate({**params.model_dump(exclude_unset=True), **(overrides or {})})


def profile_problems(chart: Chart, profile: str) -> list[str]:
    """What stops ``chart`` from running under ``profile``: a state whose params the class the
    profile runs there does not take. Empty when it can run."""
    found = variants(profile)
    problems = []
    for state, (cls, params) in chart.behaviors.items():
        variant = found.get(cls.name)
        if variant is None:
            continue
        try:
            rebind(variant, params)
        except ValueError as exc:
            first = str(exc).splitlines()
            problems.append(f"state {state!r}: profile {profile} runs {variant.name!r}, which does "
                            f"not take its params: {' '.join(first[1:3]) or first[0]}")  # fmt: skip
    return problems

"""``--set KEY=VALUE``: a parameter changed for one run or one sweep configuration, from the CLI.

``perception.<field>`` overrides the scenario's perception params; ``<behavior>.<param>`` (any
installed behavior, a profile's variant too: ``paper_turn.tolerance_deg``) overrides that param for
every leg of the mission, over what the scenario's legs say (and of every plan a goal mission's
replan writes). VALUE is read as YAML (``0.3``,
``true``, ``[1, 2]``, a word). Every override is checked before anything flies.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from typing import Any

import yaml
from pydantic import ValidationError

from ateks.behavior import registry
from ateks.mission import MissionPlan, merged_params, with_params
from ateks.perception import PerceptionParams
from ateks.scenario import Scenario


def parse_set(text: str) -> tuple[str, str, Any]:
    """``turn.gain=1.5`` as ``("turn", "gain", 1.5)``; ValueError saying what is wrong."""
    key, sep, raw = text.partition("=")
    owner, dot, name = key.strip().partition(".")
    if not sep or not dot or not owner or not name:
        raise ValueError(f"--set {text!r}: write OWNER.KEY=VALUE, e.g. turn.gain=1.5 or "
                         "perception.d_max=2.0")  # fmt: skip
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError as exc:
        raise ValueError(f"--set {text!r}: the value is not YAML: {exc}") from None
    known = registry()
    if owner != "perception" and owner not in known:
        raise ValueError(f"--set {text!r}: no behavior {owner!r} is installed, and it is not "
                         f"perception (behaviors: {', '.join(sorted(known))})")  # fmt: skip
    model = PerceptionParams if owner == "perception" else known[owner].Params
    if name not in model.model_fields:
        raise ValueError(f"--set {text!r}: {owner} has no {name!r} (it has: "
                         f"{', '.join(model.model_fields)})")  # fmt: skip
    try:
        model.model_validate({name: value})
    except ValidationError as exc:
        raise ValueError(f"--set {text!r}: {exc.errors()[0]['msg']}") from None
    return owner, name, value


def with_overrides(scenario: Scenario, sets: Iterable[str]) -> Scenario:
    """``scenario`` with the ``--set`` overrides applied (checked: ValueError)."""
    parsed = [parse_set(text) for text in sets]
    if not parsed:
        return scenario
    perception = {name: value for owner, name, value in parsed if owner == "perception"}
    params: dict[str, dict[str, Any]] = {}
    for owner, name, value in parsed:
        if owner != "perception":
            params.setdefault(owner, {})[name] = value
    legs = [with_params(leg, params) for leg in scenario.mission.legs]
    try:
        tuned = PerceptionParams.model_validate({**scenario.perception.model_dump(), **perception})
    except ValidationError as exc:  # a pair of values that do not fit together
        raise ValueError(f"--set perception: {exc.errors()[0]['msg']}") from None
    planner = scenario.planner
    if planner is not None:  # a goal's replans write legs of their own: they get the params too
        planner = dataclasses.replace(planner, leg_params=merged_params(planner.leg_params, params))
    return dataclasses.replace(scenario, mission=MissionPlan(legs=legs), perception=tuned, planner=planner)

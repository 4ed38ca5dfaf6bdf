"""docs/behaviors.md and docs/perception.md list every param with its default and its valid range."""

import re

import pytest
from annotated_types import Ge, Gt, Le, Lt, MaxLen, MinLen

from ateks.behavior import registry
from ateks.perception.params import PerceptionParams
from ateks.resources import REPO_ROOT

BEHAVIORS = (REPO_ROOT / "docs" / "behaviors.md").read_text()
PERCEPTION = (REPO_ROOT / "docs" / "perception.md").read_text()
ROW = re.compile(r"^\| `(\w+)` \| (`[^|]*`) \| ([^|]*) \|", flags=re.M)
BOUNDS = {Gt: ("> {}", "gt"), Ge: (">= {}", "ge"), Lt: ("< {}", "lt"), Le: ("<= {}", "le"),
          MinLen: ("at least {} items", "min_length"), MaxLen: ("at most {} items", "max_length")}  # fmt: skip


def default_text(field) -> str:
    value = field.default if field.default_factory is None else field.default_factory()
    return f"`{value}`"


def valid_text(field) -> str:
    """The field's bounds as the docs write them: ``> 0, <= 180``; ``any`` without bounds."""
    parts = [template.format(getattr(bound, name)) for bound in field.metadata
             for kind, (template, name) in BOUNDS.items() if isinstance(bound, kind)]  # fmt: skip
    return ", ".join(parts) or "any"


def documented(section: str) -> dict[str, tuple[str, str]]:
    return {name: (default, valid.strip()) for name, default, valid in ROW.findall(section)}


def expected(model) -> dict[str, tuple[str, str]]:
    return {key: (default_text(f), valid_text(f)) for key, f in model.model_fields.items()}


@pytest.mark.parametrize("name", sorted(registry()))
def test_every_behavior_param_is_documented_with_its_default_and_range(name):
    section = BEHAVIORS.split(f"\n## {name}\n", 1)[1].split("\n## ", 1)[0]
    assert documented(section) == expected(registry()[name].Params)


def test_every_perception_param_is_documented_with_its_default_and_range():
    section = PERCEPTION.split("\n## Parameters\n", 1)[1].split("\n## ", 1)[0]
    assert documented(section) == expected(PerceptionParams)


@pytest.mark.parametrize("name", sorted(registry()))
def test_behavior_params_are_read_only_as_documented(name):
    """One Params instance serves every entry of a chart state: a behavior that could change it
    would change the next entry's behavior too."""
    from pydantic import ValidationError

    params = registry()[name].Params()
    key = next(iter(registry()[name].Params.model_fields), None)
    if key is None:
        return
    with pytest.raises(ValidationError, match="frozen"):
        setattr(params, key, getattr(params, key))

"""docs/behaviors.md lists every param of every built-in behavior with its default."""

import re

import pytest

from ateks.behavior import registry
from ateks.resources import REPO_ROOT

DOC = (REPO_ROOT / "docs" / "behaviors.md").read_text()


def default_text(field) -> str:
    value = field.default if field.default_factory is None else field.default_factory()
    return f"`{value}`"


def documented_params(name: str) -> dict[str, str]:
    section = DOC.split(f"\n## {name}\n", 1)[1].split("\n## ", 1)[0]
    return dict(re.findall(r"^\| `(\w+)` \| (`[^|]*`) \|", section, flags=re.M))


@pytest.mark.parametrize("name", sorted(registry()))
def test_every_param_is_documented_with_its_default(name):
    fields = registry()[name].Params.model_fields
    expected = {key: default_text(field) for key, field in fields.items()}
    assert documented_params(name) == expected

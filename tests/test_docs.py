"""docs/behaviors.md and docs/perception.md list every param with its default and its valid range."""

import re

import pytest
from annotated_types import Ge, Gt, Le, Lt, MaxLen, MinLen

from ateks.behavior import registry
from ateks.files.resources import REPO_ROOT
from ateks.perception.params import PerceptionParams

BEHAVIORS = (REPO_ROOT / "docs" / "behaviors.md").read_text()
PERCEPTION = (REPO_ROOT / "docs" / "perception.md").read_text()
ROW = re.compile(r"^\| `(\w+)` \| (`[^|]*`) \| ([^|]*) \|", flags=re.M)
BOUNDS = {Gt: ("> {}", "gt"), Ge: (">= {}", "ge"), Lt: ("< {}", "lt"), Le: ("<= {}", "le"),
          MinLen: ("at least {} items", "min_length"), MaxLen: ("at most {} items", "max_length")}  # fmt: skip


def default_text(field) -> str:
    if field.is_required():
        return "`required`"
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

    params = registry()[name].Params.model_construct()  # required params (a model file) unset
    key = next(iter(registry()[name].Params.model_fields), None)
    if key is None:
        return
    with pytest.raises(ValidationError, match="frozen"):
        setattr(params, key, getattr(params, key, None))


CHARTS = (REPO_ROOT / "docs" / "charts.md").read_text()
KEY_ROW = re.compile(r"^\| `(\w+)` \| ", flags=re.M)


def key_table(title: str) -> list[str]:
    """The keys of the table that follows ``title`` in docs/charts.md."""
    section = CHARTS.split(f"\n{title}\n", 1)[1].lstrip("\n").split("\n\n", 1)[0]
    return KEY_ROW.findall(section)


def schema_keys(model) -> list[str]:
    return [field.alias or name for name, field in model.model_fields.items()]


@pytest.mark.parametrize("title, model", [
    ("Top level:", "ChartFile"), ("A state:", "StateSpec"),
    ("changes nothing):", "Route"),
])  # fmt: skip
def test_the_chart_key_tables_are_the_schemas_keys(title, model):
    from ateks.chart import schema

    assert sorted(key_table(title)) == sorted(schema_keys(getattr(schema, model)))


def test_every_chart_key_has_an_example_in_a_yaml_block():
    import yaml

    from ateks.chart import include, schema

    blocks = re.findall(r"```yaml\n(.*?)```", CHARTS, flags=re.S)
    for block in blocks:  # every example is YAML, but for the elisions of the paper's chart
        if not any(line.strip() == "..." for line in block.splitlines()):
            yaml.safe_load(block.replace("${", "_{"))
    written = "\n".join(blocks)
    models = (schema.ChartFile, schema.StateSpec, schema.Route, schema.DataKey, schema.RetrySpec,
              schema.TimedEvent, include.SubChartFile)  # fmt: skip
    missing = [f"{m.__name__}.{key}" for m in models for key in schema_keys(m)
               if not re.search(rf"(^|[\s{{,]){key}:", written, flags=re.M)]  # fmt: skip
    assert missing == []


def test_the_cli_reference_is_generated_from_every_command():
    """The docs site's CLI page (mkdocs_hooks.py) is written from the commands at each build."""
    import typer

    from ateks.cli import app
    from mkdocs_hooks import cli_reference

    reference = cli_reference()
    commands = typer.main.get_command(app).commands
    assert {"run", "check", "compare", "sweep", "behaviors"} <= set(commands)
    for name in commands:
        assert f"## `ateks {name}`" in reference
    assert "--profile" in reference

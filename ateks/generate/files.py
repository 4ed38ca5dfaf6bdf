"""A generated world and scenario, written as the ordinary files a user would write by hand."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import Field

from ateks.files.resources import DEFAULT_CHART

#: A ``[low, high]`` range of a generator parameter.
Range = tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]]


class _FlowLists(yaml.SafeDumper):
    """Lists of numbers on one line (``[1.5, 2.0]``), everything else in block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
    flat = all(isinstance(item, int | float) for item in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flat)


def _represent_float(dumper: yaml.SafeDumper, data: float) -> yaml.Node:
    return dumper.represent_float(round(data, 4))


_FlowLists.add_representer(list, _represent_list)
_FlowLists.add_representer(float, _represent_float)


def _dump(data: dict, header: str) -> str:
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    return comment + yaml.dump(data, Dumper=_FlowLists, sort_keys=False, width=100)


def scenario_data(name: str, description: str, seed: int, heading_deg: float, time_limit: float,
                  mission: list[dict]) -> dict[str, Any]:  # fmt: skip
    """A generated scenario's data: it starts at the world's ``start`` node."""
    return {"name": name, "description": description, "seed": seed,
            "start": {"node": "start", "theta_deg": round(heading_deg, 1)},
            "time_limit": time_limit, "mission": mission}  # fmt: skip


@dataclass(frozen=True)
class Generated:
    """A world file's data, a scenario's data (without its file paths) and facts about them."""

    world: dict[str, Any]
    scenario: dict[str, Any]
    stats: dict[str, float] = field(default_factory=dict)

    def write(self, folder: Path, chart: Path = DEFAULT_CHART) -> tuple[Path, Path]:
        """Write ``world.yaml`` and ``scenario.yaml`` into ``folder``; returns both paths."""
        folder.mkdir(parents=True, exist_ok=True)
        facts = "\n".join(f"{key}: {value}" for key, value in self.stats.items())
        world_path, scenario_path = folder / "world.yaml", folder / "scenario.yaml"
        world_path.write_text(_dump(self.world, f"{self.world['description']}\n{facts}"))
        try:
            chart_ref = os.path.relpath(chart.resolve(), folder.resolve())
        except ValueError:  # another drive on Windows
            chart_ref = str(chart.resolve())
        scenario = {"name": self.scenario["name"], "description": self.scenario["description"],
                    "world": "world.yaml", "chart": chart_ref,
                    **{k: v for k, v in self.scenario.items() if k not in ("name", "description")}}  # fmt: skip
        scenario_path.write_text(_dump(scenario, f"generated scenario\n{facts}"))
        return world_path, scenario_path

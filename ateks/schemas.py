"""JSON Schemas of the files users write, for editors' YAML language support."""

from __future__ import annotations

import json
from pathlib import Path

from ateks.chart.schema import ChartFile
from ateks.scenario import ScenarioFile
from ateks.sim.world import WorldFile

FILES = {"chart": ChartFile, "world": WorldFile, "scenario": ScenarioFile}


def write_schemas(directory: str | Path) -> list[Path]:
    """Write ``<kind>.schema.json`` for every file kind into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for kind, model in FILES.items():
        schema = model.model_json_schema()
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema["title"] = f"ATEKS {kind} file"
        path = directory / f"{kind}.schema.json"
        path.write_text(json.dumps(schema, indent=2) + "\n")
        written.append(path)
    return written

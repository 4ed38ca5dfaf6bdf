"""Which kind of file a user handed us, and its full validation."""

from __future__ import annotations

from pathlib import Path

from ateks.diagnostics import Diagnostic, InputError
from ateks.yamlsource import load_yaml


def check_file(path: str | Path) -> str:
    """Validate a world (or later chart/scenario) file; returns its kind or raises InputError."""
    from ateks.sim.world import check_world_document

    doc = load_yaml(path)
    if isinstance(doc.data, dict) and ("walls" in doc.data or "nodes" in doc.data):
        check_world_document(doc)
        return "world"
    raise InputError(
        [
            Diagnostic(
                doc.file,
                1,
                1,
                "",
                "not a world file (expected `walls:` or `nodes:` at the top level)",
            )
        ]
    )

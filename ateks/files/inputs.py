"""Which kind of file a user handed us, told apart by its top-level keys, and its full check."""

from __future__ import annotations

from pathlib import Path

from ateks.files.diagnostics import Diagnostic, InputError
from ateks.files.yamlsource import WORLD_MAX_BYTES, WORLD_MAX_VALUES, load_yaml, validate

#: A top-level key that only this kind of file has.
MARKERS = (("mission", "scenario"), ("goal", "scenario"), ("sweep", "sweep"), ("subchart", "subchart"),
           ("states", "chart"), ("walls", "world"), ("rooms", "annotations"), ("closed", "annotations"),
           ("doors", "annotations"), ("nodes", "world"))  # fmt: skip


def check_file(path: str | Path) -> str:
    """Validate a world, chart or scenario file; returns its kind or raises InputError."""
    from ateks.chart.include import SubChartFile
    from ateks.chart.loader import check_chart_document
    from ateks.scenario import check_scenario_document
    from ateks.sim.world import check_world_document

    try:
        doc = load_yaml(path)
    except InputError as common:  # only a world may be larger than the common bounds
        try:
            doc = load_yaml(path, max_bytes=WORLD_MAX_BYTES, max_values=WORLD_MAX_VALUES)
        except InputError:
            raise common from None
        if kind_of(doc) != "world":
            raise common from None
    kind = kind_of(doc)
    if kind == "chart":
        check_chart_document(doc)
    elif kind == "scenario":
        check_scenario_document(doc)
    elif kind == "world":
        check_world_document(doc)
    elif kind == "sweep":
        from ateks.sweep.spec import check_sweep_document

        check_sweep_document(doc)
    elif kind == "annotations":
        from ateks.building.annotations import Annotations

        validate(doc, Annotations)  # its names are checked on a graph (ateks graph, a goal scenario)
    elif kind == "subchart":
        validate(doc, SubChartFile)  # its states are checked where a chart includes it
    else:
        message = ("not an ATEKS file: expected a top-level `mission:` or `goal:` (scenario), "
                   "`states:` (chart), `subchart:` (sub-chart), `sweep:` (sweep), `walls:` (world) "
                   "or `rooms:` (annotations) key")
        raise InputError([Diagnostic(doc.file, 1, 1, "", message)])
    return kind


def kind_of(doc) -> str | None:
    """Which kind of ATEKS file a parsed document is, by its top-level keys (None: none of ours)."""
    if isinstance(doc.data, dict):
        return next((k for marker, k in MARKERS if marker in doc.data), None)
    return None

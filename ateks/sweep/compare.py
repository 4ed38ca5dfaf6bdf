"""The profile comparison: per scenario and profile, over the same seeds, the figures that say
where our default behaviors improve on the paper's method (docs/behaviors.md prints this table).
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ateks.sweep.table import wilson

#: (column heading, how it is read from a group's rows)
HEADINGS = ("scenario", "profile", "runs", "success (95 %)", "contacts", "time [s]", "path [m]",
            "min clearance [m]", "corridor lateral std [cm]", "w swings per m",
            "stops at hand-overs", "lowest speed ratio (others)")  # fmt: skip


def _mean(values: Iterable[float | None]) -> float | None:
    known = [v for v in values if v is not None and math.isfinite(v)]
    return statistics.fmean(known) if known else None


def _least(values: Iterable[float | None]) -> float | None:
    known = [v for v in values if v is not None and math.isfinite(v)]
    return min(known) if known else None


def comparison(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per (scenario, profile), in first-seen order: success rate with its Wilson
    interval, runs with a contact, means over the accomplished runs (time, path, corridor
    lateral std after settling, w swings per metre, hand-overs made on the move that led into a
    stop), the least clearance and the lowest speed ratio of a hand-over that is not a stop,
    over every run."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault((Path(row["scenario"]).stem, row.get("profile") or "scenario's"), []).append(row)
    table = []
    for (scenario, profile), members in groups.items():
        won = [row for row in members if row["success"]]
        low, high = wilson(len(won), len(members))
        table.append({
            "scenario": scenario, "profile": profile, "runs": len(members), "successes": len(won),
            "success_low95": low, "success_high95": high,
            "contacts": sum(row.get("contacts", 0) > 0 for row in members),
            "time": _mean(row.get("sim_time") for row in won),
            "path": _mean(row.get("path_length") for row in won),
            "min_clearance": _least(row.get("min_clearance") for row in members),
            "corridor_lateral_std": _mean(row.get("corridor_lateral_std") for row in won),
            "oscillation_per_m": _mean(row.get("oscillation_per_m") for row in won),
            "stopping_hand_overs": _mean(row.get("stopping_hand_overs") for row in won),
            "lowest_speed_ratio": _least(row.get("lowest_speed_ratio") for row in members),
        })  # fmt: skip
    return table


def _cell(value: float | None, digits: int, scale: float = 1.0) -> str:
    return "-" if value is None else f"{value * scale:.{digits}f}"


def markdown(table: list[dict[str, Any]]) -> str:
    """The comparison as a Markdown table."""
    lines = ["| " + " | ".join(HEADINGS) + " |", "|" + "---|" * len(HEADINGS)]
    for entry in table:
        rate = entry["successes"] / entry["runs"]
        success = f"{rate:.2f} ({entry['success_low95']:.2f}-{entry['success_high95']:.2f})"
        cells = [entry["scenario"], entry["profile"], str(entry["runs"]), success,
                 str(entry["contacts"]), _cell(entry["time"], 1), _cell(entry["path"], 1),
                 _cell(entry["min_clearance"], 3), _cell(entry["corridor_lateral_std"], 1, 100),
                 _cell(entry["oscillation_per_m"], 2), _cell(entry["stopping_hand_overs"], 1),
                 _cell(entry["lowest_speed_ratio"], 2)]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"

"""A sweep's outputs: ``runs.parquet`` (one row per run), ``summary.csv`` (per configuration: runs,
success rate with a Wilson 95 % interval, contact rate) and ``success.png``."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

#: z of a two-sided 95 % interval.
Z95 = 1.959963984540054


def wilson(successes: int, runs: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a success rate: sound at 0 and at 100 %, unlike p +- z*se."""
    if runs == 0:
        return 0.0, 1.0
    p = successes / runs
    centre = (p + z * z / (2 * runs)) / (1 + z * z / runs)
    half = z * math.sqrt(p * (1 - p) / runs + z * z / (4 * runs * runs)) / (1 + z * z / runs)
    return max(0.0, centre - half), min(1.0, centre + half)


def write_parquet(rows: Iterable[dict[str, Any]], path: Path) -> Path:
    """All rows, sorted by configuration, generated world and seed; columns a row lacks are null."""
    ordered = sorted(rows, key=lambda row: (row["config"], row.get("world") or 0, row["seed"]))
    columns = list(dict.fromkeys(key for row in ordered for key in row))
    table = pa.Table.from_pylist([{key: row.get(key) for key in columns} for row in ordered])
    pq.write_table(table, path)
    return path


def summarise(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per configuration, in first-seen order."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault(row["config"], []).append(row)
    summary = []
    for config, members in groups.items():
        runs = len(members)
        successes = sum(bool(row["success"]) for row in members)
        low, high = wilson(successes, runs)
        summary.append({"config": config, "label": members[0]["label"], "runs": runs,
                        "successes": successes, "success_rate": successes / runs,
                        "success_low95": low, "success_high95": high,
                        "contact_rate": sum(row.get("contacts", 0) > 0 for row in members) / runs,
                        "errors": sum(row.get("status") == "error" for row in members)})  # fmt: skip
    return summary


def write_summary(summary: list[dict[str, Any]], path: Path) -> Path:
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(summary[0]) if summary else ["config"])
        writer.writeheader()
        for entry in summary:
            writer.writerow({key: (f"{value:.4f}" if isinstance(value, float) else value)
                             for key, value in entry.items()})  # fmt: skip
    return path


def save_success_figure(summary: list[dict[str, Any]], path: Path) -> Path:
    """Success rate per configuration with its 95 % interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [entry["label"] for entry in summary]
    rates = [entry["success_rate"] for entry in summary]
    below = [max(0.0, entry["success_rate"] - entry["success_low95"]) for entry in summary]
    above = [max(0.0, entry["success_high95"] - entry["success_rate"]) for entry in summary]
    figure, axes = plt.subplots(figsize=(max(4.0, 1.2 * len(labels) + 2), 3.5))
    axes.bar(range(len(labels)), rates, color="#4c72b0")
    axes.errorbar(range(len(labels)), rates, yerr=[below, above], fmt="none", ecolor="black", capsize=4)
    axes.set_xticks(range(len(labels)), labels, rotation=20, ha="right")
    axes.set_ylim(0, 1.05)
    axes.set_ylabel("success rate (95 % Wilson interval)")
    for index, entry in enumerate(summary):
        axes.annotate(f"{entry['successes']}/{entry['runs']}", (index, 0.02), ha="center", fontsize=8,
                      color="white")  # fmt: skip
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path

"""``ateks sweep``: check the scenarios, fly what is missing, write the table, summary and figure."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ateks.sweep.local import fly_local, load_rows, saved_keys
from ateks.sweep.plan import Run
from ateks.sweep.ray_backend import fly_ray
from ateks.sweep.table import save_success_figure, summarise, write_parquet, write_summary


@dataclass(frozen=True)
class SweepOutputs:
    folder: Path

    @property
    def rows(self) -> Path:
        return self.folder / "rows"

    @property
    def parquet(self) -> Path:
        return self.folder / "runs.parquet"

    @property
    def summary(self) -> Path:
        return self.folder / "summary.csv"

    @property
    def figure(self) -> Path:
        return self.folder / "success.png"


def missing_runs(runs: list[Run], outputs: SweepOutputs) -> list[Run]:
    """The runs whose row is not saved yet (``--resume`` flies only these)."""
    saved = saved_keys(outputs.rows)
    return [run for run in runs if run.key not in saved]


BACKENDS = ("local", "ray")


def sweep(runs: list[Run], outputs: SweepOutputs, jobs: int, done=lambda row: None,
          backend: str = "local", address: str | None = None) -> list[dict[str, Any]]:  # fmt: skip
    """Fly the missing runs on ``backend`` (a local pool of ``jobs`` workers, or Ray tasks on the
    cluster at ``address``), then write the outputs from every row of ``runs`` saved so far (even
    when the flying is interrupted); the summary per configuration."""
    try:
        if backend == "ray":
            fly_ray(missing_runs(runs, outputs), outputs.rows, address, done)
        else:
            fly_local(missing_runs(runs, outputs), outputs.rows, jobs, done)
    finally:
        summary = write_outputs(runs, outputs)
    return summary


def write_outputs(runs: list[Run], outputs: SweepOutputs) -> list[dict[str, Any]]:
    saved = load_rows(outputs.rows)
    rows = [saved[run.key] for run in runs if run.key in saved]
    if not rows:
        return []
    write_parquet(rows, outputs.parquet)
    summary = summarise(rows)
    write_summary(summary, outputs.summary)
    save_success_figure(summary, outputs.figure)
    return summary

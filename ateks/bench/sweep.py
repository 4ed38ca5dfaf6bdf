"""``ateks bench sweep``: runs per hour of Scenario 1 swept on the local pool (and on Ray)."""

from __future__ import annotations

import time
from pathlib import Path

from ateks.files.resources import DEFAULT_WORLD


def bench_sweep(seeds: int = 32, jobs: int | None = None) -> dict[str, float]:
    """Runs per hour of Scenario 1 swept at 160x120 and at 640x480, start-up and worker imports
    included (what a user waits for): on the local pool of ``jobs`` workers (default: the cores),
    and, when Ray is installed, on a Ray started on this machine (``..._ray``, and its share of
    the local figure)."""
    import importlib.util
    import os
    import tempfile

    from ateks.sweep.command import SweepOutputs, sweep
    from ateks.sweep.plan import grid

    scenario = str(DEFAULT_WORLD.with_name("scenario1.yaml"))
    workers = jobs or os.cpu_count() or 1
    figures: dict[str, float] = {"workers": workers, "seeds": seeds}
    backends = ["local"] + (["ray"] if importlib.util.find_spec("ray") is not None else [])
    for backend in backends:
        tag = "" if backend == "local" else "_ray"
        for width, height in ((160, 120), (640, 480)):
            with tempfile.TemporaryDirectory() as folder:
                runs = grid([scenario], list(range(seeds)), [(width, height)], [()])
                started = time.perf_counter()
                summary = sweep(runs, SweepOutputs(Path(folder)), workers, backend=backend)
                elapsed = time.perf_counter() - started
            figures[f"runs_per_hour_{width}{tag}"] = len(runs) / elapsed * 3600
            figures[f"success_rate_{width}{tag}"] = summary[0]["success_rate"]
            if tag:
                figures[f"ray_over_local_{width}"] = (figures[f"runs_per_hour_{width}{tag}"]
                                                      / figures[f"runs_per_hour_{width}"])  # fmt: skip
    return figures

"""The local backend: a warm process pool, one numba thread per worker, rows saved as they come.

Each finished run is written to ``rows/<key>.json`` at once (to a temporary name, then renamed),
so a sweep stopped or killed at any moment keeps every row it finished. A worker that dies (killed,
out of memory) breaks the pool: the runs it took down are flown again once in a fresh pool, and a
run that takes a pool down twice is an error row; the sweep goes on.
"""

from __future__ import annotations

import json
import multiprocessing
import os
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from ateks.sweep.fly import error_row, fly, warm_worker
from ateks.sweep.plan import Run

Row = dict[str, Any]


def save_row(folder: Path, row: Row) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    partial = folder / f".{row['key']}.json.part"
    partial.write_text(json.dumps(row, default=str))
    os.replace(partial, folder / f"{row['key']}.json")


def saved_keys(folder: Path) -> set[str]:
    """The keys of the rows saved so far, from their file names (no file is read)."""
    return {path.stem for path in folder.glob("*.json")} if folder.is_dir() else set()


def load_rows(folder: Path) -> dict[str, Row]:
    """The rows saved so far, by run key."""
    if not folder.is_dir():
        return {}
    return {path.stem: json.loads(path.read_text()) for path in sorted(folder.glob("*.json"))}


def fly_local(runs: Iterable[Run], folder: Path, jobs: int,
              done: Callable[[Row], None] = lambda row: None,
              flyer: Callable[[Run], Row] = fly) -> None:  # fmt: skip
    """Fly ``runs`` on ``jobs`` worker processes, saving each row in ``folder`` as it finishes.

    When a worker dies, the pool breaks and every run not finished in it is flown again in a
    fresh pool; runs that break that one too are flown once more, each alone in its own worker,
    so only the run that kills its worker becomes an error row."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # inherited by the workers when they start
    again = _fly_pool(list(runs), jobs, folder, done, flyer)
    if again:
        again = _fly_pool(again, jobs, folder, done, flyer)
    for run in again:
        if _fly_pool([run], 1, folder, done, flyer):
            row = error_row(run, "error: its worker died (killed, or out of memory)")
            save_row(folder, row)
            done(row)


def _fly_pool(runs: list[Run], jobs: int, folder: Path, done: Callable[[Row], None],
              flyer: Callable[[Run], Row]) -> list[Run]:  # fmt: skip
    """Fly ``runs`` in one pool; the runs it could not finish because it broke."""
    broken = []
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=warm_worker) as pool:
        futures: dict[Future, Run] = {pool.submit(flyer, run): run for run in runs}
        while futures:
            finished, _ = wait(futures, return_when=FIRST_COMPLETED)
            for future in finished:
                run = futures.pop(future)
                try:
                    row = future.result()
                except BrokenProcessPool:
                    broken.append(run)
                    continue
                except Exception as exc:  # the flyer raised, or its row could not come back
                    row = error_row(run, f"error: {type(exc).__name__}: {exc}")
                save_row(folder, row)
                done(row)
    return broken

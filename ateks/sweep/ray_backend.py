"""The Ray backend: each run a Ray Core task, on this machine or on a cluster (``--address``).

Rows are saved by the driver as the tasks finish, exactly as the local backend saves them, so a
sweep stopped at any moment keeps every finished row and ``--resume`` flies only the others. A task
whose worker dies (killed, out of memory) is an error row; the sweep goes on. Every node must have
the same ATEKS (and the scenario files at the same paths) installed: docs/sweeps.md.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path

from ateks.sweep.fly import error_row, fly
from ateks.sweep.local import Row, save_row
from ateks.sweep.plan import Run


def _fly_one_thread(run: Run) -> Row:
    """A task: one numba thread, as a local worker has. Set here rather than in a Ray runtime_env,
    which would make Ray start a second set of workers for it (about a second more per sweep)."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # a worker that has not imported numba yet
    import numba

    numba.set_num_threads(1)  # and one that has (the setting is per thread)
    return fly(run)


def fly_ray(runs: Iterable[Run], folder: Path, address: str | None = None,
            done: Callable[[Row], None] = lambda row: None) -> None:  # fmt: skip
    """Fly ``runs`` as Ray tasks (one CPU each) on the cluster at ``address`` (None: start a
    local one), saving each row in ``folder`` as it finishes."""
    try:
        import ray
    except ImportError as exc:  # the optional extra is not installed
        raise RuntimeError("the ray backend needs Ray: pip install 'ateks[ray]'") from exc
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, log_to_driver=False)
    task = ray.remote(num_cpus=1, max_retries=0)(_fly_one_thread)
    try:
        pending = {task.remote(run): run for run in runs}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                run = pending.pop(ref)
                try:
                    row = ray.get(ref)
                except ray.exceptions.RayError as exc:  # its worker died, or Ray lost it
                    row = error_row(run, f"error: its worker died ({type(exc).__name__})")
                save_row(folder, row)
                done(row)
    finally:
        if started_here:
            ray.shutdown()

"""One run of a sweep in a worker process: fly it, and say what happened as one flat row."""

from __future__ import annotations

import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

from ateks.sweep.plan import Run

#: Metrics copied into each row as they are (numbers and flags), beside the fields every row has.
METRIC_COLUMNS = ("path_length", "min_clearance", "max_abs_v", "max_abs_w", "rms_tracking_error_v",
                  "rms_tracking_error_w", "real_time_factor", "parking_heading_error_deg",
                  "oscillation_per_m", "lowest_speed_ratio", "stopping_hand_overs")  # fmt: skip


def warm_worker() -> None:
    """A pool worker's start: the heavy imports done once, so each run pays only for itself (its
    one numba thread comes from the environment the pool's parent sets)."""
    import ateks.scenario  # noqa: F401
    import ateks.session  # noqa: F401


def base_row(run: Run) -> dict[str, Any]:
    """What every row says of its run: which it is, and the command that flies it again."""
    config = run.config
    return {"key": run.key, "config": config.id, "label": config.label, "scenario": config.scenario,
            "generator": config.generator or "", "world": run.world,
            "kinect": f"{config.kinect[0]}x{config.kinect[1]}" if config.kinect else "",
            "faults": ";".join(config.faults), "profile": config.profile or "",
            "sets": ";".join(config.sets), "seed": run.seed,
            "refly": run.refly}


def error_row(run: Run, reason: str, wall_time: float = 0.0) -> dict[str, Any]:
    """A run that did not fly to an end: why, in ``reason``."""
    return {**base_row(run), "status": "error", "success": False, "contacts": 0, "reason": reason,
            "wall_time": wall_time}


def _scenario(run: Run, folder: Path):
    """The run's scenario: its file, or its generated world written into ``folder`` (checked
    against the run's faults, which a sweep could not check before the world existed)."""
    from ateks.faults import fault_problems
    from ateks.generate.families import generate_world
    from ateks.overrides import with_overrides
    from ateks.scenario import load_scenario

    config = run.config
    if config.generator is None:
        return with_overrides(load_scenario(config.scenario), config.sets)
    _, path = generate_world(config.generator, run.world, config.generator_options).write(folder)
    scenario = with_overrides(load_scenario(path), config.sets)
    sonars = [mount.name for mount in scenario.spec.sim.sonar.mounts]
    problems = fault_problems(config.fault_models(), scenario.world, sonars)
    if problems:
        index, key, message = problems[0]
        raise ValueError(f"fault {config.faults[index]!r}: {key}: {message}")
    return scenario


def fly(run: Run) -> dict[str, Any]:
    """The row of one run; an exception in it is an error row, not a lost sweep."""
    from ateks.session import run_scenario

    config, row = run.config, base_row(run)
    started = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="ateks-sweep-") as folder:
            scenario = _scenario(run, Path(folder))
            result, metrics = run_scenario(scenario, seed=run.seed,
                                           kinect=config.kinect, faults=config.fault_models(),
                                           profile=config.profile)  # fmt: skip
    except Exception as exc:  # a row that says why, so the sweep goes on
        last = traceback.extract_tb(exc.__traceback__)[-1]
        return error_row(run, f"error: {type(exc).__name__}: {exc} ({last.filename}:{last.lineno})",
                         time.perf_counter() - started)  # fmt: skip
    row.update(status="flown", success=result.success, reason=result.reason,
               contacts=len(result.contacts), sim_time=float(result.time[-1]) if len(result.time) else 0.0,
               wall_time=time.perf_counter() - started)  # fmt: skip
    if metrics is not None:
        row.update({name: getattr(metrics, name) for name in METRIC_COLUMNS})
        row["corridor_lateral_std"] = metrics.corridor.get("lateral_std_settled")
        row["corridor_w_swings_in_2m"] = metrics.corridor.get("w_swings_in_2m")
    return row

"""Whether numba's cache holds the sensor and perception kernels: a first run on a machine compiles
them (20-30 s on two cores: 22 s for scenario 1 at 160x120 on 2026-12-21), and ``ateks run`` says
so instead of sitting silent."""

from __future__ import annotations

import importlib
import os

#: The modules with cached numba kernels.
KERNEL_MODULES = ("ateks.sim.kinect", "ateks.sim.raycast", "ateks.sim.sonar", "ateks.perception.grid",
                  "ateks.perception.memory", "ateks.perception.forces", "ateks.perception.clearance",
                  "ateks.perception.sectors", "ateks.perception.sonar", "ateks.perception.movers", "ateks.geometry",
                  "ateks.navigation.routing", "ateks.navigation.lattice", "ateks.perception.numsum",
                  "ateks.perception.closing", "ateks.perception.plan_walls")  # fmt: skip


def uncached_kernels() -> list[str]:
    """The cached kernels (``cache=True``, not inlined) that have no cache index yet."""
    from numba.core.dispatcher import Dispatcher

    missing = []
    for module_name in KERNEL_MODULES:
        module = importlib.import_module(module_name)
        for name, value in vars(module).items():
            if not isinstance(value, Dispatcher) or value.targetoptions.get("inline") == "always":
                continue
            if _uncached(value):
                missing.append(f"{module_name}.{name}")
    return missing


def _uncached(kernel) -> bool:
    """Whether a cached kernel has no index in numba's cache yet."""
    index = getattr(getattr(getattr(kernel, "_cache", None), "_cache_file", None), "_index_path", None)
    return index is not None and not os.path.exists(index)


def run_will_compile() -> bool:
    """Whether the next run compiles its kernels first (20-30 s): the first run on a machine.

    It asks of one kernel every Kinect frame calls: while that has no cache index, this machine
    has not flown a run (or kinect.py changed). Kernels only some runs call (the threaded render
    and grid, the manoeuvre lattice) stay uncompiled after the others, so their absence says
    nothing about the next run."""
    from ateks.sim.kinect import _prepare

    return _uncached(_prepare)

"""ATEKS: a declarative state-chart framework and 2.5D simulator for intelligent wheelchairs."""

import os

__version__ = "0.1.0"

# The sensor kernels' OpenMP threads sleep when idle instead of spinning: on a core another
# process keeps busy, spinning threads make a 640x480 frame wait for the slowest one (measured:
# render 2.5 -> 6.3 ms spinning, 4.2 ms passive; the same 2.5 ms on a quiet machine). Set before
# numba starts OpenMP; a user's own setting wins.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

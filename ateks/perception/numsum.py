"""numpy's float64 summation order, in numba: a figure summed in a kernel is the one np.sum gave.

np.sum (and np.mean) of a contiguous float64 array adds it pairwise: blocks of up to 128 with eight
accumulators, halves above that. A kernel that replaces numpy code and sums in a plain loop would
differ in the last bits, and a route or a force that differs there can send a run another way.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def pairwise_sum(a, lo, n):
    """``np.sum`` of a[lo:lo + n] to the bit: numpy's pairwise summation (eight accumulators per
    block of up to 128, halves above that), so a force summed here is the one numpy gave.

    The halving is walked with a stack: numba cannot cache a function that calls itself.
    """
    starts, sizes = np.empty(64, np.int64), np.empty(64, np.int64)
    phases = np.zeros(64, np.int64)
    partial = np.empty(64)
    starts[0], sizes[0], top, done = lo, n, 1, 0
    while top > 0:
        t = top - 1
        if sizes[t] <= 128:
            partial[done] = block_sum(a, starts[t], sizes[t])
            done += 1
            top -= 1
            continue
        half = sizes[t] // 2
        half -= half % 8
        if phases[t] == 2:  # both halves summed: add them
            partial[done - 2] += partial[done - 1]
            done -= 1
            top -= 1
            continue
        first = phases[t] == 0
        phases[t] += 1
        starts[top] = starts[t] if first else starts[t] + half
        sizes[top] = half if first else sizes[t] - half
        phases[top] = 0
        top += 1
    return partial[0]


@numba.njit(cache=True, nogil=True)
def block_sum(a, lo, n):
    """One block of numpy's pairwise sum (n <= 128)."""
    if n < 8:
        total = 0.0
        for i in range(lo, lo + n):
            total += a[i]
        return total
    r = a[lo:lo + 8].copy()
    i = 8
    while i < n - n % 8:
        for j in range(8):
            r[j] += a[lo + i + j]
        i += 8
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        total += a[lo + i]
        i += 1
    return total

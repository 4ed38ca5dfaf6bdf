"""Sonar echoes that close on the chair faster than its own motion explains: someone walking at
it from where the Kinect is blind.

The Kinect sees 57 degrees ahead, and the mover tracker follows only what it sees; someone who
walks at the chair's side or back is heard by one sonar, whose echo is a range on its cone's
axis. Over three readings each range is compared with what the chair's own motion does to the
echo of something static: the mount's speed along its axis (a surface square to it closes that
fast, an oblique one slower), and its cone sliding across a surface seen obliquely, by the
mount's speed across its axis (the turn's share of it included) times ``SLACK`` (up to 60 degrees
of incidence). What closes faster than that, steadily, is coming at the chair, or a surface the
cone's edge grazes or its turn sweeps across (beside a door jamb or a shelf end a 20 degree
cone's echo closes 5.7 times as fast as the cone slides; allowing for that, someone walking at
the side of a turning chair went unheard): the caller tells the two apart by what it knows is
static there.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: How fast the echo of a static surface seen at up to 60 degrees of incidence closes, per m/s of
#: the cone's motion across its axis.
SLACK = math.tan(math.radians(60.0))

#: The most an echo of someone walking moves in one reading [m]: 2 m/s walking, 0.8 m/s chair
#: (an approach, not a chase), 0.1 s apart; a larger jump is another surface entering the cone.
STEP_LIMIT = 0.3


class ClosingEchoes:
    """The last three sonar scans, and how fast each echo closes beyond the chair's motion."""

    def __init__(self) -> None:
        self._scans: list[tuple[float, np.ndarray]] = []

    def update(self, time: float, ranges: np.ndarray, mounts: np.ndarray, v: float, w: float) -> np.ndarray:
        """Each sonar's closing speed [m/s] beyond what the chair's (v, w) explains, the lesser
        of the two last intervals' (0 where it did not close on both, where a reading is
        missing, or where an echo jumped more than ``STEP_LIMIT``), after adding the scan
        ``ranges`` of ``mounts`` (N, 3: x, y, yaw in the chair's frame) taken at ``time``."""
        if self._scans and time <= self._scans[-1][0]:
            self._scans.clear()  # time went back: a new run or a reset
        self._scans = [*self._scans[-2:], (time, np.array(ranges, float))]
        if len(self._scans) < 3:
            return np.zeros(len(ranges))
        (t0, r0), (t1, r1), (t2, r2) = self._scans
        return _closing(r0, r1, r2, t1 - t0, t2 - t1, np.asarray(mounts, float), float(v), float(w))


@numba.njit(cache=True, nogil=True)
def _closing(r0, r1, r2, dt0, dt1, mounts, v, w):
    """The kernel of :meth:`ClosingEchoes.update`: per sonar, compiled (ten numpy operations on
    ten sonars cost a tick's 5 %)."""
    out = np.zeros(r0.shape[0])
    for n in range(r0.shape[0]):
        first, second = r0[n] - r1[n], r1[n] - r2[n]
        if not (abs(first) <= STEP_LIMIT and abs(second) <= STEP_LIMIT):  # NaN: no reading
            continue
        x, y, yaw = mounts[n, 0], mounts[n, 1], mounts[n, 2]
        forward, sideways = v - w * y, w * x  # the mount's velocity in the chair's frame
        along = forward * math.cos(yaw) + sideways * math.sin(yaw)
        across = abs(sideways * math.cos(yaw) - forward * math.sin(yaw))
        closing = min(first / dt0, second / dt1) - max(along, 0.0) - across * SLACK
        out[n] = max(closing, 0.0)
    return out

"""People in the Rerun recording: each walker as an upright cylinder with its name, and the trail
of where it walked, on the run's timeline (``world/people``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun as rr

from ateks.sim.walkers import Walker

#: Colour of the people in the 3D view (the chair's path is blue, goals yellow).
COLOUR = (220, 60, 160)
#: Ticks of trail drawn behind each person while the run plays (5 s at 10 Hz).
TRAIL = 50


def log_people_static(stream: rr.RecordingStream, walkers: Sequence[Walker]) -> None:
    """What does not change: each person's size, name and colour (their centres move, so they
    are not static: static data would hide them), and each route as planned."""
    if not walkers:
        return
    stream.log("world/people", rr.Cylinders3D.from_fields(
        lengths=[w.height for w in walkers], radii=[w.radius for w in walkers],
        labels=[w.name for w in walkers], colors=[COLOUR] * len(walkers), show_labels=True),
        static=True)  # fmt: skip
    stream.log("world/people/routes", rr.LineStrips3D(
        [[(x, y, 0.01) for x, y in w.route] for w in walkers], colors=[(*COLOUR, 90)] * len(walkers),
        radii=0.01), static=True)  # fmt: skip


def send_people(stream: rr.RecordingStream, timeline: str, times: Sequence[float],
                walked: np.ndarray, walkers: Sequence[Walker]) -> None:  # fmt: skip
    """A batch of ticks: each person's centre and the trail of the last ``TRAIL`` ticks; ``walked``
    (N, P, 2) is every position so far, the batch's ticks last."""
    count = len(walkers)
    if not count or not len(times):
        return
    at = [rr.TimeColumn(timeline, duration=list(times))]
    first = len(walked) - len(times)
    heights = np.array([w.height / 2 for w in walkers])
    centres = np.concatenate((walked[first:], np.broadcast_to(heights, (len(times), count))[..., None]),
                             axis=2).reshape(-1, 3)  # fmt: skip
    stream.send_columns("world/people", at, rr.Cylinders3D.columns(centers=centres).partition(
        [count] * len(times)))  # fmt: skip
    strips = []
    for tick in range(first, len(walked)):
        trail = walked[max(0, tick + 1 - TRAIL): tick + 1]
        strips += [np.column_stack((trail[:, p], np.full(len(trail), 0.02))) for p in range(count)]
    stream.send_columns("world/people/trails", at, rr.LineStrips3D.columns(strips=strips).partition(
        [count] * len(times)))  # fmt: skip


def log_people_paths(stream: rr.RecordingStream, walked: np.ndarray) -> None:
    """Every person's whole path, at the time the stream is set to (the run's end)."""
    if walked.size:
        stream.log("world/people/trails", rr.LineStrips3D(
            [np.column_stack((walked[:, p], np.full(len(walked), 0.02))) for p in range(walked.shape[1])]))  # fmt: skip

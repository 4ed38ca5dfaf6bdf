"""How the chair kept its distance from people: the figures crowd-navigation work reports.

The gap to a person is the distance from the chair's footprint to the person's circle, read at
every control tick from the true poses. Intimate space is a gap under 0.45 m and personal space
one under 1.2 m (Hall's proxemics, as HuNavSim and SocNavBench count them); the seconds in them
count only while the chair moves (|v| > 0.05 m/s): a chair standing aside while someone passes
close is yielding, not intruding. A contact is the chair's when it moved toward the person
(``ateks.sim.physics.TOWARD_PERSON``), else the person's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ateks.geometry import footprint_circle_gap
from ateks.record.tick import RunResult

INTIMATE = 0.45
PERSONAL = 1.2
#: The chair counts as moving above this measured speed [m/s].
MOVING = 0.05


def person_gaps(pose: np.ndarray, people: np.ndarray, radii: np.ndarray,
                footprint: tuple[float, float]) -> np.ndarray:  # fmt: skip
    """Gap (T, P) between the chair's footprint at ``pose`` (T, 3) and each person's circle at
    ``people`` (T, P, 2), negative where they overlap."""
    return footprint_circle_gap(pose[:, 0:1], pose[:, 1:2], pose[:, 2:3], people[..., 0], people[..., 1],
                                radii[None, :], *footprint)


def people_metrics(result: RunResult, names: Sequence[str], radii: Sequence[float],
                   footprint: tuple[float, float]) -> dict:  # fmt: skip
    """``count``, ``min_distance`` (None without people), ``intimate_s``, ``personal_s``,
    ``chair_contacts``, ``person_contacts``, and each person's ``nearest`` approach."""
    people = result.people
    figures = {"count": len(names), "min_distance": None, "intimate_s": 0.0, "personal_s": 0.0,
               "chair_contacts": sum(c.obstacle.startswith("person ") for c in result.contacts),
               "person_contacts": len(result.person_contacts), "nearest": []}  # fmt: skip
    if not len(names) or people.shape[0] < 1:
        return figures
    gaps = np.maximum(person_gaps(result.pose, people, np.asarray(radii, float), footprint), 0.0)
    periods = np.diff(result.time, append=result.time[-1])
    moving = np.abs(result.measured[:, 0]) > MOVING
    nearest = gaps.min(axis=1)
    figures["min_distance"] = round(float(gaps.min()), 4)
    figures["intimate_s"] = round(float(periods[moving & (nearest < INTIMATE)].sum()), 3)
    figures["personal_s"] = round(float(periods[moving & (nearest < PERSONAL)].sum()), 3)
    for index, name in enumerate(names):
        tick = int(np.argmin(gaps[:, index]))
        figures["nearest"].append({"name": name, "time": round(float(result.time[tick]), 2),
                                   "distance": round(float(gaps[tick, index]), 4),
                                   "place": [round(float(v), 3) for v in people[tick, index]],
                                   "chair": [round(float(v), 3) for v in result.pose[tick, :2]]})  # fmt: skip
    return figures

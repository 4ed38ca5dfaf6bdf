"""The control law every paper behavior shares: eq. 3-5 forces, their sum, the ratio law.

The Kinect's sectors within the behavior's perception distance and the four sonars the paper uses
(right, front-right, left, front-left), each weighted by its reliability factor, push; the goal
pulls with a unit vector; v and w are the resultant's forward and lateral shares of Vmax and wmax.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ateks.behavior import Observation
from ateks.perception import (
    PerceptionParams,
    attraction,
    field_resultant,
    goal_in_robot_frame,
    ratio_velocities,
)

#: The paper's four sonars. Doorway passing needs the wider view, so it trusts the side ones most;
#: the other behaviors trust the front-side ones most (the factors are ours: the paper gives none).
ROOM_TRUST = {"front_left": 1.0, "front_right": 1.0, "left": 0.5, "right": 0.5}
DOOR_TRUST = {"front_left": 0.5, "front_right": 0.5, "left": 1.0, "right": 1.0}
#: In a corridor both walls push all the way along, so every factor is lower: at 1 the front-side
#: sonars, reading the walls at a slant, brake the chair to 0.13 m/s and the walls' pushes make
#: w swing at every opening (measured on teknopark's corridor, docs/behaviors.md).
CORRIDOR_TRUST = {"front_left": 0.25, "front_right": 0.25, "left": 0.5, "right": 0.5}


@dataclass(frozen=True, slots=True)
class FieldStep:
    """One tick of the law: the three forces (robot frame) and the command they give."""

    attraction: np.ndarray
    repulsion: np.ndarray
    resultant: np.ndarray
    v: float
    w: float


def field_step(observation: Observation, perception: PerceptionParams, goal: tuple[float, float],
               reach: float, reliability: np.ndarray) -> FieldStep:  # fmt: skip
    """Eq. 3-5 toward ``goal`` (world frame) with sectors read up to ``reach``, then the ratio law."""
    percept = observation.perceive(perception, reach, reliability)
    pull = attraction(goal_in_robot_frame(observation.pose, *goal))
    total = field_resultant(pull, percept.repulsion)
    v, w = ratio_velocities(total, perception)
    return FieldStep(pull, percept.repulsion, total, v, w)


def heading_rate(error: float, w_max: float) -> float:
    """The ratio law on a unit attraction ``error`` radians off the heading, in place: its lateral
    share of wmax (sin error), the whole of wmax once the target lies behind."""
    if abs(error) >= math.pi / 2:
        return math.copysign(w_max, error)
    return w_max * math.sin(error)

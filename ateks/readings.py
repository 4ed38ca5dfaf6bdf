"""What a plant reports each control period, in core types: a simulator and a real chair alike."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ateks.geometry import Pose2D


@dataclass(frozen=True, slots=True)
class Readings:
    """What the chair's own sensors report in one tick: never the simulator's truth.

    A real chair (a ROS 2 bridge, say) fills the same fields from its drivers.
    """

    time: float
    pose_fix: Pose2D
    cloud: np.ndarray
    sonar: np.ndarray
    measured_v: float
    measured_w: float
    #: When the cloud was captured; None: this tick. A Kinect that stopped streaming leaves an
    #: empty cloud whose time stays at its last frame's.
    cloud_time: float | None = None
    #: The depth image the cloud was computed from (H, W) float32 [m]; a value outside the Kinect's
    #: range limits (NaN, inf) is no depth. None where the plant has none (no frame this tick, or
    #: a plant that gives points).
    depth: np.ndarray | None = None

    @property
    def cloud_age(self) -> float:
        """Seconds since the cloud was captured (0 for a fresh one)."""
        return 0.0 if self.cloud_time is None else self.time - self.cloud_time


@dataclass(frozen=True, slots=True)
class PlantFrame:
    """One period's readings, plus the true pose where the plant knows it (a simulator does).

    The runner hands behaviors the readings only; the truth goes to the tick record, for metrics
    and the recording.
    """

    readings: Readings
    truth: Pose2D | None = None
    #: Where the simulator's people are (P, 2), the truth, for the record and metrics only.
    people: np.ndarray | None = None

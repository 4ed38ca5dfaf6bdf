"""Parking, the paper's way (a sub-state of Move In Room): an arc until the chair is parallel to
the object, the heading checked against a small error.

The arc is a constant (v, wmax) toward the facing of the parking line nearest the chair's heading;
inside ``arc_until_deg`` it stops moving on and turns in place at the ratio law's share of wmax
until the error is within ``tolerance_deg`` and the chair has stopped turning.
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import leg_perception, limit, require_leg, require_plan
from ateks.behaviors.paper.fields import heading_rate
from ateks.behaviors.parking import Parking, parking_line
from ateks.geometry import wrap_angle


class PaperParkingParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    arc_speed: float = Field(0.2, gt=0, description="speed along the arc [m/s]")
    arc_until_deg: float = Field(5.0, gt=0, description="heading error where the arc ends [deg]")
    tolerance_deg: float = Field(2.0, gt=0, description="heading error that counts as parallel")
    settle_rate: float = Field(0.03, gt=0, description="turn rate that counts as stopped [rad/s]")


class PaperParking(Behavior):
    name = "paper_parking"
    profile = "paper"
    variant_of = "parking"
    outcomes = Parking.outcomes
    Params = PaperParkingParams
    leg_needs = Parking.leg_needs

    def start(self, context):
        super().start(context)
        leg = require_leg(context)
        if leg.park is None or leg.node is None:
            raise ValueError("a parking leg needs `node` and `park` (the object to park beside)")
        plan = require_plan(context)
        self.faces = plan.wall_faces(leg.park)
        if not self.faces:
            raise ValueError(f"the building plan has no faces of {leg.park!r} to park beside")
        self.node = plan.nodes[leg.node]
        self.limits = leg_perception(context)
        self.heading: float | None = None
        self.arcing = True

    def step(self, observation: Observation) -> Command:
        pose, p = observation.pose, self.params
        if self.heading is None:
            lines = [parking_line(self.faces, self.node, self.context.leg.park_gap,
                                  self.limits.footprint_width, facing) for facing in (1, -1)]  # fmt: skip
            self.heading = min((q.theta for q in lines),
                               key=lambda theta: abs(float(wrap_angle(theta - pose.theta))))  # fmt: skip
        error = float(wrap_angle(self.heading - pose.theta))
        if self.arcing and abs(error) > math.radians(p.arc_until_deg):
            return Command(*limit(p.arc_speed, math.copysign(self.limits.w_max, error), self.limits))
        self.arcing = False
        if abs(error) <= math.radians(p.tolerance_deg) and abs(observation.measured_w) <= p.settle_rate:
            return Command(0.0, 0.0, outcome="parking_accomplished")
        return Command(*limit(0.0, heading_rate(error, self.limits.w_max), self.limits))

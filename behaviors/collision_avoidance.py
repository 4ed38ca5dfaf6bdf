"""Collision Avoidance: the safety layer that runs in a parallel region of the chart.

In ``watch`` mode it has no opinion until a reading (Kinect, sonar, or the memories of Kinect cells
and sonar echoes that just left every sensor) violates the active leg's minimum distance, comes
closer ahead than that distance plus the chair's stopping distance at the speed it will have when
a stop acts (ahead: what the Kinect and its memory hold, and a sonar looking ahead whose echo is in
the path), or comes within that distance of the footprint swept along the measured motion until
the chair could stop (a turn on the spot, and reversing, against the sonar echoes too; every
motion against the plan's walls the Kinect has not seen through), or a sonar beside the chair
hears someone close on it, nearer than it could stand for them (``Observation.closing``); then
it raises ``collision_imminent``. In ``avoid`` mode it
overrides every mission command (a higher priority): it brakes, then picks the escape motion
(turn, creep or back off) whose swept footprint keeps the most clearance
(``ateks.perception.swept_clearances``, the one clearance model), counting where each moving track
will be over the next second, and where each person lost to the sensors was last seen, as sensed
too (someone it hears coming it stands for, or creeps straight away from), and raises
``path_clear`` once the readings have stayed clear for a few ticks. (Watching a standing chair,
it answers only for where people are, not where they will be: walking into a standing chair is
the person's contact.) With someone near who has walked it never turns: it backs away from one
whose way meets the footprint, or stands.
In ``escape`` mode (the chart enters it when avoiding takes too long) it reverses straight, the
way the chair came, for up to ``escape_distance``. Where that is not safe it stands while someone
who walked is near or a sonar hears something near that nothing static explains (someone beside
it, lost to the Kinect: the chart's timeout ends it); with nobody about it takes any motion that
gains clearance, and ``escape_failed`` once none has for ``give_up_after``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ateks.behavior import Behavior, Command, Observation
from ateks.behaviors.navigation import leg_perception, limit
from ateks.behaviors.plan_wall_guard import WALL_GAIN, WALL_LOOK, PlanWallGuard
from ateks.geometry import Pose2D, footprint_circle_gap
from ateks.mission import DEFAULT_MIN_DISTANCE
from ateks.perception import (
    berth_margin,
    footprint_clearance,
    on_walls,
    sonar_bearings,
    sonar_cone_points,
    sonar_points,
    swept_clearances,
)
from ateks.perception.movers import Mover

#: Seconds ahead at which someone walking counts where they will be (``Observation.predicted_movers``).
PREDICTED = (0.25, 0.5, 0.75, 1.0)
#: How far beyond half the footprint's length from a door's line the jambs may still be beside it:
#: a wall's half thickness and more [m].
DOOR_FRAME = 0.15
#: An echo within this of something static the Kinect saw is that thing, not someone coming [m].
STATIC_ECHO = 0.15

class CollisionParams(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: Literal["watch", "avoid", "escape"] = Field(
        "watch", description="what this chart state does: watch, avoid or escape"
    )
    min_distance: float = Field(
        DEFAULT_MIN_DISTANCE, ge=0, description="minimum distance before the first leg [m]"
    )
    deceleration: float = Field(0.8, gt=0, description="braking the chair can count on [m/s^2]")
    angular_deceleration: float = Field(1.6, gt=0, description="turn-rate braking the chair can count on [rad/s^2]")
    turn_sweep_rate: float = Field(0.15, ge=0, description="turn rate above which a turn on the spot is swept against the sonar echoes too [rad/s]")
    wall_berth: float = Field(0.1, ge=0, description="the gap kept from the plan's walls where the sensors may miss them, if the leg's minimum is more (where they see a wall, the minimum holds) [m]")
    turn_berth: float = Field(0.1, ge=0, description="a turn on the spot or reversing keeps at least this from whatever sensed may be someone (no plan wall, no table top above the sonar ring) [m]")
    spot_speed: float = Field(0.05, ge=0, description="speed below which a turn is on the spot [m/s]")
    ahead_sonar_deg: float = Field(40.0, ge=0, le=90, description="a sonar looking within this of straight ahead says what lies ahead where its echo is in the path [deg]")
    reaction_time: float = Field(0.2, ge=0, description="sensing and control latency [s]")
    clear_margin: float = Field(
        0.1, ge=0, description="extra distance ahead before handing back [m]"
    )
    side_margin: float = Field(
        0.02, ge=0, description="extra distance all round before handing back [m]"
    )
    clear_ticks: int = Field(3, ge=1, description="ticks the readings must stay clear")
    recheck_gap: float = Field(0.85, ge=0, description="something only remembered in the chair's way nearer its front than this is backed away from until the Kinect sees there again, before handing back [m]")
    turn_rate: float = Field(0.3, ge=0, description="turn rate of the escape candidates [rad/s]")
    creep_speed: float = Field(0.1, ge=0, description="speed of the escape candidates [m/s]")
    horizon: float = Field(1.0, gt=0, description="how far ahead escape motions are checked [s]")
    clear_cap: float = Field(0.6, gt=0, description="clearance beyond which escapes rank equal [m]")
    give_up_after: float = Field(2.0, ge=0, description="how long the escape must find no motion that gains clearance, with nobody to wait for, before it fails [s]")
    escape_distance: float = Field(1.0, gt=0, description="how far escape mode backs out [m]")
    kinect_stale: float = Field(0.3, gt=0, description="Kinect frame age that stops the chair [s]")
    approach_horizon: float = Field(3.0, gt=0, description="someone walking whose way meets the footprint within this is backed away from; one who walks past is stood for [s]")
    people_reach: float = Field(2.5, gt=0, description="someone walking nearer than this who comes closer is backed away from, never turned at; someone standing who walked is waited for [m]")
    people_distance: float = Field(DEFAULT_MIN_DISTANCE, ge=0, description="the gap kept from anyone who has walked, whatever the leg's minimum (a doorway leg's is for its jambs) [m]")
    closing_speed: float = Field(0.3, gt=0, description="a sonar echo beside or behind the chair closing faster than this beyond the chair's own motion is someone coming at it [m/s]")
    closing_beside_deg: float = Field(60.0, ge=0, le=180, description="watching, sonars looking at least this far off straight ahead listen for someone coming (ahead, the Kinect's tracker sees them); avoiding, every sonar [deg]")
    closing_margin: float = Field(0.3, ge=0, description="someone coming is stood for when they would reach the leg's minimum distance less than this after the chair could stand [s]")


class CollisionAvoidance(Behavior):
    name = "collision_avoidance"
    Params = CollisionParams
    priority = 100

    @classmethod
    def declared_outcomes(cls, params: CollisionParams) -> tuple[str, ...]:
        return {"watch": ("collision_imminent",), "avoid": ("path_clear",),
                "escape": ("path_clear", "escape_failed")}[params.mode]  # fmt: skip

    def start(self, context):
        super().start(context)
        self.clear_for = 0
        self.escape: int | None = None
        self.backed_from = None
        self.pinned = False  # reversing was blocked with nobody about: no going back to it
        self.stuck_since: float | None = None  # no escape motion, nobody to wait for, since
        self.last_speed: tuple[float, float] | None = None
        self.walls = np.zeros((0, 2))  # the plan's walls near the chair (robot frame), from ``step``
        self.guard = PlanWallGuard(context.perception.carve_cone_deg, self.params.wall_berth)

    def _min_distance(self) -> float:
        leg = self.context.leg
        if leg is None:
            return self.params.min_distance
        return leg.safety_distance

    def _stopping_distance(self, speed: float) -> float:
        speed = max(speed, 0.0)
        return speed * self.params.reaction_time + speed * speed / (2 * self.params.deceleration)

    def _reachable_speed(self, observation: Observation) -> float:
        """The speed the chair may reach before a stop acts: one gaining speed goes on gaining it
        for the reaction time (its ramp has the faster command in hand). From a stand, a chair
        0.15 m short of someone ran into them with the measured speed's stopping distance; one
        gaining speed in reverse went on backing 0.1 m after the stop, into a wall no sonar heard
        (negative: the reverse speed it may reach)."""
        time, speed = observation.readings.time, observation.measured_v
        last, self.last_speed = self.last_speed, (time, speed)
        if last is None or time <= last[0] or speed == 0:
            return speed
        gain = (speed - last[1]) / (time - last[0])
        return speed + (max(gain, 0.0) if speed > 0 else min(gain, 0.0)) * self.params.reaction_time

    def _stopping_too_near(self, observation: Observation, seen: np.ndarray, obstacles: np.ndarray,
                           perception, minimum: float) -> bool:  # fmt: skip
        """The footprint swept along the measured (v, w) until the chair could stop comes within
        ``minimum``: a corner that runs at an obstacle beside the path is caught as early as the
        front. Where the Kinect does not look, only the sonar ring hears: a turn on the spot
        (slower than ``spot_speed``, faster than ``turn_sweep_rate``), swept until it could stop
        turning, counts the echoes too; reversing counts each echo anywhere across its cone. Both
        keep ``turn_berth`` from whatever may be someone (``_berth_margin``)."""
        p = self.params
        v, w = observation.measured_v, observation.measured_w
        if abs(v) <= p.spot_speed and abs(w) > p.turn_sweep_rate:
            horizon = p.reaction_time + abs(w) / p.angular_deceleration
            return (self._berth_margin(observation, obstacles, (v, w), horizon, perception, minimum) < 0
                    or self.guard.into(observation.pose, ((v, w, horizon),), perception, minimum))  # fmt: skip
        if abs(v) < 1e-3:
            return False
        if v > 0:
            horizon = self._stopping_distance(v) / v
            # Nearer than 0.8 m the Kinect sees nothing, and a doorway leg keeps no memory: a front
            # corner runs at a jamb, or at the wall across the corridor, that only the plan holds.
            # A chair gaining speed goes on until the speed it may reach; braking, its turn rate
            # dies first (twice the deceleration): it may stop on the straight as well as on the
            # arc, which it follows no longer than it could go on turning (a creep at a few mm/s
            # swept along its arc for the whole of ``WALL_LOOK`` spun round into every wall near).
            reaching = max(self._stopping_distance(max(v, self.reachable)), WALL_LOOK) / v
            turning = min(reaching, p.reaction_time + abs(w) / p.angular_deceleration)
            return (float(swept_clearances(seen, np.array([(v, w)]), horizon, perception)[0]) < minimum
                    or self.guard.into(observation.pose, ((v, w, turning), (v, 0.0, reaching)), perception, minimum))  # fmt: skip
        cones = sonar_cone_points(observation.readings.sonar, observation.percepts.sonar_mounts,
                                  perception.sonar_cone_deg)  # fmt: skip
        stopping = self._stopping_distance(-min(v, self.reachable))
        return (self._berth_margin(observation, np.concatenate((seen, cones)), (v, w), stopping / -v, perception, minimum) < 0
                or self.guard.into(observation.pose, ((v, w, max(stopping, WALL_LOOK) / -v),), perception, minimum))  # fmt: skip

    def _turning_at_a_jamb(self, observation: Observation, perception, minimum: float) -> bool:
        """Outside a doorway leg, the chair turns with part of it still in a door's frame and
        the footprint swept along the measured (v, w) until it could stop turning comes within
        ``minimum`` of the plan's walls: no sensor sees the jambs behind a chair that has just
        come through (no memory is kept in a doorway leg), and a rear corner swung into one
        (``ateks bench people --set office --count 1 --seed 1 --pose-noise``)."""
        v, w = observation.measured_v, observation.measured_w
        if abs(w) < 0.02 or self._in_doorway() or not self._in_door_frame(observation.pose, perception):
            return False
        walls = self.guard.near(observation.pose, 1.5)
        horizon = self.params.reaction_time + abs(w) / self.params.angular_deceleration
        return bool(swept_clearances(walls, np.array([(v, w)]), horizon, perception)[0] < minimum)

    def _berth_margin(self, observation: Observation, points: np.ndarray, command: tuple[float, float],
                      horizon: float, perception, minimum: float) -> float:  # fmt: skip
        """``berth_margin`` of ``points`` keeping ``turn_berth`` from what may be someone; the plan's
        walls, and remembered cells that do not reach the sonar ring (a table top: nobody's
        legs), keep only ``minimum``: a turn leg's manoeuvre beside a table needs its 4 cm."""
        known = observation.pose.to_local(self.guard.world)
        cells, audible = observation.remembered, observation.audible
        if len(audible) == len(cells) and len(cells):
            known = np.concatenate((known, cells[~audible]))
        return berth_margin(points, known, command, horizon, perception, minimum, self.params.turn_berth)

    def _sonar_ahead(self, observation: Observation, perception) -> float:
        """Gap ahead of the front to the nearest echo of a sonar that looks within
        ``ahead_sonar_deg`` of straight ahead, where the echo's axis point lies in the chair's
        path: such a cone (the SMO15's is 20 degrees) stays inside the footprint's width for
        metres, so its echo is something in the way."""
        mounts = observation.percepts.sonar_mounts
        forward = np.abs(mounts[:, 2]) <= math.radians(self.params.ahead_sonar_deg)
        points, _ = sonar_points(observation.readings.sonar[forward], mounts[forward])
        return footprint_clearance(points, perception)[1]

    def _someone_coming(self, observation: Observation, minimum: float) -> float | None:
        """A sonar beside or behind the chair (avoiding, any sonar) hears something close on it
        steadily faster than ``closing_speed`` beyond the chair's own motion
        (``Observation.closing``), which would come within ``minimum`` before the chair could
        stand, ``closing_margin`` to spare: someone not looking who walks at its side, where the
        Kinect is blind. A chair that stands when they arrive is walked into; one still turning
        swings its corner into them. The yaw of the sonar that hears the nearest, or None."""
        p = self.params
        v, w = observation.measured_v, observation.measured_w
        mounts = observation.percepts.sonar_mounts
        ranges = observation.readings.sonar
        closing = observation.closing
        if len(closing) != len(mounts) or not (closing > p.closing_speed).any():
            return None  # nobody coming: most ticks end here
        # Watching a chair on its way, ahead is the Kinect tracker's; an avoiding one answers to
        # every sonar (its escape creeps forward too).
        beside = np.abs(mounts[:, 2]) >= math.radians(p.closing_beside_deg) if p.mode == "watch" else True
        standing_in = p.reaction_time + abs(v) / p.deceleration + abs(w) / p.angular_deceleration
        with np.errstate(invalid="ignore"):
            coming = beside & (closing > p.closing_speed) & \
                (ranges - minimum < closing * (standing_in + p.closing_margin))  # fmt: skip
        # The cone's edge grazing a wall or a shelf end closes fast too.
        sonar = self._unexplained_echo(observation, coming)
        return None if sonar is None else float(mounts[sonar, 2])

    def _unexplained_echo(self, observation: Observation, among: np.ndarray) -> int | None:
        """The nearest of the sonars ``among`` (a mask) whose echo nothing known to be static
        explains: no plan wall, and nothing the Kinect saw, across its cone at the echo's range
        (``STATIC_ECHO``). Someone, maybe; else None."""
        ranges, mounts = observation.readings.sonar, observation.percepts.sonar_mounts
        among = among & np.isfinite(ranges)
        if not among.any():
            return None
        static = np.concatenate((observation.mapped, observation.remembered,
                                 self.guard.near(observation.pose, ranges[among].max() + 1.0)))  # fmt: skip
        for sonar in sorted(np.flatnonzero(among), key=lambda k: ranges[k]):
            arc = sonar_cone_points(ranges[sonar:sonar + 1], mounts[sonar:sonar + 1],
                                    self.context.perception.sonar_cone_deg, spread=9)  # fmt: skip
            if not len(static) or np.hypot(*(arc[:, None, :] - static[None]).T).min() > STATIC_ECHO:
                return int(sonar)
        return None

    def _sweep_at_people(self, observation: Observation, people: np.ndarray, perception) -> float:
        """Least gap to someone walking or lost from view of the footprint swept along the
        measured (v, w) for ``horizon`` seconds: a turn in place swings the corners, and beside
        its front the chair is blind (the Kinect looks ahead, the sonar ring has gaps)."""
        v, w = observation.measured_v, observation.measured_w
        if len(people) == 0 or (abs(v) < 1e-3 and abs(w) < 1e-3):
            return np.inf
        return float(swept_clearances(people, np.array([(v, w)]), self.params.horizon, perception)[0])

    def step(self, observation: Observation) -> Command | None:
        perception = leg_perception(self.context)
        percept = observation.perceive(perception)
        self.guard.look(observation, self.context.plan)
        # Remembered echoes keep a thin obstacle that every sensor has lost sight of; in a doorway
        # leg they would be the jambs, placed on the cones' axes, inside the opening.
        echoes = observation.echoes if not self._in_doorway() else np.zeros((0, 2))
        # Where someone walking will be stops a chair that moves in time; one that stands only
        # answers for where they are (walking into it is their contact, not the chair's).
        standing = self.params.mode == "watch" and self._standing(observation)
        people = (observation.predicted_movers(() if standing else PREDICTED), observation.unseen_people())
        seen = np.concatenate((observation.remembered, percept.near_points, echoes, *people))
        obstacles = np.concatenate((seen, percept.sonar_points))
        clearance = min(footprint_clearance(obstacles, perception)[0], percept.clearance)
        # A sonar echo is placed on its cone's axis, so it says how near, not where: it counts
        # for the clearance all round, but what lies ahead only the Kinect, its memory and a
        # sonar looking straight ahead say (nearer than 0.8 m the Kinect sees nothing).
        ahead = min(footprint_clearance(seen, perception)[1], percept.kinect_ahead,
                    self._sonar_ahead(observation, perception))  # fmt: skip
        minimum = self._min_distance()
        self.reachable = self._reachable_speed(observation)
        stopping = self._stopping_distance(self.reachable)
        # A person is no door jamb: whoever has walked keeps at least ``people_distance``.
        from_people = max(minimum, self.params.people_distance)
        people_gap = self._people_gap(observation, perception)
        coming = self._someone_coming(observation, minimum)
        if self.params.mode == "watch":
            if observation.readings.cloud_age > self.params.kinect_stale:
                return Command(0.0, 0.0)  # the Kinect is late or gone: brake, never drive blind
            if (clearance < minimum or ahead < minimum + stopping or people_gap < from_people or coming is not None
                    or self._stopping_too_near(observation, seen, obstacles, perception, minimum)
                    or self._turning_at_a_jamb(observation, perception, minimum)
                    or self._sweep_at_people(observation, np.concatenate(people), perception) < from_people):  # fmt: skip
                return Command(0.0, 0.0, outcome="collision_imminent")
            return None
        # Ahead it wants room to spare; all round only a little more than the minimum: a wall
        # beside a corridor or gap may never be further away than that.
        margin = self.params.clear_margin
        # The plan's walls as far as an escape sweeps and the hand-back looks. One straight ahead is
        # in the way, seen or not: a doorway leg keeps no memory of the wall across a corridor.
        reach = max(self.params.creep_speed * self.params.horizon, minimum + margin + stopping) + WALL_GAIN
        self.walls = self.guard.blocking(observation.pose, math.hypot(perception.footprint_length, perception.footprint_width) / 2 + reach)
        ahead = min(ahead, footprint_clearance(self.walls, perception)[1])
        # Backing off to look again only helps where the chair can back off; where it cannot,
        # what it remembers is judged as what it is (``ahead``, ``clearance``).
        blind = (self._blind_ahead(observation, perception, minimum)
                 and self._creep_clear(-self.params.creep_speed, obstacles, perception, minimum))  # fmt: skip
        # Nor beside one nearer than it keeps: an agent's tick of a turn at it each hand-back edged it in.
        beside = footprint_clearance(self.walls, perception)[0] - min(minimum, self.params.wall_berth)
        clear = (clearance >= minimum + self.params.side_margin and beside >= self.params.side_margin
                 and ahead >= minimum + margin + stopping and not blind
                 and people_gap >= from_people + self.params.side_margin and coming is None)  # fmt: skip
        self.clear_for = self.clear_for + 1 if clear else 0
        approaching = self._approaching(observation, perception, minimum)
        if self.params.mode == "escape":
            return self._back_out(observation, obstacles, perception, minimum, approaching, coming)
        outcome = "path_clear" if self.clear_for >= self.params.clear_ticks else None
        if approaching:
            v, w = self._away_from(approaching, observation, obstacles, perception, minimum)
            return Command(v, w, outcome=outcome)
        if coming is not None:
            return Command(*self._out_of_the_way(coming, observation, obstacles, perception, minimum), outcome=outcome)
        if self._people_near(observation):
            return Command(0.0, 0.0, outcome=outcome)  # someone stands by: a turn swings into them
        if blind and clearance >= minimum:
            # Only the memory holds it there, too near for the Kinect to see whether it is still
            # there: back off straight until the Kinect looks again (who stood there may be gone).
            return Command(*self._straight_away(True, observation, obstacles, perception, minimum), outcome=outcome)
        escape = self._escape(obstacles, perception, observation, minimum)
        return Command(*limit(*escape, perception), outcome=outcome)

    def _escape(self, obstacles: np.ndarray, perception, observation: Observation,
                minimum: float) -> tuple[float, float]:  # fmt: skip
        """An escape motion judged by sweeping the footprint along it for ``horizon`` seconds.

        While the chair still rolls faster than an escape it only brakes. Then, of the candidates
        that keep ``minimum`` clearance all along, it prefers creeping forward; when none does, only
        a motion that gains clearance. In a doorway leg, or wherever it stands in a door's frame
        (the next leg starts before the rear is out), the chair may stand in a frame whose jambs
        no sensor sees from so close, so it only moves along its axis there: forward or back.
        """
        p = self.params
        if abs(observation.measured_v) > p.creep_speed + 0.05 or len(obstacles) == 0:
            return 0.0, 0.0
        candidates = np.array([(0.0, 0.0), (p.creep_speed, 0.0), (-p.creep_speed, 0.0),
                               (0.0, p.turn_rate), (0.0, -p.turn_rate),
                               (p.creep_speed, p.turn_rate), (p.creep_speed, -p.turn_rate),
                               (-p.creep_speed, p.turn_rate), (-p.creep_speed, -p.turn_rate)])  # fmt: skip
        if self._in_doorway() or self._in_door_frame(observation.pose, perception):
            candidates = candidates[:3]
        clearances = swept_clearances(obstacles, candidates, p.horizon, perception)
        now = clearances[0]
        walled = self.guard.blocked(self.walls, candidates, self._creep_horizon(), perception, minimum, turning=True)
        safe = (clearances >= minimum) & ~walled
        safe[0] = False  # standing still is always safe, and never clears the way
        if safe.any():  # keep moving where it is safe, forward first
            score = np.where(
                safe, np.minimum(clearances, p.clear_cap) + 2.0 * candidates[:, 0], -np.inf
            )
        else:  # already too close: a motion that never comes closer and ends further away
            final = swept_clearances(obstacles, candidates, p.horizon, perception, steps=1)
            gains = (clearances >= now - 0.005) & (final > now + 0.01) & ~walled
            gains[0] = False
            score = np.where(gains, final, -np.inf)
            score[0] = -1.0
        best = int(np.argmax(score))
        if self.escape is not None and self.escape < len(candidates) and safe[self.escape]:
            best = self.escape  # keep going the way it started while that stays safe
        self.escape = best if safe[best] else None
        return float(candidates[best, 0]), float(candidates[best, 1])

    def _in_doorway(self) -> bool:
        leg = self.context.leg
        return leg is not None and leg.kind == "doorway_passing"

    def _in_door_frame(self, pose: Pose2D, perception) -> bool:
        """Some part of the footprint may lie between a door's jambs: the chair's centre is
        within half its length (and ``DOOR_FRAME`` more) of the door's line, inside its width."""
        plan = self.context.plan
        for door in plan.doors.values() if plan is not None else ():
            dx, dy = pose.x - door.center[0], pose.y - door.center[1]
            across = abs(dx * door.normal[0] + dy * door.normal[1])
            along = abs(dy * door.normal[0] - dx * door.normal[1])
            if across < perception.footprint_length / 2 + DOOR_FRAME and along < door.width / 2:
                return True
        return False

    def _standing(self, observation: Observation) -> bool:
        """The chair neither rolls nor turns faster than a turn on the spot is swept at."""
        return abs(observation.measured_v) <= self.params.spot_speed and \
            abs(observation.measured_w) <= self.params.turn_sweep_rate  # fmt: skip

    def _approaching(self, observation: Observation, perception, minimum: float) -> list[Mover]:
        """Moving tracks within ``people_reach`` that come nearer the chair and whose way, over
        ``approach_horizon`` seconds at their velocity, comes within ``minimum`` of its
        footprint: one who walks past it at a distance is stood for, not backed away from."""
        pose, found = observation.pose, []
        times = np.linspace(0.0, self.params.approach_horizon, 13)
        for mover in observation.movers:
            dx, dy = mover.x - pose.x, mover.y - pose.y
            if mover.moving and math.hypot(dx, dy) < self.params.people_reach and \
                    dx * mover.vx + dy * mover.vy < 0:  # fmt: skip
                gaps = footprint_circle_gap(pose.x, pose.y, pose.theta, mover.x + mover.vx * times,
                                            mover.y + mover.vy * times, mover.radius,
                                            perception.footprint_length, perception.footprint_width)  # fmt: skip
                if gaps.min() < minimum:
                    found.append(mover)
        return found

    def _blind_ahead(self, observation: Observation, perception, minimum: float) -> bool:
        """A remembered cell that reaches the sonar ring's height and that no plan wall explains
        lies in the chair's way (across its width and ``minimum`` more) nearer its front than
        ``recheck_gap``, where the Kinect sees nothing now and no sonar hears anything: the
        Kinect cannot see that near, and the sonar ring has gaps beside its front axis, so only
        backing off tells a box from where someone stood and walked off unseen (whose cells the
        memory keeps for as long as the chair stands near them). A table top above the ring is
        no one's legs: it stays remembered as it is."""
        cells, audible = observation.remembered, observation.audible
        if len(audible) != len(cells) or not audible.any():
            return False
        half_length, half_width = perception.footprint_length / 2, perception.footprint_width / 2
        way = cells[audible & (cells[:, 0] > half_length) & (cells[:, 0] < half_length + self.params.recheck_gap)
                    & (np.abs(cells[:, 1]) <= half_width + minimum)]  # fmt: skip
        if not len(way):
            return False
        way = way[~on_walls(way, self.guard.near(observation.pose, half_length + self.params.recheck_gap + 1.0))]
        seen = observation.perceive(perception).near_points
        if len(way) and len(seen):  # what the Kinect sees now is no memory
            way = way[np.hypot(*(way[:, None, :] - seen[None]).T).min(axis=0) > perception.near_cell]
        return len(way) > 0 and not self._heard_at(observation, way).any()

    def _heard_at(self, observation: Observation, points: np.ndarray) -> np.ndarray:
        """Which of ``points`` (robot frame) a sonar hears now: inside its cone, its echo no
        further than they are (``STATIC_ECHO`` to spare)."""
        distance, off_axis = sonar_bearings(points, observation.percepts.sonar_mounts)
        inside = off_axis <= math.radians(self.context.perception.sonar_cone_deg) / 2
        with np.errstate(invalid="ignore"):
            return (inside & (observation.readings.sonar[None, :] <= distance + STATIC_ECHO)).any(axis=1)

    def _people_gap(self, observation: Observation, perception) -> float:
        """Least gap of the footprint to anyone who has walked (moving now or standing), where
        the tracker has them now."""
        pose = observation.pose
        people = [m for m in observation.movers if m.moving or m.walked]
        if not people:
            return np.inf
        x, y, radius = np.array([(m.x, m.y, m.radius) for m in people], float).T
        return float(np.min(footprint_circle_gap(pose.x, pose.y, pose.theta, x, y, radius,
                                                 perception.footprint_length, perception.footprint_width)))  # fmt: skip

    def _people_near(self, observation: Observation) -> bool:
        """Someone who has walked (moving now or standing) is within ``people_reach``."""
        pose = observation.pose
        return any((m.moving or m.walked) and pose.distance_to(m.x, m.y) < self.params.people_reach
                   for m in observation.movers)  # fmt: skip

    def _away_from(self, movers: list[Mover], observation: Observation, obstacles: np.ndarray,
                   perception, minimum: float) -> tuple[float, float]:  # fmt: skip
        """Someone walking comes at the chair: never turn (a corner swings into whoever is beside
        it) and never move toward them; back straight away from the nearest where that stays
        clear, else stand."""
        nearest = min(movers, key=lambda m: observation.pose.distance_to(m.x, m.y))
        ahead = observation.pose.to_local(np.array([[nearest.x, nearest.y]]))[0, 0] > 0
        return self._straight_away(ahead, observation, obstacles, perception, minimum)

    def _out_of_the_way(self, bearing: float, observation: Observation, obstacles: np.ndarray,
                        perception, minimum: float) -> tuple[float, float]:  # fmt: skip
        """Someone the tracker does not see comes at the chair from ``bearing`` (the hearing
        sonar's yaw): never turn; straight away from them where they come from ahead or behind
        and that stays clear; else (from the side, whose line a creeping chair cannot leave in
        time) stand: they walk into a chair that stands."""
        if abs(math.cos(bearing)) <= 0.5:
            return 0.0, 0.0
        return self._straight_away(math.cos(bearing) > 0, observation, obstacles, perception, minimum)

    def _straight_away(self, ahead: bool, observation: Observation, obstacles: np.ndarray,
                       perception, minimum: float) -> tuple[float, float]:  # fmt: skip
        """Creep straight back from someone ``ahead``, else straight forward, where the footprint
        swept along it keeps half of ``minimum``, once the chair rolls no faster than an escape
        creeps; else stand."""
        p = self.params
        if abs(observation.measured_v) > p.creep_speed + 0.05:
            return 0.0, 0.0
        away = -p.creep_speed if ahead else p.creep_speed
        return (away, 0.0) if self._creep_clear(away, obstacles, perception, minimum) else (0.0, 0.0)

    def _creep_clear(self, v: float, obstacles: np.ndarray, perception, minimum: float) -> bool:
        """The footprint swept for ``horizon`` creeping straight at ``v`` keeps half of ``minimum``
        from what is sensed, and runs into none of the plan's walls (``_wall_blocked``)."""
        creep = np.array([(v, 0.0)])
        swept = swept_clearances(obstacles, creep, self.params.horizon, perception)
        return bool(swept[0] >= minimum / 2) and not self.guard.blocked(self.walls, creep, self._creep_horizon(),
                                                                         perception, minimum, turning=True)[0]  # fmt: skip

    def _creep_horizon(self) -> float:
        """How long an escape is swept against the plan's walls: until it could stop (``WALL_LOOK``
        at least); the whole ``horizon`` held a chair 0.19 m before a wall from backing away."""
        p = self.params
        return min(p.horizon, max(self._stopping_distance(p.creep_speed), WALL_LOOK) / max(p.creep_speed, 1e-9))

    def _back_out(self, observation: Observation, obstacles: np.ndarray, perception,
                  minimum: float, approaching: list[Mover], coming: float | None) -> Command:  # fmt: skip
        """Escape mode: reverse straight, the way the chair came, while that stays safe and
        nobody comes at it from beside or behind; where that is not safe, stand while someone
        who walked is near or an echo near the chair is unexplained (the chart's timeout ends
        it); with nobody about, take whatever motion gains clearance (``_escape``), and where
        none does, ``escape_failed`` once the chair has stood ``give_up_after`` seconds."""
        p = self.params
        if self.backed_from is None:
            self.backed_from = observation.pose
        backed = observation.pose.distance_to(self.backed_from.x, self.backed_from.y)
        safe = self._creep_clear(-p.creep_speed, obstacles, perception, minimum)
        if self.clear_for >= p.clear_ticks or backed >= p.escape_distance:
            return Command(0.0, 0.0, outcome="path_clear")
        if coming is not None:
            return Command(0.0, 0.0)
        if safe and not self.pinned:
            self.stuck_since = None
            return Command(-p.creep_speed, 0.0)
        # Someone who walked, or an echo near the chair that nothing static explains (a person
        # beside it, lost to the Kinect), may yet go: wait for them.
        near = observation.readings.sonar < p.people_reach
        if approaching or self._people_near(observation) or self._unexplained_echo(observation, near) is not None:
            self.stuck_since = None
            return Command(0.0, 0.0)
        # Backed into something with nobody about: any motion that gains clearance (``_escape``)
        # gets the chair out of a pinch that reversing cannot, and it keeps to that (reversing
        # again as soon as it was safe rocked the chair back and forth in the pinch).
        self.pinned = True
        v, w = limit(*self._escape(obstacles, perception, observation, minimum), perception)
        if v or w:
            self.stuck_since = None
            return Command(v, w)
        # Someone who just stepped off is given ``give_up_after`` to clear the way.
        self.stuck_since = observation.time if self.stuck_since is None else self.stuck_since
        failed = observation.time - self.stuck_since >= p.give_up_after
        return Command(0.0, 0.0, outcome="escape_failed" if failed else None)

"""People who walk through a world: scripted walkers and reactive ones (ORCA, from navground).

A scenario's ``people:`` list says who walks where (``ateks.sim.walkers.PersonSpec``); the
simulator turns each into a ``Walker`` with its route in world coordinates, and a :class:`Crowd`
chooses every walker's velocity once per control period. The physics moves them as kinematic
bodies, and the Kinect and the sonar see each as a cylinder of its radius and height; the
behaviors never see a walker, only the points it leaves in the sensors (DESIGN.md, third wave).
A walker held up by the chair steps aside (``ateks.sim.stepping_aside``) or turns back.

Reactive walkers (``reacts: true``) avoid each other, the chair and the walls with navground's
ORCA (Optimal Reciprocal Collision Avoidance; van den Berg et al. 2011), a pure computation with no
randomness, so a run stays the same for a seed. A walker that does not react walks its route at
its speed whatever is in the way, like someone not looking: it stops where its next step would
enter a wall, an obstacle or another person, and walks up to (and into contact with) the chair;
having bumped into it, it looks, and walks on round it as a reactive walker does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ateks.geometry import Pose2D, footprint_circle_gap
from ateks.sim.obstacles import RECT, Obstacles
from ateks.sim.raycast import footprint_distance, footprint_distances
from ateks.sim.stepping_aside import aside_point, drives_along
from ateks.sim.walkers import Walker

#: How near a walker comes to a route point before it walks to the next [m].
REACHED = 0.15
#: How far a walker that does not react steps into the chair it walks into: a contact, not a
#: shove (pymunk lets shapes overlap by its 5 mm collision slop before it pushes them apart) [m].
TOUCH = 0.003
#: A reactive walker with the chair in its way this near heads for a point beside it [m].
DETOUR = 3.0
#: How much room beyond touching a walker heads for beside the chair it passes [m].
SIDE_STEP = 0.15
#: The same where a corridor leaves no more beside a standing chair: ORCA's safety margin [m].
PASSING_STEP = 0.05
#: How far ahead in time ORCA keeps a walker clear of the others [s] (navground: 10): people
#: adjust their pace a few seconds before they meet someone, not ten.
TIME_HORIZON = 3.0
#: How far ahead a reactive walker looks for walls and people [m] (ORCA's neighbourhood).
NEIGHBOURHOOD = 4.0
#: How far ahead in time ORCA keeps a walker clear of walls, furniture and a standing chair [s]
#: (navground: 10, which lets a walker close on a wall at no more than a tenth of the gap per
#: second: it never steps aside into the room beside a standing chair).
STATIC_TIME_HORIZON = 10.0
#: The same beside a standing chair, whose footprint is then one more static obstacle: a walker
#: steps round it into the room beside it at a walking pace [s].
PASSING_TIME_HORIZON = 3.0
#: The room a reactive walker leaves the chair when there is room [m]: ORCA's social margin for
#: it, which shrinks to half the gap when the gap is smaller (navground's linear modulation), so
#: a narrow corridor is never walled off. People give a wheelchair a wider berth than each other.
CHAIR_BERTH = 0.4
#: The chair's neighbour type in ORCA (the walkers are 0, 1, 2, ...).
CHAIR = 1_000_000
#: How long a reactive walker stands held up beside the chair before it turns back [s]: ORCA
#: alone stands for good before a chair that fills a corridor, and so does the chair, which
#: waits for it to pass; someone held up by a wheelchair steps back out of its way.
PATIENCE = 4.0
#: Slower than this share of its pace, within ``HELD_UP_REACH`` metres of the disc round the
#: chair (its corners' circle), a walker is held up by the chair.
HELD_UP_PACE = 0.2
HELD_UP_REACH = 1.0
#: How long a held-up walker that stepped aside (``ateks.sim.stepping_aside``) waits there for the
#: chair to pass before it walks on [s].
ASIDE_FOR = 15.0
#: How far back a held-up walker goes at least: to the first point of its route behind it this
#: far off (or its route's first point) [m].
BACK_OFF = 1.5
#: Slower than this (and turning slower than this in rad/s) the chair stands, and a walker sees
#: its footprint, not the disc its corners sweep when it turns [m/s].
STANDING = 0.05
#: The room a walker leaves a standing chair's footprint beyond its own safety margin [m].
STANDING_BERTH = 0.1
#: How often a reactive walker decides its velocity again on a straight stretch of its route,
#: by its gap to the disc round the chair [s]: every control period within ``CLOSE_GAP``,
#: ``NEAR_DECISION`` while the chair may be in its way (``DETOUR``), ``FAR_DECISION`` beyond;
#: at each route point it decides at once. People need no ten decisions a second with the chair
#: metres off, and ten walkers' ORCA every period cost more than the chair's own tick (CrowdSim
#: steps its ORCA humans every 0.25 s). Nobody reaches the chair on a held velocity: at ORCA's top
#: speed (1.2 x 2.5 m/s) against a chair at 1 m/s, 0.2 s closes 0.8 m of a gap of 1 m or more, and
#: 0.4 s closes 1.6 m of one beyond ``DETOUR``.
CLOSE_GAP = 1.0
NEAR_DECISION = 0.2
FAR_DECISION = 0.4
#: The spacing of the probes that look for a wall between the chair and a point beside it [m].
WALL_PROBE = 0.05
#: How far a walker walks before the walls and furniture that may be near it are culled again [m].
PIECES_MARGIN = 1.0


def chair_gap(point: np.ndarray, radius: float, pose: Pose2D, length: float, width: float) -> float:
    """Gap between a person's circle at ``point`` and the chair's footprint (negative: overlap)."""
    return float(footprint_circle_gap(pose.x, pose.y, pose.theta, point[0], point[1], radius, length, width))


@dataclass(slots=True)
class _OrcaWalker:
    """A reactive walker's ORCA behavior, its environment state, and what was last handed to
    them (the target point; the obstacles near it and whether it squeezed past the chair)."""

    behavior: object
    state: object
    aim: tuple[float, ...] | None = None
    handed: tuple[tuple[int, ...], tuple[int, ...], bool, bool] | None = None


def _none_along(wanted: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """``wanted`` less its component along the unit vector ``toward`` where it has one: a step
    that slides along or away, never in that direction."""
    into = float(wanted @ toward)
    return wanted - into * toward if into > 0 else wanted


class Crowd:
    """The walkers of one run: where each is, and the velocity each takes for the next period."""

    def __init__(self, walkers: Sequence[Walker], static: Obstacles, chair_length: float,
                 chair_width: float):  # fmt: skip
        from navground import core  # the crowd library: only for a run with people

        self._core = core
        self.walkers = tuple(walkers)
        self.chair_length, self.chair_width = chair_length, chair_width
        self.chair_reach = math.hypot(chair_length, chair_width) / 2  # centre to a corner
        self.positions = np.array([w.route[0] for w in self.walkers], float).reshape(-1, 2)
        self.velocities = np.zeros_like(self.positions)
        self._next = [1] * len(self.walkers)
        self._step = [1] * len(self.walkers)
        self._held_since: list[float | None] = [None] * len(self.walkers)
        self._turned_back = [False] * len(self.walkers)
        self._went_back = [False] * len(self.walkers)
        self._aside: list[tuple[np.ndarray, np.ndarray, float] | None] = [None] * len(self.walkers)
        self._noticed: set[int] = set()
        self._static = static
        self._blocking = [np.flatnonzero(static.z[:, 0] < w.height) for w in self.walkers]
        self._reach = static.reach()
        self._beyond_chair: np.ndarray | None = None
        self._probe_spacing: dict[int, np.ndarray] = {}
        self._lines, self._discs = self._orca_obstacles(static)
        self._orca = [self._orca_walker(w) if w.reacts else None for w in self.walkers]
        self._squeezing = [False] * len(self.walkers)
        self._chair_standing = False
        self._chair_edges: list | None = None
        self._chair_neighbour = None
        self._as_neighbour: list = [None] * len(self.walkers)
        self._decided: list[tuple[float, int, int] | None] = [None] * len(self.walkers)
        self._around: list[tuple | None] = [None] * len(self.walkers)
        self._where: list[list[float]] = []

    def _orca_obstacles(self, static: Obstacles):
        """The walls and furniture as ORCA sees them: rectangles' edges and circles, each with
        the centre and reach of its piece, for culling by distance."""
        core = self._core
        lines, discs = ([], [], []), ([], [], [])
        for k in range(len(static)):
            centre = static.center[k]
            if static.kind[k] == RECT:
                corners = static.rect_corners(k)
                for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True):
                    for into, value in zip(lines, (centre, float(self._reach[k]), core.LineSegment(a, b)),
                                           strict=True):  # fmt: skip
                        into.append(value)
            else:
                radius = float(static.half[k, 0])
                for into, value in zip(discs, (centre, radius, core.Disc(centre, radius)), strict=True):
                    into.append(value)
        return tuple((np.array(c, float).reshape(-1, 2), np.array(r, float), items)
                     for c, r, items in (lines, discs))  # fmt: skip

    def _near(self, index: int) -> tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]:
        """What lies near walker ``index``: the edges and the discs whose piece's centre is
        within ORCA's neighbourhood plus the piece's reach, and the other walkers within it."""
        x, y = self.positions[index].tolist()
        around = self._around[index]
        if around is None or math.hypot(x - around[0], y - around[1]) >= PIECES_MARGIN - 1e-9:
            around = self._around[index] = self._pieces_around(x, y)
        pieces = tuple(tuple(candidates[np.hypot(cx - x, cy - y) < threshold].tolist())
                       for candidates, cx, cy, threshold in around[2])  # fmt: skip
        walkers = tuple(j for j, (wx, wy) in enumerate(self._where) if j != index and
                        math.hypot(wx - x, wy - y) < NEIGHBOURHOOD)  # fmt: skip
        return pieces[0], pieces[1], walkers

    def _pieces_around(self, x: float, y: float) -> tuple:
        """(x, y, candidates): for the edges and for the discs, those that can be near a walker
        within ``PIECES_MARGIN`` of (x, y), with their centres and thresholds, so that each
        period tests a few dozen pieces, not every wall of the world."""
        candidates = []
        for centres, reach, _ in (self._lines, self._discs):
            threshold = NEIGHBOURHOOD + reach
            keep = np.flatnonzero(np.hypot(centres[:, 0] - x, centres[:, 1] - y) < threshold + PIECES_MARGIN)
            candidates.append((keep, centres[keep, 0].copy(), centres[keep, 1].copy(), threshold[keep].copy()))
        return x, y, candidates

    def _orca_walker(self, walker: Walker) -> _OrcaWalker:
        core = self._core
        behavior = core.Behavior.make_type("ORCA")
        behavior.kinematics = core.kinematics.OmnidirectionalKinematics(max_speed=walker.speed * 1.2)
        behavior.radius = walker.radius
        behavior.optimal_speed = walker.speed
        behavior.safety_margin = 0.05
        behavior.horizon = NEIGHBOURHOOD
        behavior.set("time_horizon", TIME_HORIZON)
        behavior.set("static_time_horizon", STATIC_TIME_HORIZON)
        behavior.social_margin.modulation = core.SocialMarginLinearModulation(2 * CHAIR_BERTH)
        behavior.social_margin.set(CHAIR_BERTH, CHAIR)
        return _OrcaWalker(behavior, behavior.environment_state)

    def plan(self, time: float, period: float, chair: Pose2D, chair_velocity: tuple[float, float],
             chair_turn: float) -> np.ndarray:  # fmt: skip
        """Each walker's velocity (P, 2) for the period that starts at ``time``, the chair at
        ``chair`` moving at ``chair_velocity`` (world frame) and turning at ``chair_turn``."""
        self._chair_standing = math.hypot(*chair_velocity) < STANDING and abs(chair_turn) < STANDING
        self._chair_edges = None  # the standing chair's footprint edges, made when one needs them
        self._chair_neighbour = None  # and the chair as ORCA's neighbour
        self._beyond_chair = None  # and how far each piece lies beyond the chair's centre
        self._where = self.positions.tolist()
        self._as_neighbour = [None] * len(self.walkers)
        for index, walker in enumerate(self.walkers):
            x, y = self._where[index]
            chair_distance = math.hypot(x - chair.x, y - chair.y)  # centre to centre
            if self._holds(index, walker, time, chair_distance):
                continue
            self.velocities[index] = self._velocity(index, walker, time, period, chair, chair_velocity,
                                                    chair_distance)  # fmt: skip
            self._as_neighbour[index] = None  # those planned after it see its new velocity
        return self.velocities

    def _holds(self, index: int, walker: Walker, time: float, chair_distance: float) -> bool:
        """Whether a reactive walker keeps its velocity for this period: on the same stretch of
        its route, less than its decision interval (by its gap to the chair) after it last
        decided."""
        if self._orca[index] is None or time < walker.start_time - 1e-9:
            return False
        x, y = self._where[index]
        gap = chair_distance - self.chair_reach - walker.radius
        stretch = (self._next[index], self._step[index])
        heading = walker.route[stretch[0]]
        decided = self._decided[index]
        if gap >= CLOSE_GAP and decided is not None and decided[1:] == stretch and \
                math.hypot(heading[0] - x, heading[1] - y) >= REACHED:  # fmt: skip
            interval = NEAR_DECISION if gap < DETOUR + 0.2 else FAR_DECISION
            if time - decided[0] < interval - 1e-9:
                return True
        self._decided[index] = (time, *stretch)
        return False

    def _neighbour(self, index: int):
        """Walker ``index`` as ORCA's neighbour for the others, made once per velocity it has."""
        if self._as_neighbour[index] is None:
            self._as_neighbour[index] = self._core.Neighbor(self.positions[index], self.walkers[index].radius,
                                                            self.velocities[index], index)  # fmt: skip
        return self._as_neighbour[index]

    def _target(self, index: int, walker: Walker) -> np.ndarray | None:
        """The route point the walker heads for, moving on past the ones it reached; None at
        the end of a route it does not loop. One who turned back takes its route on again from
        the point it went back to."""
        route = walker.route
        position = self.positions[index]
        for _ in range(2 * len(route)):  # a route whose points all lie within REACHED: it stands
            if math.dist(position, route[self._next[index]]) >= REACHED:
                return np.asarray(route[self._next[index]], float)
            if self._turned_back[index]:
                self._turned_back[index] = False
                self._went_back[index] = True
                self._step[index] = -self._step[index]
            following = self._next[index] + self._step[index]
            if not 0 <= following < len(route):
                if not walker.loop:
                    return None
                self._step[index] = -self._step[index]
                following = self._next[index] + self._step[index]
            self._next[index] = following
        return None

    def _turn_back_if_held_up(self, index: int, walker: Walker, time: float, target: np.ndarray,
                              chair: Pose2D) -> bool:  # fmt: skip
        """A walker kept standing for ``PATIENCE`` seconds by the chair in its way (within
        ``HELD_UP_REACH`` of the disc round it, ahead toward its target) steps aside where the
        walls leave the chair room to drive by (:func:`aside_point`; False, and
        :meth:`_standing_aside` holds it there), else heads back to the first route point behind
        it ``BACK_OFF`` away, waits there as one that stepped aside does where the chair drives
        along its way (not in a hall the chair crosses), and then takes its route on again
        (True); held up on the way back, it turns round again. Walking on at once, it met the
        chair again a few seconds later: in and out of a door the chair waited at for 100 s.
        Slowed by anything else (ORCA slows a walker near a wall at the end of its route) it is
        not held up by the chair."""
        x, y = self.positions[index].tolist()
        vx, vy = self.velocities[index].tolist()
        cx, cy = chair.x - x, chair.y - y  # scalars: this runs for every walker every period
        hx, hy = float(target[0]) - x, float(target[1]) - y
        distance = max(math.hypot(hx, hy), 1e-9)
        in_way = cx * hx + cy * hy > 0 and abs(hx * cy - hy * cx) / distance < self.chair_reach + walker.radius
        gap = math.hypot(cx, cy) - self.chair_reach - walker.radius
        slow = math.hypot(vx, vy) < HELD_UP_PACE * walker.speed
        if not (slow and in_way and gap < HELD_UP_REACH):
            self._held_since[index] = None
            return False
        if self._held_since[index] is None:
            self._held_since[index] = time
        previous = self._next[index] - self._step[index]
        if time - self._held_since[index] < PATIENCE or not 0 <= previous < len(walker.route):
            return False
        self._held_since[index] = None
        way = np.subtract(walker.route[self._next[index]], walker.route[previous])  # the stretch it walks
        heading = way / max(float(np.hypot(*way)), 1e-9)
        aside = aside_point(self._static, self._blocking[index], self.positions[index], walker.radius, heading,
                            chair, self.chair_width)  # fmt: skip
        if aside is not None:
            self._aside[index] = (aside, heading, time)
            return False
        self._turned_back[index] = not self._turned_back[index]
        back, route = -self._step[index], walker.route
        while math.dist(route[previous], (x, y)) < BACK_OFF and 0 <= previous + back < len(route):
            previous += back  # out of the chair's way, not to a point a step behind
        self._step[index] = back
        self._next[index] = previous
        return True

    def _standing_aside(self, index: int, chair: Pose2D, time: float) -> np.ndarray | None:
        """Where a walker that stepped aside for the chair, or went back for it, stands: until
        the chair's centre has come level with it along its way (or gone off), at most
        ``ASIDE_FOR`` seconds."""
        if self._aside[index] is None:
            return None
        point, heading, since = self._aside[index]
        x, y = self.positions[index].tolist()
        ahead = (chair.x - x) * heading[0] + (chair.y - y) * heading[1] > 0
        if time - since >= ASIDE_FOR or not ahead or math.hypot(chair.x - x, chair.y - y) > NEIGHBOURHOOD:
            self._aside[index] = None
            return None
        return point

    def _wait_where_it_went_back(self, index: int, target: np.ndarray, chair: Pose2D, time: float) -> None:
        """Back at the point it went back to for the chair, the walker waits there as one that
        stepped aside does (:meth:`_standing_aside`), where the chair drives along its way: in a
        hall the chair crosses, waiting there stood in its way."""
        self._went_back[index] = False
        way = target - self.positions[index]
        way = way / max(float(np.hypot(*way)), 1e-9)
        if drives_along(chair, way):
            self._aside[index] = (self.positions[index].copy(), way, time)

    def _velocity(self, index: int, walker: Walker, time: float, period: float, chair: Pose2D,
                  chair_velocity: tuple[float, float], chair_distance: float) -> np.ndarray:  # fmt: skip
        if time < walker.start_time - 1e-9:
            return np.zeros(2)
        target = self._target(index, walker)
        if target is None:
            return np.zeros(2)
        if walker.reacts or index in self._noticed:
            if self._went_back[index]:
                self._wait_where_it_went_back(index, target, chair, time)
            aside = self._standing_aside(index, chair, time)
            if aside is not None:
                target = aside
            elif self._turn_back_if_held_up(index, walker, time, target, chair):
                target = self._target(index, walker)
            wanted = self._avoiding(index, walker, target, period, chair, chair_velocity, chair_distance,
                                    aside is not None)  # fmt: skip
        else:
            offset = target - self.positions[index]
            distance = float(np.hypot(*offset))
            wanted = self._regardless(index, walker, offset / distance * min(walker.speed, distance / period), period)
        return self._no_push(index, walker, wanted, period, chair, chair_distance)

    def _avoiding(self, index: int, walker: Walker, target: np.ndarray, period: float, chair: Pose2D,
                  chair_velocity: tuple[float, float], chair_distance: float, aside: bool) -> np.ndarray:  # fmt: skip
        """ORCA's velocity toward the target among the other walkers, the chair and the walls.
        Squeezing past a standing chair or stepping aside for one (``aside``), it closes on the
        walls at a walking pace (navground's 10 s horizon for them: a tenth of the gap a second)."""
        core = self._core
        orca = self._orca[index]
        behavior, state = orca.behavior, orca.state
        position = self.positions[index]
        behavior.position = position
        behavior.velocity = self.velocities[index]
        point, self._squeezing[index] = self._keep_right(index, position, target, chair)
        aim = tuple(point.tolist())
        if aim != orca.aim:  # each of navground's setters costs microseconds: only when it changes
            behavior.target = core.Target.Point(point, REACHED / 2)
            orca.aim = aim
        edges, discs, walkers = self._near(index)
        neighbours = [self._neighbour(j) for j in walkers]
        squeezing = self._squeezing[index]
        if chair_distance < NEIGHBOURHOOD + self.chair_length and not squeezing:
            if self._chair_neighbour is None:  # the same for every walker this period
                centre, radius = self._chair_disc(chair)
                self._chair_neighbour = core.Neighbor(centre, radius, np.asarray(chair_velocity, float), CHAIR)
            neighbours.append(self._chair_neighbour)
        state.neighbors = neighbours
        passing = squeezing or aside
        handed = (edges, discs, squeezing, passing)
        if handed != orca.handed or squeezing:  # handing them over copies each: only when they change
            every_edge, every_disc = self._lines[2], self._discs[2]
            state.line_obstacles = [every_edge[k] for k in edges] + (self._footprint_edges(chair) if squeezing else [])
            state.static_obstacles = [every_disc[k] for k in discs]
            orca.handed = handed
            behavior.set("static_time_horizon", PASSING_TIME_HORIZON if passing else STATIC_TIME_HORIZON)
        command = behavior.compute_cmd(period, core.Frame.absolute)
        return np.asarray(command.velocity, float)

    def _chair_disc(self, chair: Pose2D) -> tuple[np.ndarray, float]:
        """The chair as ORCA sees it: one disc round its footprint. Slimmer shapes let people
        pass it closer, into the gaps of its sonar ring beside its front, where the chair turned
        into them: three discs along it (`ateks bench people --set corridor --count 40`:
        chair_contact_rate 0.15, against 0.10 with one disc), and a capsule round its long axis
        (the disc of half its width round the axis point nearest the walker; in a trial with two
        other changes, `--set crowd --count 20`: 0.55, against 0 with one disc)."""
        return np.array([chair.x, chair.y]), self.chair_reach

    def _footprint_edges(self, chair: Pose2D) -> list:
        """The standing chair's footprint, grown by ``STANDING_BERTH``, as four ORCA line obstacles."""
        if self._chair_edges is None:
            half = np.array([self.chair_length, self.chair_width]) / 2 + STANDING_BERTH
            corners = chair.to_parent(np.array([(1, 1), (-1, 1), (-1, -1), (1, -1)]) * half)
            self._chair_edges = [self._core.LineSegment(a, b)
                                 for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True)]  # fmt: skip
        return self._chair_edges

    def _keep_right(self, index: int, position: np.ndarray, target: np.ndarray,
                    chair: Pose2D) -> tuple[np.ndarray, bool]:  # fmt: skip
        """Where to head, and whether it squeezes past a standing chair: the target, or, with the
        chair in the way within ``DETOUR`` metres, a point beside its far half, on the walker's
        right where a person fits there, else on its left (people pass on the right, and ORCA
        alone can stand head-on before someone for good). Where neither fits beside the disc
        round the chair (a corridor) but one fits beside a standing chair's footprint, the walker
        squeezes past it there: ORCA then sees the footprint, not the disc that walls the
        corridor off."""
        walker = self.walkers[index]
        x, y = position.tolist()
        if math.hypot(chair.x - x, chair.y - y) > DETOUR + self.chair_reach + walker.radius + 0.2:
            return target, False  # too far for the chair to be in the way: no arrays to build
        offset = target - position
        distance = math.hypot(*offset.tolist())
        if distance < 1e-9:
            return target, False
        d = offset / distance
        centre = np.array([chair.x, chair.y])
        c = centre - position
        along, across = float(c @ d), float(d[0] * c[1] - d[1] * c[0])
        clear = self.chair_reach + walker.radius
        # One squeezing past a standing chair goes on seeing its footprint until clear of its disc.
        still = self._squeezing[index] and self._chair_standing and math.hypot(*c) < clear + SIDE_STEP
        if not 0 < along < min(DETOUR, distance) or abs(across) > clear + 0.2:
            return target, still
        sides = (np.array([d[1], -d[0]]), np.array([-d[1], d[0]]))
        past = d * self.chair_length / 2  # past its middle
        for side in sides:
            point = centre + side * (clear + SIDE_STEP) + past
            if self._fits(walker, self._blocking[index], point, centre):
                return point, False
        if not self._chair_standing:
            return target, still
        heading = np.array([math.cos(chair.theta), math.sin(chair.theta)])
        for side in sides:
            extent = abs(float(side @ heading)) * self.chair_length / 2 + \
                abs(float(side[0] * heading[1] - side[1] * heading[0])) * self.chair_width / 2  # fmt: skip
            for step in (SIDE_STEP, PASSING_STEP):  # wide of it where that fits, else closer
                point = centre + side * (extent + STANDING_BERTH + walker.radius + step) + past
                if self._fits(walker, self._blocking[index], point, centre):
                    return point, True
        return target, still

    def _fits(self, walker: Walker, blocking: np.ndarray, point: np.ndarray, chair: np.ndarray) -> bool:
        """A walker at ``point`` keeps ORCA's margin to every wall and obstacle, on the chair's
        side of them: no wall lies between the chair's centre and the point (beside a chair
        against a corridor's wall, the point beyond the wall is free, and out of reach)."""
        if self._beyond_chair is None:  # the same for every walker this period
            self._beyond_chair = np.hypot(self._static.center[:, 0] - chair[0],
                                          self._static.center[:, 1] - chair[1]) - self._reach  # fmt: skip
        length = math.dist(point, chair)
        margin = walker.radius + 0.05
        # Every probe lies within ``length`` of the chair's centre: a piece farther beyond it than
        # that and the margin cannot decide the answer (the tests' thresholds are at most the margin).
        blocking = blocking[self._beyond_chair[blocking] < length + margin + 1e-6]
        if not len(blocking):
            return True
        count = max(2, math.ceil(length / WALL_PROBE) + 1)
        if count not in self._probe_spacing:
            self._probe_spacing[count] = np.linspace(0.0, 1.0, count)[:, None]
        probes = np.empty((count + 1, 2))  # one kernel call for the point and the line to it
        probes[0] = point
        probes[1:] = chair + self._probe_spacing[count] * (point - chair)
        static = self._static
        distances = footprint_distances(static.kind, static.center, static.half, static.cos, static.sin,
                                        blocking, probes)  # fmt: skip
        return distances[0].min() >= margin and distances[1:].min() >= WALL_PROBE / 2

    def _regardless(self, index: int, walker: Walker, wanted: np.ndarray, period: float) -> np.ndarray:
        """The route's velocity, stopped where the step ends inside a wall, an obstacle or
        another person."""
        end = self.positions[index] + wanted * period
        blocking = self._blocking[index]
        if len(blocking) and footprint_distance(self._static, blocking, end).min() < walker.radius:
            return np.zeros(2)
        for j, other in enumerate(self.walkers):  # where those planned before it will be, the rest are
            there = self.positions[j] + (self.velocities[j] * period if j < index else 0.0)
            if j != index and math.dist(end, there) < walker.radius + other.radius:
                return np.zeros(2)
        return wanted

    def _no_push(self, index: int, walker: Walker, wanted: np.ndarray, period: float,
                 chair: Pose2D, chair_distance: float) -> np.ndarray:  # fmt: skip
        """Nobody shoves the chair: a step that would enter its footprint ends touching it (a
        contact), and from touching a walker only steps off. One who was not looking has bumped
        into it and looks from then on (it walks round it as a reactive walker does)."""
        reach = self.chair_reach + walker.radius
        if chair_distance - math.hypot(*wanted) * period > reach:  # no step of it reaches the chair
            return wanted
        if walker.reacts:
            wanted = self._no_closer(index, wanted, period, chair, reach)
        end = self.positions[index] + wanted * period
        after = chair_gap(end, walker.radius, chair, self.chair_length, self.chair_width)
        if after >= 0:
            return wanted
        now = chair_gap(self.positions[index], walker.radius, chair, self.chair_length, self.chair_width)
        if not walker.reacts and index not in self._noticed:
            self._noticed.add(index)
            self._orca[index] = self._orca_walker(walker)
        if now <= 0:  # touching: slide along the chair, never into it
            return _none_along(wanted, -self._away_from_chair(self.positions[index], chair))
        return wanted * (now + TOUCH) / (float(np.hypot(*wanted)) * period)

    def _no_closer(self, index: int, wanted: np.ndarray, period: float, chair: Pose2D,
                   reach: float) -> np.ndarray:  # fmt: skip
        """Within ``reach`` of the chair's centre (inside the disc ORCA keeps it out of, where a
        wall, a door's jambs or a crowd left it no way round), a reactive walker steps no nearer
        the centre, only along or away, as ORCA alone does not (`ateks bench people --set
        corridor --count 40`: chair_contact_rate 0.10 -> 0.075). One squeezing past a standing
        chair steps no nearer its footprint than ``STANDING_BERTH``."""
        centre = np.array([chair.x, chair.y])
        if self._squeezing[index]:  # past the standing chair's footprint, not round its disc
            walker = self.walkers[index]
            end = self.positions[index] + wanted * period
            if chair_gap(end, walker.radius, chair, self.chair_length, self.chair_width) >= STANDING_BERTH:
                return wanted
            return _none_along(wanted, -self._away_from_chair(self.positions[index], chair))
        offset = self.positions[index] + wanted * period - centre
        if float(np.hypot(*offset)) >= reach:
            return wanted
        radial = self.positions[index] - centre
        norm = float(np.hypot(*radial))
        if norm < 1e-9:
            return wanted
        return _none_along(wanted, -radial / norm)

    def _away_from_chair(self, point: np.ndarray, chair: Pose2D) -> np.ndarray:
        """Unit vector from the nearest point of the chair's footprint to ``point``."""
        c, s = math.cos(chair.theta), math.sin(chair.theta)
        dx, dy = point[0] - chair.x, point[1] - chair.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        nx = min(max(lx, -self.chair_length / 2), self.chair_length / 2)
        ny = min(max(ly, -self.chair_width / 2), self.chair_width / 2)
        ox, oy = lx - nx, ly - ny
        if math.hypot(ox, oy) < 1e-9:  # the centre is inside: out through the nearer side
            ox, oy = (math.copysign(1.0, lx), 0.0) if self.chair_length / 2 - abs(lx) < \
                self.chair_width / 2 - abs(ly) else (0.0, math.copysign(1.0, ly))  # fmt: skip
        norm = math.hypot(ox, oy)
        return np.array([c * ox - s * oy, s * ox + c * oy]) / norm

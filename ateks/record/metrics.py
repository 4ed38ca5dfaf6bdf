"""Run metrics: what a user compares between runs, computed from a :class:`RunResult` and the world."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from ateks.chart.loader import Chart
from ateks.geometry import footprint_outline, segment_distance, wrap_angle
from ateks.record.social import people_metrics
from ateks.record.tick import RunResult
from ateks.sim.obstacles import compile_obstacles
from ateks.sim.raycast import footprint_distance
from ateks.sim.walkers import Walker
from ateks.sim.world import WorldFile, object_faces

#: A hand-over counts when the chair was commanded at least this fast just before it [m/s].
MOVING = 0.1
#: The window after a hand-over in which the lowest commanded speed is read [s].
RATIO_WINDOW = 0.5
#: Corridor figures are read after this much of the corridor leg, once the chair has settled [m].
SETTLING = 2.0
#: The stretch of travel over which "at most one swing of w" is read [m].
SWING_STRETCH = 2.0
#: A swing of w counts when w crosses from beyond -this to beyond +this, or back [rad/s]: noise
#: around zero is not an oscillation.
SWING = 0.01


@dataclass
class Transition:
    """A hand-over between mission states while the chair moves: ``speed_ratio`` is the lowest
    commanded v within ``RATIO_WINDOW`` after it over v just before (1: no speed lost, as the
    paper's Fig. 10 and 13 claim); ``stop`` when the mission plan stops the chair there (into a
    parking, or out of a leg whose plan says ``stop: true``), decided from the plan and never
    from what the chair did: every other hand-over is judged by its ``speed_ratio``."""

    time: float
    source: str
    target: str
    v_before: float
    speed_ratio: float
    stop: bool

    def as_dict(self) -> dict:
        return {"time": self.time, "from": self.source, "to": self.target,
                "v_before": round(self.v_before, 4), "speed_ratio": round(self.speed_ratio, 4),
                "stop": self.stop}  # fmt: skip


@dataclass
class Metrics:
    success: bool
    reason: str
    sim_time: float
    wall_time: float
    real_time_factor: float
    path_length: float
    nodes_reached: dict[str, float]
    contacts: dict
    min_clearance: float
    max_abs_v: float
    max_abs_w: float
    rms_tracking_error_v: float
    rms_tracking_error_w: float
    transitions: list[dict]
    corridor: dict
    parking_heading_error_deg: float | None
    collision_avoidance: list[dict] = field(default_factory=list)
    #: Swings of the commanded w (across +-SWING) per metre travelled, over the whole run.
    oscillation_per_m: float | None = None
    #: The lowest speed_ratio of the hand-overs that are not stops (None: there are none).
    lowest_speed_ratio: float | None = None
    #: How many of the hand-overs made on the move led into a stop.
    stopping_hand_overs: int = 0
    interrupted: bool = False
    #: Distances kept from people and contacts with them (``ateks.record.social``).
    people: dict = field(default_factory=dict)
    events: list[dict] = field(default_factory=list)
    data: dict = field(default_factory=dict)
    data_changes: list[dict] = field(default_factory=list)

    def as_dict(self) -> dict:
        return asdict(self)


def mission_leaves(chart: Chart) -> set[str]:
    """Leaf states inside the top-level regions that can end the mission (not the safety layer)."""
    nodes, spec = chart.nodes, chart.spec
    roots = [r for r in spec.states if any(nodes[c].spec.final and nodes[c].spec.result == "success"
                                           for c in nodes[r].children)]  # fmt: skip
    if not spec.parallel:
        roots = list(spec.states)
    inside = set()
    for state, node in nodes.items():
        top = state
        while nodes[top].parent is not None:
            top = nodes[top].parent
        if top in roots and not node.children and not node.spec.final:
            inside.add(state)
    return inside


def compute_metrics(result: RunResult, world: WorldFile, chart: Chart, *, wall_time: float,
                    epsilon: float = 0.5, footprint: tuple[float, float] = (1.10, 0.65),
                    parking_states: tuple[str, ...] = ("parking",),
                    corridor_states: tuple[str, ...] = ("follow_corridor",),
                    avoidance_states: tuple[str, ...] = ("avoiding",),
                    people: Sequence[Walker] = ()) -> Metrics:  # fmt: skip
    """All metrics of one run; state names select what counts as parking, corridor, avoidance;
    ``people`` are the run's walkers (their names and radii)."""
    t, pose = result.time, result.pose
    sim_time = float(t[-1]) if len(t) else 0.0
    steps = np.diff(pose[:, :2], axis=0)
    reached = {}
    for name, (x, y) in world.nodes.items():
        inside = np.flatnonzero(np.hypot(pose[:, 0] - x, pose[:, 1] - y) <= epsilon)
        if len(inside):
            reached[name] = round(float(t[inside[0]]), 2)
    path = float(np.hypot(steps[:, 0], steps[:, 1]).sum()) if len(steps) else 0.0
    transitions = moving_transitions(result, mission_leaves(chart), parking_states)
    contacts = {"count": len(result.contacts)}
    if result.contacts:
        first = result.contacts[0]
        contacts.update(
            first_time=first.time, first_place=[first.x, first.y], obstacle=first.obstacle
        )
    return Metrics(
        success=result.success,
        reason=result.reason,
        interrupted=result.interrupted,
        sim_time=sim_time,
        wall_time=wall_time,
        real_time_factor=sim_time / wall_time if wall_time > 0 else math.inf,
        path_length=path,
        nodes_reached=dict(sorted(reached.items(), key=lambda item: item[1])),
        contacts=contacts,
        min_clearance=min_clearance(pose, world, footprint),
        max_abs_v=float(np.abs(result.command[:, 0]).max()) if len(t) else 0.0,
        max_abs_w=float(np.abs(result.command[:, 1]).max()) if len(t) else 0.0,
        rms_tracking_error_v=_rms(result.command[:, 0] - result.measured[:, 0]),
        rms_tracking_error_w=_rms(result.command[:, 1] - result.measured[:, 1]),
        transitions=[tr.as_dict() for tr in transitions],
        oscillation_per_m=w_swings(result.command[:, 1]) / path if path > 0 else None,
        lowest_speed_ratio=min((tr.speed_ratio for tr in transitions if not tr.stop), default=None),
        stopping_hand_overs=sum(tr.stop for tr in transitions),
        corridor=corridor_quality(result, world, corridor_states),
        parking_heading_error_deg=parking_error(result, world, parking_states),
        collision_avoidance=[
            {
                "time": round(i.start, 2),
                "duration": round(i.end - i.start, 2),
                "place": _place(result, i.start),
            }
            for i in result.intervals
            if i.state in avoidance_states
        ],  # fmt: skip
        people=people_metrics(result, [w.name for w in people], [w.radius for w in people],
                              footprint),
        events=[{"time": round(e.time, 3), "event": e.event, "origin": e.origin,
                 "source": e.source} for e in result.events],  # fmt: skip
        data=dict(result.data),
        data_changes=[asdict(change) for change in result.data_changes],
    )


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values**2))) if len(values) else 0.0


def _place(result: RunResult, time: float) -> list[float]:
    k = int(np.searchsorted(result.time, time - 1e-9))
    k = min(k, len(result.time) - 1)
    return [round(float(result.pose[k, 0]), 2), round(float(result.pose[k, 1]), 2)]


def min_clearance(pose: np.ndarray, world: WorldFile, footprint: tuple[float, float]) -> float:
    """Smallest distance between the chair's true footprint outline and any obstacle footprint."""
    obstacles = compile_obstacles(world)
    if len(obstacles) == 0 or len(pose) == 0:
        return math.inf
    outline = footprint_outline(*footprint)
    everything = np.arange(len(obstacles))
    best = math.inf
    samples = pose[:: max(1, len(pose) // 2000)]
    for chunk in np.array_split(samples, max(1, len(samples) // 200)):
        c, s = np.cos(chunk[:, 2:3]), np.sin(chunk[:, 2:3])
        world_points = np.stack((chunk[:, :1] + c * outline[:, 0] - s * outline[:, 1],
                                 chunk[:, 1:2] + s * outline[:, 0] + c * outline[:, 1]), axis=-1)  # fmt: skip
        best = min(best, float(footprint_distance(obstacles, everything, world_points).min()))
    return best


def moving_transitions(result: RunResult, leaves: set[str],
                       parking_states: tuple[str, ...] = ("parking",)) -> list[Transition]:  # fmt: skip
    """Every hand-over between mission states while the chair moves (a Turn that stops the chair
    included), with the speed kept through the half second after it, and whether the plan stops
    the chair there (``Transition.stop``)."""
    intervals = sorted((i for i in result.intervals if i.state in leaves and i.end > i.start),
                       key=lambda i: i.start)  # fmt: skip
    found = []
    v = result.command[:, 0]
    for before, after in zip(intervals, intervals[1:], strict=False):
        k = int(np.searchsorted(result.time, after.start - 1e-9))
        if k == 0 or k >= len(v):
            continue
        v_before = float(v[k - 1])
        if v_before < MOVING:
            continue
        window = (result.time >= after.start - 1e-9) & (result.time <= after.start + RATIO_WINDOW + 1e-9)
        lowest = float(v[window].min())
        found.append(Transition(round(after.start, 2), before.state, after.state, v_before,
                                max(lowest, 0.0) / v_before, _planned_stop(result, k, after.state,
                                                                           parking_states)))  # fmt: skip
    return found


def _planned_stop(result: RunResult, k: int, target: str, parking_states: tuple[str, ...]) -> bool:
    """The plan stops the chair at the hand-over of tick ``k``: into a parking, or out of a leg
    whose plan says ``stop``."""
    if target in parking_states:
        return True
    if len(result.legs) <= k:
        return False
    ending = result.legs[k - 1]
    return ending is not None and ending is not result.legs[k] and ending.stop


def corridor_quality(result: RunResult, world: WorldFile, states: tuple[str, ...]) -> dict:
    """Lateral deviation from the nearest corridor centreline and w sign changes while following it."""
    mask = np.zeros(len(result.time), bool)
    for interval in result.intervals:
        if interval.state in states:
            mask |= (result.time >= interval.start - 1e-9) & (result.time < interval.end - 1e-9)
    if not mask.any() or not world.corridors:
        return {}
    points = result.pose[mask, :2]
    offsets = []
    for corridor in world.corridors:
        (ax, ay), (bx, by) = corridor.centerline
        length = math.hypot(bx - ax, by - ay)
        ux, uy = (bx - ax) / length, (by - ay) / length
        offsets.append((points[:, 0] - ax) * -uy + (points[:, 1] - ay) * ux)
    lateral = min(offsets, key=lambda o: float(np.mean(np.abs(o))))
    w = result.command[mask, 1]
    nonzero = w[w != 0]
    changes = int(np.sum(np.sign(nonzero[1:]) != np.sign(nonzero[:-1]))) if len(nonzero) > 1 else 0
    steps = np.hypot(*np.diff(points, axis=0).T) if len(points) > 1 else np.zeros(0)
    travelled = np.concatenate(([0.0], np.cumsum(steps)))
    settled = travelled >= SETTLING
    distance = float(travelled[-1])
    at = swing_places(w[settled], travelled[settled])
    return {"lateral_std": float(np.std(lateral)), "lateral_max": float(np.max(np.abs(lateral))),
            "w_sign_changes": changes, "distance": distance,
            "lateral_std_settled": float(np.std(lateral[settled])) if settled.any() else None,
            "w_swings_settled": len(at), "w_swings_in_2m": most_within(at, SWING_STRETCH)}  # fmt: skip


def swing_places(w: np.ndarray, where: np.ndarray, band: float = SWING) -> np.ndarray:
    """``where`` (e.g. the distance travelled) at each swing of w from one side of ``band`` to
    the other; noise inside the band is no swing."""
    outside = np.abs(w) >= band
    sides, places = np.sign(w[outside]), where[outside]
    return places[1:][sides[1:] != sides[:-1]]


def most_within(places: np.ndarray, stretch: float) -> int:
    """The most of the sorted ``places`` that lie within any one ``stretch`` of them."""
    if len(places) == 0:
        return 0
    return int((np.searchsorted(places, places + stretch, side="right") - np.arange(len(places))).max())


def w_swings(w: np.ndarray, band: float = SWING) -> int:
    """How often w swings from one side of ``band`` to the other."""
    return len(swing_places(w, np.arange(len(w), dtype=float), band))


def parking_error(result: RunResult, world: WorldFile, states: tuple[str, ...]) -> float | None:
    """Final heading error [deg] against the nearest straight face, if the run parked."""
    if not any(i.state in states for i in result.intervals) or len(result.time) == 0:
        return None
    x, y, theta = result.pose[-1]
    best = None
    for name in sorted({o.name for o in (*world.walls, *world.boxes, *world.tables) if o.name}):
        for (ax, ay), (bx, by) in object_faces(world, name):
            distance = segment_distance((x, y), (ax, ay), (bx, by))
            error = (
                abs(math.degrees(float(wrap_angle(2 * (theta - math.atan2(by - ay, bx - ax)))))) / 2
            )
            if best is None or distance < best[0]:
                best = (distance, error)
    return None if best is None else best[1]

"""A run as a Rerun recording: the map, the chair, its sensors and perception, velocities, the chart.

Everything goes on the ``sim`` timeline (simulated seconds), one row per tick, sent in column batches
(``send_columns`` of about 100 ticks is 12-20x faster than per-frame ``log``). The default blueprint
opens a 3D view of the world, v and w plots, the chart's state timeline and the event log. The
file is written as the run goes: whatever happened before a crash or Ctrl-C is in it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ateks.chart.loader import Chart
from ateks.mission import door_control_points, leg_goal
from ateks.perception import Percept, PerceptionParams
from ateks.perception.forces import attraction, field_resultant, goal_in_robot_frame, resultant
from ateks.perception.grid import cell_centres
from ateks.plan import BuildingPlan
from ateks.profiles import DEFAULT_PROFILE
from ateks.record.graph_log import log_graph, log_route
from ateks.record.people_log import log_people_paths, log_people_static, send_people
from ateks.record.tick import TickRecord
from ateks.sim.obstacles import KINECT_VISIBLE, RECT, compile_obstacles
from ateks.sim.simulation import SimSpec
from ateks.sim.walkers import Walker
from ateks.sim.world import WorldFile

if TYPE_CHECKING:
    from ateks.building.goals import GoalPlanner

BATCH = 100
TIMELINE = "sim"
#: The chair-frame force arrows: attraction to the leg's goal, repulsion, their resultant.
FORCE_COLOURS = np.array([[40, 170, 60], [230, 40, 40], [40, 90, 230]], np.uint8)
FORCE_LABELS = np.array(["attraction", "repulsion", "resultant"])
#: The growing path: redrawn every PATH_EVERY ticks, through every PATH_STEP-th pose.
PATH_EVERY, PATH_STEP = 10, 5
#: Entities written once per tick (the read-back test checks them).
PER_TICK = (
    "world/chair",
    "world/goal",
    "world/control_points",
    "chart/driver",
    "chart/leg",
    "world/chair/kinect/points",
    "world/chair/sonar",
    "world/chair/grid",
    "world/chair/sectors",
    "world/chair/forces",
    "plots/v/command",
    "plots/v/measured",
    "plots/w/command",
    "plots/w/measured",
)


@dataclass(frozen=True, slots=True)
class _Row:
    """What a batch needs of one tick. The full cloud is left behind at once: a batch of ticks
    holding their clouds would keep about 250 MB alive."""

    time: float
    x: float
    y: float
    theta: float
    v_cmd: float
    w_cmd: float
    measured_v: float
    measured_w: float
    active_states: tuple[str, ...]
    cloud: np.ndarray
    sonar: np.ndarray
    percept: Percept
    driver: str | None
    leg: str
    commands: tuple[tuple[str, float, float], ...]
    goal: tuple[float, float] | None
    control_points: list[tuple[float, float]]
    forces: np.ndarray  # attraction, repulsion, resultant: (3, 2), chair frame


def blueprint(regions: list[str]) -> rrb.Blueprint:
    """World view on the left; velocities (the winner's and each behavior's wish), sonar ranges,
    the chart's states with the current leg and the driving state, and the events on the right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="World", origin="/world"),
            rrb.Vertical(
                rrb.TimeSeriesView(name="Linear velocity v [m/s]", origin="/plots/v"),
                rrb.TimeSeriesView(name="Angular velocity w [rad/s]", origin="/plots/w"),
                rrb.TimeSeriesView(name="Sonar ranges [m]", origin="/plots/sonar"),
                rrb.StateTimelineView(
                    name="Chart", origin="/chart",
                    contents=[*(f"/chart/{r}" for r in regions), "/chart/leg", "/chart/driver"],
                ),  # fmt: skip
                rrb.TextLogView(name="Events", origin="/events"),
                row_shares=[2, 2, 1, 1, 1],
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


class RerunRecorder:
    """Receives ticks from the runner and writes them to an ``.rrd`` file."""

    def __init__(self, path: str | Path, world: WorldFile, chart: Chart, spec: SimSpec,
                 perception: PerceptionParams, *, cloud_stride: int = 100,
                 profile: str = DEFAULT_PROFILE, plan: BuildingPlan | None = None,
                 planner: GoalPlanner | None = None, people: Sequence[Walker] = ()):  # fmt: skip
        self.path = Path(path)
        self.profile = profile
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.chart = chart
        self.spec = spec
        self.perception = perception
        self.cloud_stride = max(1, cloud_stride)
        self.regions = list(chart.spec.states) if chart.spec.parallel else ["mission"]
        self.stream = rr.RecordingStream("ateks", recording_id=None)
        self.stream.save(self.path, default_blueprint=blueprint(self.regions))
        self._pending: list[_Row] = []
        self._path_xy: list[tuple[float, float]] = []
        self.plan = plan if plan is not None else BuildingPlan.from_world(world)
        self.planner = planner
        self._plans_logged = 0
        self.people = tuple(people)
        self._walked: list[np.ndarray] = []
        self._log_static(world)
        log_people_static(self.stream, self.people)
        if planner is not None:
            log_graph(self.stream, planner.graph)

    def _log_static(self, world: WorldFile) -> None:
        log = self.stream.log
        obstacles = compile_obstacles(world)
        rects = np.flatnonzero(obstacles.kind == RECT)
        circles = np.flatnonzero(obstacles.kind != RECT)
        colours = np.where(
            (obstacles.flags & KINECT_VISIBLE)[:, None] > 0, [[90, 90, 110]], [[120, 180, 255]]
        )
        z0, z1 = obstacles.z[:, 0], obstacles.z[:, 1]
        log("world/map/boxes", rr.Boxes3D(
            centers=np.column_stack((obstacles.center[rects], (z0[rects] + z1[rects]) / 2)),
            half_sizes=np.column_stack((obstacles.half[rects], (z1[rects] - z0[rects]) / 2)),
            rotation_axis_angles=[rr.RotationAxisAngle([0, 0, 1], radians=math.atan2(s, c))
                                  for c, s in zip(obstacles.cos[rects], obstacles.sin[rects], strict=True)],
            colors=colours[rects], labels=[obstacles.labels[k] for k in rects], show_labels=True,
        ), static=True)  # fmt: skip
        if len(circles):
            log("world/map/cylinders", rr.Cylinders3D(
                lengths=z1[circles] - z0[circles], radii=obstacles.half[circles, 0],
                centers=np.column_stack((obstacles.center[circles], (z0[circles] + z1[circles]) / 2)),
                colors=colours[circles], labels=[obstacles.labels[k] for k in circles], show_labels=True,
            ), static=True)  # fmt: skip
        nodes = self.plan.nodes
        names = list(nodes)
        log("world/map/nodes", rr.Points3D([(*nodes[n], 0.0) for n in names], labels=names,
                                           radii=0.08, colors=[220, 40, 40]), static=True)  # fmt: skip
        if world.doors:
            log("world/map/doors", rr.Points3D([(*d.center, 0.0) for d in world.doors],
                                               labels=[d.name for d in world.doors], radii=0.06,
                                               colors=[40, 160, 40]), static=True)  # fmt: skip
        log("world/path", rr.LineStrips3D.from_fields(colors=[[30, 100, 230]]), static=True)
        log("world/goal", rr.Points3D.from_fields(colors=[[255, 200, 0]], radii=0.12), static=True)
        log("world/control_points", rr.Points3D.from_fields(colors=[[255, 120, 0]], radii=0.07),
            static=True)  # fmt: skip
        chair = self.spec.chair
        log("world/chair/footprint", rr.Boxes3D(half_sizes=[[chair.length / 2, chair.width / 2, 0.4]],
                                                centers=[[0, 0, 0.4]], colors=[[230, 160, 30]]),
            static=True)  # fmt: skip
        to_robot = self.spec.kinect.mount.camera_to_robot_matrix()
        log("world/chair/kinect", rr.Transform3D(translation=to_robot[:3, 3], mat3x3=to_robot[:3, :3]),
            static=True)  # fmt: skip

    def _targets(self, tick: TickRecord, percept: Percept):
        """What the chair is heading for on this leg, as it knows it (the plan and its pose
        estimate), and the paper's fields there: attraction to the goal, the perceived
        repulsion, their resultant."""
        leg, estimate = tick.leg, tick.pose_estimate
        goal, controls = None, []
        if leg is not None and (leg.control_points or leg.corridor or leg.door or leg.node):
            goal = leg_goal(self.plan, leg, estimate)
            controls = list(leg.control_points)
            if leg.door is not None and not controls:
                controls = list(door_control_points(self.plan, leg.door, (estimate.x, estimate.y)))
        pull = attraction(goal_in_robot_frame(estimate, *goal)) if goal is not None else np.zeros(2)
        push = np.asarray(percept.repulsion, dtype=float)
        profile = leg.profile if leg is not None and leg.profile is not None else self.profile
        total = field_resultant(pull, push) if profile == "paper" else resultant(pull, push, self.perception)
        return goal, controls, np.array([pull, push, total])

    def record(self, tick: TickRecord) -> None:
        pose = tick.true_pose
        percept = tick.percepts.get(self.perception)
        goal, controls, forces = self._targets(tick, percept)
        self._pending.append(_Row(
            tick.time, pose.x, pose.y, pose.theta, tick.v_cmd, tick.w_cmd, tick.measured_v,
            tick.measured_w, tick.active_states, tick.frame.cloud[:: self.cloud_stride].copy(),
            tick.frame.sonar, percept, tick.driver,
            f"{tick.leg_index + 1}/{tick.leg_count} {tick.leg.kind}" if tick.leg else "-",
            tick.commands, goal, controls, forces,
        ))  # fmt: skip
        if tick.people is not None:
            self._walked.append(tick.people.copy())
        if self.planner is not None and len(self.planner.history) > self._plans_logged:
            self.stream.set_time(TIMELINE, duration=tick.time)
            for plan in self.planner.history[self._plans_logged:]:
                log_route(self.stream, self.planner, plan)
            self._plans_logged = len(self.planner.history)
        for event in tick.events:
            self.stream.set_time(TIMELINE, duration=tick.time)
            where = event.origin if event.source in ("outcome", "timeout") else (
                f"{event.source} of {event.origin}" if event.origin else event.source)  # fmt: skip
            self.stream.log("events", rr.TextLog(f"{event.event}  (from {where})", level="INFO"))
        for change in tick.data_changes:
            self.stream.set_time(TIMELINE, duration=tick.time)
            self.stream.log("events/data", rr.TextLog(f"data.{change.key} = {change.value!r}  "
                                                     f"(by {change.by})", level="INFO"))  # fmt: skip
        if len(self._pending) >= BATCH:
            self._flush()

    def _flush(self) -> None:
        ticks, self._pending = self._pending, []
        if not ticks:
            return
        send = self.stream.send_columns
        times = [rr.TimeColumn(TIMELINE, duration=[t.time for t in ticks])]
        poses = np.array([(t.x, t.y, t.theta) for t in ticks])
        send("world/chair", times, rr.Transform3D.columns(
            translation=np.column_stack((poses[:, :2], np.zeros(len(ticks)))),
            rotation_axis_angle=[rr.RotationAxisAngle([0, 0, 1], radians=th) for th in poses[:, 2]],
        ))  # fmt: skip
        for name, values in (("plots/v/command", [t.v_cmd for t in ticks]),
                             ("plots/v/measured", [t.measured_v for t in ticks]),
                             ("plots/w/command", [t.w_cmd for t in ticks]),
                             ("plots/w/measured", [t.measured_w for t in ticks])):  # fmt: skip
            send(name, times, rr.Scalars.columns(scalars=values))
        clouds = [t.cloud for t in ticks]
        send("world/chair/kinect/points", times, rr.Points3D.columns(
            positions=np.concatenate(clouds).reshape(-1, 3)).partition([len(c) for c in clouds]))  # fmt: skip
        self._send_sensors(ticks, times)
        for region in self.regions:
            send(f"chart/{region}", times, rr.StateChange.columns(
                state=[self._state_of(region, t.active_states) for t in ticks]))  # fmt: skip
        send("chart/driver", times, rr.StateChange.columns(state=[t.driver or "-" for t in ticks]))
        send("chart/leg", times, rr.StateChange.columns(state=[t.leg for t in ticks]))
        self._send_wishes(ticks)
        self._send_path(ticks)
        if self.people:
            send_people(self.stream, TIMELINE, [t.time for t in ticks], np.array(self._walked),
                        self.people)  # fmt: skip

    def _send_wishes(self, ticks: list[_Row]) -> None:
        """Each behavior's commanded v and w as its own series (``plots/v/wish/<state>``), on the
        ticks it had an opinion; ``plots/v/command`` is the one that drove."""
        wishes: dict[str, list[tuple[float, float, float]]] = {}
        for tick in ticks:
            for state, v, w in tick.commands:
                wishes.setdefault(state, []).append((tick.time, v, w))
        for state, rows in wishes.items():
            at = [rr.TimeColumn(TIMELINE, duration=[row[0] for row in rows])]
            self.stream.send_columns(f"plots/v/wish/{state}", at,
                                     rr.Scalars.columns(scalars=[row[1] for row in rows]))  # fmt: skip
            self.stream.send_columns(f"plots/w/wish/{state}", at,
                                     rr.Scalars.columns(scalars=[row[2] for row in rows]))  # fmt: skip

    def _send_path(self, ticks: list[_Row]) -> None:
        """The path flown so far, growing with time: every ``PATH_EVERY`` ticks, the path up to
        then (a point each ``PATH_STEP`` ticks), so a replay shows where the chair has been."""
        strips, stamps = [], []
        for tick in ticks:
            self._path_xy.append((tick.x, tick.y))
            if (len(self._path_xy) - 1) % PATH_EVERY == 0:
                points = np.array(self._path_xy[::PATH_STEP] + [self._path_xy[-1]])
                strips.append(np.column_stack((points, np.full(len(points), 0.02))))
                stamps.append(tick.time)
        if strips:
            self.stream.send_columns("world/path", [rr.TimeColumn(TIMELINE, duration=stamps)],
                                     rr.LineStrips3D.columns(strips=strips).partition([1] * len(strips)))  # fmt: skip

    def _send_sensors(self, ticks: list[_Row], times) -> None:
        """Sonar cones, grid cells, sector fan and force arrows, in the chair's frame."""
        send = self.stream.send_columns
        mounts = self.spec.sonar.mount_array()
        half_cone = math.radians(self.spec.sonar.cone_deg) / 2
        cones, cone_counts = [], []
        centres = cell_centres(self.perception).reshape(-1, 2)
        cell = np.array([self.perception.cell_uy / 2, self.perception.cell_ux / 2, 0.01])
        grid_colours, fans, fan_counts = [], [], []
        for tick in ticks:
            echoes = 0
            for (mx, my, yaw), reading in zip(mounts, tick.sonar, strict=True):
                if not math.isfinite(reading):
                    continue
                arc = yaw + np.linspace(-half_cone, half_cone, 5)
                outline = [(mx, my)] + [
                    (mx + reading * math.cos(a), my + reading * math.sin(a)) for a in arc
                ]
                cones.append(
                    np.column_stack(
                        (np.array(outline + [(mx, my)]), np.full(len(outline) + 1, 0.4))
                    )
                )
                echoes += 1
            cone_counts.append(echoes)
            percept = tick.percept
            occupied = percept.occupied.reshape(-1)
            grid_colours.append(
                np.where(occupied[:, None], [[220, 50, 50, 160]], [[120, 120, 120, 40]])
            )
            table = percept.sectors
            used = np.flatnonzero(table.count)
            for k in used:
                r = table.mean_range[k]
                fans.append(np.array([[0, 0, 0.02], [r * math.cos(table.bisector[k]),
                                                     r * math.sin(table.bisector[k]), 0.02]]))  # fmt: skip
            fan_counts.append(len(used))
        send(
            "world/chair/sonar", times, rr.LineStrips3D.columns(strips=cones).partition(cone_counts)
        )
        ranges = np.array([tick.sonar for tick in ticks], dtype=float)
        ranges[~np.isfinite(ranges)] = np.nan  # no echo: a gap in the plot
        for index, mount in enumerate(self.spec.sonar.mounts):
            send(f"plots/sonar/{mount.name}", times, rr.Scalars.columns(scalars=ranges[:, index]))
        n = len(ticks)
        send("world/chair/grid", times, rr.Boxes3D.columns(
            centers=np.tile(np.column_stack((centres, np.zeros(len(centres)))), (n, 1)),
            half_sizes=np.tile(cell, (n * len(centres), 1)),
            colors=np.concatenate(grid_colours)).partition([len(centres)] * n))  # fmt: skip
        send(
            "world/chair/sectors", times, rr.LineStrips3D.columns(strips=fans).partition(fan_counts)
        )
        forces = np.concatenate([tick.forces for tick in ticks])
        send("world/chair/forces", times, rr.Arrows3D.columns(
            origins=np.tile([0.0, 0.0, 0.05], (3 * n, 1)),
            vectors=np.column_stack((forces, np.zeros(len(forces)))),
            colors=np.tile(FORCE_COLOURS, (n, 1)), labels=np.tile(FORCE_LABELS, n),
        ).partition([3] * n))  # fmt: skip
        goals = [np.array([[*tick.goal, 0.05]]) if tick.goal else np.zeros((0, 3)) for tick in ticks]
        send("world/goal", times, rr.Points3D.columns(positions=np.concatenate(goals)).partition(
            [len(g) for g in goals]))  # fmt: skip
        controls = [np.array([[x, y, 0.05] for x, y in tick.control_points]).reshape(-1, 3) for tick in ticks]
        send("world/control_points", times, rr.Points3D.columns(
            positions=np.concatenate(controls)).partition([len(c) for c in controls]))  # fmt: skip

    def _state_of(self, region: str, active: tuple[str, ...]) -> str:
        """The region's active states, outermost first, as ``move_in_room/parking``."""
        nodes = self.chart.nodes
        inside = []
        for state in active:
            parent, chain = nodes[state].parent, []
            while parent is not None:
                chain.append(parent)
                parent = nodes[parent].parent
            if (self.chart.spec.parallel and chain and chain[-1] == region and state != region) or (
                not self.chart.spec.parallel
            ):
                inside.append(state)
        return "/".join(inside) or "-"

    def close(self, result) -> None:
        """Flush the last batch, draw the whole path at the last tick and finish the file."""
        self._flush()
        self.stream.set_time(TIMELINE, duration=float(result.time[-1]) if len(result.time) else 0.0)
        if self._path_xy:
            path = np.column_stack((np.array(self._path_xy), np.full(len(self._path_xy), 0.02)))
            self.stream.log("world/path", rr.LineStrips3D([path]))
        if self._walked:
            log_people_paths(self.stream, np.array(self._walked))
        self.stream.log("events", rr.TextLog(f"run ended: {result.reason}",
                                             level="INFO" if result.success else "ERROR"))  # fmt: skip
        self.stream.disconnect()

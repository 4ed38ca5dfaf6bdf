"""The building graph: rooms and corridors (regions of the floor), the doors between them, nodes.

Regions are the free space the chair fits in (clearance of at least ``pass_clearance``), split by
a watershed on the clearance from the places wider than any door (clearance above half of
``door_max_width``), so the flood fronts meet where the floor narrows. Two regions whose meeting
place is hardly narrower than the smaller of them (by less than ``bulge``) are one region, as are
a sliver and its neighbour, and two regions joined by a narrow place deeper than ``door_depth``
(an aisle, not a doorway); every other meeting place is a door: its centre is the widest point of
the meeting line, its width twice the clearance there, its normal across the line to the nearest
jamb. Declared doors are drawn shut first and win: they divide their two regions and are never
detected again.

A region is a corridor when the world declares one through it, or when it is long, narrow and
straight (what Follow Corridor can follow: one straight centreline).
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage
from skimage.segmentation import watershed

from ateks.building.annotations import Annotations
from ateks.building.raster import FloorRaster, floor_raster
from ateks.files.yamlsource import Loc
from ateks.geometry import segment_distance, segment_points
from ateks.navigation.lattice import FootprintLattice
from ateks.navigation.manoeuvring import ManoeuvreSettings
from ateks.navigation.routing import ClearanceGrid
from ateks.plan import BuildingPlan, PlanCorridor, PlanDoor, PlanWall
from ateks.sim.world import WorldFile

Point = tuple[float, float]
#: The most cells a region's footprint lattice may have (50 x 50 m at 5 cm); a larger region's narrow
#: legs are not checked for the footprint before the run.
FOOTPRINT_MAX_CELLS = 1_000_000


class GraphParams(BaseModel):
    """How the floor is divided into regions and doors."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    cell: float = Field(0.05, gt=0.01, le=0.5, description="raster cell [m]")
    pass_clearance: float = Field(0.34, gt=0, description="least clearance of the chair's centre "
                                  "[m]: half its width and a margin; narrower floor is no region")
    door_max_width: float = Field(1.4, gt=0, description="widest opening that is a door [m]")
    bulge: float = Field(0.2, gt=0, description="a narrowing by less than this is no door [m]")
    door_depth: float = Field(1.0, gt=0, description="a narrow passage deeper than this (an "
                              "aisle between shelves) is no door [m]")
    min_area: float = Field(1.0, gt=0, description="smaller regions join a neighbour [m^2]")
    corridor_length: float = Field(4.0, gt=0, description="least length of a corridor [m]")
    corridor_ratio: float = Field(3.0, gt=1, description="least length over width of a corridor")
    corridor_width: float = Field(3.0, gt=0, description="widest corridor [m]")


@dataclass(frozen=True)
class Region:
    """A room or corridor: ``centre`` is its most open point (where a room goal goes)."""

    name: str
    kind: Literal["room", "corridor"]
    label: int
    centre: Point
    area: float


@dataclass(frozen=True)
class GraphDoor:
    """A door between two regions; ``declared`` when the world names it, ``closed`` when the
    annotations (or a replan) shut it."""

    name: str
    center: Point
    width: float
    normal: Point
    regions: tuple[str, str] | None
    declared: bool
    closed: bool = False

    def as_plan_door(self) -> PlanDoor:
        return PlanDoor(self.name, self.center, self.width, self.normal, drawn=self.declared)


@dataclass
class BuildingGraph:
    """Regions, doors, corridors and nodes of one world, on its floor raster."""

    plan: BuildingPlan
    raster: FloorRaster
    labels: np.ndarray
    regions: dict[str, Region]
    doors: dict[str, GraphDoor]
    corridors: dict[str, PlanCorridor]
    nodes: dict[str, Point]
    #: Annotated room names by their point: a room goal goes there. Open-plan floors are one
    #: region, so several names (kitchen, living room) may share a region.
    places: dict[str, Point] = field(default_factory=dict)
    params: GraphParams = field(default_factory=GraphParams)
    _floors: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=dict, repr=False)
    _footprints: dict[tuple[ManoeuvreSettings, str], tuple[FootprintLattice, np.ndarray] | None] = field(
        default_factory=dict, repr=False)

    def footprint(self, settings: ManoeuvreSettings, region: str) -> tuple[FootprintLattice, np.ndarray] | None:
        """The footprint lattice of ``region`` (its cells and a metre round them; the plan's walls,
        declared doors shut) for a chair and its margins, and which of its cells are the region's;
        shared by every planner on this graph. None for a region of more than
        ``FOOTPRINT_MAX_CELLS`` (its search would take gigabytes)."""
        key = (settings, region)
        if key not in self._footprints:
            rows, cols = np.nonzero(self.labels == self.regions[region].label)
            pad = math.ceil(1.0 / self.raster.cell)
            low = (max(rows.min() - pad, 0), max(cols.min() - pad, 0))
            high = (min(rows.max() + pad + 1, self.raster.shape[0]), min(cols.max() + pad + 1, self.raster.shape[1]))
            lattice = None
            if (high[0] - low[0]) * (high[1] - low[1]) <= FOOTPRINT_MAX_CELLS:
                shut = [segment_points(a, b, 0.05) for a, b in _shut_lines(self.plan, 0.1)]
                points = np.concatenate([self.plan.wall_points(), *shut])
                origin = self.raster.centre(*low)
                grid = ClearanceGrid((origin[0] - self.raster.cell / 2, origin[1] - self.raster.cell / 2),
                                     self.raster.cell, self.raster.clearance[low[0]:high[0], low[1]:high[1]])  # fmt: skip
                inside = self.labels[low[0]:high[0], low[1]:high[1]] == self.regions[region].label
                lattice = (FootprintLattice(points, grid, settings.lattice()), inside)
            self._footprints[key] = lattice
        return self._footprints[key]

    def floor_components(self, clearance: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Components of the floor with at least ``clearance`` (labels), each cell's distance to
        the nearest such floor and that cell's index; computed once per clearance, so every
        planner on this graph shares them."""
        if clearance not in self._floors:
            floor = self.raster.clearance >= clearance
            labels, _ = ndimage.label(floor)
            distance, nearest = ndimage.distance_transform_edt(~floor, sampling=self.raster.cell,
                                                               return_indices=True)  # fmt: skip
            self._floors[clearance] = (labels, distance, nearest)
        return self._floors[clearance]

    def region_at(self, point: Point, reach: float = 0.6) -> str | None:
        """The region holding ``point``, or the nearest within ``reach`` metres (a point by a wall
        lies outside every region: the chair's centre cannot be there)."""
        index = self.raster.index(point)
        if index is None:
            return None
        label = int(self.labels[index])
        if label == 0:
            distance, nearest = self._to_labelled
            if distance[index] > reach:
                return None
            label = int(self.labels[tuple(nearest[:, index[0], index[1]])])
        return self._by_label.get(label)

    @cached_property
    def _by_label(self) -> dict[int, str]:
        return {region.label: region.name for region in self.regions.values()}

    @cached_property
    def _to_labelled(self) -> tuple[np.ndarray, np.ndarray]:
        """Distance from each cell to the nearest region cell, and that cell's index."""
        return ndimage.distance_transform_edt(self.labels == 0, sampling=self.raster.cell,
                                              return_indices=True)  # fmt: skip

    def summary(self) -> dict:
        """The graph as plain data (``ateks graph --json``)."""
        return {
            "regions": [{"name": r.name, "kind": r.kind, "centre": list(r.centre),
                         "area_m2": round(r.area, 2)} for r in self.regions.values()],
            "doors": [{"name": d.name, "center": list(d.center), "width": d.width,
                       "normal": list(d.normal), "regions": list(d.regions or ()),
                       "declared": d.declared, "closed": d.closed} for d in self.doors.values()],
            "corridors": [{"name": c.name, "centerline": [list(p) for p in c.centerline],
                           "width": c.width} for c in self.corridors.values()],
            "places": {name: list(point) for name, point in self.places.items()},
        }  # fmt: skip

    @cached_property
    def walls(self) -> tuple[PlanWall, ...]:
        """The plan's walls, each unnamed one named ``wall-<index>`` (a goal may park beside it)."""
        return tuple(wall if wall.name else replace(wall, name=f"wall-{index}")
                     for index, wall in enumerate(self.plan.walls))  # fmt: skip

    def nearest_wall(self, point: Point) -> str | None:
        """The name of the wall whose face is nearest ``point`` (see ``walls``)."""
        best, name = math.inf, None
        for wall in self.walls:
            for a, b in wall.faces():
                distance = segment_distance(point, a, b)
                if distance < best:
                    best, name = distance, wall.name
        return name

    def building_plan(self, extra_nodes: dict[str, Point] | None = None) -> BuildingPlan:
        """The plan behaviors see: the walls (named, see ``walls``), every door (declared and
        detected), every corridor, the nodes and ``extra_nodes``."""
        return BuildingPlan(self.plan.name, self.walls,
                            {name: door.as_plan_door() for name, door in self.doors.items()},
                            dict(self.corridors), {**self.nodes, **(extra_nodes or {})}, self.plan.jambs)  # fmt: skip


def _shut_lines(plan: BuildingPlan, reach: float) -> list[tuple[Point, Point]]:
    """Each declared door's opening as a segment across it, ``reach`` past each jamb."""
    lines = []
    for door in plan.doors.values():
        tx, ty = -door.normal[1], door.normal[0]
        half = door.width / 2 + reach
        cx, cy = door.center
        lines.append(((cx - tx * half, cy - ty * half), (cx + tx * half, cy + ty * half)))
    return lines


def _meeting_places(labels: np.ndarray, clearance: np.ndarray) -> dict[tuple[int, int], tuple[float, int, int]]:
    """For each pair of touching labels (a < b): the widest clearance on their meeting line (the
    smaller of two touching cells' clearances) and the (row, column) of that place."""
    found: dict[tuple[int, int], tuple[float, int, int]] = {}
    rows, cols = np.indices(labels.shape)
    for axis in (0, 1):
        here = [slice(None), slice(None)]
        there = [slice(None), slice(None)]
        here[axis], there[axis] = slice(None, -1), slice(1, None)
        a, b = labels[tuple(here)], labels[tuple(there)]
        touch = (a > 0) & (b > 0) & (a != b)
        if not touch.any():
            continue
        lo, hi = np.minimum(a, b)[touch], np.maximum(a, b)[touch]
        width = np.minimum(clearance[tuple(here)], clearance[tuple(there)])[touch]
        r, c = rows[tuple(here)][touch], cols[tuple(here)][touch]
        order = np.lexsort((-width, hi, lo))
        first = np.ones(len(order), bool)
        first[1:] = (np.diff(lo[order]) != 0) | (np.diff(hi[order]) != 0)
        for k in order[first]:
            key = (int(lo[k]), int(hi[k]))
            if key not in found or width[k] > found[key][0]:
                found[key] = (float(width[k]), int(r[k]), int(c[k]))
    return found


def _segment(raster: FloorRaster, params: GraphParams) -> np.ndarray:
    """Region labels (0: no region): watershed from the wide places, bulges merged, the outside
    of the building and slivers dropped."""
    clearance = raster.clearance
    mask = clearance >= params.pass_clearance
    cores, _ = ndimage.label(mask & (clearance > params.door_max_width / 2))
    labels = watershed(-clearance, cores, mask=mask, connectivity=1)
    rest, _ = ndimage.label(mask & (labels == 0))
    labels = np.where(rest > 0, rest + labels.max(), labels)
    count = int(labels.max())
    if count == 0:
        return labels
    index = np.arange(1, count + 1)
    peak = dict(zip(index.tolist(), ndimage.maximum(clearance, labels, index), strict=True))
    area = dict(zip(index.tolist(), np.bincount(labels.ravel(), minlength=count + 1)[1:] * raster.cell ** 2,
                    strict=True))  # fmt: skip
    parent = {label: label for label in index.tolist()}

    def root(label: int) -> int:
        while parent[label] != label:
            parent[label] = parent[parent[label]]
            label = parent[label]
        return label

    def join(a: int, b: int) -> None:
        keep, gone = (a, b) if a < b else (b, a)
        parent[gone] = keep
        peak[keep] = max(peak[keep], peak[gone])
        area[keep] += area[gone]

    places = _meeting_places(labels, clearance)
    for (a, b), (width, _, _) in sorted(places.items(), key=lambda item: -item[1][0]):
        ra, rb = root(a), root(b)
        if ra != rb and min(peak[ra], peak[rb]) - width < params.bulge:
            join(ra, rb)
    for (a, b), (width, row, col) in sorted(places.items(), key=lambda item: -item[1][0]):
        ra, rb = root(a), root(b)
        if ra != rb and (min(area[ra], area[rb]) < params.min_area
                         or _passage_depth(raster, row, col, width) > params.door_depth):  # fmt: skip
            join(ra, rb)
    lookup = np.zeros(count + 1, labels.dtype)
    for label in index.tolist():
        lookup[label] = root(label)
    labels = lookup[labels]
    border = np.unique(np.concatenate((labels[0], labels[-1], labels[:, 0], labels[:, -1])))
    small = [label for label in np.unique(labels) if label and area[int(label)] < params.min_area]
    labels[np.isin(labels, [*border[border > 0], *small])] = 0
    kept = np.unique(labels[labels > 0])
    lookup = np.zeros(int(labels.max()) + 1, labels.dtype)
    lookup[kept] = np.arange(1, len(kept) + 1)
    return lookup[labels]


def _jamb_normal(raster: FloorRaster, row: int, col: int) -> Point:
    """The unit normal of a door at cell (row, col): across the line to its nearest jamb."""
    jr, jc = raster.nearest[:, row, col]
    dx, dy = float(jc - col), float(jr - row)
    length = math.hypot(dx, dy) or 1.0
    return (-dy / length, dx / length)


def _passage_depth(raster: FloorRaster, row: int, col: int, half_width: float) -> float:
    """How far the floor stays narrow (clearance under ``half_width`` + 0.15 m) along the normal
    through a narrow place at cell (row, col): a wall's thickness at a door, a shelf's length
    along an aisle."""
    nx, ny = _jamb_normal(raster, row, col)
    centre = raster.centre(row, col)
    depth = 0.0
    for sign in (1.0, -1.0):
        for step in np.arange(raster.cell, 3.0, raster.cell):
            point = (centre[0] + sign * step * nx, centre[1] + sign * step * ny)
            if raster.clearance_at(point) >= half_width + 0.15:
                break
            depth += raster.cell
    return depth


def _side_label(labels: np.ndarray, raster: FloorRaster, center: Point, normal: Point, sign: float) -> int:
    for step in np.arange(0.2, 2.0, raster.cell):
        index = raster.index((center[0] + sign * step * normal[0], center[1] + sign * step * normal[1]))
        if index is not None and labels[index] > 0:
            return int(labels[index])
    return 0


def _corridor_axis(raster: FloorRaster, cells: np.ndarray, params: GraphParams) -> tuple[tuple[Point, Point], float] | None:
    """A straight centreline and width for a region's cells when the region is a corridor."""
    points = np.column_stack((raster.origin[0] + (cells[:, 1] + 0.5) * raster.cell,
                              raster.origin[1] + (cells[:, 0] + 0.5) * raster.cell))  # fmt: skip
    mean = points.mean(axis=0)
    _, _, axes = np.linalg.svd(points - mean, full_matrices=False)
    along = (points - mean) @ axes[0]
    across = (points - mean) @ axes[1]
    length = float(along.max() - along.min())
    width = float(len(points) * raster.cell ** 2 / max(length, 1e-9)) + 2 * params.pass_clearance
    straight = np.mean(np.abs(across) <= (width / 2)) >= 0.95
    if length < params.corridor_length or length / width < params.corridor_ratio or \
            width > params.corridor_width or not straight:  # fmt: skip
        return None
    offset = float(np.median(across))
    centre = mean + offset * axes[1]
    ends = [centre + t * axes[0] for t in (along.min() + 0.6, along.max() - 0.6)]
    (ax, ay), (bx, by) = sorted((round(float(p[0]), 3), round(float(p[1]), 3)) for p in ends)
    return ((ax, ay), (bx, by)), round(width, 3)


def _region_table(labels: np.ndarray, raster: FloorRaster) -> dict[int, dict]:
    """Each label's cells, area and most open point (of the near-ties, a rectangle's whole
    ridge, the one nearest the middle)."""
    regions: dict[int, dict] = {}
    for label, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        cells = np.argwhere(labels[box] == label) + [box[0].start, box[1].start]
        values = raster.clearance[cells[:, 0], cells[:, 1]]
        open_cells = cells[values >= values.max() - raster.cell]
        row, col = open_cells[np.argmin(((open_cells - cells.mean(axis=0)) ** 2).sum(axis=1))]
        cx, cy = raster.centre(int(row), int(col))
        regions[label] = {"centre": (round(cx, 3), round(cy, 3)),
                          "area": float(len(cells) * raster.cell ** 2), "cells": cells}  # fmt: skip
    return regions


def _region_names(plan: BuildingPlan, labels: np.ndarray, raster: FloorRaster, regions: dict[int, dict],
                  params: GraphParams) -> tuple[dict[int, str], dict[int, str], dict[str, PlanCorridor]]:  # fmt: skip
    """Names for the regions by position (``room-N``), the corridors among them (declared ones by
    their name, detected ones ``corridor-N``) and every corridor's plan."""
    corridors = dict(plan.corridors)
    corridor_of: dict[int, str] = {}
    for corridor in plan.corridors.values():
        (ax, ay), (bx, by) = corridor.centerline
        index = raster.index(((ax + bx) / 2, (ay + by) / 2))
        if index is not None and labels[index] > 0:
            corridor_of[int(labels[index])] = corridor.name
    names: dict[int, str] = {}
    rooms = detected = 0
    for label in sorted(regions, key=lambda lab: (round(regions[lab]["centre"][1], 1),
                                                  round(regions[lab]["centre"][0], 1))):  # fmt: skip
        if label in corridor_of:
            names[label] = corridor_of[label]
        elif (axis := _corridor_axis(raster, regions[label]["cells"], params)) is not None:
            detected += 1
            name = _unused(f"corridor-{detected}", corridors)
            corridors[name] = PlanCorridor(name, axis[0], axis[1])
            corridor_of[label] = names[label] = name
        else:
            rooms += 1
            names[label] = f"room-{rooms}"
    return names, corridor_of, corridors


def _unused(name: str, taken) -> str:
    while name in taken:
        name += "'"
    return name


def _named_places(annotations: Annotations | None, labels: np.ndarray, raster: FloorRaster,
                  names: dict[int, str], corridor_of: dict[int, str],
                  problems: list[tuple[Loc, str]]) -> dict[str, Point]:  # fmt: skip
    """The annotated rooms as places; a region holding one of them takes its name."""
    places: dict[str, Point] = {}
    named: dict[int, list[str]] = {}
    for name, point in (annotations.rooms.items() if annotations else ()):
        index = raster.index(point)
        label = int(labels[index]) if index is not None else 0
        if label == 0:
            problems.append((("rooms", name), f"({point[0]}, {point[1]}) lies in no room "
                                              "(in a wall, outside, or where the chair does not fit)"))
        elif label in corridor_of:
            problems.append((("rooms", name), f"({point[0]}, {point[1]}) lies in corridor "
                                              f"{corridor_of[label]!r}, not a room"))
        else:
            places[name] = point
            named.setdefault(label, []).append(name)
    for label, given in named.items():
        if len(given) == 1:
            names[label] = given[0]
    return places


def _doors(plan: BuildingPlan, labels: np.ndarray, raster: FloorRaster,
           region_of: dict[int, Region]) -> dict[str, GraphDoor]:  # fmt: skip
    """The declared doors with the regions either side, then the detected ones (``door-N``, in
    order of position) at the regions' other meeting places."""
    doors: dict[str, GraphDoor] = {}
    for door in plan.doors.values():
        a = _side_label(labels, raster, door.center, door.normal, 1.0)
        b = _side_label(labels, raster, door.center, door.normal, -1.0)
        between = (region_of[b].name, region_of[a].name) if a and b and a != b else None
        doors[door.name] = GraphDoor(door.name, door.center, door.width, door.normal, between, True)
    detected = []
    for (a, b), (width, row, col) in _meeting_places(labels, raster.clearance).items():
        if a not in region_of or b not in region_of:
            continue
        center = raster.centre(row, col)
        normal = _jamb_normal(raster, row, col)
        if _side_label(labels, raster, center, normal, 1.0) == a:
            normal = (-normal[0], -normal[1])
        detected.append(((round(center[1], 2), round(center[0], 2)), center, 2 * width, normal, a, b))
    for number, (_, center, width, normal, a, b) in enumerate(sorted(detected), start=1):
        name = _unused(f"door-{number}", doors)
        doors[name] = GraphDoor(name, (round(center[0], 3), round(center[1], 3)), round(width, 3),
                                (round(normal[0], 4), round(normal[1], 4)),
                                (region_of[a].name, region_of[b].name), False)  # fmt: skip
    return doors


def _annotated_doors(doors: dict[str, GraphDoor], annotations: Annotations,
                     problems: list[tuple[Loc, str]]) -> dict[str, GraphDoor]:  # fmt: skip
    """The doors renamed by the annotations' points and shut where they say so."""
    renamed: dict[str, str] = {}
    for name, point in annotations.doors.items():
        near = min(doors.values(), key=lambda d: math.dist(d.center, point), default=None)
        if near is None or math.dist(near.center, point) > 1.5:
            problems.append((("doors", name), f"no door within 1.5 m of ({point[0]}, {point[1]})"))
        elif near.name in renamed:
            problems.append((("doors", name), f"door {near.name!r} is already named {renamed[near.name]!r}"))
        else:
            renamed[near.name] = name
    doors = {renamed.get(name, name): replace(door, name=renamed.get(name, name))
             for name, door in doors.items()}  # fmt: skip
    for index, name in enumerate(annotations.closed):
        if name in doors:
            doors[name] = replace(doors[name], closed=True)
            continue
        hint = difflib.get_close_matches(name, sorted(doors), n=1)
        problems.append((("closed", index), f"no door {name!r} in the graph (doors: "
                         f"{', '.join(sorted(doors)) or 'none'})"
                         + (f"; did you mean {hint[0]!r}?" if hint else "")))  # fmt: skip
    return doors


def build_graph(world: WorldFile, annotations: Annotations | None = None,
                params: GraphParams | None = None) -> tuple[BuildingGraph, list[tuple[Loc, str]]]:  # fmt: skip
    """The building graph of ``world`` with ``annotations`` applied, and the annotations'
    problems as ``(location in the annotations file, message)``."""
    params = params or GraphParams()
    plan = BuildingPlan.from_world(world)
    raster = floor_raster(plan, params.cell, _shut_lines(plan, 0.1))
    labels = _segment(raster, params)
    problems: list[tuple[Loc, str]] = []
    regions = _region_table(labels, raster)
    names, corridor_of, corridors = _region_names(plan, labels, raster, regions, params)
    places = _named_places(annotations, labels, raster, names, corridor_of, problems)
    region_of = {label: Region(names[label], "corridor" if label in corridor_of else "room", label,
                               regions[label]["centre"], regions[label]["area"])
                 for label in regions}  # fmt: skip
    doors = _doors(plan, labels, raster, region_of)
    if annotations:
        doors = _annotated_doors(doors, annotations, problems)
    nodes = {**world.nodes, **(annotations.nodes if annotations else {})}
    graph = BuildingGraph(plan, raster, labels, {r.name: r for r in region_of.values()}, doors,
                          corridors, nodes, places, params)  # fmt: skip
    return graph, problems

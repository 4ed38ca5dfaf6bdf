"""The pymunk world: static obstacle shapes, the chair body driven by wheel forces, contacts.

Facts measured for pymunk 7 (DESIGN.md): a metre-scale world needs ``collision_slop`` of about 5 mm,
and the chair must be pushed by forces, never by overwriting ``body.velocity``, or it tunnels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from ateks.geometry import Pose2D
from ateks.sim.chair import ChairSpec, LowLevelController, WheelEncoders
from ateks.sim.obstacles import KINECT_VISIBLE, RECT, SONAR_VISIBLE, Obstacles

GRAVITY = 9.81
CHAIR_TYPE, OBSTACLE_TYPE, PERSON_TYPE = 1, 2, 3
#: A contact is the chair's when the chair's velocity at the contact point has more than this
#: component toward the person [m/s]; else the person walked into it (issue #31's definition).
TOWARD_PERSON = 0.05
#: A touch of a person within this long of the last time they parted is the same bump (the shapes
#: part and meet again as the chair's controller holds it against the push) [s].
SAME_BUMP = 2.0
#: ShapeFilter categories: what the chair collides with, and what each sensor can see.
COLLIDABLE, KINECT_CATEGORY, SONAR_CATEGORY, CHAIR_CATEGORY = 1, 2, 4, 8


@dataclass(frozen=True, slots=True)
class Contact:
    """The chair touched an obstacle: when, where (world contact point) and what; ``by`` says
    who moved into whom: ``chair`` (always, for walls and furniture) or ``person`` (someone walked
    into a chair that was not moving toward them)."""

    time: float
    x: float
    y: float
    obstacle: str
    by: str = "chair"


def obstacle_filter(flags: int, collidable: bool) -> pymunk.ShapeFilter:
    """ShapeFilter whose categories say who may query or hit an obstacle shape."""
    categories = COLLIDABLE if collidable else 0
    if flags & KINECT_VISIBLE:
        categories |= KINECT_CATEGORY
    if flags & SONAR_VISIBLE:
        categories |= SONAR_CATEGORY
    return pymunk.ShapeFilter(categories=categories, mask=CHAIR_CATEGORY)


class PhysicsWorld:
    """One chair among static obstacles; :meth:`step` advances ``dt`` seconds under wheel forces."""

    def __init__(self, obstacles: Obstacles, chair: ChairSpec, dt: float = 0.01):
        self.chair = chair
        self.dt = dt
        self.time = 0.0
        self.contacts: list[Contact] = []
        self.max_penetration = 0.0
        self.space = pymunk.Space()
        self.space.collision_slop = 0.005
        self.space.iterations = 20
        self._labels: dict[pymunk.Shape, str] = {}
        self.add_static(obstacles)
        self.body = pymunk.Body(chair.mass, chair.moment)
        self.shape = pymunk.Poly.create_box(self.body, (chair.length, chair.width))
        self.shape.collision_type = CHAIR_TYPE
        self.shape.friction = 0.6
        self.shape.elasticity = 0.0
        self.shape.filter = pymunk.ShapeFilter(categories=CHAIR_CATEGORY, mask=COLLIDABLE)
        self.space.add(self.body, self.shape)
        self.space.on_collision(CHAIR_TYPE, OBSTACLE_TYPE, begin=self._on_begin,
                                post_solve=self._on_contact)  # fmt: skip
        self.people: list[pymunk.Body] = []
        self._people_velocities: list[tuple[float, float]] = []  # as last handed to pymunk
        self._person_parted: dict[str, float] = {}
        self.space.on_collision(CHAIR_TYPE, PERSON_TYPE, begin=self._on_person,
                                separate=self._parted)  # fmt: skip
        self.controller = LowLevelController(chair)
        self.encoders = WheelEncoders(chair.encoder_resolution)
        self._last_counts = (0.0, 0.0)

    def add_static(self, obstacles: Obstacles) -> None:
        """Add obstacle primitives as static shapes (also while a run is under way)."""
        for k in range(len(obstacles)):
            shape = self._static_shape(self.space.static_body, obstacles, k)
            collidable = obstacles.z[k, 0] < self.chair.height
            shape.sensor = not collidable
            shape.filter = obstacle_filter(int(obstacles.flags[k]), collidable)
            shape.collision_type = OBSTACLE_TYPE
            shape.friction = 0.6
            shape.elasticity = 0.0
            self._labels[shape] = obstacles.labels[k]
            self.space.add(shape)

    @staticmethod
    def _static_shape(static: pymunk.Body, obstacles: Obstacles, k: int) -> pymunk.Shape:
        if obstacles.kind[k] == RECT:
            return pymunk.Poly(static, [tuple(p) for p in obstacles.rect_corners(k)])
        return pymunk.Circle(static, float(obstacles.half[k, 0]), tuple(obstacles.center[k]))

    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        if arbiter.is_first_contact:
            obstacle = next(s for s in arbiter.shapes if s is not self.shape)
            points = arbiter.contact_point_set.points
            where = points[0].point_a if points else self.body.position
            self.contacts.append(Contact(self.time, where.x, where.y, self._labels[obstacle]))

    def add_people(self, radii, positions, labels) -> None:
        """Kinematic circles the chair bumps into (and is pushed by): people, moved by
        :meth:`move_people`. They pass through walls, so whoever steers them keeps them out."""
        for radius, position, label in zip(radii, positions, labels, strict=True):
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            body.position = (float(position[0]), float(position[1]))
            shape = pymunk.Circle(body, float(radius))
            shape.collision_type = PERSON_TYPE
            shape.friction = 0.6
            shape.elasticity = 0.0
            shape.filter = pymunk.ShapeFilter(categories=COLLIDABLE, mask=CHAIR_CATEGORY)
            self._labels[shape] = label
            self.space.add(body, shape)
            self.people.append(body)
            self._people_velocities.append((0.0, 0.0))

    def move_people(self, velocities) -> None:
        """The people's velocities until the next call [m/s], a (P, 2) array."""
        for index, velocity in enumerate(map(tuple, velocities.tolist())):
            if velocity != self._people_velocities[index]:  # pymunk's setter costs microseconds
                self.people[index].velocity = velocity
                self._people_velocities[index] = velocity

    def people_positions(self):
        """Where the people are, [(x, y), ...]."""
        return [tuple(body.position) for body in self.people]

    def _on_person(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        """A chair-person contact, the chair's when its velocity at the contact point heads into
        the person faster than :data:`TOWARD_PERSON`."""
        person = next(s for s in arbiter.shapes if s is not self.shape)
        label = self._labels[person]
        parted = self._person_parted.get(label)
        if not arbiter.is_first_contact or (parted is not None and self.time - parted < SAME_BUMP):
            return
        points = arbiter.contact_point_set.points
        where = points[0].point_a if points else self.body.position
        toward = person.body.position - where
        length = toward.length
        moving = self.body.velocity_at_world_point(where)
        closing = moving.dot(toward) / length if length > 1e-9 else moving.length
        by = "chair" if closing > TOWARD_PERSON else "person"
        self.contacts.append(Contact(self.time, where.x, where.y, label, by))

    def _parted(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        person = next(s for s in arbiter.shapes if s is not self.shape)
        self._person_parted[self._labels[person]] = self.time

    def _on_contact(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        for point in arbiter.contact_point_set.points:
            self.max_penetration = max(self.max_penetration, -point.distance)

    def set_pose(self, pose: Pose2D) -> None:
        """Place the chair at rest at ``pose`` and reset the controller."""
        self.body.position = (pose.x, pose.y)
        self.body.angle = pose.theta
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.body)
        self.controller.reset()

    @property
    def pose(self) -> Pose2D:
        x, y = self.body.position
        return Pose2D(float(x), float(y), math.remainder(self.body.angle, 2 * math.pi))

    def body_velocity(self) -> tuple[float, float, float]:
        """(forward, lateral, yaw rate) velocity in the chair's frame."""
        c, s = math.cos(self.body.angle), math.sin(self.body.angle)
        vx, vy = self.body.velocity
        return c * vx + s * vy, -s * vx + c * vy, self.body.angular_velocity

    def wheel_speeds(self) -> tuple[float, float]:
        """True left and right wheel speeds (the wheels do not slip sideways) [m/s]."""
        forward, _, yaw_rate = self.body_velocity()
        half_track = self.chair.track / 2
        return forward - yaw_rate * half_track, forward + yaw_rate * half_track

    def step(self, v_cmd: float, w_cmd: float) -> None:
        """One physics step: encoders -> AKBL wheel forces -> tyre forces -> pymunk step."""
        chair, dt, body = self.chair, self.dt, self.body
        left_count, right_count = self.encoders.counts()
        last_left, last_right = self._last_counts
        self._last_counts = (left_count, right_count)
        measured = ((left_count - last_left) / dt, (right_count - last_right) / dt)
        left, right = self.controller.forces(v_cmd, w_cmd, measured, dt)
        forward, lateral, _ = self.body_velocity()
        grip = chair.traction * chair.mass * GRAVITY
        side = max(-grip, min(grip, -chair.mass * lateral / dt))
        rolling = -math.copysign(chair.rolling_resistance * chair.mass * GRAVITY, forward)
        if abs(forward) < 1e-3:
            rolling = 0.0
        half_track = chair.track / 2
        body.apply_force_at_local_point((left + rolling / 2, 0.0), (0.0, half_track))
        body.apply_force_at_local_point((right + rolling / 2, 0.0), (0.0, -half_track))
        body.apply_force_at_local_point((0.0, side), (0.0, 0.0))
        self.space.step(dt)
        self.time += dt
        self.encoders.advance(*self.wheel_speeds(), dt)

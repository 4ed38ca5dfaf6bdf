"""Sensor and actuator faults a real chair has, injected between the plant and the runner.

A scenario's ``faults:`` list (or ``ateks run --fault``) names them; :class:`FaultyPlant` wraps any
plant and changes what it reports (or what it is told) while a fault is active, so the behaviors
meet the fault exactly as they would on a chair: through the readings. Each fault starts at ``at``
seconds, or when the chair first comes within ``radius`` of a named ``node`` or ``door`` (the
injector is on the simulator's side, so it may use the true pose), and lasts ``duration`` seconds
(for the rest of the run when not given).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import replace
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.geometry import Pose2D
from ateks.plant import Plant
from ateks.readings import PlantFrame
from ateks.sim.world import NodeName, WorldFile


class _Fault(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    at: float = Field(0.0, ge=0, le=86_400, description="start time [s] (without node/door)")
    node: NodeName | None = Field(None, description="start when the chair nears this node")
    door: str | None = Field(None, description="start when the chair nears this door")
    radius: float = Field(1.5, gt=0, le=100, description="how near is near [m]")
    duration: float | None = Field(None, gt=0, le=86_400, description="how long [s]; default: to the end")

    @model_validator(mode="after")
    def _one_place(self) -> _Fault:
        if self.node is not None and self.door is not None:
            raise ValueError("give node or door, not both")
        return self


class KinectBlackout(_Fault):
    """No depth frame arrives: the cloud is empty and its time stays at the last frame's."""

    kind: Literal["kinect_blackout"]


class FixFreeze(_Fault):
    """The positioning system repeats its last fix."""

    kind: Literal["fix_freeze"]


class FixNaN(_Fault):
    """The positioning system reports NaN."""

    kind: Literal["fix_nan"]


class SonarStuck(_Fault):
    """One sonar reports the same range whatever is there (5 m: it hears nothing)."""

    kind: Literal["sonar_stuck"]
    sonar: str = Field(description="sonar name, as in the sim's sonar mounts")
    range: float = Field(5.0, gt=0, le=100, description="the range it reports [m]")


class SonarDropout(_Fault):
    """Each sonar's echo is lost with this probability, each tick."""

    kind: Literal["sonar_dropout"]
    probability: float = Field(ge=0, le=1)


class PoseNoise(_Fault):
    """Extra Gaussian noise on every fix, which the pose filter was not tuned for."""

    kind: Literal["pose_noise"]
    sigma_xy: float = Field(0.1, ge=0, le=10, description="per axis [m]")
    sigma_theta_deg: float = Field(3.0, ge=0, le=180, description="heading [deg]")


class FixBias(_Fault):
    """Every fix is off by the same amount (multipath, or a map registered a few cm off): an error
    no filter can average away, which only sensing the building can see."""

    kind: Literal["fix_bias"]
    dx: float = Field(0.0, ge=-10, le=10, description="world x offset [m]")
    dy: float = Field(0.0, ge=-10, le=10, description="world y offset [m]")
    dtheta_deg: float = Field(0.0, ge=-180, le=180, description="heading offset [deg]")


class WheelSlip(_Fault):
    """The encoders report ``factor`` times the motion the chair really makes."""

    kind: Literal["wheel_slip"]
    factor: float = Field(1.2, gt=0, le=10)


class ActuatorDelay(_Fault):
    """Each command reaches the wheels ``seconds`` late."""

    kind: Literal["actuator_delay"]
    seconds: float = Field(0.2, ge=0, le=5)


Fault = Annotated[KinectBlackout | FixFreeze | FixNaN | SonarStuck | SonarDropout | PoseNoise
                  | FixBias | WheelSlip | ActuatorDelay, Field(discriminator="kind")]  # fmt: skip



def fault_problems(faults: Sequence[_Fault], world: WorldFile, sonar_names: Sequence[str]) -> list:
    """(index, key, message) for every fault naming a node, door or sonar that does not exist."""
    doors = {door.name for door in world.doors}
    found = []
    for index, fault in enumerate(faults):
        if fault.node is not None and fault.node not in world.nodes:
            found.append((index, "node", f"no node {fault.node!r} in world {world.name!r}"))
        if fault.door is not None and fault.door not in doors:
            found.append((index, "door", f"no door {fault.door!r} in world {world.name!r}"))
        if isinstance(fault, SonarStuck) and fault.sonar not in sonar_names:
            found.append((index, "sonar", f"no sonar {fault.sonar!r} (known: "
                                          f"{', '.join(sonar_names)})"))  # fmt: skip
    return found


class _Window:
    """When one fault is active: from its trigger for its duration."""

    def __init__(self, fault: _Fault, world: WorldFile | None):
        self.fault = fault
        self.place: tuple[float, float] | None = None
        if fault.node is not None and world is not None:
            self.place = tuple(world.nodes[fault.node])
        elif fault.door is not None and world is not None:
            self.place = next(tuple(d.center) for d in world.doors if d.name == fault.door)
        self.started: float | None = None
        self.is_on = False

    def active(self, time: float, truth: Pose2D | None) -> bool:
        if self.started is None:
            if self.place is None:
                triggered = time >= self.fault.at - 1e-9
            else:
                triggered = truth is not None and math.hypot(
                    truth.x - self.place[0], truth.y - self.place[1]) <= self.fault.radius  # fmt: skip
            if triggered:
                self.started = time
        if self.started is None:
            return False
        return self.fault.duration is None or time < self.started + self.fault.duration - 1e-9


class FaultyPlant:
    """A plant whose readings (and commands) go through the active faults."""

    def __init__(self, plant: Plant, faults: Sequence[_Fault], world: WorldFile | None = None,
                 seed: int = 0):  # fmt: skip
        self.plant = plant
        self.windows = [_Window(fault, world) for fault in faults]
        self.rng = np.random.default_rng([seed, 0xFA017])
        for name in ("control_period", "kinect_to_robot", "kinect_mount", "kinect_hfov",
                     "kinect_vfov", "sonar_mounts", "sonar_height", "sonar_names", "fix_sigma"):  # fmt: skip
            setattr(self, name, getattr(plant, name))
        self._commands: deque[tuple[float, float]] = deque()
        self._cloud_time = 0.0
        self._last_fix: Pose2D | None = None

    @property
    def contacts(self):
        return self.plant.contacts

    def reset(self, pose: Pose2D) -> PlantFrame:
        self._commands.clear()
        self._cloud_time, self._last_fix = 0.0, None
        for window in self.windows:
            window.started = None
        return self._filtered(self.plant.reset(pose))

    def step(self, v: float, w: float) -> PlantFrame:
        delays = [f.seconds for f in self._active(ActuatorDelay)]
        self._commands.append((v, w))
        lag = round(max(delays, default=0.0) / self.control_period)
        while len(self._commands) > lag + 1:
            self._commands.popleft()
        v, w = self._commands[0] if len(self._commands) > lag else (0.0, 0.0)
        return self._filtered(self.plant.step(v, w))

    def _active(self, kind: type[_Fault]) -> list:
        return [w.fault for w in self.windows if isinstance(w.fault, kind) and w.is_on]

    def _filtered(self, frame: PlantFrame) -> PlantFrame:
        r = frame.readings
        for window in self.windows:
            window.is_on = window.active(r.time, frame.truth)
        cloud, cloud_time, depth = r.cloud, r.time if r.cloud_time is None else r.cloud_time, r.depth
        if self._active(KinectBlackout):
            cloud, cloud_time, depth = np.zeros((0, 3), np.float32), self._cloud_time, None
        else:
            self._cloud_time = cloud_time
        fix = r.pose_fix
        if self._active(FixFreeze) and self._last_fix is not None:
            fix = self._last_fix
        self._last_fix = fix  # what the receiver computed; noise and bias are laid on each report
        for noise in self._active(PoseNoise):
            dx, dy, dt = self.rng.standard_normal(3)
            fix = Pose2D(fix.x + noise.sigma_xy * dx, fix.y + noise.sigma_xy * dy,
                         fix.theta + math.radians(noise.sigma_theta_deg) * dt)  # fmt: skip
        for bias in self._active(FixBias):
            fix = Pose2D(fix.x + bias.dx, fix.y + bias.dy, fix.theta + math.radians(bias.dtheta_deg))
        if self._active(FixNaN):
            fix = Pose2D(math.nan, math.nan, math.nan)
        sonar = r.sonar.copy()
        for stuck in self._active(SonarStuck):
            sonar[self.sonar_names.index(stuck.sonar)] = stuck.range
        for dropout in self._active(SonarDropout):
            sonar[self.rng.random(len(sonar)) < dropout.probability] = np.nan
        sonar = sonar.astype(np.float32).astype(float)  # a stuck range as a Range message holds it
        v, w = r.measured_v, r.measured_w
        for slip in self._active(WheelSlip):
            v, w = v * slip.factor, w * slip.factor
        readings = replace(r, pose_fix=fix, cloud=cloud, cloud_time=cloud_time, sonar=sonar,
                           measured_v=v, measured_w=w, depth=depth)  # fmt: skip
        return replace(frame, readings=readings)


def with_faults(plant: Plant, faults: Sequence[_Fault], world: WorldFile | None,
                seed: int) -> Plant:  # fmt: skip
    """``plant`` itself when there is no fault, else wrapped in a :class:`FaultyPlant`."""
    return FaultyPlant(plant, faults, world, seed) if faults else plant



def parse_fault(text: str) -> Fault:
    """``kinect_blackout:at=10,duration=5`` as a fault; a ValueError says what is wrong in words
    (``--fault`` and sweep files write faults this way)."""
    from pydantic import TypeAdapter, ValidationError

    kind, _, rest = text.partition(":")
    try:
        fields = dict(item.split("=", 1) for item in rest.split(",") if item)
        return TypeAdapter(Fault).validate_python({"kind": kind, **fields})
    except ValidationError as exc:
        details = exc.errors(include_url=False)
        why = "; ".join(f"{'.'.join(map(str, e['loc'][1:])) or 'kind'}: {e['msg']}" for e in details)
        raise ValueError(f"{text!r}: {why}") from None
    except ValueError:
        raise ValueError(f"{text!r}: write KIND[:key=value,...]") from None

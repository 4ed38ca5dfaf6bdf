"""Sweep files: a grid (or a random sample of one) written down, checked like every ATEKS file.

```yaml
sweep: door-widths
scenarios: [../worlds/teknopark/scenario1.yaml, ../worlds/teknopark/scenario2.yaml]
generated:                                         # optional: worlds of a generator family
  - {family: office, worlds: 0-99, options: {door_width: [0.8, 0.9]}}
seeds: 0-49
kinect: [160x120, 640x480]
faults: [[], ["sonar_dropout:probability=0.3"]]   # fault sets: each is one axis value
sample: {count: 40, seed: 1}                       # optional: 40 runs of the grid, at random
```
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ateks.files.diagnostics import InputError
from ateks.files.yamlsource import YamlDocument, load_yaml, referenced_file, validate
from ateks.generate.families import FAMILIES, family_params, option_text
from ateks.profiles import Profile
from ateks.sweep.plan import GeneratedWorlds, Run, grid, parse_seeds


class Sample(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    count: int = Field(ge=1, le=1_000_000, description="runs drawn from the grid")
    seed: int = Field(0, ge=0, description="seed of the draw")


def _check_seeds(value: str | list[int]) -> str | list[int]:
    if isinstance(value, str):
        parse_seeds(value)
    elif any(seed < 0 for seed in value) or not value:
        raise ValueError("seeds are at least one number >= 0")
    return value


def _seed_list(value: str | list[int]) -> list[int]:
    return parse_seeds(value) if isinstance(value, str) else sorted(set(value))


class Generator(BaseModel):
    """Worlds of one generator family (as ``ateks generate FAMILY --seed W`` draws them)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    family: str = Field(description=f"generator family: {', '.join(FAMILIES)}")
    worlds: str | list[int] = Field("0-9", description="world seeds: N, A-B, a comma list, or a list")
    options: dict[str, float | list[float]] = Field(
        default_factory=dict, description="generator options, as ateks generate takes them "
        "(office: door_width, corridor_width; clutter: density, min_side_margin)")  # fmt: skip

    @field_validator("family")
    @classmethod
    def _known(cls, value: str) -> str:
        if value not in FAMILIES:
            raise ValueError(f"unknown world generator {value!r} (known: {', '.join(FAMILIES)})")
        return value

    _worlds = field_validator("worlds")(_check_seeds)

    @model_validator(mode="after")
    def _options(self) -> Generator:
        family_params(self.family, self.option_texts)
        return self

    @property
    def option_texts(self) -> tuple[str, ...]:
        return tuple(option_text(key, value) for key, value in sorted(self.options.items()))


class SweepFile(BaseModel):
    """A whole sweep file; scenario paths are relative to it."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    sweep: str = Field(description="the sweep's name")
    description: str = ""
    scenarios: list[str] = Field(default_factory=list, max_length=1000, description="scenario files")
    generated: list[Generator] = Field(default_factory=list, max_length=100,
                                       description="generated worlds, each family over its seeds")
    seeds: str | list[int] = Field("0-9", description="N, A-B, a comma list of those, or a list")
    kinect: list[str] | None = Field(None, description="Kinect resolutions WxH (default: each scenario's)")
    profiles: list[Profile] | None = Field(None, description="behavior profiles (default: each scenario's)")
    sets: list[list[str]] = Field(default_factory=lambda: [[]], min_length=1,
                                  description="override sets (each OWNER.KEY=VALUE strings, as --set)")
    faults: list[list[str]] = Field(default_factory=lambda: [[]], min_length=1,
                                    description="fault sets (each KIND[:key=value,...] strings)")
    sample: Sample | None = Field(None, description="draw this many runs of the grid at random")

    _seeds = field_validator("seeds")(_check_seeds)

    @model_validator(mode="after")
    def _some_world(self) -> SweepFile:
        if not self.scenarios and not self.generated:
            raise ValueError("a sweep names scenarios, generated worlds or both")
        return self

    @field_validator("kinect")
    @classmethod
    def _resolutions(cls, value: list[str] | None) -> list[str] | None:
        for text in value or ():
            parts = text.lower().split("x")
            if len(parts) != 2 or not all(part.isdigit() and int(part) > 0 for part in parts):
                raise ValueError(f"a resolution is WIDTHxHEIGHT, e.g. 160x120; got {text!r}")
        return value


@dataclass(frozen=True)
class SweepPlan:
    file: str
    spec: SweepFile
    runs: list[Run]


def load_sweep(path: str | Path) -> SweepPlan:
    """A sweep file's runs; raises :class:`InputError` with every problem, located."""
    return check_sweep_document(load_yaml(path))


def check_sweep_document(doc: YamlDocument) -> SweepPlan:
    from ateks.faults import fault_problems, parse_fault
    from ateks.scenario import load_scenario

    spec = validate(doc, SweepFile)
    problems: list = []
    fault_sets = []
    for set_index, fault_set in enumerate(spec.faults):
        fault_sets.append([])
        for index_in_set, text in enumerate(fault_set):
            try:
                fault_sets[-1].append(parse_fault(text))
            except ValueError as exc:
                problems.append(doc.diagnostic(("faults", set_index, index_in_set), str(exc)))
    faults_parse = not problems
    scenarios = []
    for index, name in enumerate(spec.scenarios):
        path, found = referenced_file(doc, ("scenarios", index), name)
        problems.extend(found)
        if path is None:
            continue
        try:
            loaded = load_scenario(path)
        except InputError as error:
            problems.extend(error.diagnostics)
            continue
        scenarios.append(str(path))
        sonars = [mount.name for mount in loaded.spec.sim.sonar.mounts]
        # A generated world is checked against the faults when it is flown: it does not exist yet.
        for set_index, models in enumerate(fault_sets if faults_parse else ()):
            for index_in_set, key, message in fault_problems(models, loaded.world, sonars):
                problems.append(doc.diagnostic(("faults", set_index, index_in_set), f"{key}: {message}"))
    from ateks.overrides import parse_set

    for set_index, group in enumerate(spec.sets):
        for index_in_set, text in enumerate(group):
            try:
                parse_set(text)
            except ValueError as exc:
                problems.append(doc.diagnostic(("sets", set_index, index_in_set), str(exc)))
    if problems:
        raise InputError(list(dict.fromkeys(problems)))
    seeds = _seed_list(spec.seeds)
    generated = [GeneratedWorlds(entry.family, tuple(_seed_list(entry.worlds)), entry.option_texts)
                 for entry in spec.generated]  # fmt: skip
    resolutions = [tuple(int(p) for p in text.lower().split("x")) for text in spec.kinect] if spec.kinect \
        else [None]  # fmt: skip
    runs = grid(scenarios, seeds, resolutions, [tuple(fault_set) for fault_set in spec.faults],
                list(spec.profiles) if spec.profiles else [None], [tuple(group) for group in spec.sets],
                generated)
    if spec.sample is not None and spec.sample.count < len(runs):
        chosen = sorted(random.Random(spec.sample.seed).sample(range(len(runs)), spec.sample.count))
        runs = [runs[index] for index in chosen]
    return SweepPlan(doc.file, spec, runs)

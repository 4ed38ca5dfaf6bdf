"""What a sweep flies: configurations (scenario x profile x Kinect resolution x fault set) times seeds.

A configuration's world is a scenario file or a generator family (``office``, ``clutter``, ``shop``
with its options); a generated configuration flies each of its worlds over the seeds. A
configuration has an id made from what it is, so a row's file name says which run it holds and
``--resume`` knows what is missing however the sweep was stopped.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from itertools import product
from pathlib import Path

from ateks.faults import Fault, parse_fault

_SEEDS = re.compile(r"^(\d+)(?:-(\d+))?$")
#: Most seeds one range may ask for, so a typo (0-9999999) is an error, not a week of runs.
MAX_SEEDS = 100_000


def parse_seeds(text: str) -> list[int]:
    """``0-99``, ``7`` or ``0-9,20,30-31`` as a sorted list of distinct seeds."""
    seeds: set[int] = set()
    for part in text.split(","):
        match = _SEEDS.match(part.strip())
        if match is None:
            raise ValueError(f"seeds are N, A-B or a comma list of those; got {part.strip()!r}")
        first, last = int(match.group(1)), int(match.group(2) or match.group(1))
        if last < first:
            raise ValueError(f"seed range {part.strip()!r} ends before it starts")
        if last - first + 1 + len(seeds) > MAX_SEEDS:
            raise ValueError(f"at most {MAX_SEEDS} seeds")
        seeds.update(range(first, last + 1))
    return sorted(seeds)


@dataclass(frozen=True)
class Config:
    """One configuration: a scenario file, a Kinect resolution (None: the scenario's), faults, a
    behavior profile (None: the scenario's). With ``generator`` set, the worlds are that family's
    (``scenario`` is then empty) drawn with ``generator_options`` (``key=value``)."""

    scenario: str
    kinect: tuple[int, int] | None = None
    faults: tuple[str, ...] = ()
    profile: str | None = None
    sets: tuple[str, ...] = ()  # --set KEY=VALUE overrides (ateks.overrides)
    generator: str | None = None
    generator_options: tuple[str, ...] = ()

    @property
    def id(self) -> str:
        world = self.scenario if self.generator is None else ["generated", self.generator,
                                                               self.generator_options]  # fmt: skip
        parts: list = [world, self.kinect, self.faults]
        if self.profile is not None:  # ids of sweeps without profiles stay as they were
            parts.append(self.profile)
        if self.sets:
            parts.append(self.sets)
        text = json.dumps(parts)
        return f"{self.stem}-{hashlib.sha1(text.encode()).hexdigest()[:10]}"

    @property
    def stem(self) -> str:
        """The world's short name: the scenario file's stem, or the generator family."""
        return self.generator if self.generator is not None else Path(self.scenario).stem

    @property
    def label(self) -> str:
        """How tables and figures name it."""
        parts = [self.stem, *self.generator_options]
        if self.kinect is not None:
            parts.append(f"{self.kinect[0]}x{self.kinect[1]}")
        if self.profile is not None:
            parts.append(f"profile={self.profile}")
        parts.extend(self.sets)
        parts.extend(self.faults)
        return " ".join(parts)

    def fault_models(self) -> list[Fault]:
        return [parse_fault(text) for text in self.faults]

    def refly(self, seed: int, world: int | None = None) -> str:
        """The one command that flies this run again, alone, with its recording and figures (for a
        generated world, ``ateks generate`` writes it into a folder first)."""
        scenario, first = self.scenario, ""
        if self.generator is not None:
            from ateks.generate.families import generate_command

            folder = f"{self.generator}-{world}"
            first = generate_command(self.generator, world, self.generator_options, folder) + " && "
            scenario = f"{folder}/scenario.yaml"
        words = ["ateks", "run", scenario, "--seed", str(seed)]
        if self.kinect is not None:
            words += ["--kinect", f"{self.kinect[0]}x{self.kinect[1]}"]
        if self.profile is not None:
            words += ["--profile", self.profile]
        for override in self.sets:
            words += ["--set", override]
        for fault in self.faults:
            words += ["--fault", fault]
        return first + " ".join(words)


@dataclass(frozen=True)
class Run:
    """One run: a configuration, a seed and, for a generated configuration, the world's seed."""

    config: Config
    seed: int
    world: int | None = None

    @property
    def key(self) -> str:
        world = "" if self.world is None else f"-world{self.world}"
        return f"{self.config.id}{world}-seed{self.seed}"

    @property
    def refly(self) -> str:
        return self.config.refly(self.seed, self.world)


@dataclass(frozen=True)
class GeneratedWorlds:
    """Worlds of one generator family, drawn with the same options: a sweep's world axis value."""

    family: str
    worlds: tuple[int, ...]
    options: tuple[str, ...] = ()


def grid(scenarios: list[str], seeds: list[int], kinects: list[tuple[int, int] | None],
         fault_sets: list[tuple[str, ...]], profiles: list[str | None] = (None,),
         override_sets: list[tuple[str, ...]] = ((),),
         generated: list[GeneratedWorlds] = ()) -> list[Run]:  # fmt: skip
    """Every scenario, then every generated family, x profile x override set x resolution x fault
    set, each over every seed (a family: over every world, each over every seed), in that order."""
    runs = []
    for world, p, o, k, f in product([*scenarios, *generated], profiles, override_sets, kinects,
                                     fault_sets):  # fmt: skip
        if isinstance(world, GeneratedWorlds):
            config = Config("", k, f, p, o, world.family, world.options)
            runs += [Run(config, seed, number) for number in world.worlds for seed in seeds]
        else:
            runs += [Run(Config(world, k, f, p, o), seed) for seed in seeds]
    return runs

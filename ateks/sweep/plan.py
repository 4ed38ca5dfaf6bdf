"""What a sweep flies: configurations (scenario x profile x Kinect resolution x fault set) times seeds.

A configuration has an id made from what it is, so a row's file name says which run it holds and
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
    behavior profile (None: the scenario's)."""

    scenario: str
    kinect: tuple[int, int] | None = None
    faults: tuple[str, ...] = ()
    profile: str | None = None
    sets: tuple[str, ...] = ()  # --set KEY=VALUE overrides (ateks.overrides)

    @property
    def id(self) -> str:
        parts: list = [self.scenario, self.kinect, self.faults]
        if self.profile is not None:  # ids of sweeps without profiles stay as they were
            parts.append(self.profile)
        if self.sets:
            parts.append(self.sets)
        text = json.dumps(parts)
        return f"{Path(self.scenario).stem}-{hashlib.sha1(text.encode()).hexdigest()[:10]}"

    @property
    def label(self) -> str:
        """How tables and figures name it."""
        parts = [Path(self.scenario).stem]
        if self.kinect is not None:
            parts.append(f"{self.kinect[0]}x{self.kinect[1]}")
        if self.profile is not None:
            parts.append(f"profile={self.profile}")
        parts.extend(self.sets)
        parts.extend(self.faults)
        return " ".join(parts)

    def fault_models(self) -> list[Fault]:
        return [parse_fault(text) for text in self.faults]

    def refly(self, seed: int) -> str:
        """The one command that flies this run again, alone, with its recording and figures."""
        words = ["ateks", "run", self.scenario, "--seed", str(seed)]
        if self.kinect is not None:
            words += ["--kinect", f"{self.kinect[0]}x{self.kinect[1]}"]
        if self.profile is not None:
            words += ["--profile", self.profile]
        for override in self.sets:
            words += ["--set", override]
        for fault in self.faults:
            words += ["--fault", fault]
        return " ".join(words)


@dataclass(frozen=True)
class Run:
    config: Config
    seed: int

    @property
    def key(self) -> str:
        return f"{self.config.id}-seed{self.seed}"


def grid(scenarios: list[str], seeds: list[int], kinects: list[tuple[int, int] | None],
         fault_sets: list[tuple[str, ...]], profiles: list[str | None] = (None,),
         override_sets: list[tuple[str, ...]] = ((),)) -> list[Run]:  # fmt: skip
    """Every scenario x profile x override set x resolution x fault set, each over every seed, in
    that order."""
    configs = [Config(s, k, f, p, o) for s, p, o, k, f
               in product(scenarios, profiles, override_sets, kinects, fault_sets)]  # fmt: skip
    return [Run(config, seed) for config in configs for seed in seeds]

"""Every mutant of a set of files, named so a person can find it, and a seeded sample of them."""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from pathlib import Path

from tests.mutation.operators import OPERATORS


@dataclass(frozen=True, order=True)
class Mutant:
    path: str
    line: int
    operator: str
    occurrence: int

    def name(self) -> str:
        return f"{self.path}:{self.line}: {self.operator.removeprefix('core/')} #{self.occurrence}"

    def source(self, root: Path) -> str:
        """The file's text with this one mutation applied."""
        from cosmic_ray.mutating import mutate_code
        from cosmic_ray.plugins import get_operator

        code = mutate_code((root / self.path).read_text(), get_operator(self.operator)(),
                           self.occurrence)  # fmt: skip
        if code is None:
            raise RuntimeError(f"{self.name()} no longer applies")
        return code


def mutants_of(root: Path, paths: list[str]) -> list[Mutant]:
    from cosmic_ray.ast import ast_nodes, get_ast_from_path
    from cosmic_ray.plugins import get_operator

    found = []
    for path in paths:
        # A bare ``*`` in a parameter list is a marker, not a multiplication: ``*`` -> ``/`` there
        # makes keyword-only parameters positional too, which no caller can tell apart.
        nodes = [node for node in ast_nodes(get_ast_from_path(root / path))
                 if not (node.type == "operator" and node.parent.type in ("parameters", "lambdef"))]  # fmt: skip
        for name in OPERATORS:
            operator = get_operator(name)()
            positions = (start for node in nodes for start, _ in operator.mutation_positions(node))
            found += [Mutant(path, start[0], name, k) for k, start in enumerate(positions)]
    return sorted(found)


def sample(mutants: list[Mutant], count: int | None, seed: int) -> list[Mutant]:
    """``count`` mutants drawn without replacement by ``seed`` (all of them without a count)."""
    if count is None or count >= len(mutants):
        return list(mutants)
    return sorted(random.Random(seed).sample(mutants, count))


def named(mutants: list[Mutant], text: str) -> list[Mutant]:
    """The mutants ``text`` names as ``path:line: Operator #k`` (one per line, other text ignored)."""
    known = {m.name(): m for m in mutants}
    chosen = []
    for found in re.finditer(r"(\S+\.py:\d+: \w+ #\d+)", text):
        if found[1] not in known:
            raise SystemExit(f"no such mutant in the chosen groups: {found[1]}")
        chosen.append(known[found[1]])
    return sorted(set(chosen))

"""Every mutant of a set of files, named so a person can find it, and a seeded sample of them."""

from __future__ import annotations

import random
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
        nodes = list(ast_nodes(get_ast_from_path(root / path)))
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

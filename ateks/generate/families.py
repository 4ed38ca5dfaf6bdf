"""The generator families by name: a world drawn from a family, a seed and options, and the
``ateks generate`` command that draws the same world into files.

Sweeps and benches name worlds this way, so a run on a generated world can be flown again from a
shell. Options are the ones ``ateks generate`` takes as flags, written ``key=value`` with a range as
``low,high``; the generator's other parameters keep their defaults.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from pydantic import BaseModel, ValidationError

from ateks.generate.clutter import ClutterParams, generate_clutter
from ateks.generate.files import Generated
from ateks.generate.shop import ShopParams, generate_shop
from ateks.generate.traffic import (
    CorridorTrafficParams,
    CrowdParams,
    OfficePeopleParams,
    generate_corridor_traffic,
    generate_crowd,
    generate_office_floor,
)


@dataclass(frozen=True)
class Family:
    """One generator: its function, its parameter model and the options ``ateks generate`` takes."""

    generate: Callable[[int, BaseModel], Generated]
    params: type[BaseModel]
    flags: dict[str, str]  # option -> its ``ateks generate`` flag


FAMILIES: dict[str, Family] = {
    "office": Family(generate_office_floor, OfficePeopleParams,
                     {"door_width": "--door-width", "corridor_width": "--corridor-width",
                      "people": "--people"}),
    "clutter": Family(generate_clutter, ClutterParams,
                      {"density": "--density", "min_side_margin": "--min-side-margin"}),
    "shop": Family(generate_shop, ShopParams, {}),
    "corridor-traffic": Family(generate_corridor_traffic, CorridorTrafficParams,
                               {"door_width": "--door-width", "corridor_width": "--corridor-width"}),
    "crowd": Family(generate_crowd, CrowdParams, {}),
}  # fmt: skip


def _family(name: str) -> Family:
    if name not in FAMILIES:
        raise ValueError(f"unknown world generator {name!r} (known: {', '.join(FAMILIES)})")
    return FAMILIES[name]


def option_text(key: str, value: object) -> str:
    """``key=value`` as ``ateks generate`` spells the value (a range ``low,high``), every digit
    kept so the text draws the same world."""
    parts = value if isinstance(value, (list, tuple)) else [value]
    if not parts or any(isinstance(part, bool) or not isinstance(part, (int, float)) for part in parts):
        raise ValueError(f"{key}: a number or a [low, high] pair, got {value!r}")
    return f"{key}={','.join(repr(float(part)) for part in parts)}"


def family_params(name: str, options: Iterable[str] = ()) -> BaseModel:
    """The family's parameters with ``options`` (``key=value`` strings) applied; ValueError says
    which option is wrong and why."""
    family = _family(name)
    values: dict[str, object] = {}
    for text in options:
        key, _, value = text.partition("=")
        if key not in family.flags:
            known = ", ".join(family.flags) or "none"
            raise ValueError(f"{name} takes no option {key!r} (options: {known})")
        try:
            parts = [float(part) for part in value.split(",")]
        except ValueError:
            raise ValueError(f"{key}: a number or LOW,HIGH, got {value!r}") from None
        values[key] = tuple(parts) if len(parts) > 1 else parts[0]
    try:
        return family.params(**values)
    except ValidationError as exc:
        error = exc.errors()[0]
        where = ".".join(str(part) for part in error["loc"])
        raise ValueError(f"{name} options: {where + ': ' if where else ''}{error['msg']}") from None


def generate_world(name: str, seed: int, options: Iterable[str] = ()) -> Generated:
    """World ``seed`` of the family, drawn with ``options``."""
    return _family(name).generate(seed, family_params(name, options))


def generate_command(name: str, seed: int, options: Iterable[str], folder: str) -> str:
    """The ``ateks generate`` command that writes this world into ``folder``."""
    family = _family(name)
    words = ["ateks", "generate", name, "--seed", str(seed), "-o", folder]
    for text in options:
        key, _, value = text.partition("=")
        words += [family.flags[key], value]
    return " ".join(words)

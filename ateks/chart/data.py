"""A run's chart data: the ``data:`` keys with their current values, typed, with every change told.

Behaviors read and write it through ``context.data``, routes through ``set:``, outside events
through their payload; a value of the wrong type is refused where it is written, so a guard
never meets one.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from ateks.chart.schema import DataKey, DataValue


@dataclass(frozen=True, slots=True)
class DataChange:
    """``key`` became ``value`` at ``time``; ``by`` says who wrote it (a state, a route, an event)."""

    time: float
    key: str
    value: DataValue
    by: str


class ChartData(Mapping[str, DataValue]):
    """The current values; ``on_change(key, value, by)`` hears every write that changes one."""

    def __init__(self, spec: Mapping[str, DataKey],
                 on_change: Callable[[str, DataValue, str], None] | None = None):  # fmt: skip
        self.spec = dict(spec)
        self._values: dict[str, DataValue] = {key: _stored(s, s.default) for key, s in spec.items()}
        self._on_change = on_change

    def __getitem__(self, key: str) -> DataValue:
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def writer(self, by: str) -> DataWriter:
        """The same values, writable with ``data[key] = value``; each write is told as ``by``."""
        return DataWriter(self, by)

    def check(self, key: str, value: Any) -> None:
        """Raise what writing ``value`` to ``key`` would raise, without writing it."""
        if key not in self.spec:
            known = ", ".join(sorted(self.spec)) or "none declared"
            raise KeyError(f"the chart declares no data key {key!r} (keys: {known})")
        problem = self.spec[key].problem(value)
        if problem:
            raise ValueError(f"data.{key} = {value!r}: the value {problem}")

    def set(self, key: str, value: DataValue, by: str) -> None:
        self.check(key, value)
        stored = _stored(self.spec[key], value)
        if self._values[key] != stored or type(self._values[key]) is not type(stored):
            self._values[key] = stored
            if self._on_change is not None:
                self._on_change(key, stored, by)


def _stored(spec: DataKey, value: DataValue) -> DataValue:
    """Numbers are kept as floats, so ``1`` and ``1.0`` are the same value."""
    return float(value) if spec.type == "number" else value


class DataWriter(Mapping[str, DataValue]):
    """What a behavior's ``context.data`` is: the run's chart data, writes signed by its state."""

    def __init__(self, data: ChartData, by: str):
        self._data = data
        self._by = by

    def __getitem__(self, key: str) -> DataValue:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __setitem__(self, key: str, value: DataValue) -> None:
        self._data.set(key, value, self._by)

"""The paper's figures for a run: position output (Fig. 9/12), behavior outputs (Fig. 10/13) and
measured velocities (Fig. 11/14)."""

from __future__ import annotations

import zlib
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ateks.record.metrics import Transition, moving_transitions  # noqa: E402
from ateks.record.social import person_gaps  # noqa: E402
from ateks.record.tick import RunResult  # noqa: E402
from ateks.record.worldmap import draw_world  # noqa: E402
from ateks.sim.walkers import Walker  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402

#: The paper's states keep their colour in every figure of every run; others take one from their name.
STATE_COLOURS = {"start_mission": "#7f7f7f", "decide": "#bcbd22", "turn": "#9467bd",
                 "approach": "#1f77b4", "parking": "#17becf", "door_approach": "#2ca02c",
                 "door_align": "#98df8a", "door_pass": "#006d2c", "door_back_out": "#8c564b",
                 "follow_corridor": "#ff7f0e", "paused": "#c7c7c7", "heading_home": "#e377c2"}  # fmt: skip


def state_colour(state: str) -> str | tuple:
    """A state's colour, the same in every run (a stable hash for states not listed)."""
    if state in STATE_COLOURS:
        return STATE_COLOURS[state]
    return plt.get_cmap("tab20")(zlib.crc32(state.encode()) % 20)


def _shade_states(ax, result: RunResult, states: set[str]) -> None:
    """Colour the background by the active mission state, one legend entry per state, and hatch
    in red where the safety layer drove (collision avoidance, Fig. 13)."""
    seen: set[str] = set()
    for interval in result.intervals:
        if interval.state not in states or interval.end <= interval.start:
            continue
        ax.axvspan(interval.start, interval.end, color=state_colour(interval.state), alpha=0.18,
                   lw=0, label=None if interval.state in seen else interval.state)  # fmt: skip
        seen.add(interval.state)
    safety = np.array([d is not None and d not in states for d in result.drivers])
    edges = np.flatnonzero(np.diff(np.concatenate(([0], safety.astype(int), [0]))))
    for number, (first, last) in enumerate(zip(edges[::2], edges[1::2], strict=True)):
        end = result.time[min(last, len(result.time) - 1)]
        ax.axvspan(result.time[first], end, facecolor="none", edgecolor="#d62728", hatch="////",
                   lw=0, label=None if number else "collision avoidance drives")  # fmt: skip


def _mark_transitions(ax, transitions: list[Transition]) -> None:
    """Each hand-over made on the move, with the share of its speed kept (its speed_ratio)."""
    for number, tr in enumerate(transitions):
        ax.plot(tr.time, tr.v_before, "v", color="black", ms=5,
                label=None if number else "hand-over (speed kept)")  # fmt: skip
        ax.annotate(f"{tr.speed_ratio:.2f}", (tr.time, tr.v_before), textcoords="offset points",
                    xytext=(3, 4), fontsize=7)  # fmt: skip


def _draw_people(ax, result: RunResult, people: Sequence[Walker], footprint: tuple[float, float]) -> None:
    """Each person's path, and a line from the chair to the person where they came nearest."""
    if not people or result.people.shape[1] == 0:
        return
    gaps = person_gaps(result.pose, result.people, np.array([w.radius for w in people]), footprint)
    for index, walker in enumerate(people):
        path = result.people[:, index]
        ax.plot(path[:, 0], path[:, 1], color="tab:purple", lw=1.0, alpha=0.7,
                label="people" if index == 0 else None)  # fmt: skip
        tick = int(np.argmin(gaps[:, index]))
        (px, py), (cx, cy) = path[tick], result.pose[tick, :2]
        ax.plot([cx, px], [cy, py], ":", color="tab:purple", lw=1.0)
        ax.add_patch(plt.Circle((px, py), walker.radius, fill=False, color="tab:purple", lw=1.0))
        ax.annotate(f"{walker.name} {max(gaps[tick, index], 0.0):.2f} m at {result.time[tick]:.0f} s",
                    (px, py), textcoords="offset points", xytext=(4, 4), fontsize=7,
                    color="tab:purple")  # fmt: skip
    for contact in result.person_contacts:
        ax.plot(contact.x, contact.y, "X", color="tab:purple", ms=9)


def _velocity_figure(result: RunResult, states: set[str], columns: tuple[np.ndarray, ...],
                     labels: tuple[str, ...], title: str, path: Path,
                     transitions: list[Transition] | None = None) -> Path:  # fmt: skip
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    if transitions:
        _mark_transitions(axes[0], transitions)
    for ax, unit, name in zip(axes, ("m/s", "rad/s"), ("v", "w"), strict=True):
        _shade_states(ax, result, states)
        for values, label in zip(columns, labels, strict=True):
            index = 0 if name == "v" else 1
            ax.plot(result.time, values[:, index], lw=1.2, label=f"{name} {label}")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(alpha=0.3)
    handles, names = axes[0].get_legend_handles_labels()
    unique = dict(zip(names, handles, strict=True))
    # outside the axes, so no legend hides data
    axes[0].legend(unique.values(), unique.keys(), fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[1].set_xlabel("simulated time [s]")
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def save_run_figures(result: RunResult, world: WorldFile, mission_states: set[str],
                     directory: str | Path, name: str, epsilon: float = 0.5,
                     footprint: tuple[float, float] = (1.10, 0.65),
                     people: Sequence[Walker] = ()) -> list[Path]:  # fmt: skip
    """Write ``position.png`` (with each person's path and where each came nearest the chair),
    ``behavior_outputs.png`` and ``measured_velocities.png``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(12, 7.5))
    heights = draw_world(ax, world, epsilon=epsilon)
    if heights is not None:
        fig.colorbar(heights, ax=ax, shrink=0.7, pad=0.01, label="obstacle height [m]")
    ax.plot(result.pose[:, 0], result.pose[:, 1], color="tab:blue", lw=1.5, label="path")
    ax.plot(*result.pose[0, :2], "o", color="tab:green", label="start")
    ax.plot(*result.pose[-1, :2], "s", color="black", label="finish")
    x, y, theta = result.pose[-1]
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)]) * np.array(footprint) / 2
    c, s = np.cos(theta), np.sin(theta)
    ax.plot(x + c * corners[:, 0] - s * corners[:, 1], y + s * corners[:, 0] + c * corners[:, 1],
            color="black", lw=1.2, label="final footprint")  # fmt: skip
    avoiding = np.array([d == "avoiding" for d in result.drivers])
    if avoiding.any():
        ax.plot(result.pose[avoiding, 0], result.pose[avoiding, 1], ".", color="tab:red", ms=3,
                label="collision avoidance")  # fmt: skip
    for contact in result.contacts:
        ax.plot(contact.x, contact.y, "X", color="red", ms=10)
    _draw_people(ax, result, people, footprint)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.06), ncol=5, fontsize=8)
    ax.set_title(f"{name}: position output ({'accomplished' if result.success else result.reason})")
    fig.tight_layout()
    position = directory / "position.png"
    fig.savefig(position, dpi=120)
    plt.close(fig)
    outputs = _velocity_figure(result, mission_states, (result.command,), ("command",),
                               f"{name}: behavior outputs (commanded v and w), active state shaded",
                               directory / "behavior_outputs.png",
                               moving_transitions(result, mission_states))  # fmt: skip
    measured = _velocity_figure(result, mission_states, (result.command, result.measured),
                                ("command", "measured"), f"{name}: measured velocities",
                                directory / "measured_velocities.png")  # fmt: skip
    return [position, outputs, measured]

"""The paper's figures for a run: position output (Fig. 9/12), behavior outputs (Fig. 10/13) and
measured velocities (Fig. 11/14)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ateks.record.worldmap import draw_world  # noqa: E402
from ateks.runner import RunResult  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402


def _shade_states(ax, result: RunResult, states: set[str]) -> None:
    """Colour the background by the active mission state, one legend entry per state."""
    cmap = plt.get_cmap("tab10")
    colours: dict[str, tuple] = {}
    for interval in result.intervals:
        if interval.state not in states or interval.end <= interval.start:
            continue
        first = interval.state not in colours
        colour = colours.setdefault(interval.state, cmap(len(colours) % 10))
        ax.axvspan(interval.start, interval.end, color=colour, alpha=0.15, lw=0,
                   label=interval.state if first else None)  # fmt: skip


def _velocity_figure(result: RunResult, states: set[str], columns: tuple[np.ndarray, ...],
                     labels: tuple[str, ...], title: str, path: Path) -> Path:  # fmt: skip
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for ax, unit, name in zip(axes, ("m/s", "rad/s"), ("v", "w"), strict=True):
        _shade_states(ax, result, states)
        for values, label in zip(columns, labels, strict=True):
            index = 0 if name == "v" else 1
            ax.plot(result.time, values[:, index], lw=1.2, label=f"{name} {label}")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(alpha=0.3)
    handles, names = axes[0].get_legend_handles_labels()
    unique = dict(zip(names, handles, strict=True))
    axes[0].legend(unique.values(), unique.keys(), fontsize=7, ncol=4, loc="upper right")
    axes[1].legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("simulated time [s]")
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def save_run_figures(result: RunResult, world: WorldFile, mission_states: set[str],
                     directory: str | Path, name: str, epsilon: float = 0.5) -> list[Path]:  # fmt: skip
    """Write ``position.png``, ``behavior_outputs.png`` and ``measured_velocities.png``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(12, 7.5))
    draw_world(ax, world, epsilon=epsilon)
    ax.plot(result.pose[:, 0], result.pose[:, 1], color="tab:blue", lw=1.5, label="path")
    ax.plot(*result.pose[0, :2], "o", color="tab:green", label="start")
    ax.plot(*result.pose[-1, :2], "s", color="black", label="finish")
    avoiding = np.array([d == "avoiding" for d in result.drivers])
    if avoiding.any():
        ax.plot(result.pose[avoiding, 0], result.pose[avoiding, 1], ".", color="tab:red", ms=3,
                label="collision avoidance")  # fmt: skip
    for contact in result.contacts:
        ax.plot(contact.x, contact.y, "X", color="red", ms=10)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{name}: position output ({'accomplished' if result.success else result.reason})")
    fig.tight_layout()
    position = directory / "position.png"
    fig.savefig(position, dpi=120)
    plt.close(fig)
    outputs = _velocity_figure(result, mission_states, (result.command,), ("command",),
                               f"{name}: behavior outputs (commanded v and w), active state shaded",
                               directory / "behavior_outputs.png")  # fmt: skip
    measured = _velocity_figure(result, mission_states, (result.command, result.measured),
                                ("command", "measured"), f"{name}: measured velocities",
                                directory / "measured_velocities.png")  # fmt: skip
    return [position, outputs, measured]

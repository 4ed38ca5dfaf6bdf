"""One perception frame drawn the way the paper's Fig. 7 explains it: points, grid, sectors, forces."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle, Wedge  # noqa: E402

from ateks.geometry import Pose2D  # noqa: E402
from ateks.perception import (  # noqa: E402
    PerceptionParams,
    attraction,
    goal_in_robot_frame,
    perceive,
    resultant,
    velocity_command,
)
from ateks.perception.grid import cell_centres  # noqa: E402
from ateks.sim import SimSpec, Simulation  # noqa: E402
from ateks.sim.world import WorldFile  # noqa: E402


def save_perception_figure(world: WorldFile, pose: Pose2D, goal: tuple[float, float],
                           path: str | Path, seed: int = 0) -> Path:  # fmt: skip
    """Render the Kinect and sonars at ``pose`` and draw the frame's perception in the robot frame."""
    params = PerceptionParams()
    spec = SimSpec()
    sim = Simulation(world, spec, seed=seed)
    frame = sim.reset(pose)
    to_robot = spec.kinect.mount.camera_to_robot_matrix()
    percept = perceive(frame.cloud, params, to_robot=to_robot, sonar_ranges=frame.sonar,
                       sonar_mounts=spec.sonar.mount_array())  # fmt: skip
    goal_robot = goal_in_robot_frame(pose, *goal)
    pull = attraction(goal_robot)
    total = resultant(pull, percept.repulsion, params)
    v, w = velocity_command(total, params)

    robot = frame.cloud.astype(np.float64) @ to_robot[:3, :3].T + to_robot[:3, 3]
    keep = slice(None, None, max(1, len(robot) // 20000))
    fig, ax = plt.subplots(figsize=(8, 8))
    # Plot with forward (x) up and left (y) to the left, as a driver sees it.
    sc = ax.scatter(-robot[keep, 1], robot[keep, 0], c=robot[keep, 2], s=0.3, cmap="viridis",
                    vmin=0, vmax=2.0, rasterized=True)  # fmt: skip
    fig.colorbar(sc, ax=ax, shrink=0.6, label="point height [m]")
    centres = cell_centres(params)
    for i in range(centres.shape[0]):
        for j in range(centres.shape[1]):
            x, y = centres[i, j]
            occupied = percept.occupied[i, j]
            ax.add_patch(Rectangle((-y - params.cell_ux / 2, x - params.cell_uy / 2),
                                   params.cell_ux, params.cell_uy,
                                   facecolor="tab:red" if occupied else "none",
                                   alpha=0.35 if occupied else 1.0, edgecolor="0.6", lw=0.5))  # fmt: skip
            if percept.counts[i, j]:  # on a white plate above the points, so it can be read
                ax.text(-y + params.cell_ux / 2 - 0.03, x + params.cell_uy / 2 - 0.03,
                        str(percept.counts[i, j]), ha="right", va="top", fontsize=6, zorder=5,
                        bbox={"facecolor": "white", "alpha": 0.85, "lw": 0, "pad": 0.8})  # fmt: skip
    table = percept.sectors
    for k, bisector in enumerate(table.bisector):
        half = params.sector_angle_deg / 2
        start = 90 + np.degrees(bisector) - half
        ax.add_patch(Wedge((0, 0), percept.reach, start, start + 2 * half, fill=False,
                           ls="--", lw=0.6, edgecolor="tab:blue"))  # fmt: skip
        if table.count[k]:
            r = table.mean_range[k]
            ax.plot(-r * np.sin(bisector), r * np.cos(bisector), "o", color="tab:blue", ms=4)
    arrows = (
        (percept.repulsion, "tab:red", "repulsion (eq. 3-4)"),
        (pull, "tab:green", "attraction (eq. 5)"),
        (total, "black", f"resultant -> v={v:.2f} m/s, w={w:.2f} rad/s"),
    )
    for vector, colour, label in arrows:
        ax.annotate("", xy=(-vector[1], vector[0]), xytext=(0, 0),
                    arrowprops={"arrowstyle": "->", "color": colour, "lw": 2})  # fmt: skip
        ax.plot([], [], color=colour, lw=2, label=label)
    ax.plot(percept.sonar_points[:, 1] * -1, percept.sonar_points[:, 0], "x", color="tab:orange",
            label="sonar echoes")  # fmt: skip
    ax.add_patch(Rectangle((-params.footprint_width / 2, -params.footprint_length / 2),
                           params.footprint_width, params.footprint_length, fill=False, lw=1.5))  # fmt: skip
    ax.set_xlim(-params.grid_rx - 0.5, params.grid_rx + 0.5)
    ax.set_ylim(-1.0, params.grid_ry + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("-y (to the right) [m]")
    ax.set_ylabel("x (forward) [m]")
    ax.set_title("Kinect frame: points, 8x8 grid (red: >= alpha points), sectors (dashed), forces")
    ax.legend(loc="lower left", fontsize=7)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path

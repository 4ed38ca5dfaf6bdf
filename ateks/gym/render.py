"""The environment's ``rgb_array`` frame: the world from above, the chair's true footprint, what
it senses (world frame, through its pose estimate) and the leg's control points and goal."""

from __future__ import annotations

import numpy as np

from ateks.geometry import Pose2D
from ateks.learned.legs import LegTarget
from ateks.perception import PerceptionParams
from ateks.sim.world import WorldFile

#: The frame's size [pixels] and how much of the world round the chair it shows [m].
SIZE, SPAN = 400, 8.0


def top_down(world: WorldFile, pose: Pose2D, perception: PerceptionParams, sensed: np.ndarray,
             target: LegTarget | None) -> np.ndarray:  # fmt: skip
    """An (SIZE, SIZE, 3) uint8 image centred on the chair, ``SPAN`` metres across."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from ateks.record.worldmap import draw_world

    fig = plt.figure(figsize=(SIZE / 100, SIZE / 100), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1))
    try:
        draw_world(ax, world, epsilon=None, labels=False)
        half_l, half_w = perception.footprint_length / 2, perception.footprint_width / 2
        corners = pose.to_parent(np.array([(half_l, half_w), (-half_l, half_w), (-half_l, -half_w), (half_l, -half_w)]))
        ax.add_patch(Polygon(corners, closed=True, facecolor="tab:orange", edgecolor="black", alpha=0.8))
        ax.plot([pose.x, pose.x + half_l * np.cos(pose.theta)], [pose.y, pose.y + half_l * np.sin(pose.theta)], color="black")
        if len(sensed):
            ax.scatter(sensed[:, 0], sensed[:, 1], s=2, color="tab:red")
        if target is not None:
            ax.plot(*np.array([*target.points, target.goal]).T, "o--", color="tab:purple", markersize=4)
        ax.set_xlim(pose.x - SPAN / 2, pose.x + SPAN / 2)
        ax.set_ylim(pose.y - SPAN / 2, pose.y + SPAN / 2)
        ax.set_axis_off()
        fig.canvas.draw()
        return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    finally:
        plt.close(fig)

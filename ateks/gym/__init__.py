"""Gymnasium environments of ATEKS legs, registered on import (Gymnasium 1.x has no plugin
entry points): ``gymnasium.make("ateks.gym:ateks/Doorway-v0")`` works from a fresh interpreter.

- ``ateks/Doorway-v0``: doorway_passing legs of generated office floors;
- ``ateks/Corridor-v0``: follow_corridor legs of generated office floors;
- ``ateks/Room-v0``: move_in_room legs of generated clutter rooms.

Keyword arguments of ``make`` go to :class:`ateks.gym.env.LegEnv` (world family and options,
Kinect resolution, the other behaviors' profile, the episode's length).
"""

from __future__ import annotations

import gymnasium

#: Each registered id and the leg kind its episodes fly.
ENVIRONMENTS = {"ateks/Doorway-v0": "doorway_passing", "ateks/Corridor-v0": "follow_corridor",
                "ateks/Room-v0": "move_in_room"}  # fmt: skip

for _id, _leg in ENVIRONMENTS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="ateks.gym.env:LegEnv", kwargs={"leg": _leg})

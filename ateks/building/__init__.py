"""The building graph (rooms, corridors, doors and nodes derived from a world) and the missions
planned on it from a goal (:mod:`ateks.building.goals`)."""

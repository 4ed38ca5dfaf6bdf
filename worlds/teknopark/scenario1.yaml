# yaml-language-server: $schema=../../schemas/scenario.schema.json
# The paper's Scenario 1: from node 1 in room A, through door A, along the corridor, through door E
# and across the cluttered room E to node 6.
name: scenario1
description: Room A -> door A -> corridor -> door E -> cluttered room E (nodes 1 to 6)
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: 1, theta_deg: 45}
time_limit: 300
mission:
  - {kind: move_in_room, node: 2}
  - {kind: doorway_passing, door: door-a, perception: {epsilon: 0.1}}
  - {kind: turn}                                  # toward the next leg's goal
  - {kind: follow_corridor, corridor: main, node: 4}
  - {kind: turn}                                  # Fig. 10: face the door before passing it
  - {kind: doorway_passing, door: door-e, perception: {epsilon: 0.1}}
  - {kind: move_in_room, node: 6, max_distance: 1.2}

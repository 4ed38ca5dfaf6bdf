# yaml-language-server: $schema=../../schemas/scenario.schema.json
# Scenario 1 flown with the user chart: in the corridor the user asks to go home, and the chair
# retraces its way (turn, corridor back to door A, door A, room A) to node 1, where it started.
name: scenario4
description: Scenario 1 with a go_home in the corridor (33 s); the chair flies back to node 1
world: world.yaml
chart: ../../statecharts/ateks_user.yaml
seed: 0
start: {node: 1, theta_deg: 45}
time_limit: 300
events:
  - {at: 33.0, event: go_home}
mission:
  - {kind: move_in_room, node: 2}
  - {kind: doorway_passing, door: door-a}
  - {kind: turn}                                  # toward the next leg's goal
  - {kind: follow_corridor, corridor: main, node: 4}
  - {kind: turn}                                  # Fig. 10: face the door before passing it
  - {kind: doorway_passing, door: door-e}
  - {kind: move_in_room, node: 6}

# yaml-language-server: $schema=../../schemas/scenario.schema.json
# Scenario 1 among people: someone walks down the corridor toward the chair, someone walks the
# same way ahead of it more slowly, and someone steps out of door C and walks west along the
# corridor as the chair follows it.
name: scenario5
description: Scenario 1 (nodes 1 to 6) with an oncoming walker, a slower one ahead, one out of door C
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: 1, theta_deg: 45}
time_limit: 300
mission:
  - {kind: move_in_room, node: 2}
  - {kind: doorway_passing, door: door-a, perception: {epsilon: 0.1}}
  - {kind: turn}
  - {kind: follow_corridor, corridor: main, node: 4}
  - {kind: turn}
  - {kind: doorway_passing, door: door-e, perception: {epsilon: 0.1}}
  - {kind: move_in_room, node: 6, max_distance: 1.2}
people:
  - {name: oncoming, route: [[23.0, 7.4], [1.0, 7.4]], speed: 1.1, start_time: 10}
  - {name: ahead, route: [[5.5, 6.8], [23.0, 6.8]], speed: 0.45, start_time: 18}
  - {name: door-c, route: [[18.0, 4.5], [18.0, 7.0], [1.0, 7.0]], speed: 1.1, start_time: 15}

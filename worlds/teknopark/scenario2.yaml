# yaml-language-server: $schema=../../schemas/scenario.schema.json
# The paper's Scenario 2: from node 7 in room F, through door F, west along the corridor, through
# door C, past the table in room C (whose leg triggers collision avoidance) and parking at node 13.
name: scenario2
description: Room F -> door F -> corridor -> door C -> past table C -> park by the wall (nodes 7 to 13)
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: 7, theta_deg: -70}
time_limit: 300
mission:
  - {kind: move_in_room, node: 8}
  - {kind: doorway_passing, door: door-f, perception: {epsilon: 0.1}}
  - {kind: turn}
  - {kind: follow_corridor, corridor: main, toward: start, node: 10}
  - {kind: turn}                                  # face door C before passing it
  - {kind: doorway_passing, door: door-c, perception: {epsilon: 0.1}}         # ends at node 11
  # Past the leg of table C. The paper's run shows collision avoidance acting at the leg, so this
  # leg steers by free headings as the paper does: a planned route would keep 0.4 m clear of the
  # leg and the safety layer would never act.
  - {kind: move_in_room, node: 12, min_distance: 0.4, params: {move_in_room: {route: false}}}
  - {kind: move_in_room, node: 13, park: outer, park_gap: 0.3, min_distance: 0.1, max_distance: 1.0}

# yaml-language-server: $schema=../../schemas/world.schema.json
# Three rooms for replanning: room A (south-west) opens straight into room C (south-east) through
# door-ac, and both open into room B (north) through door-ab and door-bc. A crate stands just
# behind door-ac in room C: the plan knows walls and doors, not crates, so a goal in room C is
# planned through door-ac, the pass finds it blocked, and the planner routes through room B.
name: blocked_door
description: two ways from room A to room C; the short one is blocked behind its door
walls:
  - name: outer
    thickness: 0.2
    points: [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]
  - {name: middle, points: [[0, 5], [10, 5]]}
  - {name: a-c, points: [[5, 0], [5, 5]]}
doors:
  - {name: door-ab, center: [2.5, 5.0], width: 0.95}
  - {name: door-bc, center: [7.5, 5.0], width: 0.95}
  - {name: door-ac, center: [5.0, 2.5], width: 0.95}
boxes:
  - {name: crate, center: [5.45, 2.5], size: [0.4, 0.8], z: [0, 0.8]}
nodes:
  start: [1.5, 2.5]
  goal: [8.5, 2.5]

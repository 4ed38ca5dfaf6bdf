# yaml-language-server: $schema=../schemas/scenario.schema.json
# The paper's Scenario 1 (worlds/teknopark/scenario1.yaml) with both door legs flown by the PPO
# policy examples/train_doorway.py trained (examples/doorway.onnx); the chart's safety region
# watches it. docs/learning.md says what it reached.
name: doorway-learned
description: Scenario 1 with a learned Doorway Passing (room A -> door A -> corridor -> door E -> room E)
world: ../worlds/teknopark/world.yaml
chart: doorway_learned_chart.yaml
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

# yaml-language-server: $schema=../../schemas/scenario.schema.json
# The paper's Scenario 1 as a goal: the legs are planned on the building graph (ateks plan shows
# them): room A, door A, the corridor, door E, room E to node 6.
name: scenario1_goal
description: Room A to node 6 in room E, planned from the goal
world: world.yaml
chart: ../../statecharts/ateks.yaml
annotations: annotations.yaml
seed: 0
start: {node: 1, theta_deg: 45}
time_limit: 300
goal: {node: 6}

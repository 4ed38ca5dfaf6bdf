# yaml-language-server: $schema=../../schemas/scenario.schema.json
# The paper's Scenario 2 as a goal: from room F to node 13 in room C, parked beside the outer wall.
name: scenario2_goal
description: Room F to node 13 in room C, parked beside the outer wall, planned from the goal
world: world.yaml
chart: ../../statecharts/ateks.yaml
annotations: annotations.yaml
seed: 0
start: {node: 7, theta_deg: -70}
time_limit: 300
goal: {node: 13, park: outer}

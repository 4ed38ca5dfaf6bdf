# yaml-language-server: $schema=../../schemas/scenario.schema.json
# A goal in room C: planned through door-ac, found blocked, planned again through room B.
name: blocked_door
description: room A to room C; door-ac is blocked, so the chair replans through room B
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: start, theta_deg: 0}
time_limit: 300
goal: {node: goal}

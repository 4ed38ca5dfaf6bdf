# yaml-language-server: $schema=../../schemas/scenario.schema.json
# "Go to the dining room": a goal mission on the imported AWS small house, planned on its
# building graph with the names in annotations.yaml (ateks plan shows the legs).
name: house_to_dining_room
description: living room to the dining room of the AWS small house, planned from the goal
world: world.yaml
chart: ../../statecharts/ateks.yaml
annotations: annotations.yaml
seed: 0
start: {x: -6.0, y: -2.5, theta_deg: 0}
time_limit: 300
goal: {room: dining_room}

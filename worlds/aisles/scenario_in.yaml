# yaml-language-server: $schema=../../schemas/scenario.schema.json
# Into a 1.1 m aisle: from the lobby, facing away, to the far end of the west aisle. The chair turns
# where the floor is wide enough, then drives straight in.
name: aisle_in
description: lobby to the end of a 1 m dead-end aisle, planned from the goal
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: lobby, theta_deg: 180}
time_limit: 200
goal: {node: aisle-west-end}

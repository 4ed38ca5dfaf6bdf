# yaml-language-server: $schema=../../schemas/scenario.schema.json
# Out of a 1 m dead-end aisle: the chair faces the dead end and cannot turn round in the aisle,
# so it backs out into the open floor, turns there, and drives on to the east of the shop.
name: aisle_out
description: from the end of a 1 m dead-end aisle, facing the dead end, to the shop's east side
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: aisle-east-end, theta_deg: -90}
time_limit: 200
goal: {node: east}

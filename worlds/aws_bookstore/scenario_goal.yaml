# yaml-language-server: $schema=../../schemas/scenario.schema.json
# A goal mission on the imported AWS bookstore: from the south tables to the centre aisle. The
# store's aisles are about 1 m wide: the leg is narrow, flown on manoeuvres (docs/goals.md).
name: bookstore_to_centre_aisle
description: south tables to the centre aisle of the AWS bookstore, planned from the goal
world: world.yaml
chart: ../../statecharts/ateks.yaml
annotations: annotations.yaml
seed: 0
start: {x: 3.0, y: -3.0, theta_deg: 180}
time_limit: 300
goal: {room: centre_aisle}

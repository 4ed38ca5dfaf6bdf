# yaml-language-server: $schema=../../schemas/annotations.schema.json
# Names for the AWS small house's building graph (`ateks graph aws_small_house/world.yaml
# --annotations worlds/aws_small_house/annotations.yaml`). The house is open-plan: its graph is one
# large region (and a nook behind the dining table's chairs), so the rooms here are places in it,
# named by our reading of the map.
rooms:
  living_room: [-6.0, -2.5]     # west, by the long sofa
  kitchen: [0.5, 0.3]           # centre, north of the L-shaped counter
  dining_room: [6.8, -2.5]      # east, south of the table and chairs
nodes:
  hall: [1.0, 2.0]

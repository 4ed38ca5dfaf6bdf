# yaml-language-server: $schema=../../schemas/annotations.schema.json
# Names for the AWS bookstore's building graph: the shop floor is one region, so these are places
# in it (our reading of the map); the round stand's inside is a region nobody reaches.
rooms:
  south_tables: [3.0, -3.0]
  centre_aisle: [-1.0, -0.9]
  north_lounge: [-0.65, 5.0]
  west_lounge: [-6.0, 6.2]

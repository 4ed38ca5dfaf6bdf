# yaml-language-server: $schema=../../schemas/annotations.schema.json
# The teknopark building graph's names (ateks graph worlds/teknopark/world.yaml --annotations
# worlds/teknopark/annotations.yaml): each room by a point inside it, as the paper names them.
rooms:
  room-a: [3.0, 3.0]
  room-b: [12.0, 3.0]
  room-c: [19.0, 3.0]
  room-d: [5.5, 11.4]
  room-e: [11.0, 11.0]
  room-f: [19.0, 11.0]

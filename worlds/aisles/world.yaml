# yaml-language-server: $schema=../../schemas/world.schema.json
# Two 1.1 m aisles between shelves, as in a bookshop: the chair (1.10 x 0.65 m) fits in them with
# 17 cm either side but cannot turn round inside one, so it must turn before it enters and back
# out of the dead-end one. The shelves are walls: the plan knows them, as an imported map does.
name: aisles
description: a shop floor with two dead-end aisles 1.1 m wide between 0.6 m shelves
walls:
  - name: outer
    thickness: 0.2
    points: [[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]]
  - {name: shelf-west, thickness: 0.6, points: [[3.0, 0.1], [3.0, 5.0]]}
  - {name: shelf-middle, thickness: 0.6, points: [[4.7, 0.1], [4.7, 5.0]]}
  - {name: shelf-east, thickness: 0.6, points: [[6.4, 0.1], [6.4, 5.0]]}
nodes:
  lobby: [1.5, 6.5]
  east: [8.3, 6.5]
  aisle-west-end: [3.85, 1.2]
  aisle-east-end: [5.55, 1.2]

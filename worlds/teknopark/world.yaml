# yaml-language-server: $schema=../../schemas/world.schema.json
# Teknopark first floor, in the spirit of the paper's Fig. 8: six rooms off a 24 m corridor.
# Units are metres; x east, y north. Every obstacle has a height band z: [z_min, z_max].
# Scenario 1 runs 1 -> 6 (room A, door A, corridor, door E, cluttered room E);
# Scenario 2 runs 7 -> 13 (room F, door F, corridor, door C, past the table in room C, parking).
name: teknopark
description: Office floor with rooms A-C south and D-F north of a 2.1 m wide corridor.

walls:
  - name: outer
    points: [[0, 0], [24, 0], [24, 14], [0, 14], [0, 0]]
    thickness: 0.2
  - name: corridor-south
    points: [[0, 6.0], [24, 6.0]]
  - name: corridor-north
    points: [[0, 8.2], [24, 8.2]]
  - name: wall-ab
    points: [[8, 0], [8, 6.0]]
  - name: wall-bc
    points: [[16, 0], [16, 6.0]]
  - name: wall-de
    points: [[8, 8.2], [8, 14]]
  - name: wall-ef
    points: [[16, 8.2], [16, 14]]

doors:
  - {name: door-a, center: [4.0, 6.0], width: 0.95}
  - {name: door-b, center: [10.0, 6.0], width: 0.95}
  - {name: door-c, center: [18.0, 6.0], width: 0.95}
  - {name: door-d, center: [4.0, 8.2], width: 0.95}
  - {name: door-e, center: [12.0, 8.2], width: 0.95}
  - {name: door-f, center: [22.0, 8.2], width: 0.95}

corridors:
  - name: main
    centerline: [[0.6, 7.1], [23.4, 7.1]]
    width: 2.1

boxes:
  # Room A
  - {name: cabinet-a, center: [0.45, 4.5], size: [0.5, 1.2], z: [0, 1.8]}
  # Room B
  - {name: shelf-b, center: [15.6, 3.5], size: [0.5, 2.0], z: [0, 2.0]}
  # Room C
  - {name: cabinet-c, center: [23.55, 4.5], size: [0.5, 1.2], z: [0, 1.8]}
  # Room E (cluttered): chairs, crates and a shelf between nodes 5 and 6
  - {name: chair-e1, center: [13.6, 10.8], size: [0.5, 0.5], z: [0, 0.9]}
  - {name: crate-e, center: [10.6, 10.2], size: [0.6, 0.6], z: [0, 0.6]}
  - {name: shelf-e, center: [15.65, 10.5], size: [0.4, 1.6], z: [0, 2.0]}
  - {name: chair-e2, center: [11.1, 13.3], size: [0.5, 0.5], z: [0, 0.9]}
  - {name: chair-e3, center: [12.2, 12.7], size: [0.45, 0.45], z: [0, 0.9]}
  # Room F
  - {name: sofa-f, center: [18.5, 12.9], size: [2.0, 0.9], z: [0, 0.5]}

cylinders:
  - {name: bin-a, center: [7.5, 5.4], radius: 0.2, z: [0, 0.5]}
  - {name: plant-e, center: [15.0, 11.9], radius: 0.25, z: [0, 1.2]}
  - {name: bin-e, center: [11.8, 11.6], radius: 0.2, z: [0, 0.5]}
  - {name: bin-e2, center: [14.1, 9.9], radius: 0.2, z: [0, 0.5]}
  - {name: pillar, center: [0.45, 7.1], radius: 0.15, z: [0, 2.5]}

tables:
  - {name: desk-a, center: [6.5, 1.2], size: [1.4, 0.7]}
  - {name: table-b, center: [12.0, 2.5], size: [1.8, 0.9]}
  - {name: table-c, center: [18.4, 2.8], size: [1.2, 0.8]}
  - {name: table-d, center: [5.5, 12.0], size: [1.6, 0.8]}
  - {name: table-e, center: [9.4, 12.6], size: [1.6, 0.8]}
  - {name: table-f, center: [23.0, 11.0], size: [0.8, 1.2]}

glass:
  - {name: glass-d, points: [[1.0, 11.0], [3.0, 11.0]], z: [0, 2.0]}
  - {name: glass-b, points: [[9.0, 4.2], [9.0, 5.4]], z: [0, 2.0]}

nodes:
  1: [1.5, 1.5]
  2: [4.0, 4.4]
  3: [4.0, 7.1]
  4: [12.0, 7.1]
  5: [12.0, 9.4]
  6: [14.3, 12.9]
  7: [21.0, 12.3]
  8: [22.0, 9.6]
  9: [22.0, 7.1]
  10: [18.0, 7.1]
  11: [18.0, 4.9]
  12: [20.6, 2.4]
  13: [22.9, 1.8]
  14: [11.5, 4.3]                 # room B, for the tutorial's mission

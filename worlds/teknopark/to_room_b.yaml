# The tutorial's mission (docs/tutorial.md): from node 4 in the corridor into room B.
name: to_room_b
world: world.yaml
chart: ../../statecharts/ateks.yaml
seed: 0
start: {node: 4, theta_deg: 180}
time_limit: 120
mission:
  - {kind: follow_corridor, corridor: main, toward: start, door: door-b}   # stop level with door B
  - {kind: turn}                                                          # face the door
  - {kind: doorway_passing, door: door-b}
  - {kind: move_in_room, node: 14}

# yaml-language-server: $schema=../../schemas/scenario.schema.json
# Scenario 1 flown with the user chart: the user stops the chair in the corridor for 5 s and
# resumes it; the corridor leg carries on from where it was (deep history), it does not restart.
name: scenario3
description: Scenario 1 with a user stop in the corridor (33 s) and a resume 5 s later
world: world.yaml
chart: ../../statecharts/ateks_user.yaml
seed: 0
start: {node: 1, theta_deg: 45}
time_limit: 300
events:
  - {at: 33.0, event: user_stop}
  - {at: 38.0, event: resume}
mission:
  - {kind: move_in_room, node: 2}
  - {kind: doorway_passing, door: door-a}
  - {kind: turn}                                  # toward the next leg's goal
  - {kind: follow_corridor, corridor: main, node: 4}
  - {kind: turn}                                  # Fig. 10: face the door before passing it
  - {kind: doorway_passing, door: door-e}
  - {kind: move_in_room, node: 6}

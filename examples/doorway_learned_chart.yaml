# yaml-language-server: $schema=../schemas/chart.schema.json
# statecharts/ateks.yaml with the Doorway Passing compound flown by a learned policy
# (docs/learning.md). Written by ateks.gym.chart.stand_in_chart; tests/gym/test_example.py
# checks that it still is what that function writes.
chart: ateks
description: ATEKS high-level controller (Fig. 5) with a collision-avoidance safety
  region (doorway_passing by learned_policy)
parallel: true
states:
  mission:
    description: Mission
    initial: start_mission
    states:
      start_mission:
        description: Start Mission
        behavior: start_mission
        outcomes:
          mission_started: decide
      decide:
        description: Decide
        behavior: decide
        outcomes:
          start_turn: turn
          start_move_in_room: move_in_room
          start_doorway_passing: doorway_passing
          start_follow_corridor: follow_corridor
          target_reached: mission_accomplished
      turn:
        description: Turn
        behavior: turn
        timeout: 60
        outcomes:
          turn_accomplished: decide
          timeout: mission_failed
      move_in_room:
        description: Move In Room
        initial: approach
        timeout: 240
        states:
          approach:
            description: Approach
            behavior: move_in_room
            outcomes:
              move_in_room_accomplished: room_done
              start_parking: parking
              no_progress: mission_failed
          parking:
            description: Parking
            behavior: parking
            timeout: 90
            outcomes:
              parking_accomplished: room_done
              timeout: mission_failed
          room_done:
            final: true
        outcomes:
          done: decide
          timeout: mission_failed
      doorway_passing:
        description: Doorway Passing (a learned policy)
        behavior: learned_policy
        params:
          leg: doorway_passing
          model: doorway.onnx
        timeout: 60.0
        outcomes:
          doorway_passing_accomplished: decide
          timeout:
          - target: replan
            when: mission.replans_left > 0
          - target: mission_failed
      replan:
        description: Replan (shut the failed door, plan the rest of the goal mission
          again)
        behavior: replan
        outcomes:
          replanned: decide
          no_route: mission_failed
      follow_corridor:
        description: Follow Corridor
        behavior: follow_corridor
        timeout: 240
        outcomes:
          follow_corridor_accomplished: decide
          timeout: mission_failed
      mission_accomplished:
        description: Mission Accomplished
        final: true
      mission_failed:
        description: Mission Failed (a behavior timed out)
        final: true
        result: failure
  people:
    description: People (give way to someone whose path meets the chair's)
    priority: 50
    initial: people_clear
    states:
      people_clear:
        description: No one in the way
        behavior: yield_to_people
        params:
          mode: watch
        outcomes:
          give_way: giving_way
      giving_way:
        description: Giving way (follow someone ahead, or wait while someone passes)
        behavior: yield_to_people
        params:
          mode: yield
        timeout: 30
        outcomes:
          way_clear: people_clear
          timeout: stuck_behind_people
      stuck_behind_people:
        description: Gave way for 30 s and the way never cleared
        final: true
        result: failure
  safety:
    description: Safety
    priority: 100
    initial: watching
    states:
      watching:
        description: Watching
        behavior: collision_avoidance
        params:
          mode: watch
        outcomes:
          collision_imminent: avoiding
      avoiding:
        description: Collision Avoidance
        behavior: collision_avoidance
        params:
          mode: avoid
        timeout: 15
        outcomes:
          path_clear: watching
          timeout: escaping
      escaping:
        description: Escape (back out the way the chair came)
        behavior: collision_avoidance
        params:
          mode: escape
        timeout: 20
        outcomes:
          path_clear: watching
          escape_failed: safety_failed
          timeout: safety_failed
      safety_failed:
        description: Safety failed (no safe motion clears the way)
        final: true
        result: failure

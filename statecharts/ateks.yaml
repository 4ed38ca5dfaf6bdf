# The paper's Fig. 5 finite state machine as a hierarchical chart, plus a parallel safety region.
#
# mission: Start Mission -> Decide -> {Turn | Move In Room | Doorway Passing | Follow Corridor}
#          -> Decide ... -> Mission Accomplished. Move In Room is compound: it approaches its node
#          and, when the leg asks for it, parks (the paper's Parking sub-state).
# safety:  collision avoidance watches every reading against the active leg's minimum distance and,
#          when one is violated, takes over with a higher priority until the way is clear.
chart: ateks
description: ATEKS high-level controller (Fig. 5) with a collision-avoidance safety region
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
        description: Doorway Passing
        behavior: doorway_passing
        timeout: 120
        outcomes:
          doorway_passing_accomplished: decide
          timeout: mission_failed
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
  safety:
    description: Safety
    initial: watching
    states:
      watching:
        description: Watching
        behavior: collision_avoidance
        params: {mode: watch}
        outcomes:
          collision_imminent: avoiding
      avoiding:
        description: Collision Avoidance
        behavior: collision_avoidance
        params: {mode: avoid}
        outcomes:
          path_clear: watching

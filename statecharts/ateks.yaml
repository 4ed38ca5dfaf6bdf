# yaml-language-server: $schema=../schemas/chart.schema.json
# The paper's Fig. 5 finite state machine as a hierarchical chart, plus a parallel safety region.
#
# mission: Start Mission -> Decide -> {Turn | Move In Room | Doorway Passing | Follow Corridor}
#          -> Decide ... -> Mission Accomplished. Move In Room is compound: it approaches its node
#          and, when the leg asks for it, parks (the paper's Parking sub-state). Doorway Passing is
#          compound too: approach, align, pass, back out (and align again), each with a timeout.
#          A mission planned from a goal (`goal:` in the scenario) that gives up on a door replans:
#          the door is shut in the building graph and the rest of the legs planned again from
#          where the chair is, up to the planner's bound; a hand-written mission fails there.
# safety:  collision avoidance watches every reading against the active leg's minimum distance and,
#          when one is violated, takes over with a higher priority until the way is clear; when that
#          takes too long it backs out the way the chair came, and fails the mission if even that
#          is not safe.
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
        description: Doorway Passing
        initial: door_approach
        timeout: 180
        states:
          door_approach:
            description: Approach the near control point
            behavior: doorway_passing
            params: {phase: approach}
            timeout: 60
            outcomes:
              at_control_point: door_align
              timeout:
                - {target: replan, when: "mission.replans_left > 0"}
                - {target: mission_failed}
          door_align:
            description: Align on the door axis, outside the frame
            behavior: doorway_passing
            params: {phase: align}
            timeout: 30
            outcomes:
              aligned: door_pass
              timeout: door_back_out
          door_pass:
            description: Pass along the axis, never turning in place
            behavior: doorway_passing
            params: {phase: pass}
            timeout: 40
            outcomes:
              doorway_passing_accomplished: door_done
              misaligned: door_back_out
              blocked: door_back_out
              timeout: door_back_out
          door_back_out:
            description: Back out to the near control point
            behavior: doorway_passing
            params: {phase: back_out}
            timeout: 30
            outcomes:
              backed_out: door_align
              gave_up:
                - {target: replan, when: "mission.replans_left > 0"}
                - {target: mission_failed}
              timeout: mission_failed
          door_done:
            final: true
        outcomes:
          done: decide
          timeout: mission_failed
      replan:
        description: Replan (shut the failed door, plan the rest of the goal mission again)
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
    priority: 50       # above the mission, below the safety layer
    initial: people_clear
    states:
      people_clear:
        description: No one in the way
        behavior: yield_to_people
        params: {mode: watch}
        outcomes:
          give_way: giving_way
      giving_way:
        description: Giving way (follow someone ahead, or wait while someone passes)
        behavior: yield_to_people
        params: {mode: yield}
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
    priority: 100      # outranks every mission state's behavior (they default to 0)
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
        timeout: 15
        outcomes:
          path_clear: watching
          timeout: escaping
      escaping:
        description: Escape (back out the way the chair came)
        behavior: collision_avoidance
        params: {mode: escape}
        timeout: 20
        outcomes:
          path_clear: watching
          escape_failed: safety_failed
          timeout: safety_failed
      safety_failed:
        description: Safety failed (no safe motion clears the way)
        final: true
        result: failure

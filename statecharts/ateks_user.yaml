# yaml-language-server: $schema=../schemas/chart.schema.json
# The paper's chart (statecharts/ateks.yaml) with a user who can stop and resume the chair.
#
# mission: the paper's states sit in `flying`, a compound with deep history: `user_stop` leaves
#          it for `paused` (the chair brakes to a stop and holds), `resume` re-enters it where it
#          was: the same state, the same behavior instance carrying on with its progress.
#          `go_home` replaces the rest of the mission with the way back to the start node
#          (the legs flown so far, retraced) and flies it from Decide. A goal mission replans
#          around a door that fails, as in the paper chart.
# user:    mirrors what the user asked for (riding or stopped) and owns `emergency`, which ends
#          the run in a failed state whatever the mission is doing.
# safety:  the paper chart's collision-avoidance region, unchanged.
#
# Send the events from a scenario's timeline (worlds/teknopark/scenario3.yaml), from the CLI
# (`ateks run S --event 20:user_stop`) or from code (`Runner.send("user_stop")`).
chart: ateks_user
description: ATEKS controller (Fig. 5) with user stop, resume and emergency, and the safety region
parallel: true
states:
  mission:
    description: Mission
    initial: flying
    states:
      flying:
        description: Flying the mission (the paper's Fig. 5)
        history: deep          # resume: back to the very state (and behavior) it left
        initial: start_mission
        on: {user_stop: paused, go_home: heading_home}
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
      paused:
        description: Paused by the user (the chair brakes to a stop)
        behavior: hold
        on: {resume: flying, go_home: heading_home}
      heading_home:
        description: Plan the way back to the start
        behavior: go_home
        outcomes:
          home_planned: decide   # into flying afresh at Decide, not through its history
      mission_accomplished:
        description: Mission Accomplished
        final: true
      mission_failed:
        description: Mission Failed (a behavior timed out)
        final: true
        result: failure
  user:
    description: User commands
    initial: riding
    states:
      riding:
        description: Riding (the user lets the mission run)
        behavior: listen
        on: {user_stop: stopped, emergency: emergency_stopped}
      stopped:
        description: Stopped by the user
        behavior: listen
        on: {resume: riding, emergency: emergency_stopped}
      emergency_stopped:
        description: Emergency stop (the user ended the run)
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

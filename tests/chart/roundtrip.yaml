chart: roundtrip
parallel: true
data: {tries: 0}
states:
  mission:
    initial: flying
    states:
      flying:
        history: deep
        initial: start_mission
        on: {user_stop: paused}
        states:
          start_mission:
            behavior: start_mission
            outcomes: {mission_started: decide}
          decide:
            behavior: decide
            outcomes:
              start_turn: turn
              start_move_in_room: room
              start_doorway_passing: turn
              start_follow_corridor: turn
              target_reached: accomplished
          turn:
            behavior: turn
            outcomes:
              turn_accomplished:
                - {target: turn, when: "data.tries < 2", set: {tries: "data.tries + 1"}}
                - {target: decide, set: {tries: 0}}
          room:
            initial: approach
            states:
              approach:
                behavior: move_in_room
                outcomes: {move_in_room_accomplished: room_done, start_parking: parking, no_progress: failed}
              parking:
                behavior: parking
                outcomes: {parking_accomplished: room_done}
              room_done: {final: true}
            outcomes: {done: decide}
      paused:
        behavior: hold
        on: {resume: flying}
      accomplished: {final: true}
      failed: {final: true, result: failure}
  user:
    initial: riding
    states:
      riding:
        behavior: listen
        on: {user_stop: stopped}
      stopped:
        behavior: listen
        on: {resume: riding}

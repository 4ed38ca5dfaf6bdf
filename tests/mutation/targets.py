"""What is mutated, and which tests judge each module's mutants (fast ones first: ``-x`` stops at
the first failure, so a killed mutant costs the first failing test only)."""

from __future__ import annotations

from pathlib import Path

#: Report groups and the source files in them (relative to the checkout): a pattern or several.
GROUPS: dict[str, str | tuple[str, ...]] = {
    "perception": "ateks/perception/*.py",
    "chart": "ateks/chart/*.py",
    "runner": "ateks/runner.py",
    "yamlsource": "ateks/files/yamlsource.py",
    "navigation": "ateks/navigation/*.py",
    "cli": "ateks/cli/*.py",
    "people": ("ateks/sim/people.py", "ateks/sim/walkers.py", "ateks/sim/stepping_aside.py"),
    "behaviors": "behaviors/*.py",
    "ros": "ateks/ros/*.py",
    "scenario": "ateks/scenario.py",
    "obstacles": "ateks/sim/obstacles.py",
    "gym": ("ateks/gym/*.py", "ateks/learned/*.py", "ateks/bench/learned.py", "ateks/bench/gym.py"),
    "plan": "ateks/plan.py",
}

_CHART = ["tests/chart/test_expr.py", "tests/chart/test_language_errors.py",
          "tests/chart/test_chart_errors.py", "tests/chart/test_events_and_data.py",
          "tests/chart/test_include.py", "tests/chart/test_diagram.py", "tests/chart/test_scxml.py",
          "tests/chart/test_runner.py", "tests/chart/test_plugins.py",
          "tests/test_mission_and_scenario.py", "tests/test_scenario_events.py",
          "tests/test_docs.py"]  # fmt: skip

#: Tests per source file (a file not listed takes its group's default).
TESTS = {
    "perception": ["tests/perception", "tests/test_sensing_boundary.py", "tests/test_docs.py"],
    "ateks/perception/memory.py": ["tests/perception", "tests/behaviors/test_hazards.py",
                                   "tests/test_sensing_boundary.py", "tests/test_docs.py"],
    "ateks/perception/clearance.py": ["tests/perception/test_clearance.py", "tests/perception",
                                      "tests/behaviors/test_collision_avoidance.py", "tests/test_sensing_boundary.py"],
    "ateks/perception/plan_walls.py": ["tests/perception/test_plan_walls.py",
                                       "tests/behaviors/test_doorway_passing.py"],
    "plan": ["tests/building/test_plan.py", "tests/building/test_graph.py", "tests/test_sensing_boundary.py",
             "tests/test_routing.py", "tests/gym/test_safety_region.py"],
    "ateks/perception/movers.py": ["tests/perception/test_movers.py",
                                   "tests/behaviors/test_yield_to_people.py",
                                   "tests/behaviors/test_people_cases.py"],
    "chart": _CHART,
    "runner": ["tests/chart/test_runner.py", "tests/chart/test_events_and_data.py",
               "tests/test_scenario_events.py", "tests/test_faults.py",
               "tests/test_mission_and_scenario.py", "tests/test_hostile_inputs.py",
               "tests/behaviors/test_people_cases.py"],
    "yamlsource": ["tests/test_hostile_inputs.py", "tests/chart/test_chart_errors.py",
                   "tests/sim/test_world_files.py", "tests/test_mission_and_scenario.py"],
    "navigation": ["tests/test_routing.py", "tests/test_lattice.py", "tests/test_tracking.py",
                   "tests/test_manoeuvring.py", "tests/test_localization.py",
                   "tests/behaviors/test_move_in_room.py"],
    "cli": ["tests/test_cli_conventions.py", "tests/test_catalog.py", "tests/test_hostile_inputs.py",
            "tests/test_warmup.py", "tests/chart/test_chart_errors.py", "tests/chart/test_diagram.py",
            "tests/chart/test_scxml.py", "tests/test_mission_and_scenario.py", "tests/test_sweep.py",
            "tests/test_generate.py", "tests/test_rosmap_import.py", "tests/test_overrides.py",
            "tests/test_profiles.py", "tests/scenarios/test_run_outputs.py"],
    "people": ["tests/sim/test_people.py", "tests/behaviors/test_yield_to_people.py"],
    "ros": ["tests/ros/test_messages.py", "tests/ros/test_bag_out.py", "tests/ros/test_cli_bag.py",
            "tests/ros/test_replay.py"],
    "scenario": ["tests/test_mission_and_scenario.py", "tests/test_hostile_inputs.py",
                 "tests/test_scenario_events.py", "tests/test_faults.py", "tests/sim/test_people.py"],
    "obstacles": ["tests/sim/test_obstacles.py", "tests/sim/test_world_files.py",
                  "tests/test_mission_and_scenario.py", "tests/sim/test_sensors.py"],
    "gym": ["tests/gym/test_layout.py", "tests/gym/test_episodes.py", "tests/gym/test_learned_policy.py",
            "tests/gym/test_env.py", "tests/gym/test_benches.py", "tests/gym/test_safety_region.py",
            "tests/gym/test_example.py"],
    "ateks/cli/replay.py": ["tests/ros/test_cli_bag.py", "tests/ros/test_replay.py"],
    "behaviors": ["tests/behaviors", "tests/test_docs.py"],
    "behaviors/learned_policy.py": ["tests/gym/test_learned_policy.py", "tests/test_docs.py"],
    "behaviors/yield_to_people.py": ["tests/behaviors/test_yield_to_people.py", "tests/test_docs.py"],
    "behaviors/turn.py": ["tests/behaviors/test_turn.py", "tests/chart/test_runner.py", "tests/test_docs.py"],
    "behaviors/follow_corridor.py": ["tests/behaviors/test_follow_corridor.py", "tests/test_docs.py"],
    "behaviors/collision_avoidance.py": ["tests/behaviors/test_collision_avoidance.py",
                                         "tests/behaviors/test_robustness.py", "tests/gym/test_safety_region.py",
                                         "tests/test_docs.py"],
    "behaviors/navigation.py": ["tests/behaviors/test_turn.py", "tests/behaviors/test_doorway_phases.py",
                                "tests/behaviors/test_follow_corridor.py", "tests/behaviors/test_move_in_room.py"],
    "behaviors/plan_wall_guard.py": ["tests/behaviors/test_collision_avoidance.py", "tests/gym/test_safety_region.py",
                                     "tests/behaviors/test_doorway_passing.py"],
    "behaviors/doorway_passing.py": ["tests/behaviors/test_doorway_passing.py",
                                    "tests/behaviors/test_doorway_phases.py", "tests/test_docs.py"],
    "behaviors/move_in_room.py": ["tests/behaviors/test_move_in_room.py",
                                  "tests/behaviors/test_robustness.py", "tests/test_docs.py"],
    "behaviors/parking.py": ["tests/behaviors/test_parking_planner.py",
                             "tests/behaviors/test_parking.py", "tests/test_docs.py"],
    "behaviors/decide.py": ["tests/chart/test_runner.py", "tests/test_mission_and_scenario.py",
                            "tests/test_docs.py"],
    "behaviors/start_mission.py": ["tests/chart/test_runner.py", "tests/test_docs.py"],
    "behaviors/hold.py": ["tests/scenarios/test_user_commands.py", "tests/test_docs.py"],
    "behaviors/listen.py": ["tests/scenarios/test_user_commands.py", "tests/test_docs.py"],
    "behaviors/go_home.py": ["tests/scenarios/test_user_commands.py",
                             "tests/test_mission_and_scenario.py", "tests/test_docs.py"],
}  # fmt: skip


def _patterns(group: str) -> tuple[str, ...]:
    patterns = GROUPS[group]
    return (patterns,) if isinstance(patterns, str) else patterns


def group_of(path: str) -> str:
    return next(name for name in GROUPS if any(Path(path).match(p) for p in _patterns(name)))


def tests_for(path: str) -> list[str]:
    return TESTS.get(path) or TESTS[group_of(path)]


#: Not mutated: package re-exports, and the paper's Table II loop that the tests use as an oracle.
SKIPPED = {"__init__.py", "oracle.py"}


def sources(root: Path, groups: list[str] | None = None) -> list[str]:
    """Source files of the chosen groups (all by default), relative to ``root``, sorted."""
    chosen = groups or list(GROUPS)
    unknown = sorted(set(chosen) - set(GROUPS))
    if unknown:
        raise SystemExit(f"unknown module group(s) {unknown}; choose from {sorted(GROUPS)}")
    return sorted({str(p.relative_to(root)) for g in chosen for pattern in _patterns(g)
                   for p in root.glob(pattern) if p.name not in SKIPPED})  # fmt: skip

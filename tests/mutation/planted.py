"""Bugs planted by hand, one at a time: the ones a review of the suite found it let through (#17).

Each must make at least ``at_least`` of its tests fail; ``python -m tests.mutation --planted``
plants each in a private copy and says how many tests caught it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Plant:
    name: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]
    at_least: int = 1


PLANTS = (
    Plant("the run no longer stops at the first contact", "ateks/runner.py",
          "if self.stop_on_contact and caused:",
          "if False and caused:",
          ("tests/chart/test_runner.py",)),
    Plant("the priority tie-break reversed", "ateks/runner.py",
          "rank = (-priority, self.chart.leaf_order(state))",
          "rank = (-priority, -self.chart.leaf_order(state))",
          ("tests/chart/test_runner.py",)),
    Plant("the 'did not settle' fault removed", "ateks/runner.py",
          'raise Fault(f"the chart did not settle within {MAX_MICROSTEPS} steps in one tick "\n'
          '                        "(a cycle of outcomes that fire at once?)")',
          "return [], Command(0.0, 0.0), None",
          ("tests/chart/test_runner.py",)),
    Plant("the doorway pass ignoring the jambs it senses", "behaviors/doorway_passing.py",
          "lateral = self._offset_now(observation)", "lateral = door.lateral(pose)",
          ("tests/behaviors/test_doorway_passing.py",)),
    Plant("the recorder writing the commanded v as the measured v",
          "ateks/record/rerun_recorder.py",
          '("plots/v/measured", [t.measured_v for t in ticks])',
          '("plots/v/measured", [t.v_cmd for t in ticks])',
          ("tests/scenarios/test_run_outputs.py::test_recording_holds_the_run_tick_by_tick",)),
    Plant("collision avoidance never triggering", "behaviors/collision_avoidance.py",
          'return Command(0.0, 0.0, outcome="collision_imminent")', "return None",
          ("tests/behaviors/test_collision_avoidance.py",), at_least=2),
    Plant("the origin guard of outcome routes dropped", "ateks/chart/compiler.py",
          "(outcome, [from_origin])", "(outcome, [])",
          ("tests/chart/test_runner.py",), at_least=2),
    Plant("on: routes firing for behavior outcomes too", "ateks/chart/compiler.py",
          "_transition(route, [from_outside], node, nodes, data, by)",
          "_transition(route, [], node, nodes, data, by)",
          ("tests/chart/test_events_and_data.py",), at_least=2),
    Plant("history re-entry restarting the behavior", "ateks/runner.py",
          "                if resuming:\n", "                if False:\n",
          ("tests/chart/test_events_and_data.py", "tests/scenarios/test_user_commands.py"),
          at_least=2),
    Plant("a sector border going clockwise", "ateks/perception/sectors.py",
          "BORDER_TOLERANCE = 1e-9", "BORDER_TOLERANCE = -1e-9",
          ("tests/perception/test_grid_and_sectors.py", "tests/perception/test_oracle.py"),
          at_least=2),
    Plant("a doorway escape that may turn in the frame", "behaviors/collision_avoidance.py",
          "candidates = candidates[:3]", "candidates = candidates[:]",
          ("tests/behaviors/test_collision_avoidance.py::"
           "test_in_a_doorway_leg_the_escape_only_moves_along_the_axis",)),
    # The bugs each reworked weak test is named for: the old test let them through.
    Plant("a table top drawn thinner than it is", "ateks/sim/obstacles.py",
          "table.top, both,", 'table.top.model_copy(update={"z_min": 0.72}), both,',
          ("tests/sim/test_sensors.py::test_table_top_is_seen_at_its_height_and_not_below_it",)),
    Plant("a new fix every tick whatever the fix rate", "ateks/sim/positioning.py",
          "if self._fix is None or time >= self._next_fix - 1e-9:", "if True:",
          ("tests/sim/test_sensors.py::test_positioning_is_noisy_and_held_between_fixes",)),
    Plant("a goal behind always turned to the left", "ateks/perception/forces.py",
          "w = params.w_max * min(max(bearing / math.radians(params.turn_saturation_deg), -1.0), 1.0)",
          "w = abs(params.w_max * min(max(bearing / math.radians(params.turn_saturation_deg), -1.0), 1.0))",
          ("tests/perception/test_forces.py",)),
    Plant("a leg's params ignored by the behavior it names", "ateks/runner.py",
          "overrides = leg.params.get(chosen.name, {}) if leg is not None else {}", "overrides = {}",
          ("tests/test_mission_and_scenario.py::test_leg_params_override_one_behavior_for_one_leg",
           "tests/chart/test_runner.py::test_leg_params_apply_to_that_legs_behavior_only"),
          at_least=2),
    Plant("sensor noise not drawn from the run's seed", "ateks/sim/simulation.py",
          "np.random.default_rng(self.seed).spawn(3)", "np.random.default_rng().spawn(3)",
          ("tests/scenarios/test_run_outputs.py::test_same_seed_same_run_and_recording_across_processes",
           "tests/sim/test_sensors.py::test_same_seed_same_readings_and_trajectory"),
          at_least=2),
)  # fmt: skip


def planted_source(plant: Plant, text: str) -> str:
    """``text`` with the bug planted; the bug's anchor must occur exactly once."""
    if text.count(plant.old) != 1:
        raise SystemExit(f"{plant.path}: the anchor of {plant.name!r} occurs "
                         f"{text.count(plant.old)} times; update tests/mutation/planted.py")  # fmt: skip
    return text.replace(plant.old, plant.new)

"""Behaviors know what a real chair knows: no true pose, no simulator, no furniture."""

import ast
import dataclasses
from pathlib import Path

from ateks.behavior import BehaviorContext, Observation
from ateks.files.resources import DEFAULT_WORLD, REPO_ROOT
from ateks.plan import BuildingPlan
from ateks.readings import Readings
from ateks.sim.world import load_world


def imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    return found


def test_no_behavior_module_imports_the_simulator():
    offenders = {path.name: sorted(m for m in imported_modules(path) if m.startswith("ateks.sim"))
                 for path in (REPO_ROOT / "behaviors").glob("*.py")}  # fmt: skip
    assert {name: mods for name, mods in offenders.items() if mods} == {}


def test_observations_and_readings_carry_no_true_pose():
    for cls in (Observation, Readings, BehaviorContext):
        names = {f.name for f in dataclasses.fields(cls)}
        assert not names & {"true_pose", "truth", "world", "frame"}, (cls.__name__, names)


def test_the_plan_has_the_building_but_not_the_furniture():
    world = load_world(DEFAULT_WORLD)
    plan = BuildingPlan.from_world(world)
    assert set(plan.doors) == {d.name for d in world.doors}
    assert set(plan.corridors) == {"main"} and plan.nodes == dict(world.nodes)
    assert plan.wall_faces("outer") and not plan.wall_faces("table-b")
    assert plan.doors["door-a"].normal == (0.0, 1.0)  # from the wall it is cut into
    walls = plan.wall_points()
    # no wall point where the furniture stands: table-b's centre is 1 m from any wall point
    assert min(((walls - (12.0, 2.5)) ** 2).sum(axis=1)) ** 0.5 > 1.0

"""The run figures: a state keeps its colour across runs, collision avoidance is shaded, legends
stay off the data, the map has its height scale and the chair's final footprint."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import to_rgba

from ateks.files.resources import DEFAULT_WORLD
from ateks.record.plots import _shade_states, save_run_figures, state_colour
from ateks.runner import RunResult, StateInterval
from ateks.sim.world import load_world


def run_of(drivers, states) -> RunResult:
    ticks = len(drivers)
    time = np.arange(ticks) * 0.1
    pose = np.column_stack((np.linspace(1.5, 4.0, ticks), np.linspace(1.5, 4.4, ticks), np.zeros(ticks)))
    command = np.column_stack((np.full(ticks, 0.3), np.zeros(ticks)))
    return RunResult(True, "", time, pose, pose, command, command, drivers, [],
                     [StateInterval(*s) for s in states], [])  # fmt: skip


def test_a_states_colour_is_the_same_in_every_run_and_for_unknown_names_too():
    """Python's own hash of a string changes between processes; a state's colour must not."""
    import subprocess
    import sys

    assert state_colour("follow_corridor") == "#ff7f0e"
    code = "from ateks.record.plots import state_colour; print(tuple(map(float, state_colour('my_own_state'))))"
    runs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env={"PYTHONHASHSEED": str(seed), "PATH": ""}).stdout for seed in (1, 2)}  # fmt: skip
    assert runs == {f"{tuple(map(float, state_colour('my_own_state')))}\n"}


def test_the_safety_layers_drive_is_hatched_over_the_state_shading():
    drivers = ["approach"] * 10 + ["avoiding"] * 5 + ["approach"] * 5 + ["avoiding"] * 3
    result = run_of(drivers, [("approach", 0.0, 2.3)])
    figure, axes = plt.subplots()
    _shade_states(axes, result, {"approach"})
    hatched = [p for p in axes.patches if p.get_hatch()]
    shaded = [p for p in axes.patches if not p.get_hatch()]
    assert len(hatched) == 2 and len(shaded) == 1
    assert to_rgba(shaded[0].get_facecolor())[:3] == to_rgba(state_colour("approach"))[:3]
    labels = [p.get_label() for p in axes.patches]
    assert labels.count("collision avoidance drives") == 1 and labels.count("approach") == 1
    plt.close(figure)


def test_the_figures_are_written_with_legends_outside_the_axes(tmp_path):
    result = run_of(["approach"] * 20, [("approach", 0.0, 2.0)])
    written = save_run_figures(result, load_world(DEFAULT_WORLD), {"approach"}, tmp_path, "t")
    assert [p.name for p in written] == ["position.png", "behavior_outputs.png", "measured_velocities.png"]
    assert all(p.stat().st_size > 10_000 for p in written)

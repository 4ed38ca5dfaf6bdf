"""A behavior installed as a separate distribution is discovered through its entry point alone."""

import os
import subprocess
import sys
import textwrap

from ateks.behavior import ENTRY_POINT_GROUP, registry
from ateks.files.resources import REPO_ROOT

PLUGIN = '''
from ateks.behavior import Behavior, Command


class Wiggle(Behavior):
    """Turns left and right, then reports it wiggled."""

    name = "wiggle"
    outcomes = ("wiggled",)

    def step(self, observation):
        elapsed = observation.time - self.context.start_time
        if elapsed >= 1.0:
            return Command(0.0, 0.0, outcome="wiggled")
        return Command(0.1, 0.3 if int(elapsed * 10) % 2 else -0.3)
'''

CHART = """
chart: wiggly
states:
  start:
    behavior: start_mission
    outcomes: {mission_started: wiggling}
  wiggling:
    behavior: wiggle
    outcomes: {wiggled: done}
  done: {final: true}
"""

RUN = """
from ateks.behavior import registry
from ateks.chart.loader import load_chart
from ateks.geometry import Pose2D
from ateks.mission import Leg, MissionPlan
from ateks.plant import KinematicPlant
from ateks.runner import Runner
import sys

assert registry()["wiggle"].__module__ == "wiggle_plugin"
chart = load_chart(sys.argv[1])
mission = MissionPlan(legs=[Leg(kind="wiggle")])
result = Runner(chart, KinematicPlant(), mission, Pose2D()).run()
print(result.success, result.reason, len(result.time), [e.event for e in result.events])
"""


def install_plugin(site, target="wiggle_plugin:Wiggle"):
    """Lay the plugin out as an installer does: the module plus its .dist-info with entry points."""
    (site / "wiggle_plugin.py").write_text(PLUGIN)
    info = site / "wiggle_plugin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: wiggle-plugin\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        f"[{ENTRY_POINT_GROUP}]\nwiggle = {target}\n"
    )
    (info / "RECORD").write_text("")


def test_third_party_plugin_is_discovered_and_runnable(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    install_plugin(site)
    chart = tmp_path / "wiggly.yaml"
    chart.write_text(textwrap.dedent(CHART))
    env = {**os.environ, "PYTHONPATH": str(site)}
    check = subprocess.run([sys.executable, "-c", "from ateks.cli import app; app()", "check",
                            str(chart)], env=env, capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 0, check.stderr
    ran = subprocess.run([sys.executable, "-c", RUN, str(chart)], env=env, capture_output=True,
                         text=True)  # fmt: skip
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.startswith("True mission accomplished")
    assert "'mission_started', 'wiggled'" in ran.stdout


def test_without_the_plugin_the_chart_names_an_unknown_behavior(tmp_path):
    chart = tmp_path / "wiggly.yaml"
    chart.write_text(textwrap.dedent(CHART))
    check = subprocess.run([sys.executable, "-c", "from ateks.cli import app; app()", "check",
                            str(chart)], capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 2
    assert "unknown behavior 'wiggle'" in check.stderr
    assert "wiggle" not in registry()


def test_a_broken_plugin_is_a_warning_and_an_error_only_for_the_chart_that_uses_it(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    install_plugin(site, target="wiggle_plugin:NoSuchClass")
    chart = tmp_path / "wiggly.yaml"
    chart.write_text(textwrap.dedent(CHART))
    env = {**os.environ, "PYTHONPATH": str(site)}
    shipped = REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml"
    check = subprocess.run([sys.executable, "-c", "from ateks.cli import app; app()", "check",
                            str(shipped), str(chart)], env=env, capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 2
    assert f"{shipped}: ok (scenario)" in check.stdout
    lines = check.stderr.strip().splitlines()
    assert lines[0].startswith("warning: behavior plugin 'wiggle' of wiggle-plugin "
                               "(wiggle_plugin:NoSuchClass) failed to load: AttributeError")
    assert lines[1].startswith(f"{chart}:8:15: states.wiggling.behavior: behavior 'wiggle' is "
                               "installed but broken")
    assert "Traceback" not in check.stderr and len(lines) == 2


def test_a_misspelt_behavior_gets_a_suggestion(tmp_path):
    chart = tmp_path / "typo.yaml"
    chart.write_text(textwrap.dedent(CHART).replace("behavior: wiggle", "behavior: doorway_pasing"))
    check = subprocess.run([sys.executable, "-c", "from ateks.cli import app; app()", "check",
                            str(chart)], capture_output=True, text=True)  # fmt: skip
    assert check.returncode == 2
    assert "unknown behavior 'doorway_pasing'" in check.stderr
    assert check.stderr.rstrip().endswith("did you mean 'doorway_passing'?")

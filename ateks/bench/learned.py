"""``ateks bench learned``: the nav bench's missions flown twice on the same worlds, once with a
learned policy in one leg kind's state (``learned_policy``, the chart's safety region on) and once
with the built-in behavior, with the share of those legs each accomplished.

Mission ``i`` is the world of seed ``S + i`` of ``ateks bench nav`` with the same flags, so a
failure is re-flown alone by the command its line prints.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

from ateks.bench.nav import POSE_NOISE, NavCase
from ateks.learned.stand_in import accomplished

#: The learned state's timeout [s]: a policy that stalls ends the leg (the built-in door
#: compound's is 180 s, over its four phases).
LEARNED_TIMEOUT = 60.0


@dataclass(frozen=True)
class LearnedCase:
    """One mission: the nav case, the model and the leg kind it flies, and which of the two."""

    nav: NavCase
    model: Path
    leg: str
    learned: bool

    @property
    def seed(self) -> int:
        return self.nav.seed

    def command(self) -> str:
        """The command that flies this mission's pair again, alone."""
        return self.nav.command().replace("ateks bench nav", f"ateks bench learned --model {self.model} --leg {self.leg}", 1)


@dataclass(frozen=True)
class LearnedOutcome:
    case: LearnedCase
    success: bool
    contact: bool
    reason: str
    sim_time: float
    legs: int  # legs of the kind the mission started
    passed: int  # of them, accomplished


def fly(case: LearnedCase) -> LearnedOutcome:
    """Generate the case's world and fly its mission with the learned or the built-in leg."""
    from ateks.gym.chart import write_stand_in_chart
    from ateks.scenario import load_scenario
    from ateks.session import run_scenario

    generated = case.nav.generate()
    if case.nav.pose_noise:
        generated = replace(generated, scenario={**generated.scenario, "sim": {"positioning": dict(POSE_NOISE)}})
    with tempfile.TemporaryDirectory(prefix="ateks-learned-") as folder:
        options = {}
        if case.learned:
            options["chart"] = write_stand_in_chart(Path(folder) / "chart.yaml", case.leg, "learned_policy",
                                                    {"model": str(case.model.resolve())}, LEARNED_TIMEOUT)  # fmt: skip
        _, scenario_path = generated.write(Path(folder), **options)
        result, _ = run_scenario(load_scenario(scenario_path), kinect=case.nav.kinect)
    started = sum(e.event == f"start_{case.leg}" for e in result.events)
    passed = sum(e.event == accomplished(case.leg) for e in result.events)
    sim_time = float(result.time[-1]) if len(result.time) else 0.0
    return LearnedOutcome(case, result.success, bool(result.contacts), result.reason, sim_time, started, passed)


def cases(nav: list[NavCase], model: Path, leg: str) -> list[LearnedCase]:
    """Each mission twice, the learned one first."""
    return [LearnedCase(n, model, leg, learned) for n in nav for learned in (True, False)]


def summarise(outcomes: list[LearnedOutcome]) -> dict[str, float]:
    """Per side (``learned_``, ``builtin_``): missions, success, contact and leg-pass rates."""
    figures: dict[str, float] = {}
    for side, learned in (("learned", True), ("builtin", False)):
        mine = [o for o in outcomes if o.case.learned == learned]
        legs = sum(o.legs for o in mine)
        figures[f"{side}_missions"] = len(mine)
        figures[f"{side}_success_rate"] = sum(o.success for o in mine) / len(mine)
        figures[f"{side}_contact_rate"] = sum(o.contact for o in mine) / len(mine)
        figures[f"{side}_legs"] = legs
        figures[f"{side}_leg_pass_rate"] = sum(o.passed for o in mine) / legs if legs else 0.0
    return figures

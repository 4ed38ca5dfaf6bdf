"""Learned Policy: a leg flown by a policy trained in ``ateks.gym``, exported to ONNX.

It stands in for one leg kind (``leg``: doorway_passing, follow_corridor or move_in_room) in one
chart state, which routes ``<leg>_accomplished`` like the built-in state it replaces. Each tick it
builds the observation the environment gave the policy in training (``ateks.learned.layout``), runs
the model with onnxruntime and drives its (v, w), clipped to the chair's limits. The chart's safety
region watches it like any other behavior. ``ateks check`` loads the model: a missing file, one
that is not ONNX or one whose inputs are not the observation's is a located error there; a model
made for another sector or sonar count fails the leg's start with the counts it expected.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, ValidationInfo, field_validator

from ateks.behavior import BehaviorContext, Observation
from ateks.learned.onnx_policy import load_policy
from ateks.learned.stand_in import LegStandIn, StandInParams


class LearnedPolicyParams(StandInParams):
    model: Path = Field(description="ONNX model file: relative to the chart file that names it (to the working directory in a leg's params override)")

    @field_validator("model")
    @classmethod
    def _loads(cls, model: Path, info: ValidationInfo) -> Path:
        folder = (info.context or {}).get("folder")
        path = model if model.is_absolute() or folder is None else Path(folder) / model
        load_policy(path)
        return path.resolve()


class LearnedPolicy(LegStandIn):
    name = "learned_policy"
    Params = LearnedPolicyParams

    def start(self, context: BehaviorContext) -> None:
        super().start(context)
        self.policy = load_policy(self.params.model)
        problems = self.policy.problems(self.perception.sector_count, len(context.sonar_names))
        if problems:
            raise ValueError("; ".join(problems))

    def act(self, seen, observation: Observation) -> tuple[float, float]:
        return self.policy(seen)

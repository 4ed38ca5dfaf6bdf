"""Where the files that ship in the repository live (charts, worlds, scenarios)."""

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_WORLD = REPO_ROOT / "worlds" / "teknopark" / "world.yaml"
DEFAULT_CHART = REPO_ROOT / "statecharts" / "ateks.yaml"

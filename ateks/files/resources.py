"""Where the files that ship with ATEKS live (charts, worlds, scenarios, schemas, figures).

In a checkout they are the repository's own folders; an installed wheel carries a copy of them as
package data in ``ateks/_data`` (the same layout, so a scenario's relative paths still hold).
"""

from importlib.resources import files
from pathlib import Path

#: The repository's root (for the tests and the docs, which only a checkout has).
REPO_ROOT = Path(__file__).resolve().parents[2]


def _data_root() -> Path:
    packaged = Path(str(files("ateks") / "_data"))
    return packaged if packaged.is_dir() else REPO_ROOT


#: Root of the built-in data: ``worlds/``, ``statecharts/``, ``schemas/``, ``docs/figures/``.
DATA_ROOT = _data_root()
WORLDS = DATA_ROOT / "worlds"
DEFAULT_WORLD = WORLDS / "teknopark" / "world.yaml"
DEFAULT_CHART = DATA_ROOT / "statecharts" / "ateks.yaml"


def builtin(path: Path) -> Path:
    """``path`` itself when it exists; else a built-in file it names by short name
    (``teknopark/scenario1`` is ``worlds/teknopark/scenario1.yaml``); else ``path`` unchanged, so
    the caller reports the missing file as given."""
    if path.exists():
        return path
    for candidate in (WORLDS / path, WORLDS / f"{path}.yaml", DATA_ROOT / path):
        if candidate.is_file():
            return candidate
    return path

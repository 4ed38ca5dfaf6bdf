"""Built-in ATEKS behavior plugins, registered only through the ``ateks.behaviors`` entry points.

In the repository their modules live in the top-level ``behaviors/`` folder, where a plugin author
finds them; the wheel installs them here, under a name no user's own ``behaviors`` package can
clash with. In a checkout (no ``ateks/_data``: that is the wheel's copy of the data files) this
package's path extends to that folder.
"""

from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent.parent / "behaviors"
if not (Path(__file__).resolve().parent.parent / "_data").is_dir() and _CHECKOUT.is_dir():
    __path__.append(str(_CHECKOUT))

"""ATEKS: a declarative state-chart framework and 2.5D simulator for intelligent wheelchairs.

The package's layout is docs/architecture.md. Modules that moved into a package in the third
wave still import under their old names (``import ateks.routing`` is ``ateks.navigation.routing``,
the same module object), with a DeprecationWarning naming the new place.
"""

import importlib
import importlib.abc
import importlib.util
import os
import sys
import warnings

__version__ = "0.1.0"

# The sensor kernels' OpenMP threads sleep when idle instead of spinning: on a core another
# process keeps busy, spinning threads make a 640x480 frame wait for the slowest one (measured:
# render 2.5 -> 6.3 ms spinning, 4.2 ms passive; the same 2.5 ms on a quiet machine). Set before
# numba starts OpenMP; a user's own setting wins.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

#: Old module names a plugin may import, and where each module lives now.
MOVED_MODULES = {
    "ateks.routing": "ateks.navigation.routing",
    "ateks.lattice": "ateks.navigation.lattice",
    "ateks.manoeuvring": "ateks.navigation.manoeuvring",
    "ateks.tracking": "ateks.navigation.tracking",
    "ateks.localization": "ateks.navigation.localization",
    "ateks.diagnostics": "ateks.files.diagnostics",
    "ateks.yamlsource": "ateks.files.yamlsource",
    "ateks.resources": "ateks.files.resources",
}


class _MovedModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports an old name as the moved module itself, so classes keep one identity."""

    def find_spec(self, name, path=None, target=None):
        if name not in MOVED_MODULES:
            return None
        return importlib.util.spec_from_loader(name, self)

    def create_module(self, spec):
        new = MOVED_MODULES[spec.name]
        warnings.warn(f"{spec.name} moved to {new}; import it from there", DeprecationWarning,
                      stacklevel=2)  # fmt: skip
        return importlib.import_module(new)

    def exec_module(self, module) -> None:
        """The moved module ran when it was imported under its own name."""


sys.meta_path.append(_MovedModuleFinder())

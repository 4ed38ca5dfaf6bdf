"""The ``ateks`` command: one module per command group, each registering its commands on the apps
of :mod:`ateks.cli.common`. They are imported in the order ``ateks --help`` lists them."""

from ateks.cli import check, run, replay, sweep, world, chart, bench, generate, maps  # noqa: F401, I001
from ateks.cli.common import app

__all__ = ["app"]

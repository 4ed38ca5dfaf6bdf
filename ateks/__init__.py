"""ATEKS: a declarative state-chart framework and 2.5D simulator for intelligent wheelchairs."""

__version__ = "0.1.0"

"""World generators: office floors and cluttered rooms from a seed, as ordinary world + scenario files."""

from ateks.generate.clutter import ClutterParams, NotPassable, generate_clutter
from ateks.generate.files import Generated
from ateks.generate.office import OfficeParams, generate_office

__all__ = [
    "ClutterParams",
    "Generated",
    "NotPassable",
    "OfficeParams",
    "generate_clutter",
    "generate_office",
]

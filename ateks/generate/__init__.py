"""World generators: office floors, cluttered rooms and shop floors from a seed, as ordinary world +
scenario files."""

from ateks.generate.clutter import ClutterParams, NotPassable, generate_clutter
from ateks.generate.files import Generated
from ateks.generate.office import OfficeParams, generate_office
from ateks.generate.shop import NoShopMission, ShopParams, generate_shop

__all__ = [
    "ClutterParams",
    "Generated",
    "NoShopMission",
    "NotPassable",
    "OfficeParams",
    "ShopParams",
    "generate_clutter",
    "generate_office",
    "generate_shop",
]

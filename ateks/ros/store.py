"""The ROS 2 Humble message types (``rosbags``' typestore), or a clear error without rosbags."""

from __future__ import annotations

try:
    from rosbags.typesys import Stores, get_typestore
except ImportError as exc:  # the optional extra is not installed
    raise ImportError("ROS 2 bags need the rosbags package: pip install 'ateks[ros]'") from exc

STORE = get_typestore(Stores.ROS2_HUMBLE)
TYPES = STORE.types

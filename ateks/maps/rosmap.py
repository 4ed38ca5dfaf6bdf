"""ROS map_server maps (a YAML file naming a PGM or PNG image) read into an occupancy grid.

The cell rules are map_server's (nav2_map_server ``map_io``): a pixel's occupancy is
``(255 - value) / 255`` (``value / 255`` with ``negate: 1``); above ``occupied_thresh`` a cell is
occupied, below ``free_thresh`` free, between unknown. ``mode: scale`` reads the same thresholds and
leaves the cells between them unknown too (map_server scales them to a probability; for planning
they are not known to be free). ``mode: raw`` takes the pixel as the occupancy in percent (0-100;
above 100 is unknown) and applies the thresholds to it. Colour images are read as their grey level.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ateks.files.diagnostics import Diagnostic, InputError
from ateks.files.yamlsource import load_yaml, validate

#: Largest image read (8000 x 8000 pixels: 400 m x 400 m at 5 cm); the header is checked before
#: any pixel is decoded, so a huge or lying header costs neither time nor memory.
MAX_PIXELS = 64_000_000


class MapServerYaml(BaseModel):
    """The keys of a map_server YAML file."""

    model_config = ConfigDict(extra="forbid")

    image: str = Field(min_length=1, description="image file, relative to this file's folder")
    resolution: float = Field(gt=0, le=10, description="cell size [m]")
    origin: tuple[float, float, float] = Field(
        description="pose [x, y, yaw] of the image's lower-left corner in the map frame [m, m, rad]"
    )
    negate: Literal[0, 1] = 0
    occupied_thresh: float = Field(0.65, gt=0, le=1)
    free_thresh: float = Field(0.196, ge=0, lt=1)
    mode: Literal["trinary", "scale", "raw"] = "trinary"

    @model_validator(mode="after")
    def _thresholds_in_order(self) -> MapServerYaml:
        if self.free_thresh >= self.occupied_thresh:
            raise ValueError("free_thresh must be below occupied_thresh")
        if not all(math.isfinite(v) for v in self.origin):
            raise ValueError("origin must be finite")
        return self


@dataclass(frozen=True)
class OccupancyMap:
    """Cells of a map: row 0 is the image's top row (the map's largest y)."""

    name: str
    occupied: np.ndarray  # bool (rows, cols)
    free: np.ndarray  # bool (rows, cols); neither occupied nor free is unknown
    resolution: float
    origin: tuple[float, float, float]
    source: str

    def to_world(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Map-frame (x, y) of fractional cell indices (cell centres at whole numbers)."""
        height = self.occupied.shape[0]
        local_x = (cols + 0.5) * self.resolution
        local_y = (height - rows - 0.5) * self.resolution
        x0, y0, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack([x0 + c * local_x - s * local_y, y0 + s * local_x + c * local_y])


def read_rosmap(path: str | Path, *, max_pixels: int = MAX_PIXELS) -> OccupancyMap:
    """Read a map_server YAML file and its image; every problem is a located :class:`InputError`."""
    doc = load_yaml(path)
    spec = validate(doc, MapServerYaml)
    image_path = Path(doc.file).parent / spec.image
    if not image_path.is_file():
        raise InputError([doc.diagnostic(("image",), f"no such image file: {image_path}")])
    occupied_of, free_of = _cell_rules(spec)
    values = _pixels(image_path, max_pixels)
    occupied, free = occupied_of[values], free_of[values]
    return OccupancyMap(Path(path).stem, occupied, free, spec.resolution, spec.origin, str(path))


def _pixels(image_path: Path, max_pixels: int) -> np.ndarray:
    """Grey levels 0-255 of an image, its size checked from the header before decoding."""
    from PIL import Image, UnidentifiedImageError

    def refuse(message: str) -> InputError:
        return InputError([Diagnostic(str(image_path), 1, 1, "", message)])

    def too_large(size: str) -> InputError:
        return refuse(f"image is {size} pixels, more than the {max_pixels} this reader takes "
                      "(raise it with --max-pixels)")  # fmt: skip

    try:
        with image_path.open("rb") as stream:
            magic = stream.read(2)
        image = Image.open(image_path)
    except Image.DecompressionBombError as exc:  # Pillow's own bound, above ours by default
        raise too_large(" ".join(re.findall(r"\d+ pixels", str(exc))[:1]).removesuffix(" pixels")) from None
    except UnidentifiedImageError:
        raise refuse(f"not an image this reader knows (PGM, PNG, ...): it starts {magic!r}") from None
    except OSError as exc:
        raise refuse(f"cannot read image: {exc}") from None
    with image:
        width, height = image.size
        if width * height > max_pixels:
            raise too_large(f"{width}x{height}")
        if width == 0 or height == 0:
            raise refuse("image has no pixels")
        try:
            image.load()
        except (OSError, ValueError) as exc:
            raise refuse(f"image data is damaged: {exc}") from None
        if image.mode in ("I;16", "I;16B", "I"):
            return (np.asarray(image, dtype=np.float64) / 257.0).round().astype(np.uint8)
        return np.asarray(image.convert("L"), dtype=np.uint8)


def _cell_rules(spec: MapServerYaml) -> tuple[np.ndarray, np.ndarray]:
    """Whether each grey level 0-255 is an occupied cell, and whether it is a free one (tables
    looked up per pixel: a 4000x4000 image costs two byte arrays, no floats)."""
    level = np.arange(256, dtype=np.float64)
    if spec.mode == "raw":
        occupancy, known = level / 100.0, level <= 100
    else:
        occupancy, known = (level / 255.0 if spec.negate else 1.0 - level / 255.0), np.ones(256, bool)
    return known & (occupancy > spec.occupied_thresh), known & (occupancy < spec.free_thresh)

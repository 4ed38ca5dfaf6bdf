"""``ateks bench import``: time and memory of importing a large synthetic map_server map."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

FREE, OCCUPIED, UNKNOWN = 254, 0, 205  # map_saver's grey levels


def synthetic_map(folder: Path, cells: int, seed: int = 0) -> Path:
    """A ``cells`` x ``cells`` map at 5 cm: a floor of 5 m rooms with 1 m doors, a ring of unknown
    space round it, and furniture specks; written as map_saver would (PGM + YAML)."""
    from PIL import Image

    rng = np.random.default_rng(seed)
    image = np.full((cells, cells), UNKNOWN, np.uint8)
    margin, room, wall, door = cells // 20, 100, 3, 20
    floor = image[margin:-margin, margin:-margin]
    floor[:] = FREE
    for k in range(0, floor.shape[0], room):
        floor[k : k + wall, :] = OCCUPIED
        floor[:, k : k + wall] = OCCUPIED
    for k in range(0, floor.shape[0], room):
        for j in range(room // 2, floor.shape[1], room):
            floor[k : k + wall, j : j + door] = FREE
            floor[j : j + door, k : k + wall] = FREE
    for r, c in rng.integers(0, floor.shape[0] - 10, size=(cells * cells // 4000, 2)):
        floor[r : r + rng.integers(2, 10), c : c + rng.integers(2, 10)] = OCCUPIED
    Image.fromarray(image).save(folder / "synthetic.pgm")
    (folder / "synthetic.yaml").write_text(
        "image: synthetic.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return folder / "synthetic.yaml"


_CHILD = """
import json, sys, time
from pathlib import Path
def kib(key):
    for line in open('/proc/self/status'):
        if line.startswith(key):
            return int(line.split()[1])
from ateks.maps.importer import import_rosmap
import ateks.maps.trace, ateks.sim.world, cv2, PIL.Image
before = kib('VmRSS:')
began = time.perf_counter()
done = import_rosmap(Path(sys.argv[1]), Path(sys.argv[2]), check=False)
seconds, peak = time.perf_counter() - began, kib('VmHWM:')
began = time.perf_counter()
ateks.sim.world.load_world(done.world)
print(json.dumps({'seconds': seconds, 'peak_kib': peak, 'before_kib': before, 'walls': done.walls,
                  'segments': done.segments, 'load_seconds': time.perf_counter() - began}))
"""


def bench_import(cells: int = 4000) -> dict[str, float]:
    """Import time and memory of a ``cells``-square map, in a fresh process (imports excluded
    from the time; the peak is the whole process's, and what the import added to it), then the
    time ``load_world`` takes to read and check the world written."""
    with tempfile.TemporaryDirectory() as folder:
        map_yaml = synthetic_map(Path(folder), cells)
        done = subprocess.run([sys.executable, "-c", _CHILD, str(map_yaml), f"{folder}/out"],
                              capture_output=True, text=True, check=True)  # fmt: skip
    figures = json.loads(done.stdout)
    return {
        f"import_{cells}_s": figures["seconds"],
        f"import_{cells}_peak_mb": figures["peak_kib"] / 1024,
        f"import_{cells}_added_mb": (figures["peak_kib"] - figures["before_kib"]) / 1024,
        f"import_{cells}_walls": figures["walls"],
        f"import_{cells}_segments": figures["segments"],
        f"load_{cells}_s": figures["load_seconds"],
    }

"""utm: a UAV traffic manager built on virtual tubes.

The package reads as a pipeline: ``airspace`` (YAML networks of tubes) -> ``routing``
(tube sequences) -> ``control`` (the paper's law, vectorised) -> ``sim`` (fast-time fleet)
or ``fleet`` (one OS process per UAV over Zenoh) -> ``report`` (metrics and figures).
"""

import os
from pathlib import Path

__version__ = "0.1.0"

# numba caches the compiled kernels beside their sources by default: inside an installed
# package those are files pip does not know of, and a reinstall (`pip install .`, then
# `pip install -e .`) leaves a stray utm/ in site-packages that shadows the new one. Keep
# them in the user's cache (set before anything imports numba; a user's own setting wins).
os.environ.setdefault(
    "NUMBA_CACHE_DIR",
    str(Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "utm" / "numba"),
)

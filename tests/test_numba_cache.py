"""The compiled kernels are cached outside the package (utm/__init__.py): an installed utm
gets no files pip does not know of."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import utm


def test_kernels_are_cached_outside_the_package(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    code = (
        "import utm, numba.core.config as c; from utm.control.kernel import warm_up; "
        "warm_up(law_only=True); print(c.CACHE_DIR)"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    cache = Path(out.stdout.strip())
    assert cache == tmp_path / "utm" / "numba"
    assert any(cache.rglob("*.nbi"))  # the kernels went there
    package = Path(utm.__file__).resolve().parent
    assert package not in cache.resolve().parents

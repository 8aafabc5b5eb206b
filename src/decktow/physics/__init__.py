"""Numba kernel: one module per element, the right-hand side (system) and RK4 (integrate).

numba's ``cache=True`` keys each cached function on its own source file only, so editing a callee
in another module would leave stale machine code in the callers' caches. On import we hash all
kernel sources and clear this package's cache files when the hash changes.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def _invalidate_stale_cache() -> None:
    here = Path(__file__).parent
    digest = hashlib.sha256()
    for src in sorted(here.glob("*.py")):
        digest.update(src.name.encode())
        digest.update(src.read_bytes())
    stamp_value = digest.hexdigest()
    dirs = [here / "__pycache__"]
    if os.environ.get("NUMBA_CACHE_DIR"):
        dirs.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    for cache_dir in dirs:
        stamp = cache_dir / "decktow-kernel.stamp"
        try:
            if stamp.exists() and stamp.read_text() == stamp_value:
                continue
            if cache_dir.is_dir():
                for f in list(cache_dir.rglob("*.nbi")) + list(cache_dir.rglob("*.nbc")):
                    f.unlink(missing_ok=True)
            cache_dir.mkdir(parents=True, exist_ok=True)
            stamp.write_text(stamp_value)
        except OSError:  # read-only install: numba falls back to its user-wide cache
            pass


_invalidate_stale_cache()

"""Numba kernel: one module per element, the right-hand side (system) and RK4 (integrate).

numba's ``cache=True`` keys each cached function on its own source file only, so editing a callee
in another module would leave stale machine code in the callers' caches. On import we hash all
kernel sources and clear this package's cache files when the hash changes.

Only this package's own cache files are deleted (numba's and the native entries of
:mod:`decktow.physics.native`). numba writes them (``<module>.<function>-<line>.py311.nbi``
and ``....<n>.nbc``) either to ``__pycache__`` beside the sources or, with ``NUMBA_CACHE_DIR`` set, to
the folder ``<NUMBA_CACHE_DIR>/physics_<sha1 of this folder's absolute path>``; everything else in
``NUMBA_CACHE_DIR`` (other packages, other checkouts of decktow) is left alone. The stamp with the
sources' hash lives in that same folder.
"""

from __future__ import annotations

from ._cache import (  # noqa: F401  (the package's names, as before)
    _NUMBA_CACHE_FILE,
    KERNEL_DIGEST,
    STAMP,
    _cache_dirs,
    _invalidate_stale_cache,
    _kernel_digest,
    _numba_cache_subpath,
)

# isort: split
# Every kernel module now, from the sources just hashed: a module imported later could hold code the
# hash does not describe (the package edited or upgraded under a long-lived process), and its native
# entries would then be looked up under the older code's key.
from . import integrate as _integrate  # noqa: E402, F401  (system and every stage module with it)

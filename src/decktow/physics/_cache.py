"""The kernel's caches: the hash of its sources and the deletion of cache files made from other sources
(numba's and the native entries), run when :mod:`decktow.physics` is imported (see its docstring).

This module imports nothing of decktow but :mod:`decktow.io` (inside a function): the package's
``__init__``, the native entries (:mod:`.native`) and the tests read it without an import circle.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from pathlib import Path

# numba colours its error messages with colorama when that is installed, and colorama's exit handler
# then writes a reset sequence to every terminal: a `decktow run --quiet` would not be quiet. decktow's
# messages are its own; numba's highlighting is off unless the user sets the variable (before numba loads).
os.environ.setdefault("NUMBA_DISABLE_ERROR_MESSAGE_HIGHLIGHTING", "1")

# numba's cache file names: <module>.<qualname>-<first line>.py<major><minor><abiflags>.nbi | .<n>.nbc, and
# the kernel's native entries beside them (physics/native.py): decktow-native-<key>.bin, and the temporary
# file of one whose write was cut short (.decktow-native-<key>.bin.<8 hex>.tmp, decktow.io's temporaries)
_NUMBA_CACHE_FILE = re.compile(
    r"^([A-Za-z_]\w*\..+-\d+\.py\d+\w*\.(nbi|\d+\.nbc)|\.?decktow-native-[0-9a-f]{32}\.bin(\.[0-9a-f]{8}\.tmp)?)$"
)
STAMP = "decktow-kernel.stamp"


def _numba_cache_subpath(source_dir: Path) -> str:
    """The folder numba's ``NUMBA_CACHE_DIR`` locator uses for sources in ``source_dir``.

    As ``numba.core.caching._CacheLocator.get_suitable_cache_subpath``: the folder's name, ``_``, the
    SHA-1 of its absolute path (not resolved, as numba takes it from the code object).
    """
    path = os.path.abspath(source_dir)
    return f"{os.path.basename(path)}_{hashlib.sha1(path.encode()).hexdigest()}"


def _cache_dirs(here: Path, environ=os.environ) -> list[Path]:
    """Where numba caches the kernel in ``here``: its ``__pycache__``, and the folder numba uses instead,
    last (the native entries' folder): the one in NUMBA_CACHE_DIR when that is set, else numba's user-wide
    folder when ``__pycache__`` cannot be written (a read-only installation)."""
    dirs = [here / "__pycache__"]
    if environ.get("NUMBA_CACHE_DIR"):
        dirs.append(Path(environ["NUMBA_CACHE_DIR"]) / _numba_cache_subpath(here))
    elif not _writable(dirs[0]):
        dirs.append(_user_wide_dir(here, environ))
    return dirs


def _user_wide_dir(here: Path, environ=os.environ) -> Path:
    """numba's user-wide cache folder for sources in ``here`` (``numba.core.caching.UserWideCacheLocator``,
    numba's ``appdirs.user_cache_dir("numba")``: ``$XDG_CACHE_HOME/numba`` or ``~/.cache/numba``;
    ``~/Library/Caches/numba`` on macOS; ``%LOCALAPPDATA%\\numba\\Cache`` on Windows), then the folder of
    :func:`_numba_cache_subpath`."""
    if sys.platform == "darwin":
        base = Path(os.path.expanduser("~/Library/Caches")) / "numba"
    elif sys.platform == "win32":
        base = Path(environ.get("LOCALAPPDATA") or os.path.expanduser("~/AppData/Local")) / "numba" / "Cache"
    else:
        base = Path(environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache"))) / "numba"  # as numba: "" too
    return base / _numba_cache_subpath(here)


def _writable(folder: Path) -> bool:
    """``folder`` exists or can be made, and files can be made in it (numba's test of a cache folder)."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return folder.is_dir() and os.access(folder, os.W_OK | os.X_OK)


def _kernel_digest(here: Path) -> str:
    """SHA-256 of the package's sources: each ``*.py`` file's name and bytes, in name order. Hidden files
    (an editor's lock ``.#frames.py``, a ``._x.py``) are no source and are left out, as is one that cannot
    be read (a dangling link)."""
    digest = hashlib.sha256()
    for src in sorted(here.glob("*.py")):
        if src.name.startswith("."):
            continue
        try:
            data = src.read_bytes()
        except OSError:
            continue
        digest.update(src.name.encode())
        digest.update(data)
    return digest.hexdigest()


def _invalidate_stale_cache(here: Path | None = None, environ=os.environ) -> str:
    """Delete this package's cache files made from other sources; return the sources' hash."""
    here = Path(__file__).parent if here is None else here  # this package's folder
    stamp_value = _kernel_digest(here)
    for cache_dir in _cache_dirs(here, environ):
        stamp = cache_dir / STAMP
        try:
            if stamp.exists() and stamp.read_text() == stamp_value:
                continue
            if cache_dir.is_dir():
                for f in cache_dir.iterdir():
                    if _NUMBA_CACHE_FILE.match(f.name) and f.is_file():
                        f.unlink(missing_ok=True)
            cache_dir.mkdir(parents=True, exist_ok=True)
            from ..io import atomic_write_text  # io imports nothing of decktow: no circle

            atomic_write_text(stamp, stamp_value)
        except OSError:  # read-only install: numba falls back to its user-wide cache
            pass
    return stamp_value


#: the hash of the kernel sources this process imported (the native entries' key: physics/native.py)
KERNEL_DIGEST = _invalidate_stale_cache()

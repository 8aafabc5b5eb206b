"""The numba cache invalidator (decktow/physics/_cache.py, run when decktow.physics is imported) deletes
decktow's own cache files only."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import decktow.physics as physics
from decktow.physics import STAMP, _invalidate_stale_cache, _kernel_digest, _numba_cache_subpath

PHYSICS = Path(physics.__file__).parent
STALE = [
    "system.rhs-218.py311.nbi",
    "system.rhs-218.py311.1.nbc",
    "frames.vadd-18.py311.2.nbc",
    "decktow-native-0123456789abcdef0123456789abcdef.bin",  # a native entry (physics/native.py)
]
OTHERS = [  # other packages' caches, another checkout's decktow kernel, a file at the top level
    "otherpkg_0123456789abcdef0123456789abcdef01234567/model.step-10.py311.nbi",
    "otherpkg_0123456789abcdef0123456789abcdef01234567/model.step-10.py311.1.nbc",
    "physics_ffffffffffffffffffffffffffffffffffffffff/system.rhs-218.py311.nbi",
    "physics_ffffffffffffffffffffffffffffffffffffffff/system.rhs-218.py311.1.nbc",
    "loose.function-3.py311.nbi",
]


def _touch(path: Path, text: str = "x") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def kernel(tmp_path):
    """A stand-in kernel source folder (the invalidator hashes its *.py) and a NUMBA_CACHE_DIR."""
    here = tmp_path / "src" / "physics"
    _touch(here / "system.py", "def rhs(): pass\n")
    _touch(here / "frames.py", "def vadd(): pass\n")
    return here, tmp_path / "numba-cache"


def test_subpath_is_numbas():
    caching = pytest.importorskip("numba.core.caching")
    locator = getattr(caching, "_CacheLocator", None)
    if locator is None or not hasattr(locator, "get_suitable_cache_subpath"):
        pytest.skip("this numba has no get_suitable_cache_subpath")
    assert _numba_cache_subpath(PHYSICS) == locator.get_suitable_cache_subpath(str(PHYSICS / "system.py"))


def test_stale_decktow_files_go_and_other_packages_files_stay(kernel):
    here, cache = kernel
    ours = cache / _numba_cache_subpath(here)
    stale = [_touch(ours / name) for name in STALE] + [_touch(here / "__pycache__" / name) for name in STALE]
    keep = [_touch(cache / name) for name in OTHERS]
    keep += [_touch(ours / "notes.txt"), _touch(here / "__pycache__" / "system.cpython-311.pyc")]
    _touch(ours / STAMP, "an older kernel")

    _invalidate_stale_cache(here, environ={"NUMBA_CACHE_DIR": str(cache)})

    assert [p for p in stale if p.exists()] == []
    assert [p for p in keep if not p.exists()] == []
    assert (ours / STAMP).read_text() == (here / "__pycache__" / STAMP).read_text() == _kernel_digest(here)

    # fresh stamp: nothing is deleted; an edited source: decktow's files go again, the others stay
    fresh = [_touch(ours / name) for name in STALE]
    _invalidate_stale_cache(here, environ={"NUMBA_CACHE_DIR": str(cache)})
    assert all(p.exists() for p in fresh)
    (here / "frames.py").write_text("def vadd(): return 1\n")
    _invalidate_stale_cache(here, environ={"NUMBA_CACHE_DIR": str(cache)})
    assert [p for p in fresh if p.exists()] == []
    assert [p for p in keep if not p.exists()] == []


def test_without_numba_cache_dir_only_pycache_is_touched(kernel):
    here, cache = kernel
    other = _touch(cache / OTHERS[0])
    stale = _touch(here / "__pycache__" / STALE[0])
    _invalidate_stale_cache(here, environ={})
    assert other.exists() and not stale.exists()
    assert not (cache / _numba_cache_subpath(here)).exists()


@pytest.mark.slow
def test_with_the_files_numba_really_writes(tmp_path):
    """A real NUMBA_CACHE_DIR: numba's files for decktow land where the invalidator looks, and only they go."""
    cache = tmp_path / "numba-cache"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(PHYSICS.parents[1]))
    compile_one = "from decktow.physics.frames import vadd; vadd((1.0, 2.0, 3.0), (1.0, 1.0, 1.0))"
    subprocess.run([sys.executable, "-c", compile_one], env=env, check=True, timeout=120)
    ours = cache / _numba_cache_subpath(PHYSICS)
    written = sorted(p.name for p in ours.iterdir() if p.name != STAMP)
    assert any(n.startswith("frames.vadd-") and n.endswith(".nbi") for n in written), written
    assert any(n.startswith("frames.vadd-") and n.endswith(".nbc") for n in written), written
    assert [p for p in cache.iterdir() if p != ours] == []  # numba wrote nothing else

    keep = [_touch(cache / name) for name in OTHERS]
    (ours / STAMP).write_text("an older kernel")
    subprocess.run([sys.executable, "-c", "import decktow.physics"], env=env, check=True, timeout=120)
    assert sorted(p.name for p in ours.iterdir()) == [STAMP]
    assert [p for p in keep if not p.exists()] == []

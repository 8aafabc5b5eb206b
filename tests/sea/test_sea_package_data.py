"""The packaged RAO files and their licence are declared as package data (so `pip install .` ships them).

Checked once by hand on 2026-12-17: `pip wheel .` lists decktow/sea/data/{s175.nc, supply.nc,
LICENSE-MSS.txt}, and load_rao("s175") works from the unpacked wheel.
"""

from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

import decktow.sea

ROOT = Path(__file__).resolve().parents[2]


def test_sea_data_files_match_package_data_patterns():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = cfg["tool"]["setuptools"]["package-data"]["decktow"]
    data = Path(decktow.sea.__file__).parent / "data"
    files = sorted(p.relative_to(data.parents[1]).as_posix() for p in data.iterdir() if p.is_file())
    assert {"sea/data/s175.nc", "sea/data/supply.nc", "sea/data/LICENSE-MSS.txt"} <= set(files)
    for f in files:
        assert any(fnmatch.fnmatch(f, pat) for pat in patterns), f

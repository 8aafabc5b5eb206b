"""Bit-identity of two source trees: every preset's every data variable, compared with np.array_equal.

    python benchmarks/bit_identical.py SRC_A SRC_B [--duration 25] [--presets a,b] [--reuse-cache]

Runs each preset (``duration=`` shortened) in a subprocess per tree with ``PYTHONPATH=SRC_x`` and its
own empty NUMBA_CACHE_DIR (``--reuse-cache``: each tree's own numba cache beside its sources, no
compilation when it is warm), saves every data variable of ``Result.data`` to an .npz and compares the two.
Prints one line per preset and exits 1 on any difference. Kernel changes meant as pure speed-ups
(benchmarks/ab_kernel.py) must pass this against main.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

RUN = r"""
import sys, numpy as np, decktow
name, duration, dst = sys.argv[1], sys.argv[2], sys.argv[3]
res = decktow.simulate(decktow.load_scenario(name, [f"duration={duration}"]))
ds = res.data
arrays = {v: np.asarray(ds[v].values) for v in ds.data_vars}
arrays.update({"coord_" + c: np.asarray(ds[c].values) for c in ds.coords})
np.savez(dst, **arrays)
print(decktow.__file__, res.complete, len(arrays))
"""


def _presets(src: str) -> list[str]:
    code = "import decktow; print(' '.join(decktow.presets()))"
    env = dict(os.environ, PYTHONPATH=src)
    try:
        return subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        ).stdout.split()
    except subprocess.CalledProcessError:
        return []


def _equal(a, b, v) -> bool:
    """Same shape, dtype and values (floats: the same bits) of variable v in both archives."""
    if v not in a.files or v not in b.files:
        return False
    x, y = a[v], b[v]
    if x.dtype != y.dtype or x.shape != y.shape:
        return False
    if x.dtype.kind in "fc":  # the bits: NaN payloads and the sign of zero too
        return x.tobytes() == y.tobytes()
    return bool(np.array_equal(x, y))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src_a")
    ap.add_argument("src_b")
    ap.add_argument("--duration", default="25")
    ap.add_argument("--presets", default="", help="comma-separated (default: every preset)")
    ap.add_argument("--reuse-cache", action="store_true", help="each tree's own numba cache, not an empty one")
    args = ap.parse_args()
    names = args.presets.split(",") if args.presets else _presets(args.src_a)
    if not names:
        raise SystemExit("bit_identical: no presets (pass --presets)")
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            files = []
            for k, src in enumerate((args.src_a, args.src_b)):
                dst = os.path.join(tmp, f"{name}-{k}.npz")
                env = dict(os.environ, PYTHONPATH=src, NUMBA_CACHE_DIR=os.path.join(tmp, f"cache{k}"))
                if args.reuse_cache:
                    env.pop("NUMBA_CACHE_DIR")
                res = subprocess.run(
                    [sys.executable, "-c", RUN, name, args.duration, dst], env=env, capture_output=True, text=True
                )
                if res.returncode != 0:
                    raise SystemExit(f"bit_identical: {name} failed under {src}:\n{res.stderr[-2000:]}")
                files.append(np.load(dst))
            a, b = files
            diff = sorted(v for v in set(a.files) | set(b.files) if not _equal(a, b, v))
            failed += bool(diff)
            print(
                f"{name}: {'identical' if not diff else 'DIFFERENT ' + ', '.join(diff)} ({len(a.files)} arrays)",
                flush=True,
            )
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

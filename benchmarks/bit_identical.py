"""Bit-identity of two source trees: every preset's every data variable, compared with np.array_equal.

    python benchmarks/bit_identical.py SRC_A SRC_B [--duration 25] [--presets a,b] [--reuse-cache] [--json FILE]

Runs each preset (``duration=`` shortened) in a subprocess per tree with ``PYTHONPATH=SRC_x`` and its
own empty NUMBA_CACHE_DIR (``--reuse-cache``: each tree's own numba cache beside its sources, no
compilation when it is warm), saves every data variable (and coordinate) of ``Result.data`` to an .npz
and compares the two. Prints one line per preset, its status one of:

- ``identical``: the same arrays in both trees, every one the same bits;
- ``IDENTICAL (shared arrays)``: every array both trees have is the same bits, and one tree has arrays the
  other lacks (a new output): named as ``added`` (in SRC_B only) and ``removed`` (in SRC_A only);
- ``DIFFERENT``: an array both trees have differs (shape, dtype or bits): named, with any added or removed.

Exits 1 when a preset is DIFFERENT, else 0. ``--json FILE`` also writes ``{"status", "presets": {name:
{"status": "identical" | "identical_shared" | "different", "different", "added", "removed", "shared"}}}``
(the overall status the worst preset's). Kernel changes meant as pure speed-ups (benchmarks/ab_kernel.py)
must pass this against main.
"""

from __future__ import annotations

import argparse
import json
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


def compare(a, b) -> dict:
    """The comparison of two archives (``.files``, ``[name]``): ``status`` ("identical", "identical_shared"
    or "different"), the shared arrays that differ, those ``added`` (only in b) and ``removed`` (only in a),
    and how many are ``shared``."""
    shared = sorted(set(a.files) & set(b.files))
    different = [v for v in shared if not _equal(a, b, v)]
    added, removed = sorted(set(b.files) - set(a.files)), sorted(set(a.files) - set(b.files))
    status = "different" if different else "identical_shared" if added or removed else "identical"
    return {"status": status, "different": different, "added": added, "removed": removed, "shared": len(shared)}


def line(name: str, c: dict) -> str:
    """The printed line of one preset's comparison (:func:`compare`)."""
    extra = "".join(f"; {k}: {', '.join(c[k])}" for k in ("added", "removed") if c[k])
    count = f"({c['shared']} shared arrays)" if extra else f"({c['shared']} arrays)"
    if c["status"] == "identical":
        return f"{name}: identical {count}"
    if c["status"] == "identical_shared":
        return f"{name}: IDENTICAL (shared arrays){extra} {count}"
    return f"{name}: DIFFERENT {', '.join(c['different'])}{extra} {count}"


def _run(name: str, src: str, duration: str, dst: str, cache: str | None) -> None:
    """Simulate preset ``name`` under the tree ``src`` and save its arrays to ``dst`` (.npz); ``cache``: the
    NUMBA_CACHE_DIR (None: the tree's own cache)."""
    env = dict(os.environ, PYTHONPATH=src)
    env.pop("NUMBA_CACHE_DIR", None)
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    res = subprocess.run([sys.executable, "-c", RUN, name, duration, dst], env=env, capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"bit_identical: {name} failed under {src}:\n{res.stderr[-2000:]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src_a")
    ap.add_argument("src_b")
    ap.add_argument("--duration", default="25")
    ap.add_argument("--presets", default="", help="comma-separated (default: every preset)")
    ap.add_argument("--reuse-cache", action="store_true", help="each tree's own numba cache, not an empty one")
    ap.add_argument("--json", metavar="FILE", help="also write the comparison as JSON into FILE")
    args = ap.parse_args()
    names = args.presets.split(",") if args.presets else _presets(args.src_a)
    if not names:
        raise SystemExit("bit_identical: no presets (pass --presets)")
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            files = []
            for k, src in enumerate((args.src_a, args.src_b)):
                dst = os.path.join(tmp, f"{name}-{k}.npz")
                _run(name, src, args.duration, dst, None if args.reuse_cache else os.path.join(tmp, f"cache{k}"))
                files.append(np.load(dst))
            results[name] = compare(*files)
            print(line(name, results[name]), flush=True)
    statuses = {r["status"] for r in results.values()}
    overall = next(s for s in ("different", "identical_shared", "identical") if s in statuses)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"status": overall, "presets": results}, f, indent=1)
    sys.exit(1 if overall == "different" else 0)


if __name__ == "__main__":
    main()

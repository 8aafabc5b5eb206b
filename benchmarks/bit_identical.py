"""Bit-identity of two source trees: every preset's every data variable, compared with np.array_equal,
and every attribute of its Dataset and of its variables.

    python benchmarks/bit_identical.py SRC_A SRC_B [--duration 25] [--presets a,b] [--reuse-cache] [--json FILE]

Runs each preset (``duration=`` shortened) in a subprocess per tree with ``PYTHONPATH=SRC_x`` and its
own empty NUMBA_CACHE_DIR (``--reuse-cache``: each tree's own numba cache beside its sources, no
compilation when it is warm), saves every data variable (and coordinate) of ``Result.data`` to an .npz,
the attributes (the Dataset's, named ``attrs.<key>``, e.g. ``attrs.events``, the run's events as JSON; each
variable's, ``<variable>.attrs.<key>``) to a JSON file beside it, and compares the two trees. The run's
provenance (``IGNORED``: ``date_created``, ``decktow_version``, ``command_line``, ``history``, ``source``:
when the run was made, by which version, from which command) differs between two runs by design and is not
compared. Prints one line per preset, its status one of:

- ``identical``: the same arrays and attributes in both trees, every array the same bits;
- ``IDENTICAL (shared arrays)``: everything SRC_A has is the same in SRC_B, and SRC_B has arrays or
  attributes SRC_A lacks (a new output): named as ``added``;
- ``DIFFERENT``: an array or attribute both trees have differs (shape, dtype, bits or value), or one SRC_A
  has is missing from SRC_B (an output dropped): named, the missing ones as ``removed``, with any added.

Exits 1 when a preset is DIFFERENT, else 0. ``--json FILE`` also writes (atomically: a temporary file beside
it, then renamed onto it) ``{"status", "ignored", "presets": {name: {"status": "identical" |
"identical_shared" | "different", "different", "added", "removed", "shared", "shared_attributes"}}}`` (the
overall status the worst preset's). Kernel changes meant as pure speed-ups (benchmarks/ab_kernel.py) must
pass this against main.
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import subprocess
import sys
import tempfile

import numpy as np

RUN = r"""
import json, sys, numpy as np, decktow
name, duration, dst, attrs_dst = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
res = decktow.simulate(decktow.load_scenario(name, [f"duration={duration}"]))
ds = res.data
arrays = {v: np.asarray(ds[v].values) for v in ds.data_vars}
arrays.update({"coord_" + c: np.asarray(ds[c].values) for c in ds.coords})
np.savez(dst, **arrays)

def plain(v):
    if isinstance(v, np.ndarray):
        return {"dtype": str(v.dtype), "values": v.tolist()}
    return {"dtype": type(v).__name__, "values": v.item() if isinstance(v, np.generic) else v}

attrs = {"attrs." + k: plain(v) for k, v in ds.attrs.items()}
for v in (*ds.data_vars, *ds.coords):
    attrs.update({f"{v}.attrs.{k}": plain(x) for k, x in ds[v].attrs.items()})
with open(attrs_dst, "w", encoding="utf-8") as f:
    json.dump(attrs, f)
print(decktow.__file__, res.complete, len(arrays))
"""

#: the Dataset attributes that differ between two runs by design (the run's provenance), never compared
IGNORED = ("date_created", "decktow_version", "command_line", "history", "source")
#: the attributes' file beside a run's .npz
ATTRS_SUFFIX = ".attrs.json"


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


def _attributes(attrs: dict) -> dict:
    """``{name: value as canonical JSON}`` (so a NaN equals a NaN, -0.0 differs from 0.0), ``IGNORED`` left out."""
    ignored = {f"attrs.{k}" for k in IGNORED}
    return {k: json.dumps(v, sort_keys=True) for k, v in attrs.items() if k not in ignored}


def compare(a, b, attrs_a: dict | None = None, attrs_b: dict | None = None) -> dict:
    """The comparison of two archives (``.files``, ``[name]``) and their attributes (``{name: value}``, the
    ``IGNORED`` ones left out): ``status`` ("identical", "identical_shared" or "different"), the shared
    arrays and attributes that differ, those ``added`` (only in b) and ``removed`` (only in a: a dropped
    output, so "different"), and how many arrays are ``shared`` (``shared_attributes``: attributes)."""
    ka, kb = _attributes(attrs_a or {}), _attributes(attrs_b or {})
    shared = sorted(set(a.files) & set(b.files))
    common = sorted(set(ka) & set(kb))
    different = [v for v in shared if not _equal(a, b, v)] + [k for k in common if ka[k] != kb[k]]
    added = sorted(set(b.files) - set(a.files)) + sorted(set(kb) - set(ka))
    removed = sorted(set(a.files) - set(b.files)) + sorted(set(ka) - set(kb))
    status = "different" if different or removed else "identical_shared" if added else "identical"
    return {
        "status": status,
        "different": different,
        "added": added,
        "removed": removed,
        "shared": len(shared),
        "shared_attributes": len(common),
    }


def line(name: str, c: dict) -> str:
    """The printed line of one preset's comparison (:func:`compare`)."""
    extra = "".join(f"; {k}: {', '.join(c[k])}" for k in ("added", "removed") if c[k])
    shared = "shared " if extra else ""
    count = f"({c['shared']} {shared}arrays, {c.get('shared_attributes', 0)} {shared}attributes)"
    if c["status"] == "identical":
        return f"{name}: identical {count}"
    if c["status"] == "identical_shared":
        return f"{name}: IDENTICAL (shared arrays){extra} {count}"
    named = f" {', '.join(c['different'])}" if c["different"] else ""
    return f"{name}: DIFFERENT{named}{extra} {count}"


def write_atomically(path: str, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through a new temporary file beside it, renamed onto it when
    complete: a reader never sees a partial file, a failed write leaves the old one and no temporary."""
    folder, base = os.path.split(os.path.abspath(path))
    for _ in range(100):
        tmp = os.path.join(folder, f".{base}.{secrets.token_hex(4)}.tmp")
        try:  # mode 0o666 less the umask, as any new file
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        break
    else:
        raise FileExistsError(f"no free temporary file name for {base!r} in {folder}")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _run(name: str, src: str, duration: str, dst: str, cache: str | None) -> None:
    """Simulate preset ``name`` under the tree ``src`` and save its arrays to ``dst`` (.npz), its attributes
    to ``dst + ATTRS_SUFFIX`` (JSON); ``cache``: the NUMBA_CACHE_DIR (None: the tree's own cache)."""
    env = dict(os.environ, PYTHONPATH=src)
    env.pop("NUMBA_CACHE_DIR", None)
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    cmd = [sys.executable, "-c", RUN, name, duration, dst, dst + ATTRS_SUFFIX]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True)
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
            files, attrs = [], []
            for k, src in enumerate((args.src_a, args.src_b)):
                dst = os.path.join(tmp, f"{name}-{k}.npz")
                _run(name, src, args.duration, dst, None if args.reuse_cache else os.path.join(tmp, f"cache{k}"))
                files.append(np.load(dst))
                with open(dst + ATTRS_SUFFIX, encoding="utf-8") as f:
                    attrs.append(json.load(f))
            results[name] = compare(*files, *attrs)
            print(line(name, results[name]), flush=True)
    statuses = {r["status"] for r in results.values()}
    overall = next(s for s in ("different", "identical_shared", "identical") if s in statuses)
    if args.json:
        write_atomically(args.json, json.dumps({"status": overall, "ignored": IGNORED, "presets": results}, indent=1))
    sys.exit(1 if overall == "different" else 0)


if __name__ == "__main__":
    main()

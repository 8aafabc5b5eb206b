"""A batch's identity in its --out: the file that says which study wrote the folder and which decktow code
computed its jobs (a study's ``study.json``, an operability study's ``operability.json``), and the one
rule both commands apply before they run anything there:

- an --out holding finished jobs is refused without --resume;
- --resume is refused when the identity file names another study (what differs is said), when the
  finished jobs were computed by other decktow code (:func:`code_fingerprint`), when there are
  finished jobs but no identity file (nothing says what computed them), and when a finished job was
  computed from another scenario than the one this study gives it (:func:`check_scenarios`: an edited
  base scenario, or an edited data file it names).

What counts as a finished job, the identity and its differences, the error class and the nouns of the
messages are the caller's (:class:`IdentityRule`).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "IdentityRule",
    "check_out",
    "check_scenarios",
    "code_fingerprint",
    "keyed_differences",
    "read_identity",
    "RESULT_SOURCES",
]

# the sources that decide a job's numbers: a --resume across a change of any of them is refused (the
# element modules, the sea and its ship data, the operability realisations and the units included)
RESULT_SOURCES = (
    "physics",
    "elements",
    "model",
    "scenario",
    "sea",
    "analysis",
    "operability",
    "studies/spec.py",
    "quantities.py",
    "units.py",
    "simulate.py",
    "result.py",
)
#: what the fingerprint skips inside those folders: byte code and numba's caches, which the sources decide,
#: and texts that decide no number (a data licence)
_NOT_SOURCES = (".pyc", ".nbi", ".nbc", ".txt", ".md")
#: the libraries whose version can change the last bits of a job's numbers
RESULT_LIBRARIES = ("numpy", "numba", "llvmlite", "scipy")

#: the identity file's key holding the fingerprint of the code that computed the jobs
FINGERPRINT_KEY = "decktow"


def code_fingerprint(root: Path | None = None) -> str:
    """sha256 (first 16 hex digits) over decktow's version and every file of the sources that decide a
    job's numbers (:data:`RESULT_SOURCES`: kernel, element modules, model compiler, scenario schema and
    presets, sea and ship data, metrics, operability realisations, a study's cases, units, result builder),
    byte code, numba's caches and plain texts left out, and the versions of :data:`RESULT_LIBRARIES`.
    ``root``: the package folder (decktow's own unless given)."""
    from importlib.metadata import PackageNotFoundError, version

    from .. import __version__

    root = Path(__file__).resolve().parents[1] if root is None else Path(root)
    digest = hashlib.sha256(__version__.encode())
    for lib in RESULT_LIBRARIES:
        try:
            digest.update(f"{lib}=={version(lib)}".encode())
        except PackageNotFoundError:
            digest.update(f"{lib} absent".encode())
    for name in RESULT_SOURCES:
        path = root / name
        if path.is_dir():
            files = sorted(
                f
                for f in path.rglob("*")
                if f.is_file() and "__pycache__" not in f.relative_to(path).parts and f.suffix not in _NOT_SOURCES
            )
        else:
            files = [path]
        for f in files:
            digest.update(f.relative_to(root).as_posix().encode())
            digest.update(f.read_bytes())
    return digest.hexdigest()[:16]


def read_identity(path, error: type[Exception] = ValueError) -> dict:
    """A batch's identity file in its --out (a study's study.json, an operability study's
    operability.json or batch files): the JSON object decktow wrote, or ``error`` naming the file when it
    is damaged (no traceback)."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise error(
            f"{path}: cannot be read ({exc}); the rule is the file as decktow wrote it: run the study into "
            "another --out"
        ) from None
    if not isinstance(doc, dict):
        raise error(f"{path}: not a JSON object; the rule is the file as decktow wrote it: another --out")
    return doc


def keyed_differences(old: dict, new: dict, labels: dict[str, str]) -> list[str]:
    """``"<label> <old> then, <new> now"`` for every key of ``labels`` whose value differs (in their order)."""
    return [
        f"{label} {repr(old[key]) if key in old else 'not recorded'} then, {new.get(key)!r} now"
        for key, label in labels.items()
        if old.get(key) != new.get(key)
    ]


@dataclass(frozen=True)
class IdentityRule:
    """What a command's --out check needs to know of it.

    ``file``: the identity file's name in --out; ``jobs``: what a finished job is called in messages
    (``"finished case(s)"``); ``same``: what must stay the same for --resume, as a rule's words (``"study
    file, --set and --timeseries/--no-timeseries"``); ``differences(old, new)``: what differs between the
    identity file's object and this study's, one phrase each (none: the same study); ``error``: the class
    raised."""

    file: str
    jobs: str
    same: str
    differences: Callable[[dict, dict], list[str]]
    error: type[Exception] = ValueError


def check_out(
    out: Path, rule: IdentityRule, identity: dict, finished: int, resume: bool, fingerprint: str | None = None
) -> dict | None:
    """Refuse an --out this run must not write into (the module's rules); reads only.

    ``identity``: this study's identity object (what the caller writes into ``rule.file``; its
    ``"decktow"`` fingerprint is not compared by ``rule.differences``); ``finished``: how many finished
    jobs ``out`` holds (the caller's count: of files decktow wrote there); ``fingerprint``: this code's
    (default :func:`code_fingerprint`). Returns the earlier identity file's object, or None when there is
    none."""
    out = Path(out)
    path = out / rule.file
    fingerprint = fingerprint or code_fingerprint()
    if not path.is_file():
        if finished:
            raise rule.error(
                f"{out} already holds {finished} {rule.jobs} but no {rule.file} (which study they belong to and "
                "which decktow computed them); the rule is a folder decktow wrote whole: use another --out"
            )
        return None
    old = read_identity(path, rule.error)
    if not resume:
        if finished:
            raise rule.error(
                f"{out} already holds {finished} {rule.jobs}; the rule is --resume to finish that study or "
                "another --out"
            )
        return old
    differs = rule.differences(old, identity)
    if differs:
        raise rule.error(
            f"--resume: {out} holds a different study: " + "; ".join(differs) + f". The rule is the same "
            f"{rule.same} as the run that wrote it; another study goes into another --out"
        )
    if finished and old.get(FINGERPRINT_KEY) != fingerprint:
        raise rule.error(
            f"--resume: the {finished} {rule.jobs} in {out} were computed by other decktow code (fingerprint "
            f"{old.get(FINGERPRINT_KEY) or 'not recorded'}, this is {fingerprint}); the rule is one decktow for "
            "all results of a study: use another --out"
        )
    return old


def check_scenarios(out: Path, rule: IdentityRule, differing: list[str], shown: int = 3) -> None:
    """Refuse a --resume whose finished jobs ``differing`` (their names) were computed from another
    scenario than this study gives them (their recorded scenario SHA-256, :func:`decktow.provenance.
    scenario_hash`, is not this study's): the base scenario or a data file it names (ship.rao,
    sea.motion, sea.table) changed since. A few names, not all of them."""
    if not differing:
        return
    more = f" and {len(differing) - shown} more" if len(differing) > shown else ""
    raise rule.error(
        f"--resume: {len(differing)} of the {rule.jobs} in {out} were computed from another scenario than this "
        f"study's ({', '.join(differing[:shown])}{more}): their recorded scenario sha256 is not that of the "
        "scenario this study gives them (the base scenario, or a data file it names: ship.rao, sea.motion, "
        "sea.table, changed since); the rule is the same scenarios as the run that wrote them: run the study "
        "into another --out"
    )

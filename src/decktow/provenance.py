"""Where a run came from: the date, decktow's version, the command line and a hash of the resolved scenario.

Recorded in every run's outputs (results.nc's ``history``, ``source``, ``date_created``,
``decktow_version``, ``command_line`` and ``scenario_sha256`` attributes; summary.json's ``provenance``)
and shown on the first screen of its report.

The scenario hash is the SHA-256 of the resolved scenario's canonical JSON (its values in SI, keys
sorted, no whitespace): every value counts, the notes (where each value comes from) do not, so two
routes to the same values (a --set, an edited file, the scenario.toml a run wrote) give the same hash.
The data files a scenario names (``ship.rao`` when it is a file, its WAMIT ``.out`` beside a ``.4``,
``sea.motion``, ``sea.table``) count by their bytes as well as their paths: an edited RAO file gives
another hash. A scenario naming no data file (a packaged RAO set is a name: decktow's own data, part of
its code fingerprint) has the hash of its values alone.
"""

from __future__ import annotations

import hashlib
import json
import os
import shlex
import sys
from datetime import UTC, datetime
from pathlib import Path

__all__ = [
    "scenario_hash",
    "data_files",
    "data_digests",
    "OtherDataFiles",
    "check_data_files",
    "file_digest",
    "provenance",
    "set_command_line",
    "command_line",
    "PROVENANCE_KEYS",
]

#: the Dataset attributes of :func:`provenance` (summary.json ``provenance`` has the same keys)
PROVENANCE_KEYS = ("date_created", "decktow_version", "command_line", "scenario_sha256")

#: the packaged RAO sets' names (decktow.sea.rao.PACKAGED, a layer above): decktow's data, not a user's file
PACKAGED_RAO = ("s175", "supply")

_COMMAND: list[str] | None = None  # the decktow command line of this process, set by the CLI


def decktow_version() -> str:
    """decktow's version (pyproject.toml's, as installed; ``0+unknown`` for a source tree never installed)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("decktow")
    except PackageNotFoundError:
        return "0+unknown"


def scenario_hash(scenario) -> str:
    """The SHA-256 (hex) of ``scenario``'s canonical JSON: its values without its notes and its
    description (prose: a --set adds what it changed to the description, and a --set to the value
    a scenario already has changes no value); then, when it names data files (:func:`data_files`),
    the SHA-256 of each file's bytes (:func:`file_digest`)."""
    data = scenario.model_dump(mode="json")
    data.pop("notes", None)
    data.pop("description", None)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=True)
    digests = _digests(data)
    if digests:  # after the values' object: a scenario without data files keeps the hash of its values
        text += json.dumps({"data_files": digests}, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def data_digests(scenario) -> dict[str, list[list[str]]]:
    """``{key: [[path, SHA-256 of its bytes or "missing"], ...]}`` of the data files ``scenario`` names
    (:func:`data_files`), as this process reads them; empty for a scenario that names none."""
    return _digests(scenario.model_dump(mode="json"))


def _digests(data: dict) -> dict[str, list[list[str]]]:
    return {key: [[str(f), file_digest(f)] for f in paths] for key, paths in data_files(data).items()}


class OtherDataFiles(RuntimeError):
    """A worker reads other bytes for a scenario's data files than the process that sent it the job (another
    copy of an RAO file on a cluster's machine, or a file edited while a study runs): it ran nothing."""


def check_data_files(scenario, expected: dict, where: str) -> None:
    """Raise :class:`OtherDataFiles`, naming each file that differs and ``where`` (the worker), when the
    data files ``scenario`` names are not, here, those of ``expected`` (:func:`data_digests` in the
    process that sent the job)."""
    mine = data_digests(scenario)
    shown = []
    for key in sorted(set(mine) | set(expected)):
        here, there = dict(map(tuple, mine.get(key, []))), dict(map(tuple, expected.get(key, [])))
        for path in sorted(set(here) | set(there)):
            if here.get(path) != there.get(path):
                shown.append(
                    f"{key} {path}: {_short(here.get(path))} on the worker, {_short(there.get(path))} where the "
                    "study runs"
                )
    if not shown:  # the same files and bytes (in whatever containers they were sent)
        return
    raise OtherDataFiles(
        f"worker {where} reads other data files than the process running the study ({'; '.join(shown)}) and ran "
        "none of the job; the rule is the same bytes everywhere: the same files on every worker (a shared folder "
        "or a copy), none edited while the study runs"
    )


def _short(digest: str | None) -> str:
    if digest is None:
        return "not named"
    return "missing" if digest == "missing" else f"sha256 {digest[:12]}"


def data_files(data: dict) -> dict[str, list[Path]]:
    """The data files a scenario's values (``model_dump`` of it) name, by key: ``ship.rao`` when it is a
    file (not a packaged set's name; a WAMIT ``.4`` with its run's ``.out`` beside it), ``sea.motion``,
    ``sea.table``."""
    ship, sea = data.get("ship") or {}, data.get("sea") or {}
    out: dict[str, list[Path]] = {}
    rao = ship.get("rao")
    if isinstance(rao, str) and rao not in PACKAGED_RAO:
        path = Path(rao)
        out["ship.rao"] = [path]
        if path.suffix.lower() == ".4":  # read_wamit's Length scale comes from the .out beside it
            beside = [p for p in (path.with_suffix(".out"), path.with_suffix(".OUT")) if p.is_file()]
            out["ship.rao"] += beside[:1]
    for key in ("motion", "table"):
        if isinstance(sea.get(key), str):
            out[f"sea.{key}"] = [Path(sea[key])]
    return out


_DIGESTS: dict[str, tuple[tuple, str]] = {}  # path -> (its stat when hashed, the digest)


def file_digest(path) -> str:
    """The SHA-256 (hex) of a file's bytes; ``missing`` when it cannot be read. Kept per process while the
    file's size, modification and change times and inode stay those it had when hashed: a study's
    thousand cases naming one RAO file read it once."""
    key = os.fspath(path)
    try:
        st = os.stat(key)
    except OSError:
        _DIGESTS.pop(key, None)
        return "missing"
    stamp = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
    kept = _DIGESTS.get(key)
    if kept is not None and kept[0] == stamp:
        return kept[1]
    digest = hashlib.sha256()
    try:
        with open(key, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
    except OSError:
        return "missing"
    _DIGESTS[key] = (stamp, digest.hexdigest())
    return digest.hexdigest()


def set_command_line(args: list[str] | None) -> None:
    """The arguments of the ``decktow`` command this process runs (without the program name); None: none."""
    global _COMMAND
    _COMMAND = None if args is None else [str(a) for a in args]


def command_line() -> str:
    """``decktow ARGS`` of the command this process runs, else the Python program that called decktow."""
    if _COMMAND is not None:
        return shlex.join(["decktow", *_COMMAND])
    return "python " + shlex.join(sys.argv) if sys.argv and sys.argv[0] else "python (interactive)"


def provenance(scenario) -> dict:
    """The run's provenance now: ``{date_created, decktow_version, command_line, scenario_sha256}`` plus the
    CF ``history`` and ``source`` attributes built from them."""
    __version__ = decktow_version()
    date = datetime.now(UTC).replace(microsecond=0).isoformat().replace("+00:00", "Z")
    cmd = command_line()
    digest = scenario_hash(scenario)
    return {
        "date_created": date,
        "decktow_version": __version__,
        "command_line": cmd,
        "scenario_sha256": digest,
        "history": f"{date}: {cmd} (decktow {__version__}; scenario sha256 {digest})",
        "source": f"decktow {__version__} (https://github.com/decktow/decktow)",
    }

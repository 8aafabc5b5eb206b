"""Writing files: all of decktow's file writing goes through here.

Every writer is atomic: the data goes to a temporary file in the target's folder, which is renamed
onto the target only when writing succeeded, so a reader (or a resumed study) never sees a partial
file. The finished file gets the permissions a file created with ``open(path, "w")`` would get
(``0o666`` less the user's umask), not the ``0o600`` of :func:`tempfile.mkstemp`.

An output folder (``--out``) keeps a manifest of the files decktow wrote there,
:data:`MANIFEST_NAME` (:func:`open_out`, :func:`recording`): a new run into the folder removes the
files of the earlier run it does not write again, refuses a folder holding files decktow did not
write (unless ``overwrite``), and never deletes a file that is not in the manifest.

This module imports nothing else from decktow, so any module may use it without an import circle.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
from dataclasses import dataclass, field
from pathlib import Path

__all__ = [
    "atomic_path",
    "atomic_write_bytes",
    "atomic_write_text",
    "write_netcdf",
    "OutFolderError",
    "OutFolder",
    "open_out",
    "recording",
    "claim",
    "MANIFEST_NAME",
]

MANIFEST_NAME = ".decktow-manifest.json"
_TEMPORARY = re.compile(r"^\..+\.[0-9a-f]{8}\.tmp$")  # the names _create_temporary makes
SHOWN_FOREIGN = 5  # files named in a refusal


def _create_temporary(folder: Path, name: str) -> tuple[Path, int]:
    """Create a new empty file ``.<name>.<random>.tmp`` in ``folder``; return it and its mode.

    The file is created with mode ``0o666``, so the kernel applies the umask (and a default ACL, if
    the folder has one) exactly as for any newly created file. The process umask is never changed.
    """
    for _ in range(100):
        tmp = folder / f".{name}.{secrets.token_hex(4)}.tmp"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        try:
            mode = os.fstat(fd).st_mode & 0o7777
        finally:
            os.close(fd)
        return tmp, mode
    raise FileExistsError(f"no free temporary file name for {name!r} in {folder}")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path beside ``path``; on success rename it onto ``path``, on error delete it.

    Readers never see a partial file: ``with atomic_path(p) as tmp: write(tmp)``. The writer may
    overwrite or replace ``tmp``; the renamed file gets the mode a newly created file gets.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    claim([path])  # in the manifest before the file exists: a kill never leaves an unlisted file
    tmp, mode = _create_temporary(path.parent, path.name)
    try:
        yield tmp
        os.chmod(tmp, mode)  # in case the writer replaced the file instead of writing into it
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` as UTF-8, atomically."""
    atomic_write_bytes(path, text.encode("utf-8"))


def write_netcdf(ds, path: str | os.PathLike) -> None:
    """Write an ``xarray.Dataset`` to NetCDF4 (h5netcdf engine) atomically."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")


# ---------------------------------------------------------------------------------------------
# Output folders and their manifest


class OutFolderError(ValueError):
    """An output folder is refused before anything runs. ``messages``: one line per problem."""

    def __init__(self, messages: list[str]):
        self.messages = list(messages)
        super().__init__("\n".join(self.messages))


@dataclass
class OutFolder:
    """An output folder being written: the files of its earlier manifest (``old``, relative paths),
    those this run claims (``claimed``), the command that writes it."""

    path: Path
    old: set = field(default_factory=set)
    claimed: set = field(default_factory=set)
    command: str = "run"
    pid: int = field(default_factory=os.getpid)
    created: bool = False  # open_out created the folder

    def discard_if_empty(self) -> None:
        """A folder open_out created and nothing was written into: removed again (manifest, empty
        subfolders and the folder), so a refusal after opening leaves no trace."""
        if not self.created or any(f != MANIFEST_NAME for f in _files(self.path)):
            return
        (self.path / MANIFEST_NAME).unlink(missing_ok=True)
        for root, _, _ in sorted(os.walk(self.path), key=lambda w: -len(w[0])):
            with contextlib.suppress(OSError):
                os.rmdir(root)

    def relative(self, path: str | os.PathLike) -> str | None:
        """``path`` relative to the folder (POSIX), or None when it is outside or is the manifest."""
        try:
            rel = Path(os.path.abspath(path)).relative_to(os.path.abspath(self.path)).as_posix()
        except ValueError:
            return None
        return None if rel in (".", MANIFEST_NAME) else rel

    def write_manifest(self, files) -> None:
        """The manifest lists ``files`` (relative paths), sorted; written atomically."""
        doc = {"written_by": "decktow", "command": self.command, "files": sorted(files)}
        atomic_write_text(self.path / MANIFEST_NAME, json.dumps(doc, indent=1) + "\n")

    def finish(self) -> list[str]:
        """After a run wrote its files: delete the earlier run's files it did not write again (only
        files of the manifest), remove folders that became empty, and list what is there now."""
        removed = []
        for rel in sorted(self.old - self.claimed):
            target = self.path / rel
            if target.is_file() or target.is_symlink():
                target.unlink(missing_ok=True)
                removed.append(rel)
                _remove_empty_parents(target.parent, self.path)
        self.write_manifest(r for r in self.claimed if (self.path / r).is_file())
        return removed


_ACTIVE: list[OutFolder] = []  # the folder being recorded, in this process


def claim(paths) -> None:
    """Add ``paths`` to the manifest of the folder being recorded (:func:`recording`), if they are in
    it. Called by :func:`atomic_path` before each file appears, and by writers in other processes'
    stead (paper_figures before forking, run_study for its cases' result files)."""
    if not _ACTIVE or _ACTIVE[-1].pid != os.getpid():  # forked workers: their parent claimed for them
        return
    folder = _ACTIVE[-1]
    new = {rel for rel in map(folder.relative, paths) if rel is not None} - folder.claimed
    if new:
        folder.claimed |= new
        folder.write_manifest(folder.old | folder.claimed)


@contextlib.contextmanager
def recording(folder: OutFolder):
    """Record every file written into ``folder`` while inside; on success :meth:`OutFolder.finish`.

    On an error (or Ctrl-C) the manifest keeps the earlier files and the new ones, so the next run
    into the folder still knows them all."""
    _ACTIVE.append(folder)
    try:
        folder.write_manifest(folder.old | folder.claimed)
        yield folder
        folder.finish()
    except BaseException:
        folder.discard_if_empty()  # refused or failed before writing anything
        raise
    finally:
        _ACTIVE.remove(folder)


def add_to_manifest(folder: str | os.PathLike, paths) -> None:
    """Add files written after a run (``decktow report``'s pages) to ``folder``'s manifest, so that the
    next run into the folder knows them as decktow's. Nothing is removed; a folder with no manifest is
    left without one (decktow did not write it)."""
    folder = Path(folder)
    if not (folder / MANIFEST_NAME).is_file():
        return
    try:
        doc = json.loads((folder / MANIFEST_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return
    out = OutFolder(folder, command=str(doc.get("command", "run")) if isinstance(doc, dict) else "run")
    extra = {rel for rel in map(out.relative, paths) if rel is not None}
    out.write_manifest(_read_manifest(folder) | extra)


def _remove_empty_parents(folder: Path, top: Path) -> None:
    """rmdir ``folder`` and its parents below ``top`` while they are empty (never a non-empty one)."""
    while os.path.abspath(folder) != os.path.abspath(top):
        try:
            folder.rmdir()
        except OSError:
            return
        folder = folder.parent


def _read_manifest(folder: Path) -> set:
    """The relative paths of an earlier manifest (only plain relative paths inside the folder)."""
    try:
        doc = json.loads((folder / MANIFEST_NAME).read_text(encoding="utf-8"))
        files = doc["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return set()
    if not isinstance(files, list):
        return set()
    return {
        f
        for f in files
        if isinstance(f, str) and f and not f.startswith("/") and ".." not in Path(f).parts and f != MANIFEST_NAME
    }


def _files(folder: Path) -> list[str]:
    """Every file (or link) below ``folder``, relative, sorted; links to folders are not followed."""
    out = []
    for root, dirs, names in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out.extend((rel / n).as_posix() for n in names)
        out.extend((rel / d).as_posix() for d in dirs if (Path(root) / d).is_symlink())
    return sorted(out)


def _probe(folder: Path) -> None:
    """Create ``folder`` and a probe file in it (then delete it): an unwritable folder fails here."""
    folder.mkdir(parents=True, exist_ok=True)
    tmp, _ = _create_temporary(folder, "decktow-probe")
    try:
        tmp.write_bytes(b"decktow")
    finally:
        tmp.unlink(missing_ok=True)


def open_out(path: str | os.PathLike, *, overwrite: bool = False, command: str = "run") -> OutFolder:
    """Check an output folder before anything runs, and return it for :func:`recording`.

    Refused (OutFolderError): a path that is a file; a folder holding files decktow did not write
    (not in its manifest; the first few named), unless ``overwrite``; a folder that cannot be created
    or written (a probe file is created and deleted). Temporary files of a killed decktow write
    (``.<name>.<8 hex digits>.tmp``) are deleted.
    """
    path = Path(path)
    created = not path.exists()
    if path.exists() and not path.is_dir():
        raise OutFolderError([f"--out {path}: exists and is not a folder; the rule is a folder (new or decktow's)"])
    old = _read_manifest(path) if path.is_dir() else set()
    temporaries = [f for f in (_files(path) if path.is_dir() else []) if _TEMPORARY.match(Path(f).name)]
    foreign = [f for f in (_files(path) if path.is_dir() else []) if f not in old and f != MANIFEST_NAME]
    foreign = [f for f in foreign if f not in temporaries]
    if foreign and not overwrite:
        shown = ", ".join(foreign[:SHOWN_FOREIGN]) + (
            f" and {len(foreign) - SHOWN_FOREIGN} more" if len(foreign) > SHOWN_FOREIGN else ""
        )
        raise OutFolderError(
            [
                f"--out {path}: holds {len(foreign)} file(s) decktow did not write ({shown}); the rule is a new "
                "or empty folder or one decktow wrote (it keeps a manifest, "
                f"{MANIFEST_NAME}), or --overwrite: decktow then writes its files there and deletes none of "
                "the others"
            ]
        )
    try:
        _probe(path)
    except OSError as exc:
        raise OutFolderError(
            [f"--out {path}: cannot be written ({exc.strerror or exc}); the rule is a folder you can write"]
        ) from None
    for f in temporaries:
        (path / f).unlink(missing_ok=True)
    return OutFolder(
        path=path,
        old={f for f in old if (path / f).exists() or (path / f).is_symlink()},
        command=command,
        created=created,
    )

"""Writing files: all of decktow's file writing goes through here.

Every writer is atomic: the data goes to a temporary file in the target's folder, which is renamed
onto the target only when writing succeeded, so a reader (or a resumed study) never sees a partial
file. The finished file gets the permissions a file created with ``open(path, "w")`` would get
(``0o666`` less the user's umask), not the ``0o600`` of :func:`tempfile.mkstemp`.

An output folder (``--out``) keeps a manifest of the files decktow wrote there,
:data:`MANIFEST_NAME` (:func:`open_out`, :func:`recording`, :func:`writing`). The folder rule, the
same for every command and API function that writes a folder:

- decktow replaces or deletes only the files its manifest lists, and only for the same kind of output
  (a run's files by a run, a study's by the same study); a folder holding files decktow did not write,
  or another command's results, is refused unless ``overwrite``, and even then none of those files is
  deleted or replaced (a file decktow would write over is refused by name); the manifest keeps another
  command's files as that command's (``"others"``: {command: files}), never this command's to replace;
- nothing outside the folder is touched: every path is resolved, a symbolic link in the folder that
  leads out of it is refused, a manifest entry outside the folder or under a link is ignored;
- one process at a time: the folder is locked (``flock`` on the folder) while it is written, so a
  second command into it is refused at once;
- the manifest says ``"complete": false`` until every file was written, so a write cut short (a full
  disk, Ctrl-C) never leaves a manifest claiming success.

This module imports nothing else from decktow but :mod:`decktow.ncfile` (the NetCDF writer, which imports
nothing of decktow), so any module may use it without an import circle.
"""

from __future__ import annotations

import contextlib
import fnmatch
import glob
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
    "writing",
    "active",
    "claim",
    "discard_temporaries",
    "refuse_existing",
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


def discard_temporaries(path: str | os.PathLike) -> None:
    """Delete the temporary files a write of ``path`` cut short left (``.<name>.<8 hex digits>.tmp``
    beside it); nothing else."""
    path = Path(path)
    for tmp in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
        if _TEMPORARY.match(tmp.name) and len(tmp.name) == len(path.name) + 14 and not tmp.is_symlink():
            tmp.unlink(missing_ok=True)


def refuse_existing(path: str | os.PathLike, overwrite: bool) -> None:
    """A writer of a file the caller names (a RAO or a record converted to decktow's layout) never
    replaces a file unless told to: FileExistsError unless ``overwrite``."""
    if not overwrite and (os.path.exists(path) or os.path.islink(path)):
        raise FileExistsError(
            f"{path}: exists; the rule is a new file, or overwrite=True to replace it (decktow replaces no file "
            "it was not told to)"
        )


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` as UTF-8, atomically."""
    atomic_write_bytes(path, text.encode("utf-8"))


IN_MEMORY_NETCDF = 256e6  # [bytes] a Dataset up to this size is encoded in memory, then written in one piece


def write_netcdf(ds, path: str | os.PathLike) -> None:
    """Write an ``xarray.Dataset`` to NetCDF4 atomically: the file of xarray's h5netcdf engine.

    Up to :data:`IN_MEMORY_NETCDF` the file is encoded in memory and written as bytes: a full disk
    then raises a plain OSError (HDF5 writing into a file on a full disk fails in its destructors and
    can end the process). Coordinates get no ``_FillValue`` (CF: a coordinate has no missing values).
    A Dataset :mod:`decktow.ncfile` covers (every run's, study's and operability study's) is written by it,
    the same file in a tenth of the time; any other by xarray (``engine="h5netcdf"``)."""
    from . import ncfile

    encoding = {str(n): {"_FillValue": None} for n, c in ds.coords.items() if c.dtype.kind == "f"}
    direct = ncfile.supported(ds, encoding) is None
    if ds.nbytes <= IN_MEMORY_NETCDF:
        if direct:
            atomic_write_bytes(path, ncfile.netcdf_bytes(ds, encoding))
        else:
            atomic_write_bytes(path, bytes(ds.to_netcdf(engine="h5netcdf", encoding=encoding)))
        return
    with atomic_path(path) as tmp:
        if direct:
            ncfile.write_file(ds, tmp, encoding)
        else:
            ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)


# ---------------------------------------------------------------------------------------------
# Output folders and their manifest

try:  # POSIX: an advisory lock on the folder while it is written; elsewhere no lock
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None

_LOCKS: list[int] = []  # folder locks this process holds (closed in forked children: not theirs)


def _close_locks_in_child() -> None:
    for fd in _LOCKS:
        with contextlib.suppress(OSError):
            os.close(fd)
    _LOCKS.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_close_locks_in_child)


class OutFolderError(ValueError):
    """An output folder is refused before anything runs. ``messages``: one line per problem."""

    def __init__(self, messages: list[str]):
        self.messages = list(messages)
        super().__init__("\n".join(self.messages))


@dataclass
class OutFolder:
    """An output folder being written: the files of its earlier manifest that this command may replace
    or delete (``old``, relative paths), those this run claims (``claimed``), the command that writes it.
    ``keep_old``: add files only (``decktow report``), never delete the earlier ones."""

    path: Path
    old: set = field(default_factory=set)
    claimed: set = field(default_factory=set)
    command: str = "run"
    pid: int = field(default_factory=os.getpid)
    created: bool = False  # open_out created the folder
    keep_old: bool = False
    lock: int | None = None  # the locked folder's file descriptor
    changed: bool = False  # a file was claimed or removed: the manifest says incomplete until finish
    others: dict = field(default_factory=dict)  # {command: files} of other commands kept beside (--overwrite)

    @property
    def root(self) -> str:
        return os.path.realpath(self.path)

    def release(self) -> None:
        """Unlock the folder (idempotent): another process may write it from now on."""
        if self.lock is not None and self.pid == os.getpid():
            with contextlib.suppress(ValueError):
                _LOCKS.remove(self.lock)
            with contextlib.suppress(OSError):
                os.close(self.lock)
        self.lock = None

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

    def write_manifest(self, files, complete: bool = False) -> None:
        """The manifest lists ``files`` (relative paths), sorted; written atomically. ``complete``: every
        file of the command was written (False while writing and after a write cut short)."""
        doc = {"written_by": "decktow", "command": self.command, "complete": complete, "files": sorted(files)}
        others = {k: sorted(r for r in v if _regular(Path(self.root), r)) for k, v in sorted(self.others.items())}
        if any(others.values()):  # still decktow's, of another command: never this command's to replace
            doc["others"] = {k: v for k, v in others.items() if v}
        atomic_write_text(self.path / MANIFEST_NAME, json.dumps(doc, indent=1) + "\n")

    def retract(self, rel: str) -> None:
        """Delete one of the earlier run's files now, before this run writes the others (a summary that
        must never stand beside another run's results); the manifest says incomplete from here on."""
        if rel in self.old and _regular(Path(self.root), rel):
            self.changed = True
            self.write_manifest(self.old | self.claimed)
            (Path(self.root) / rel).unlink()

    def existing(self) -> set:
        """The files of the manifest-to-be (earlier and claimed) that are there now."""
        return {r for r in self.old | self.claimed if _regular(Path(self.root), r)}

    def finish(self) -> list[str]:
        """After a run wrote its files: delete the earlier run's files it did not write again (only
        files of the manifest, of the same kind, inside the folder and not behind a link), remove
        folders that became empty, and list what is there now."""
        removed = []
        root = Path(self.root)
        for rel in sorted(set() if self.keep_old else self.old - self.claimed):
            if _regular(root, rel):
                (root / rel).unlink(missing_ok=True)
                removed.append(rel)
                _remove_empty_parents((root / rel).parent, root)
        self.old -= set(removed)
        self.write_manifest(self.existing(), complete=True)
        return removed


_ACTIVE: list[OutFolder] = []  # the folder being recorded, in this process


def _regular(root: Path, rel: str) -> bool:
    """``root/rel`` is a regular file reached without a link, inside ``root`` (a real path)."""
    target = root / rel
    return (
        target.is_file()
        and not target.is_symlink()
        and os.path.realpath(target.parent) == os.path.normpath(target.parent)
    )


def _inside(root: Path, rel: str) -> bool:
    """Writing ``root/rel`` stays inside ``root``: no component of its folder is a link."""
    parent = (root / rel).parent
    while not parent.exists() and parent != root:  # folders still to be created
        parent = parent.parent
    return os.path.realpath(parent) == os.path.normpath(parent) and Path(os.path.normpath(parent)).is_relative_to(root)


def claim(paths) -> None:
    """Add ``paths`` to the manifest of the folder being recorded (:func:`recording`), if they are in
    it. Called by :func:`atomic_path` before each file appears, and by writers in other processes'
    stead (paper_figures before forking, run_study for its cases' result files).

    Raises OutFolderError, before anything is written, for a path that holds a file decktow may not
    replace (not in this command's manifest) or that leads out of the folder through a link."""
    if not _ACTIVE or _ACTIVE[-1].pid != os.getpid():  # forked workers: their parent claimed for them
        return
    folder = _ACTIVE[-1]
    new = {rel for rel in map(folder.relative, paths) if rel is not None} - folder.claimed
    if not new:
        return
    root = Path(folder.root)
    problems = []
    for rel in sorted(new):
        target = root / rel
        if not _inside(root, rel):
            problems.append(
                f"--out {folder.path}: {rel} leads out of the folder through a link; decktow writes nothing there"
            )
        elif (target.exists() or target.is_symlink()) and rel not in folder.old:
            problems.append(
                f"--out {folder.path}: {rel} exists and decktow did not write it (or another command did); "
                "decktow never replaces such a file: move it or use another --out"
            )
    if problems:
        raise OutFolderError(problems[:SHOWN_FOREIGN])
    folder.claimed |= new
    folder.changed = True
    folder.write_manifest(folder.old | folder.claimed)


@contextlib.contextmanager
def recording(folder: OutFolder):
    """Record every file written into ``folder`` while inside; on success :meth:`OutFolder.finish`.

    On an error (or Ctrl-C) the manifest keeps the earlier files and the new ones that were written,
    with ``"complete": false``, so the next run into the folder still knows them all. The folder's
    lock is released at the end either way."""
    _ACTIVE.append(folder)
    try:
        yield folder
        folder.finish()
    except BaseException:
        for rel in folder.claimed:  # a write cut short here or in a stopped worker: never a finished file
            with contextlib.suppress(OSError):
                discard_temporaries(Path(folder.root) / rel)
        folder.discard_if_empty()  # refused or failed before writing anything
        if folder.changed and folder.path.is_dir():  # what is there now; a refusal before any change leaves it
            with contextlib.suppress(OSError):  # a full disk may refuse this too: it says complete: false
                folder.write_manifest(folder.existing())
        raise
    finally:
        _ACTIVE.remove(folder)
        folder.release()


def active(path: str | os.PathLike) -> OutFolder | None:
    """The folder being recorded in this process whose real path is ``path``'s, if any."""
    root = os.path.realpath(path)
    for folder in reversed(_ACTIVE):
        if folder.pid == os.getpid() and folder.root == root:
            return folder
    return None


@contextlib.contextmanager
def writing(out, *, command: str, overwrite: bool = False, expect=(), add: bool = False):
    """The folder rule for a writer of the Python API (``Result.to_files``, ``run_study``,
    ``run_operability``, ``write_report``, the MuJoCo check): yield the :class:`OutFolder` to write.

    ``out`` is a path (opened with :func:`open_out` and recorded here), an OutFolder the caller opened
    (the CLI opens it before simulating) or a folder already being recorded in this process (a report
    written by a run): then its recording is used and nothing is opened again."""
    if isinstance(out, OutFolder):
        if out in _ACTIVE:
            yield out
        else:
            with recording(out) as folder:
                yield folder
        return
    folder = active(out)
    if folder is not None:
        yield folder
        return
    with recording(open_out(out, overwrite=overwrite, command=command, expect=expect, add=add)) as folder:
        yield folder


def _remove_empty_parents(folder: Path, top: Path) -> None:
    """rmdir ``folder`` and its parents below ``top`` while they are empty (never a non-empty one)."""
    while os.path.abspath(folder) != os.path.abspath(top):
        try:
            folder.rmdir()
        except OSError:
            return
        folder = folder.parent


def _plain(files) -> set:
    """The plain relative paths inside the folder among a manifest's ``files`` (a list)."""
    if not isinstance(files, list):
        return set()
    return {
        f
        for f in files
        if isinstance(f, str)
        and f
        and not f.startswith("/")
        and "\\" not in f
        and ".." not in Path(f).parts
        and f != MANIFEST_NAME
        and Path(f).as_posix() == f
    }


def _read_manifest(folder: Path) -> tuple[str | None, set, dict]:
    """The command, the relative paths of an earlier manifest (only plain relative paths inside the
    folder) and those of other commands it keeps beside them ({command: paths}); (None, empty, {}) when
    there is none or it cannot be read."""
    try:
        doc = json.loads((folder / MANIFEST_NAME).read_text(encoding="utf-8"))
        files, command, others = doc["files"], doc.get("command", "run"), doc.get("others", {})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None, set(), {}
    if not isinstance(files, list) or not isinstance(command, str):
        return None, set(), {}
    others = others if isinstance(others, dict) else {}
    return command, _plain(files), {k: _plain(v) for k, v in others.items() if isinstance(k, str) and k != command}


def _files(folder: Path) -> list[str]:
    """Every file (or link) below ``folder``, relative, sorted; links to folders are not followed."""
    out = []
    for root, dirs, names in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out.extend((rel / n).as_posix() for n in names)
        out.extend((rel / d).as_posix() for d in dirs if (Path(root) / d).is_symlink())
    return sorted(out)


def _leaving_links(folder: Path, files: list[str]) -> list[str]:
    """The links among ``files`` that lead out of ``folder`` (a real path) or nowhere."""
    out = []
    for rel in files:
        p = folder / rel
        if p.is_symlink():
            dest = Path(os.path.realpath(p))
            if not dest.is_relative_to(folder) or not dest.exists():
                out.append(rel)
    return out


def _probe(folder: Path) -> None:
    """Create ``folder`` and a probe file in it (then delete it): an unwritable folder fails here."""
    folder.mkdir(parents=True, exist_ok=True)
    tmp, _ = _create_temporary(folder, "decktow-probe")
    try:
        tmp.write_bytes(b"decktow")
    finally:
        tmp.unlink(missing_ok=True)


def _lock(folder: Path, shown: Path) -> int | None:
    """An exclusive advisory lock on ``folder`` (its descriptor), or OutFolderError if another process
    holds it. None where the platform has no flock."""
    if fcntl is None:
        return None
    fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0))
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise OutFolderError(
            [
                f"--out {shown}: another decktow command is writing into this folder now; the rule is one "
                "command per folder at a time: wait for it to end, or use another --out"
            ]
        ) from None
    _LOCKS.append(fd)
    return fd


def _listing(names: list[str]) -> str:
    more = f" and {len(names) - SHOWN_FOREIGN} more" if len(names) > SHOWN_FOREIGN else ""
    return ", ".join(names[:SHOWN_FOREIGN]) + more


def _refusals(path: Path, command: str, kind, theirs, foreign, leaving, overwrite, add) -> list[str]:
    """Why a folder is refused (open_out's rules), one line each; empty when it is not."""
    if leaving:
        return [
            f"--out {path}: holds {len(leaving)} link(s) leading out of the folder ({_listing(leaving)}); the rule "
            "is a folder whose links stay inside it: decktow never writes or deletes through them"
        ]
    if overwrite or add:
        return []
    problems = []
    if theirs:
        problems.append(
            f"--out {path}: holds the results of {kind} ({len(theirs)} file(s): {_listing(theirs)}); "
            f"the rule is another --out for this `decktow {command}`, or --overwrite: decktow then writes "
            "beside them and deletes or replaces none of them"
        )
    if foreign:
        problems.append(
            f"--out {path}: holds {len(foreign)} file(s) decktow did not write ({_listing(foreign)}); the rule is "
            "a new or empty folder or one decktow wrote (it keeps a manifest, "
            f"{MANIFEST_NAME}), or --overwrite: decktow then writes its files there and deletes or replaces "
            "none of the others"
        )
    return problems


def open_out(
    path: str | os.PathLike,
    *,
    overwrite: bool = False,
    command: str = "run",
    expect=(),
    add: bool = False,
) -> OutFolder:
    """Check an output folder before anything runs, lock it, and return it for :func:`recording`.

    Refused (OutFolderError): a path that is a file; a folder that cannot be created or written (a
    probe file is created and deleted); a folder another process is writing (locked); a folder with a
    link leading out of it; unless ``overwrite``, a folder holding files decktow did not write (not in
    its manifest; the first few named) or another command's results (its manifest names the command);
    a file of ``expect`` (relative paths the command will write, or patterns with ``*``) that decktow
    may not replace, even with ``overwrite``. ``add``: the command adds files to a folder of any kind
    (``decktow report``): the folder's files are neither refused nor deleted, its manifest's command is kept. Temporary
    files of a killed decktow write (``.<name>.<8 hex digits>.tmp`` beside a file of the manifest) are
    deleted.
    """
    path = Path(path)
    created = not path.exists() and not path.is_symlink()
    if path.is_symlink() and not path.exists():
        raise OutFolderError(
            [
                f"--out {path}: a symbolic link to {os.readlink(path)}, which does not exist; the rule is a folder "
                "(new or decktow's) or a link to one"
            ]
        )
    if (path.exists() or path.is_symlink()) and not path.is_dir():
        raise OutFolderError([f"--out {path}: exists and is not a folder; the rule is a folder (new or decktow's)"])
    try:
        _probe(path)
    except OSError as exc:
        raise OutFolderError(
            [f"--out {path}: cannot be written ({exc.strerror or exc}); the rule is a folder you can write"]
        ) from None
    root = Path(os.path.realpath(path))
    fd = _lock(root, path)
    try:
        return _open_locked(path, root, fd, created, overwrite, command, expect, add)
    except BaseException:
        if fd is not None:
            _LOCKS.remove(fd)
            os.close(fd)
        if created:
            OutFolder(path=path, created=True).discard_if_empty()
        raise


def _expected(root: Path, files: list[str], expect) -> list[str]:
    """The relative paths of ``expect`` (names, or patterns with ``*`` such as ``figures/gumbel_*.png`` for
    files whose names the command knows only when it writes them); a pattern stands for the files there
    that match it."""
    out = set()
    for rel in expect:
        out |= set(fnmatch.filter(files, rel)) if "*" in rel else {rel}
    return sorted(out)


def _open_locked(path, root, fd, created, overwrite, command, expect, add) -> OutFolder:
    files = _files(root)
    kind, listed, others = _read_manifest(root)
    if add:
        command = kind or command
    named = {**others, kind or command: listed}
    kinds = {k: {f for f in v if _regular(root, f)} for k, v in named.items()}
    listed = set().union(*kinds.values())  # no entry under a link, nor a link itself
    ours = kinds.pop(command, set())
    theirs = sorted(listed - ours)
    kind = ", ".join(f"`decktow {k}`" for k, v in sorted(kinds.items()) if v)
    # a write killed before its first rename leaves a temporary of a name the manifest claims but no file
    claimed = set(named.get(command, ()))
    temporaries = [
        f
        for f in files
        if _TEMPORARY.match(Path(f).name)
        and (Path(f).parent / Path(f).name[1:-13]).as_posix() in claimed
        and _regular(root, f)
    ]
    foreign = [f for f in files if f not in listed and f != MANIFEST_NAME and f not in temporaries]
    leaving = _leaving_links(root, files)
    problems = _refusals(path, command, kind, theirs, foreign, leaving, overwrite, add)
    for rel in _expected(root, files, expect):
        target = root / rel
        if (target.exists() or target.is_symlink()) and rel not in ours:
            problems.append(
                f"--out {path}: {rel} exists and decktow did not write it (or another command did); decktow never "
                "replaces such a file, even with --overwrite: move it or use another --out"
            )
    if problems:
        raise OutFolderError(problems)
    for f in temporaries:
        (root / f).unlink(missing_ok=True)
    others = {k: v for k, v in kinds.items() if v}
    return OutFolder(path=path, old=ours, command=command, created=created, keep_old=add, lock=fd, others=others)

"""What the commands share: the consoles, the exit codes, the options several commands take, and the
steps they have in common (the scenario loaded or refused, --out opened, warnings, the report written).

The exit codes are described in :mod:`decktow.cli`'s docstring (docs/reference/exit-codes.md is made from it).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

from .progress import Counter

console = Console(highlight=False)
err_console = Console(stderr=True, highlight=False)

EXIT_DIVERGED = 1
EXIT_BAD_INPUT = 2
EXIT_OVERTURNED = 3  # also a hard point through the deck (deck_penetration)
EXIT_INTERRUPTED = 130  # Ctrl-C: 128 + SIGINT, as a shell reports it

# the options several commands share, spelled once
Overwrite = Annotated[
    bool,
    typer.Option("--overwrite", help="write into an --out that holds files decktow did not write (none is replaced)"),
]
Workers = Annotated[
    int | None, typer.Option("--workers", "-j", metavar="N", help="local worker processes  [default: every usable CPU]")
]
Scheduler = Annotated[str | None, typer.Option(metavar="ADDRESS", help="address of a dask.distributed scheduler")]


def _record_command(ctx) -> None:
    """The command line of the command now running (``ctx``, its Typer context), rebuilt from what it was
    given on the command line (each option as typed, in its declared order), for the outputs' provenance
    (decktow.provenance)."""
    from ..provenance import set_command_line

    args = ctx.command_path.split()[1:]
    for param in ctx.command.params:
        source = ctx.get_parameter_source(param.name)
        value = ctx.params.get(param.name)
        if getattr(source, "name", "") not in ("COMMANDLINE", "ENVIRONMENT"):
            continue
        if param.param_type_name == "argument":
            args += [str(v) for v in value] if isinstance(value, list | tuple) else [str(value)]
        elif getattr(param, "is_flag", False) and not getattr(param, "count", False):
            names = param.opts if value else param.secondary_opts
            args += [next((o for o in names if o.startswith("--")), names[0])] if names else []
        else:
            name = next((o for o in param.opts if o.startswith("--")), param.opts[0])
            for v in value if param.multiple else [value]:
                args += [name, str(v)]
    set_command_line(args)
    ctx.call_on_close(lambda: set_command_line(None))  # the command's only: not a later call's of the API


def _refuse(exc, what: str = "the scenario was refused; nothing was simulated or written") -> typer.Exit:
    err_console.print(f"[bold red]error:[/] {what}.")
    for line in exc.messages:
        err_console.print(f"  {escape(line)}", soft_wrap=True)
    return typer.Exit(EXIT_BAD_INPUT)


def _load(scenario: str, overrides: list[str] | None, warn: bool = True):
    """The scenario, refused with exit 2; the keys it gives that its laws do not use warned on stderr."""
    from ..errors import ScenarioError
    from ..scenario.load import load_scenario
    from ..scenario.rules import unused_keys
    from ..scenario.window import MOVED, moved_by

    try:
        sc = load_scenario(scenario, overrides or [])
    except ScenarioError as exc:
        raise _refuse(exc) from None
    if warn:
        _print_warnings(unused_keys(sc))
    note = sc.notes.get("steady_start", "")
    if moved_by(overrides or []) and note.startswith(MOVED) and f"duration = {sc.duration:g} s (" in note:
        note = escape(note)  # moved by this run's --set (not an older note of a scenario.toml): stated
        err_console.print(f"[bold yellow]warning:[/] steady_start = {sc.steady_start:g} s: {note}", soft_wrap=True)
    return sc


def _open_out(ctx, out: Path, overwrite: bool, command: str, expect=(), report: bool = False):
    """--out checked before anything runs (decktow.io.open_out): exit 2 when refused. ``expect``: the
    files the command writes (a file of that name decktow did not write is refused, even with
    --overwrite); ``report``: with report.html. The folder's lock is released when the command's
    context ``ctx`` closes, however the command ends."""
    from ..io import OutFolderError, open_out

    try:
        folder = open_out(out, overwrite=overwrite, command=command, expect=[*expect, *(["report.html"] * report)])
    except OutFolderError as exc:
        raise _refuse(exc, "the output folder was refused; nothing was simulated or written") from None
    ctx.call_on_close(folder.release)  # the folder's lock ends with the command, however it ends
    return folder


class _Counter(Counter):
    """A progress bar of a count (:class:`.progress.Counter`) on this module's console."""

    def __init__(self, label: str, unit: str, **kw):
        super().__init__(console, label, unit, **kw)


def _write_failed(out: Path, exc: OSError) -> typer.Exit:
    """A file could not be written (a full disk, a folder gone): one line, exit 1."""
    err_console.print(f"[bold red]error:[/] cannot write into {escape(str(out))}: {escape(exc.strerror or str(exc))}")
    return typer.Exit(EXIT_DIVERGED)


def _print_warnings(warnings) -> None:
    """Warnings on stderr, also with --quiet: what of a run lies off the ship's deck (summary.json
    ``warnings``), keys a scenario's laws do not use, a study's cases that are the same scenario."""
    for w in warnings:
        err_console.print(f"[bold yellow]warning:[/] {escape(w)}", soft_wrap=True)


def _write_report(folder: Path, quiet: bool, case_reports: bool = True) -> Path:
    """Write folder/report.html; exit 1 when it cannot be written, 2 when the folder is no output."""
    from ..io import OutFolderError
    from ..report import ReportError, write_report

    try:
        path = write_report(folder, case_reports=case_reports)  # its pages join the folder's manifest
    except OutFolderError as exc:
        raise _refuse(exc, "the report was refused; no file was replaced") from None
    except ReportError as exc:  # not an output folder, or a file of it that cannot be read: named, no traceback
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}", soft_wrap=True)  # a path never cut
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:
        err_console.print(
            f"[bold red]error:[/] cannot write the report into {escape(str(folder))}: {escape(str(exc))}",
            soft_wrap=True,
        )
        raise typer.Exit(EXIT_DIVERGED) from None
    if not quiet:
        _print_report(path)
    return path


def _print_report(path: Path) -> None:
    console.print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, one file, opens offline)")

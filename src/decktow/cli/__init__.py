"""Command line: ``decktow run | presets | show | study | studies | operability | validate mujoco``.

The commands live one module a command (``run_cmd``, ``study_cmd``, ``operability_cmd``, ``report_cmd``,
``validate_cmd``; ``listing``: presets, studies, show), what they share in ``common`` (the consoles, the exit
codes, the steps of loading, refusing and writing) and the progress bars in ``progress``; this module is the
app: its options and its commands, in the order ``decktow --help`` lists them.

Exit codes: 0 success; 1 the run stopped early (diverged; partial results written, flagged
``complete: false``) or its files could not be written; 2 the input was refused (nothing simulated,
nothing written): the scenario, the run's budget (--max-memory, --max-steps) or --out; 3 the run
stopped on a safety event: a body overturned or a hard point went through the deck (status
``overturned`` / ``deck_penetration``; results up to then written, ``complete: false``); 130 Ctrl-C
(status ``interrupted``; results up to then written, ``complete: false``). ``decktow study``: 0 when
every case ran, a case stopped on a safety event included (a result: its status in cases.csv); 1 when
a case diverged or raised.
"""

from __future__ import annotations

import contextlib
from typing import Annotated

import typer

from ..tables import (  # noqa: F401 (the summary tables' old home: importable from here)
    _declared_rows,
    _fmt_intervals,
    _fmt_limit_value,
    _summary_table,
    _verdict_rows,
    comparison_table,
    fatigue_table,
    validation_tables,
)
from . import listing, operability_cmd, report_cmd, run_cmd, study_cmd, validate_cmd
from .common import (  # noqa: F401 (the exit codes described above, importable from here)
    EXIT_BAD_INPUT,
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    EXIT_OVERTURNED,
    console,
)

# plain help (rich_markup_mode=None): "[all cores]" and other bracketed defaults shown literally, flags without
# a type, the help wrapped between words at any width instead of cut in a narrow column
app = typer.Typer(
    add_completion=False,
    rich_markup_mode=None,
    pretty_exceptions_show_locals=False,
    no_args_is_help=False,
    help="decktow: shipboard aircraft traction on a moving deck. `decktow run` simulates the winch paper's baseline.",
)
with contextlib.suppress(ImportError, AttributeError):  # the help wrapped between words, never inside --no-x or a name
    from typer._click import _textwrap

    class _HelpWrapper(_textwrap.TextWrapper):
        def __init__(self, *args, **kw):
            super().__init__(*args, **kw)
            self.break_on_hyphens = False

    _textwrap.TextWrapper = _HelpWrapper


def _print_version(value: bool) -> None:
    if value:
        from .. import __version__

        console.print(f"decktow {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_print_version, is_eager=True, help="Print decktow's version and exit."),
    ] = False,
) -> None:
    pass  # the app's options only; its help text is the Typer's


# the commands, in the order `decktow --help` lists them
app.command(short_help="Simulate a scenario; its results and figures into --out.")(run_cmd.run)
app.command()(listing.presets)
app.command(short_help="Print the resolved scenario as TOML, with units and notes.")(listing.show)
app.command(short_help="Run a parameter study, its cases in parallel.")(study_cmd.study)
app.command(short_help="P(violation) per sea condition and the go / no-go envelope.")(operability_cmd.operability)
app.command("report", short_help="Write FOLDER/report.html, one page that opens offline.")(report_cmd.report_cmd)
app.command()(listing.studies)
app.add_typer(validate_cmd.validate_app, name="validate")


def main():  # console-script entry point
    app()

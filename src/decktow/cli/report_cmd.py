"""``decktow report``: FOLDER/report.html for a run's, a study's or an operability study's folder."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .common import _write_report


def report_cmd(
    folder: Annotated[
        Path, typer.Argument(metavar="FOLDER", help="a run's --out folder, a study's or an operability study's")
    ] = Path("decktow-out"),
    cases: Annotated[
        bool,
        typer.Option(
            help="for a study: also write reports/<case>.html per kept case; for an operability study, "
            "reports/<condition>/r<i>.html per kept realisation"
        ),
    ] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print nothing")] = False,
):
    """Write FOLDER/report.html: one self-contained page (verdict, scenario, summary, top-view animation,
    figures) that opens offline; for a study, the cases with their verdicts and the overlays; for an
    operability study, the envelope, the probability table with intervals and the binding criteria."""
    _write_report(folder, quiet, case_reports=cases)

"""Reports: one self-contained offline HTML page (``report.html``) per run folder, per study folder and
per operability study folder.

``decktow report DIR`` (and ``decktow run/study ... --report``) call :func:`write_report`. The page
inlines its styles, script, figures (PNG as base64) and data: it fetches nothing when opened.

Extension point: a report kind is a pair (``detect(folder) -> bool``, ``build(folder) -> (title,
subtitle, sections)``) registered with :func:`register_report`; the page is drawn by
:func:`decktow.report.page.render_page` from the :class:`~decktow.report.page.Section` list, whatever
the kind. The operability, study and run kinds are registered here; another kind registers its own,
first in the list so that it is tried before these::

    from decktow.report import Section, register_report

    def build(folder):
        return "decktow fatigue: x", "subtitle", [Section("damage", "Damage", "<p>...</p>")]

    register_report("fatigue", lambda folder: (folder / "fatigue.json").is_file(), build)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..io import atomic_write_text
from .files import ReportError
from .page import Section, render_page

__all__ = ["Section", "render_page", "register_report", "write_report", "report_kind", "ReportError"]

REPORT_NAME = "report.html"


Builder = Callable[[Path], tuple[str, str, list[Section]]]
_KINDS: list[tuple[str, Callable[[Path], bool], Builder]] = []


def register_report(kind: str, detect: Callable[[Path], bool], build: Builder, *, first: bool = True) -> None:
    """Add a report kind: ``detect(folder)`` says whether a folder is of this kind, ``build(folder)``
    returns ``(title, subtitle, sections)``. ``first``: try it before the kinds already registered."""
    global _KINDS
    entry = (kind, detect, build)
    others = [k for k in _KINDS if k[0] != kind]
    _KINDS = [entry, *others] if first else [*others, entry]


def _is_run(folder: Path) -> bool:
    return (folder / "results.nc").is_file() and (folder / "summary.json").is_file()


def _is_study(folder: Path) -> bool:
    return (folder / "study.json").is_file() or (folder / "results").is_dir() and (folder / "cases.csv").is_file()


def _build_run(folder: Path):
    from .run import load_run, run_sections

    ds, summary, sc = load_run(folder)
    from .. import __version__

    name = ds.attrs.get("scenario_name", folder.name)
    subtitle = (
        f"decktow {__version__} report of {folder.name}/: scenario {name}, "
        f"{summary.get('final_time_s', 0):.2f} s simulated, status {summary.get('status', 'complete')}."
    )
    figs = folder / "figures"
    return f"decktow run: {name}", subtitle, run_sections(ds, summary, sc, figs if figs.is_dir() else None)


def _build_study(folder: Path, case_reports: bool = True):
    from .study import _manifest, study_sections, write_case_reports

    links = write_case_reports(folder) if case_reports else {}
    manifest = _manifest(folder)
    name = manifest.get("name", folder.name)
    return (
        f"decktow study: {name}",
        f"{len(manifest.get('cases', {}))} cases in {folder.name}/",
        study_sections(folder, links),
    )


def _is_operability(folder: Path) -> bool:
    from .operability import is_operability

    return is_operability(folder)


def _build_operability(folder: Path, case_reports: bool = True):
    from .operability import build_operability

    return build_operability(folder, case_reports)


register_report("operability", _is_operability, _build_operability, first=False)
register_report("study", _is_study, _build_study, first=False)
register_report("run", _is_run, _build_run, first=False)


def report_kind(folder: str | Path) -> str | None:
    """The registered kind of ``folder``, or None."""
    folder = Path(folder)
    for kind, detect, _ in _KINDS:
        if detect(folder):
            return kind
    return None


def write_report(folder: str | Path, *, case_reports: bool = True) -> Path:
    """Write ``folder/report.html`` for a run's, a study's or an operability study's output folder (or
    a registered kind's).

    ``case_reports``: for a study, also write ``reports/<case>.html`` for each case whose time series
    were kept, linked from the study's page; for an operability study, ``reports/<condition>/r<i>.html``
    for each realisation kept with ``--keep-timeseries``.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ReportError(f"{folder}: not a folder")
    for kind, detect, build in _KINDS:
        if detect(folder):
            from ..io import OutFolderError, writing

            # decktow's folder rule: the pages join the folder's manifest; a file of that name that decktow
            # did not write is never replaced
            with writing(folder, command="report", expect=[REPORT_NAME], add=True):
                try:
                    if kind == "study":
                        title, subtitle, sections = _build_study(folder, case_reports)
                    elif kind == "operability":
                        title, subtitle, sections = _build_operability(folder, case_reports)
                    else:
                        title, subtitle, sections = build(folder)
                except (ReportError, OutFolderError):
                    raise
                except (ValueError, KeyError, TypeError, AttributeError) as exc:  # read without a check (files.py)
                    reason = " ".join(f"{type(exc).__name__}: {exc}".split())
                    raise ReportError(
                        f"{folder}: a file of this {kind}'s output cannot be read ({reason}); the rule is the files "
                        "as decktow wrote them: write the folder again with the command that wrote it"
                    ) from None
                path = folder / REPORT_NAME
                atomic_write_text(path, render_page(title, sections, subtitle=subtitle))
            return path
    raise ReportError(
        f"{folder}: neither a run's output (results.nc + summary.json), a study's (study.json) nor an "
        f"operability study's (operability.json + conditions.csv); the rule is a folder written by decktow "
        f"run, decktow study or decktow operability"
    )

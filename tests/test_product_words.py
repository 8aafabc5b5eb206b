"""The product speaks only of itself: no words of the people who build it in what users and readers see.

Searched: ``src`` (code, docstrings, messages, the presets), ``docs``, ``README.md``, ``CHANGELOG.md``,
``CONTRIBUTING.md``, ``CITATION.cff``, ``tests``, ``benchmarks``, ``tools``, ``.ci`` and the project files.
Refused (:data:`RULES`): references to issue trackers' numbers ("issue 12", "#12", "item 3 of"), words
of a work log (a "session", "this VM", "the development machine", "the issue's target", a "helper") and
file paths of the papers on a builder's disk ("../shared/papers", "000_..." file names): a paper is cited
by its authors and year (docs/references.md), a measurement by the machine (CPU model, cores) and the date.

Allowed, each precisely (:data:`ALLOWED`): pytest's fixture scope ``scope="session"`` and the journal
issue of a reference in CITATION.cff (``issue: 7``).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("src", "docs", "tests", "benchmarks", "tools", ".ci")
FILES = ("README.md", "CHANGELOG.md", "CONTRIBUTING.md", "CITATION.cff", "pyproject.toml", "mkdocs.yml")
SUFFIXES = {".py", ".md", ".toml", ".txt", ".cff", ".yml", ".yaml", ".csv", ".json", ".cfg", ".sh", ".js", ".css"}
#: generated or bulky data, no prose
SKIP_DIRS = {"__pycache__", ".pytest_cache", "site", ".ci-venv"}

#: (name, pattern): each a kind of builders' words (case-insensitive)
RULES = (
    ("an issue number", r"\bissues?[\s:#]*\d+"),
    ("an issue reference", r"(?<![&\w/#\"'])#[1-9]\d{0,3}\b(?![\w\-;\"'])"),
    ("an issue's item", r"\bitems? \d+ of\b|^\s*#+ -+ item \d+"),
    ("the issue", r"\bthe issue'?s?\b"),
    ("a work log", r"\bsessions?\b"),
    ("a remark on the machine", r"\bthis (VM|virtual machine)\b|\bdevelopment (VM|machine)\b"),
    ("a virtual machine", r"\bVMs?\b"),
    ("a helper", r"\bhelpers?\b"),
    ("a paper's file path", r"shared/papers|\b00\d_\w"),
)
_RULES = [(name, re.compile(pattern, re.IGNORECASE | re.MULTILINE)) for name, pattern in RULES]

#: (file suffix or name, the text taken out of a line before the rules read it): legitimate uses
ALLOWED = (
    (".py", re.compile(r"""\bscope=["']session["']""")),  # pytest's fixture scope
    ("CITATION.cff", re.compile(r"^\s*issue: \d+\s*$")),  # the journal issue of a cited article
)


def _files():
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            kept = path.suffix in SUFFIXES or (folder == ".ci" and not path.suffix)  # .ci/run: a script
            if path.is_file() and kept and not SKIP_DIRS.intersection(path.parts):
                yield path
    for name in FILES:
        if (ROOT / name).is_file():
            yield ROOT / name


def _without_allowed(path: Path, line: str) -> str:
    for where, rule in ALLOWED:
        if where in (path.suffix, path.name):
            line = rule.sub("", line)
    return line


def hits(path: Path, text: str) -> list[str]:
    """The lines of ``text`` (the file ``path``) with builders' words, each with the rule it breaks."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for name, rule in _RULES:
            match = rule.search(_without_allowed(path, line))
            if match:
                found.append(f"{path.relative_to(ROOT)}:{number}: {name} ({match.group(0)!r}): {line.strip()[:120]}")
    return found


@pytest.mark.slow
def test_no_builders_words_in_the_product():
    this = Path(__file__).resolve()
    found = []
    for path in _files():
        if path.resolve() == this:  # the rules' own text and examples
            continue
        found += hits(path, path.read_text(encoding="utf-8", errors="replace"))
    assert found == [], f"{len(found)} line(s) with builders' words:\n" + "\n".join(found)


def test_the_search_covers_the_product():
    names = {p.relative_to(ROOT).as_posix() for p in _files()}
    for expected in (
        "README.md",
        "CHANGELOG.md",
        "src/decktow/scenario/presets/three-winch-irregular.toml",
        "src/decktow/cli/__init__.py",
        "docs/performance.md",
        "tests/test_structure.py",
        "benchmarks/bench_run.py",
        "tools/docs_reference.py",
        ".ci/run",
    ):
        assert expected in names, expected


@pytest.mark.parametrize(
    "line",
    [
        "Issue 12: the baseline is safe",
        "as issue #27 asks",
        "fixed in #12.",
        "the issue's target (docs/performance.md)",
        "Issue 15 item 5 asks for 1000 realisations",
        "# --- item 7: kill -9 of the main process leaves no worker ----",
        "item 3 of the list",
        "measured this session",
        "## Fourth session (2026-12-13)",
        "2 min cold on the development VM",
        "on this VM's CPU",
        "a shared VM drifts",
        "Plain helpers, not a conftest.",
        "the papers (../shared/papers/000_winch.txt)",
        "see 001_rod_paper.txt",
        "issue: 7",
    ],
)
def test_the_rules_catch_builders_words(line):
    assert hits(ROOT / "README.md", line), line


def test_the_allowed_words_are_allowed_only_where_they_belong():
    assert hits(ROOT / "conftest.py", '@pytest.fixture(scope="session", autouse=True)') == []
    assert hits(ROOT / "conftest.py", '@pytest.fixture(scope="session")  # shared by the session') != []
    assert hits(ROOT / "README.md", 'a fixture of scope="session"') != []
    assert hits(ROOT / "CITATION.cff", "    issue: 7") == []
    assert hits(ROOT / "CITATION.cff", "message: see issue: 7") != []


@pytest.mark.parametrize(
    ("name", "line"),
    [
        ("run.py", '<i class="swatch" style="background:#212529"></i>'),
        ("run.py", "<span>&#9632; winch / deck fitting</span>"),
        ("cli_tests.py", "from cli_helpers import invoke"),
        ("a.py", "f'{value:#04x}'"),
        ("a.md", "Measured on 2026-12-23 on a 2-core AMD EPYC 7551 (Zen 1, 2.0 GHz)."),
        ("a.md", "| 100_000 | 1_000_000 |"),
        ("report.js", 'ctx.fillStyle = "#000";'),
        ("extra.css", "color: #333;"),
        ("a.py", "on a shared machine the numbers drift"),
    ],
)
def test_the_rules_leave_the_products_own_words(name, line):
    assert hits(ROOT / name, line) == [], line

"""The docs generators in tools/: they run, and the tables they write are the ones committed in docs/."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parents[1]


def _tool(name: str):
    """Import ``tools/<name>.py`` as a module (tools are scripts of the checkout, not a package)."""
    spec = importlib.util.spec_from_file_location(f"tools_{name}", CHECKOUT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_sea_report_reproduces_the_committed_tables(tmp_path):
    """RAO verification and parametric RAO: regenerated into a copy of docs/sea.md, nothing changes (the
    synthesis table, 3-hour records, is left to the tool's own runs)."""
    doc = tmp_path / "sea.md"
    shutil.copyfile(CHECKOUT / "docs" / "sea.md", doc)
    _tool("sea_report").main(["--doc", str(doc), "rao-verification", "parametric"])
    assert doc.read_text(encoding="utf-8") == (CHECKOUT / "docs" / "sea.md").read_text(encoding="utf-8")


def test_sea_report_replaces_only_its_block(tmp_path):
    doc = tmp_path / "sea.md"
    doc.write_text("# x\n\nbefore\n<!-- sea:rao-verification -->\nold\n<!-- /sea:rao-verification -->\nafter\n")
    _tool("sea_report").main(["--doc", str(doc), "rao-verification"])
    text = doc.read_text(encoding="utf-8")
    assert text.startswith("# x\n\nbefore\n<!-- sea:rao-verification -->\n| ship | speed [m/s] |")
    assert text.endswith("\n<!-- /sea:rao-verification -->\nafter\n") and "old" not in text
    with pytest.raises(SystemExit, match="no <!-- sea:parametric --> ... <!-- /sea:parametric --> block"):
        _tool("sea_report").main(["--doc", str(doc), "parametric"])


def test_the_paper_studies_report_covers_every_built_in_study():
    """The generator runs every built-in study and splices between the document's markers, which exist."""
    from decktow.studies import study_names

    tool = _tool("paper_studies_report")
    text = (CHECKOUT / "docs" / "paper-comparison.md").read_text(encoding="utf-8")
    assert text.count(tool.START) == 1 and text.count(tool.END) == 1
    tables = text.split(tool.START, 1)[1].split(tool.END, 1)[0]
    assert [line[4:] for line in tables.splitlines() if line.startswith("### ")] == study_names()

"""docs/assumptions.md lists every value the three-winch preset marks as 'assumed' in its [notes]."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from decktow.scenario.load import load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "assumptions.md"
NOTES = load_scenario("three-winch").notes
ASSUMED = sorted(key for key, text in NOTES.items() if text.strip().lower().startswith("assumed"))


def _doc_text() -> str:
    assert DOC.is_file(), f"{DOC} does not exist"
    return DOC.read_text(encoding="utf-8")


def test_doc_exists():
    assert DOC.is_file(), f"{DOC} does not exist"
    assert _doc_text().strip()


def test_preset_has_assumed_notes():
    # the check below would pass vacuously without them
    assert len(ASSUMED) >= 20
    assert "winches.front.rope.axial_stiffness" in ASSUMED
    assert "wind.direction" in ASSUMED
    assert "aircraft.mass" not in ASSUMED  # taken from the paper, not assumed


@pytest.mark.parametrize("key", ASSUMED)
def test_assumed_key_is_documented(key):
    # the whole key, not a prefix of a longer key (e.g. control.k vs control.kp)
    pattern = rf"(?<![\w.]){re.escape(key)}(?![\w])"
    assert re.search(pattern, _doc_text()), f"{key} (notes: {NOTES[key]!r}) is not mentioned in {DOC.name}"

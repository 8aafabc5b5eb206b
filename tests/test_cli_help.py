"""The command line's --help at 80 columns: plain flags, literal bracketed defaults, nothing cut off."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from decktow.cli import app

COMMANDS = [[], ["run"], ["show"], ["presets"], ["study"], ["studies"], ["operability"], ["report"], ["validate"]]
COMMANDS.append(["validate", "mujoco"])
FLAGS = {  # a command's on/off options: shown as flags, never with a value type
    "run": ["--figures / --no-figures", "-q, --quiet", "--overwrite", "--report"],
    "study": ["--resume / --no-resume", "--timeseries / --no-timeseries", "-q, --quiet", "--report"],
    "operability": ["--resume / --no-resume", "--figures / --no-figures", "-q, --quiet", "--report"],
    "report": ["--cases / --no-cases", "-q, --quiet"],
}


def _help(args: list[str], columns: int = 80) -> str:
    result = CliRunner(env={"COLUMNS": str(columns)}).invoke(app, [*args, "--help"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return result.output


@pytest.mark.parametrize("args", COMMANDS, ids=lambda a: " ".join(a) or "decktow")
def test_help_fits_80_columns_and_cuts_nothing(args):
    text = _help(args)
    lines = text.splitlines()
    assert max(len(line) for line in lines) <= 80, text
    assert "…" not in text and not re.search(r"\w\.\.\.$", text, re.M), text  # no shortened help or default
    assert not re.search(r"\w-$", text, re.M), text  # no word (--no-x, a preset name) broken at its hyphen
    assert "<bool>" not in text, text


@pytest.mark.parametrize("command", sorted(FLAGS))
def test_flags_are_shown_without_a_value(command):
    text = _help([command])
    for flag in FLAGS[command]:
        assert re.search(rf"^  {re.escape(flag)}  ", text, re.M), (flag, text)  # no value type after the flag
    assert re.search(r"^  --help  ", text, re.M), text


@pytest.mark.parametrize("command", ["study", "operability"])
def test_bracketed_defaults_are_shown_literally(command):
    text = " ".join(_help([command]).split())
    assert "local worker processes [default: every usable CPU]" in text, text
    assert f"[default: ./decktow-{command}-NAME]" in text, text


def test_hand_written_defaults_and_value_names():
    text = " ".join(_help(["run"]).split())
    assert "(80%) [default: 50%]" in text and "[default: 1e8]" in text, text
    assert "--set KEY=VALUE" in text and "--out FOLDER" in text, text


def test_command_list_is_not_shortened():
    text = _help([])
    for command in ("run", "show", "study", "operability", "report"):
        line = next(line for line in text.splitlines() if line.startswith(f"  {command} "))
        assert line.rstrip().endswith("."), line  # the whole one-line summary, no "..."

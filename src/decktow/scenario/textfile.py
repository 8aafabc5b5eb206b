"""Small input files read as text: scenario, study and operability files, scatter tables.

One rule for all of them: at most ``DECKTOW_MAX_SCENARIO_SIZE`` bytes (default 10 MB) are read, a larger
file is refused unread, and a file not in UTF-8 is refused with its first bad byte named (its value,
offset, line and column). The refusal is a :class:`TextFileError` (one line, the file named);
:func:`decktow.scenario.load.read_toml_text` gives it as a ScenarioError.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["read_text_file", "TextFileError"]


class TextFileError(ValueError):
    """A file refused by :func:`read_text_file`: its message names the file, what is wrong and the rule."""


def read_text_file(
    path: Path,
    where: str,
    what: str = "a scenario or study file (a scenario has a few kB)",
    rule: str = "a TOML text file in UTF-8",
) -> str:
    """The text of a small input file (``what``, e.g. a scenario, study or scatter table), refused
    (TextFileError) when larger than ``DECKTOW_MAX_SCENARIO_SIZE`` (default 10 MB; at most that much is
    read) or not UTF-8 (the first bad byte named: its value, offset, line and column)."""
    from ..budget import ENV_FILE, format_bytes, max_scenario_bytes

    try:
        limit = max_scenario_bytes()
    except ValueError as exc:
        raise TextFileError(str(exc)) from None
    with open(path, "rb") as f:  # read at most limit + 1 bytes: a huge or endless file is not read whole
        data = f.read(limit + 1)
    if len(data) > limit:
        size = max(path.stat().st_size, len(data))
        raise TextFileError(
            f"{where}: {format_bytes(size)}, more than the limit of {format_bytes(limit)} for {what}; "
            f"the rule is a smaller file, or a higher limit with {ENV_FILE} (e.g. 50 MB)"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise TextFileError(
            f"{where}: not a UTF-8 text file (byte 0x{data[exc.start]:02x} at offset {exc.start}, line {line} "
            f"column {column}: {exc.reason}); the rule is {rule}"
        ) from None

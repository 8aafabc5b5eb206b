"""The ``[scatter]`` table of an operability study: a wave scatter table (CSV) and a heading distribution.

Both are read and checked when the study file is loaded, before any realisation runs
(:func:`decktow.operability.spec.load_operability`); a refusal names the file, the line and the cell
(or the key) and the rule.

The table (docs/operability.md): a header row ``hs_m\\tp_s, Tp_1, Tp_2, ...`` [s], then one row per Hs
class ``Hs_i, p_i1, p_i2, ...``, Hs the class's upper edge [m]; lines starting with ``#`` and blank
lines are skipped. Tp values and Hs edges are finite, positive and strictly increasing; every cell holds
a number (0 for none). With ``cells = "probabilities"`` (the default) every cell is in [0, 1] and
the cells sum to 1 within :data:`SUM_TOLERANCE` (a table rounded to a few decimals); with
``cells = "counts"`` (occurrences) every cell is >= 0 and the sum positive. Either way the cells are
then divided by their sum, so the weights used sum to 1 exactly.

The heading distribution: ``"uniform"`` (equal weights on the grid's headings) or a table of weights
by heading (an angle with its unit, e.g. ``"90 deg"``); weights finite and >= 0, at least one > 0,
divided by their sum; a table needs a ``sea.heading`` condition (its headings are the grid's).
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..scenario.textfile import TextFileError, read_text_file

__all__ = ["SUM_TOLERANCE", "ScatterTable", "read_scatter", "check_headings", "heading_weights", "scatter_cells"]

SUM_TOLERANCE = 0.01  # |sum of the probabilities - 1|: a table of percentages rounded to 0.1 % is within it
CELLS = ("probabilities", "counts")
_ANGLE = re.compile(r"^\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\s*(deg|degree|degrees|rad|radian|radians)\s*$")


@dataclass(frozen=True)
class ScatterTable:
    """A checked scatter table: Hs upper edges [m], Tp [s] and the cells' probabilities (sum 1)."""

    hs: np.ndarray
    tp: np.ndarray
    p: np.ndarray
    path: str


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _axis(values: list[tuple[int, str]], what: str, where: str, problems: list[str]) -> np.ndarray:
    """Tp values or Hs edges: each a finite number > 0, strictly increasing."""
    out = []
    for line, text in values:
        v = _number(text.strip())
        if v is None or not math.isfinite(v) or v <= 0:
            problems.append(f"{where}: line {line}: {what} = {text.strip()!r}: the rule is a finite number > 0")
        elif out and v <= out[-1][1]:
            problems.append(
                f"{where}: line {line}: {what} = {text.strip()}: the rule is values strictly increasing "
                f"(after {out[-1][1]:g})"
            )
        else:
            out.append((line, v))
    return np.array([v for _, v in out])


def _rows(text: str, where: str) -> list[tuple[int, list[str]]]:
    """The table's rows with their line numbers, without comment and blank lines."""
    rows = []
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        for row in reader:
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#"):
                rows.append((reader.line_num, row))
    except csv.Error as exc:
        raise ScenarioError([f"{where}: not a CSV table: {exc}"]) from None
    return rows


def read_scatter(path: str | Path, cells: str = "probabilities", where: str | None = None) -> ScatterTable:
    """Read and check a scatter table (the module's rules); ScenarioError names the file, line and rule.

    ``where``: how the refusal names the table (default: its path)."""
    path = Path(path)
    where = where or str(path)
    if cells not in CELLS:
        raise ScenarioError([f"{where}: cells = {cells!r}: the rule is one of {', '.join(CELLS)}"])
    if not path.is_file():
        raise ScenarioError([f"{where}: not a file; the rule is a CSV scatter table (relative to the study file)"])
    try:
        text = read_text_file(path, where, "a scatter table (a few kB)", "a CSV text file in UTF-8")
    except TextFileError as exc:
        raise ScenarioError([str(exc)]) from None
    rows = _rows(text, where)
    if len(rows) < 2 or len(rows[0][1]) < 2:
        raise ScenarioError([f"{where}: the rule is a header row of Tp values and at least one row per Hs class"])
    problems: list[str] = []
    (head_line, head), body = rows[0], rows[1:]
    tp = _axis([(head_line, v) for v in head[1:]], "Tp [s]", where, problems)
    hs = _axis([(line, r[0]) for line, r in body], "Hs [m]", where, problems)
    n = len(head) - 1
    p = np.zeros((len(body), n))
    rule = "a count, a finite number >= 0" if cells == "counts" else "a probability, a finite number in [0, 1]"
    for i, (line, row) in enumerate(body):
        if len(row) != n + 1:
            problems.append(
                f"{where}: line {line} (Hs {row[0].strip()} m): {len(row) - 1} cells; the rule is {n} cells, one per "
                "Tp of the header (0 for none; an empty cell is refused)"
            )
            continue
        for j, text in enumerate(row[1:]):
            v = _number(text.strip())
            cell = f"{where}: line {line}, Hs {row[0].strip()} m, Tp {head[j + 1].strip()} s: {text.strip()!r}"
            if v is None:
                problems.append(f"{cell}: the rule is a number in every cell (0 for none)")
            elif not math.isfinite(v) or v < 0 or (cells == "probabilities" and v > 1):
                hint = (
                    '; a table of occurrence counts: cells = "counts" in [scatter]'
                    if cells == "probabilities" and 1 < v < math.inf
                    else ""
                )
                problems.append(f"{cell}: the rule is {rule}{hint}")
            else:
                p[i, j] = v
    if problems:
        raise ScenarioError(problems)
    total = float(p.sum())
    if cells == "probabilities" and abs(total - 1.0) > SUM_TOLERANCE:
        raise ScenarioError(
            [
                f"{where}: the probabilities sum to {total:.6g}: the rule is 1 within {SUM_TOLERANCE:g} (they are "
                'then scaled to sum 1); a table of occurrence counts: cells = "counts" in [scatter]'
            ]
        )
    if total <= 0:
        raise ScenarioError([f"{where}: every cell is 0: the rule is at least one cell > 0"])
    return ScatterTable(hs=hs, tp=tp, p=p / total, path=str(path))


def _heading(text: str) -> float:
    """A heading key of the distribution in rad; ValueError unless it is an angle with an angle unit."""
    from ..units import UnitError, to_si

    match = _ANGLE.match(text)
    if not match:
        raise ValueError('the rule is an angle with its unit (deg or rad), e.g. "90 deg"')
    try:
        value = to_si(text, "rad")
    except UnitError as exc:
        raise ValueError(str(exc)) from None
    if abs(value) > 2 * math.pi * (1 + 1e-12):
        raise ValueError("the rule is a heading within +-360 deg")
    return value


def check_headings(headings, where: str, keys: list[str]) -> list[str]:
    """The refusals of a ``[scatter] headings`` value (the module's rules; [] when accepted)."""
    key = f"{where}: scatter.headings"
    if isinstance(headings, str):
        if headings != "uniform":
            return [f'{key} = {headings!r}: the rule is "uniform" or a table of weights by heading']
        return []
    problems = []
    if "sea.heading" not in keys:
        problems.append(
            f"{key}: a heading distribution needs a condition grid over sea.heading (its headings are the grid's); "
            "the rule is a sea.heading condition, or no headings"
        )
    if not headings:
        problems.append(f"{key}: empty; the rule is at least one heading with a weight > 0")
    for text, w in headings.items():
        try:
            _heading(text)
        except ValueError as exc:
            problems.append(f"{key}.{text!r}: {exc}")
        number = isinstance(w, int | float) and not isinstance(w, bool)
        if not (number and math.isfinite(w) and w >= 0):
            problems.append(f"{key}.{text!r} = {w!r}: the rule is a weight, a finite number >= 0")
    if headings and not problems and sum(headings.values()) <= 0:
        problems.append(f"{key}: every weight is 0: the rule is at least one weight > 0")
    return problems


def heading_weights(spec, grid: list[float]) -> dict[float, float]:
    """The heading distribution on the grid's headings [rad]: ``"uniform"``, or {"90 deg": w, ...}
    (normalised; each heading mapped to the nearest grid heading). Checked by :func:`check_headings`."""
    if spec == "uniform":
        return {h: 1.0 / len(grid) for h in grid}
    out = dict.fromkeys(grid, 0.0)
    total = sum(spec.values())
    for text, w in spec.items():
        h = _heading(text)
        nearest = min(grid, key=lambda g: abs(math.remainder(g - h, 2 * math.pi)))
        out[nearest] += w / total
    return out


SEA_KEYS = ("sea.hs", "sea.tp", "sea.heading")  # the condition keys a scatter cell and a heading set


def scatter_cells(study, table: ScatterTable):
    """Yield, per combination of the condition keys other than sea.hs, sea.tp and sea.heading (in the
    study's order of the keys, each key's values sorted): ``(fixed, cells)``, ``fixed`` that combination's
    ``{key: value}`` and ``cells`` a list of ``(Hs class [m], Tp [s], heading [rad] or None, weight p w,
    condition name or None)`` for every cell of ``table`` with a weight and every heading of the
    distribution. A cell stands for the condition of the lowest grid Hs at or above its class's upper
    edge and the grid Tp nearest its Tp; None when the grid's Hs are all below the class (no condition
    covers the cell)."""
    others = [k for k in study.keys if k not in SEA_KEYS]
    grid = {k: sorted({c.si[k] for c in study.conditions}) for k in study.keys if k in SEA_KEYS}
    headings = grid.get("sea.heading")
    hw = heading_weights(study.scatter.headings, headings) if headings else {None: 1.0}
    by = {tuple(json.dumps(c.si[k]) for k in study.keys): c.name for c in study.conditions}
    combos = itertools.product(*(sorted({json.dumps(c.si[k]) for c in study.conditions}) for k in others))
    for combo in combos:
        fixed = {k: json.loads(v) for k, v in zip(others, combo, strict=True)}
        cells = []
        for i, j in itertools.product(range(table.hs.size), range(table.tp.size)):
            if table.p[i, j] == 0.0:
                continue
            hs, tp = float(table.hs[i]), float(table.tp[j])
            above = [h for h in grid["sea.hs"] if h >= table.hs[i] - 1e-9]
            for heading, w in hw.items():
                name = None
                if above:
                    values = {"sea.hs": above[0], **fixed}
                    if "sea.tp" in grid:
                        values["sea.tp"] = min(grid["sea.tp"], key=lambda t: abs(t - table.tp[j]))
                    if heading is not None:
                        values["sea.heading"] = heading
                    name = by[tuple(json.dumps(values[k]) for k in study.keys)]
                cells.append((hs, tp, heading, table.p[i, j] * w, name))
        yield fixed, cells

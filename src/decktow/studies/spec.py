"""Study files: a base scenario plus named cases or a grid of overrides, and the paper data to compare.

A study is TOML, validated like a scenario (unknown keys refused)::

    name = "my-sweep"
    base = "three-winch"                     # a preset or a scenario file (relative to the study file)
    set = { duration = "30 s" }              # overrides for every case (optional)

    [[cases]]                                # named cases, each a set of overrides ...
    name = "calm"
    set = { sea_state = 0 }

    [grid]                                   # ... or a grid: the product of value lists
    "ship.roll.amplitude" = ["5 deg", "9 deg"]
    "wind.speed" = ["5 m/s", "10 m/s"]

Built-in studies (``studies/builtin/*.toml``) add ``[[paper]]`` rows (numbers the papers print),
``[[trend]]`` rows (statements the papers make) and ``[[figure]]`` rows (the papers' comparison
figures). Every case is expanded and validated before any case runs.
"""

from __future__ import annotations

import itertools
import json
import re
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..model.compile import compile_model
from ..scenario.load import ScenarioError, load_scenario, preset_names
from ..scenario.schema import Scenario

__all__ = ["Study", "Case", "load_study", "study_names", "study_descriptions", "toml_value"]

_BUILTIN = "decktow.studies.builtin"
CASE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.=+-]*$")


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class CaseSpec(_Model):
    name: str
    set: dict[str, Any] = Field(default_factory=dict)


class PaperValue(_Model):
    """A number a paper prints, and where decktow's value for it is."""

    quantity: str
    case: str
    metric: str  # a summary.json key; ``*_intervals_s`` with ``index``/``bound`` picks one interval end
    element: str | list[str] | None = None  # a list (or None: all elements) is reduced by ``reduce``
    reduce: Literal["max", "sum"] = "max"
    value: float
    index: int = 0
    bound: Literal[0, 1] = 0
    relative_to: str | None = None  # a case: compare value(case) / value(relative_to) - 1 (paper: "+39.2 %")
    source: str = ""


class Trend(_Model):
    """A trend a paper states: ``metric`` (of ``element``) over ``cases`` in order rises or falls."""

    statement: str
    metric: str
    element: str | list[str] | None = None
    reduce: Literal["max", "sum"] = "max"
    cases: list[str] = Field(min_length=2)
    direction: Literal["increasing", "decreasing"]
    source: str = ""


class FigureSpec(_Model):
    """An overlay figure: one line per case of ``variables`` (after ``select``), optionally in panels."""

    file: str
    title: str
    variables: list[str] = Field(min_length=1)
    select: dict[str, Any] = Field(default_factory=dict)
    panels: str | None = None  # a dimension split into panels (with a single variable)
    ylabel: str | None = None


class StudyFile(_Model):
    name: str
    description: str = ""
    base: str
    set: dict[str, Any] = Field(default_factory=dict)
    cases: list[CaseSpec] = Field(default_factory=list)
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    paper: list[PaperValue] = Field(default_factory=list)
    trend: list[Trend] = Field(default_factory=list)
    figure: list[FigureSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _cases_or_grid(self):
        if bool(self.cases) == bool(self.grid):
            raise ValueError("a study has either [[cases]] or a [grid], exactly one of them")
        for key, values in self.grid.items():
            if not values:
                raise ValueError(f"grid.{key}: the rule is a non-empty list of values")
        return self


class Case(BaseModel):
    """One expanded case: its name, its overrides (``key=value`` text) and its validated scenario."""

    model_config = ConfigDict(arbitrary_types_allowed=True)
    name: str
    overrides: list[str]
    scenario: Scenario


class Study(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True)
    name: str
    description: str
    base: str
    cases: list[Case]
    paper: list[PaperValue]
    trend: list[Trend]
    figure: list[FigureSpec]
    builtin: bool = False
    extra: list[str] = Field(default_factory=list)  # the --set overrides, last in every case's overrides

    def manifest(self) -> dict:
        """What identifies the study's cases (written to ``study.json``; checked on --resume)."""
        cases = {c.name: c.overrides for c in self.cases}
        return {"name": self.name, "base": self.base, "set": list(self.extra), "cases": cases}


def toml_value(value: Any) -> str:
    """A Python value as TOML text, for ``key=value`` overrides."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {value!r} as TOML")


def _builtin_dir():
    return resources.files(_BUILTIN)


def study_names() -> list[str]:
    """Names of the built-in studies."""
    return sorted(p.name[:-5] for p in _builtin_dir().iterdir() if p.name.endswith(".toml"))


def study_descriptions() -> dict[str, str]:
    out = {}
    for name in study_names():
        raw = tomllib.loads((_builtin_dir() / f"{name}.toml").read_text(encoding="utf-8"))
        out[name] = str(raw.get("description", "")).strip()
    return out


def _slug(value: Any) -> str:
    """A value as part of a file name: "5 deg" -> "5-deg", "-90 deg" -> "-90-deg" (the sign kept),
    "5 m/s" -> "5-m-s", a list -> its items joined by "_"."""
    if isinstance(value, list):
        return "_".join(_slug(v) for v in value)
    return re.sub(r"[^A-Za-z0-9_.=+-]+", "-", str(value)).rstrip("-") or "x"


def load_study(source: str | Path, extra: list[str] | None = None) -> Study:
    """Read a study (a built-in name or a TOML file), expand its cases and validate every one.

    Parameters
    ----------
    source : str or Path
        A built-in study name (:func:`study_names`) or a study TOML file.
    extra : list of str, optional
        ``key=value`` overrides applied to every case after the study's own (``decktow study --set``).

    Raises
    ------
    ScenarioError
        When the study file is not valid, or any case is refused (the message names the case, the key
        and the rule). Nothing runs before every case is valid.
    """
    path = Path(source)
    builtin = isinstance(source, str) and source in study_names()
    if builtin:
        text = (_builtin_dir() / f"{source}.toml").read_text(encoding="utf-8")
        where, folder = f"study {source!r}", None
    elif path.is_file():
        text, where, folder = path.read_text(encoding="utf-8"), str(path), path.parent
    else:
        raise ScenarioError(
            [f"study {str(source)!r}: neither a file nor a built-in study; built-in: {', '.join(study_names())}"]
        )
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError([f"{where}: not valid TOML: {exc}"]) from None
    try:
        spec = StudyFile.model_validate(raw)
    except ValidationError as exc:
        lines = []
        for err in exc.errors():
            key = ".".join(str(p) for p in err["loc"]) or "(top level)"
            msg = err["msg"].removeprefix("Value error, ")
            if err["type"] == "extra_forbidden":
                msg = "unknown key"
            lines.append(f"{where}: {key}: {msg}")
        raise ScenarioError(lines) from None

    base: str | Path = spec.base
    if folder is not None and spec.base not in preset_names() and (folder / spec.base).is_file():
        base = folder / spec.base
    common = [f"{k}={toml_value(v)}" for k, v in spec.set.items()]
    if spec.cases:
        named = [(c.name, [f"{k}={toml_value(v)}" for k, v in c.set.items()]) for c in spec.cases]
    else:
        keys = list(spec.grid)
        named = []
        for values in itertools.product(*(spec.grid[k] for k in keys)):
            # "ship.roll.amplitude" = "5 deg" -> roll.amplitude=5-deg; several keys joined by "__"
            pairs = list(zip(keys, values, strict=True))
            name = "__".join(f"{'.'.join(k.split('.')[-2:])}={_slug(v)}" for k, v in pairs)
            named.append((name, [f"{k}={toml_value(v)}" for k, v in zip(keys, values, strict=True)]))
    names = [n for n, _ in named]
    problems = []
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        problems.append(f"{where}: case names must be unique, repeated: {dup}")
    for n in names:
        if not CASE_NAME.match(n):
            problems.append(f"{where}: case {n!r}: the rule is letters, digits and _ . = + - (a file name)")
    cases = []
    for name, overrides in named:
        try:
            sc = load_scenario(base, common + overrides + list(extra or []))
        except ScenarioError as exc:
            problems.extend(f"case {name}: {m}" for m in exc.messages)
            continue
        sc = sc.model_copy(update={"name": name})
        try:  # the model compiler's numeric checks (RK4 stability of the step, placement) as well
            compile_model(sc)
        except ScenarioError as exc:
            problems.extend(f"case {name}: {m}" for m in exc.messages)
            continue
        cases.append(Case(name=name, overrides=common + overrides + list(extra or []), scenario=sc))
    for p in spec.paper:
        for c in (p.case, p.relative_to):
            if c is not None and c not in names:
                problems.append(f"{where}: paper {p.quantity!r}: case {c!r} is not one of {names}")
    for t in spec.trend:
        for c in t.cases:
            if c not in names:
                problems.append(f"{where}: trend {t.statement!r}: case {c!r} is not one of {names}")
    if problems:
        raise ScenarioError(problems)
    return Study(
        name=spec.name,
        description=spec.description,
        base=str(spec.base),
        cases=cases,
        paper=spec.paper,
        trend=spec.trend,
        figure=spec.figure,
        builtin=builtin,
        extra=list(extra or []),
    )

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
import math
import re
from collections import Counter, OrderedDict
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, model_validator

from ..catalogue import study_descriptions, study_names  # noqa: F401 (importable from here)
from ..elements import BLOCKS
from ..errors import ScenarioError
from ..model.compile import (
    CHECK_FREE_FIELDS,
    SHIP_ONLY_FIELDS,
    ModelChecker,
    check_key,
    check_model,
    compile_model,
)
from ..scenario.extends import override_motion_kind
from ..scenario.load import parse_toml, preset_names, read_raw, read_toml_text, scenario_from_raw
from ..scenario.messages import plain_message
from ..scenario.overrides import apply_override, expand_wildcards
from ..scenario.schema import Scenario

__all__ = [
    "Study",
    "Case",
    "load_study",
    "study_names",
    "study_descriptions",
    "toml_value",
    "slug",
    "study_errors",
    "MAX_CASES",
]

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


class SweepPanel(_Model):
    """One panel of a sweep figure: ``variable`` (at ``select``) reduced per case to one number: its
    largest sample (``max``), smallest (``min``) or largest magnitude (``max_abs``), over every element
    left after the selection, over the whole run or from the case's first event on (``after_event``; a case
    without an event that happened: from its ship manoeuvre's start; neither: the whole run,
    :func:`decktow.studies.sweep.window_start`)."""

    variable: str
    select: dict[str, Any] = Field(default_factory=dict)
    reduce: Literal["max", "min", "max_abs"] = "max"
    window: Literal["run", "after_event"] = "run"
    label: str | None = None


class SweepSpec(_Model):
    """A figure of the cases' governing loads against one grid key (``x``): one panel per :class:`SweepPanel`,
    one line per value of the grid key ``lines`` (default: one line per combination of the other keys)."""

    file: str
    title: str
    x: str
    lines: str | None = None
    panels: list[SweepPanel] = Field(min_length=1)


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
    sweep: list[SweepSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _cases_or_grid(self):
        if "grid" in self.model_fields_set and not self.grid and not self.cases:
            raise ValueError("[grid] is empty; the rule is at least one key with a list of values")
        if "cases" in self.model_fields_set and not self.cases and not self.grid:
            raise ValueError("cases is empty; the rule is at least one [[cases]] table")
        if bool(self.cases) == bool(self.grid):
            raise ValueError("a study has either [[cases]] or a [grid], exactly one of them")
        for key, values in self.grid.items():
            if not values:
                raise ValueError(f"grid.{key}: the rule is a non-empty list of values")
        for k, sw in enumerate(self.sweep):
            for field, key in (("x", sw.x), ("lines", sw.lines)):
                if key is not None and key not in self.grid:
                    raise ValueError(f"sweep.{k}.{field} = {key!r}: the rule is a key of [grid]: {list(self.grid)}")
            if sw.lines is not None and sw.lines == sw.x:
                raise ValueError(f"sweep.{k}.lines = {sw.lines!r}: the rule is another grid key than x")
        return self


def study_errors(exc: ValidationError, where: str) -> list[str]:
    """A study file's validation errors as decktow's lines (key, value, rule), no pydantic wording (also
    an operability study file's: :mod:`decktow.operability.spec`)."""
    lines = []
    for err in exc.errors():
        key = ".".join(str(p) for p in err["loc"]) or "(top level)"
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "missing":
            msg = "required key is missing"
        else:
            msg = plain_message(err)
        lines.append(f"{where}: {key}: {msg}" if key != "(top level)" else f"{where}: {msg}")
    return lines


class Case(BaseModel):
    """One expanded case: its name, its overrides (``key=value`` text) and its validated scenario.

    A small study keeps each case's scenario; a large one (more than ``KEEP_SCENARIOS`` cases) builds
    it again from the base and the overrides when asked for (about 1 ms, before the case is submitted):
    100,000 scenarios would take about 5 GB of memory, their overrides a few MB."""

    model_config = ConfigDict(arbitrary_types_allowed=True)
    name: str
    overrides: list[str]
    _source: tuple = PrivateAttr(default=())  # (base raw dict, label), shared by all cases of a study
    _kept: Scenario | None = PrivateAttr(default=None)

    @property
    def scenario(self) -> Scenario:
        if self._kept is not None:
            return self._kept
        base_raw, label = self._source
        return scenario_from_raw(base_raw, self.overrides, label).model_copy(update={"name": self.name})


KEEP_SCENARIOS = 1000


class Study(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True)
    name: str
    description: str
    base: str
    cases: list[Case]
    paper: list[PaperValue]
    trend: list[Trend]
    figure: list[FigureSpec]
    sweep: list[SweepSpec] = Field(default_factory=list)
    grid: dict[str, list[Any]] = Field(default_factory=dict)  # the study file's grid (the sweep figures read it)
    builtin: bool = False
    extra: list[str] = Field(default_factory=list)  # the --set overrides, last in every case's overrides
    # what the study runs to no use: cases that are one scenario, keys the scenarios' laws do not use
    warnings: list[str] = Field(default_factory=list)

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


def slug(value: Any) -> str:
    """A value as part of a case or condition name (a file name): "5 deg" -> "5-deg", "-90 deg" -> "-90-deg"
    (the sign kept), "5 m/s" -> "5-m-s", "4 %" -> "4-pct", a list -> its items joined by "_"."""
    if isinstance(value, list):
        return "_".join(slug(v) for v in value)
    text = str(value).replace("%", " pct").replace("‰", " permille")  # "4 %" -> "4-pct", not "4" (a ratio of 4)
    return re.sub(r"[^A-Za-z0-9_.=+-]+", "-", text).rstrip("-") or "x"


_COMPILED: OrderedDict[str, list[str]] = OrderedDict()  # check_key -> compile_model's refusal ([]: accepted)
_COMPILED_MAX = 256


def _compile_problems(sc: Scenario) -> list[str]:
    """compile_model's refusal messages of ``sc`` ([] when accepted; :func:`~decktow.model.compile.check_model`,
    its checks without the model), checked once per distinct :func:`~decktow.model.compile.check_key`: a
    grid over wind speeds (not read by any check) compiles once per value of its other keys."""
    return _memo_problems(_COMPILED, check_key(sc), lambda: check_model(sc))


def _memo_problems(cache: OrderedDict, key, check) -> list[str]:
    """The refusal messages of ``check()`` ([] when it raises no ScenarioError), kept in ``cache`` under
    ``key`` (the last _COMPILED_MAX keys used)."""
    hit = cache.get(key)
    if hit is not None:
        cache.move_to_end(key)
        return hit
    try:
        check()
        problems = []
    except ScenarioError as exc:
        problems = exc.messages
    cache[key] = problems
    if len(cache) > _COMPILED_MAX:
        cache.popitem(last=False)
    return problems


def _check_case(source: tuple, name: str, overrides: list[str], keep: bool) -> tuple[Scenario | None, list[str]]:
    """One case validated and compiled (the model compiler's numeric checks: RK4 stability of the step,
    placement): its scenario (``keep``) and its problems."""
    try:
        sc = scenario_from_raw(source[0], overrides, source[1]).model_copy(update={"name": name})
    except ScenarioError as exc:
        return None, exc.messages
    problems = _compile_problems(sc)
    if problems:
        return None, problems
    return (sc if keep else None), []


def _check_case_full(source: tuple, name: str, overrides: list[str], keep: bool) -> tuple[Scenario | None, list]:
    """:func:`_check_case` without the compile cache (every case compiled): the reference of the tests."""
    try:
        sc = scenario_from_raw(source[0], overrides, source[1]).model_copy(update={"name": name})
        compile_model(sc)
    except ScenarioError as exc:
        return None, exc.messages
    return (sc if keep else None), []


# The scenario tables that the check of a large study validates once and reuses: a case that overrides
# nothing in one (its raw table is the base's own object) gets the object validated for an earlier case.
# No validator of the Scenario changes these objects (its after-validator changes ship: spot and the sea
# state's motions, a tractor's initial_position on its tow bar, and notes; those are validated per case)
# and the compiler only reads them. The element blocks name their own (``TABLE``).
_REUSED = ("aircraft", *(blk.TABLE for blk in BLOCKS if getattr(blk, "TABLE", None)), "wind", "limits")


class _Checker:
    """The check of a study's cases whose scenarios are not kept (more than KEEP_SCENARIOS cases; they are
    built again, fully, when they run): the same accepted cases and refusal messages as
    :func:`_check_case`, with less work per accepted case. Per case: the overrides applied to a shallow
    copy of the base, without the provenance notes (no check reads them) and the case name; the tables
    of ``_REUSED`` the case does not override are the objects validated once (not validated again);
    compile_model's checks (:func:`~decktow.model.compile.check_model`) run once per distinct rest of the
    scenario (the reused objects by identity, the rest as check_key's JSON), and for cases that differ
    only in the ship's motion (:data:`~decktow.model.compile.SHIP_ONLY_FIELDS`) over the other blocks'
    compiled part kept (:class:`~decktow.model.compile.ModelChecker`). A case refused by the
    schema is checked again by :func:`_check_case`, whose messages it reports (refusals are rare)."""

    def __init__(self, source: tuple):
        self.source = source
        self.sections: dict[str, Any] = {}  # table -> its validated object (alive: ids are unique)
        self.compiled: OrderedDict[tuple, list[str]] = OrderedDict()
        self.models = ModelChecker()  # the compiled part but the ship block's, per distinct rest
        self.fast = isinstance(source[0].get("notes", {}), dict)  # else note_override's own outcome

    def check(self, name: str, overrides: list[str]) -> tuple[None, list[str]]:
        base_raw = self.source[0]
        if not self.fast:
            return _check_case(self.source, name, overrides, keep=False)
        raw = dict(base_raw)
        try:
            overrides = expand_wildcards(raw, overrides)
            override_motion_kind(raw, overrides)
            for assignment in overrides:
                apply_override(raw, assignment, copy_path=True)
        except ScenarioError:
            return _check_case(self.source, name, overrides, keep=False)
        same = tuple(k for k in _REUSED if k in raw and raw[k] is base_raw[k])
        for k in same:
            if k in self.sections:
                raw[k] = self.sections[k]
        try:
            sc = Scenario.model_validate(raw)
        except ValidationError:
            return _check_case(self.source, name, overrides, keep=False)
        for k in same:
            self.sections.setdefault(k, getattr(sc, k))
        # the scenario but the check-free fields: the reused objects by identity, the ship's motion apart
        part = (
            tuple((k, id(self.sections[k])) for k in same),
            sc.model_dump_json(exclude=CHECK_FREE_FIELDS.union(SHIP_ONLY_FIELDS, same)),
        )
        key = (part, sc.model_dump_json(include=SHIP_ONLY_FIELDS))
        return None, _memo_problems(self.compiled, key, lambda: self.models.check(sc, part))


_CHECKER: _Checker | None = None


def _check_unkept(source: tuple, name: str, overrides: list[str]) -> tuple[None, list[str]]:
    """:func:`_check_case` of a case whose scenario is not kept, by this process's :class:`_Checker`."""
    global _CHECKER
    if _CHECKER is None or _CHECKER.source is not source:
        _CHECKER = _Checker(source)
    return _CHECKER.check(name, overrides)


_CHUNK = 250
_TO_CHECK: tuple = ()  # (source, named) of the study being checked, inherited by the forked checkers


def _check_chunk(start: int) -> list[tuple[None, list[str]]]:
    source, named = _TO_CHECK
    return [_check_unkept(source, n, o) for n, o in named[start : start + _CHUNK]]


def _check_cases(source: tuple, named: list, workers: int | None, progress) -> list:
    """Every case checked, in order: ``(scenario or None, problems)``; on several cores (fork) for a
    large study, with ``progress(checked, total)`` about every 1 %."""
    global _TO_CHECK
    import multiprocessing as mp
    import os

    from ..budget import available_cpus

    total, keep = len(named), len(named) <= KEEP_SCENARIOS
    n = max(1, min(workers or available_cpus(), total // _CHUNK))
    if keep or n == 1 or "fork" not in mp.get_all_start_methods():
        out, step = [], max(1, total // 100)
        for i, (name, overrides) in enumerate(named):
            out.append(_check_case(source, name, overrides, keep) if keep else _check_unkept(source, name, overrides))
            if progress and ((i + 1) % step == 0 or i + 1 == total):
                progress(i + 1, total)
        return out
    from ..batch import worker_start

    _TO_CHECK, out = (source, named), []
    pool = mp.get_context("fork").Pool(n, initializer=worker_start, initargs=(os.getpid(),))
    try:
        for chunk in pool.imap(_check_chunk, range(0, total, _CHUNK)):
            out.extend(chunk)
            if progress:
                progress(len(out), total)
        pool.close()
    except BaseException:  # Ctrl-C (the checkers ignore it) or an error: stop them now
        pool.terminate()
        raise
    finally:
        _TO_CHECK = ()
    pool.join()
    return out


_SAME = frozenset({"name", "notes", "description"})  # what two cases may differ in and still be one scenario


def _rounded(value):
    """TOML-like data with its floats to 12 significant digits: "18 km/h" (5.000000000000001 m/s) is 5 m/s."""
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_rounded(v) for v in value]
    return float(f"{value:.12g}") if isinstance(value, float) else value


def _fingerprint(sc: Scenario) -> str:
    """What the simulation of ``sc`` depends on, in SI to 12 significant digits (not its name nor notes)."""
    return json.dumps(_rounded(sc.model_dump(exclude=_SAME)), sort_keys=True)


def _same_scenarios(cases: list) -> list[str]:
    """Kept cases that are one scenario in SI (e.g. "1 m/s" and "3.6 km/h"): one warning per group."""
    groups: dict[str, list[str]] = {}
    for case in cases:
        groups.setdefault(_fingerprint(case.scenario), []).append(case.name)
    return [
        f"cases {', '.join(names[:_SHOWN_PROBLEMS])}{' ...' if len(names) > _SHOWN_PROBLEMS else ''} are the same "
        f"scenario in SI units ({len(names)} cases): each runs the same simulation; give values that differ"
        for names in groups.values()
        if len(names) > 1
    ]


def _same_grid_values(spec: StudyFile, source: tuple, common: list, extra: list) -> list[str]:
    """A large grid (its scenarios not kept): values of one key that give the same scenario in SI, each
    checked on the base alone (a value refused alone is not compared)."""
    out = []
    others = math.prod(len(v) for v in spec.grid.values())
    for key, values in spec.grid.items():
        seen: dict[str, list[str]] = {}
        for value in values:
            text = toml_value(value)
            try:
                sc = scenario_from_raw(source[0], [*common, f"{key}={text}", *extra], source[1])
            except ScenarioError:
                continue
            seen.setdefault(_fingerprint(sc), []).append(text)
        for texts in seen.values():
            if len(texts) > 1:
                twice = (len(texts) - 1) * others // len(values)
                out.append(
                    f"grid.{key}: the values {', '.join(texts)} are the same in SI units: {twice:,} case(s) run a "
                    "simulation another case runs too; give values that differ"
                )
    return out


def study_warnings(spec: StudyFile, source: tuple, common: list, extra: list, cases: list) -> list[str]:
    """The study's warnings: cases that are one scenario; the keys its scenarios give that their laws do
    not use (:func:`decktow.scenario.rules.unused_keys`, each once)."""
    from ..scenario.rules import unused_keys

    kept = [c for c in cases if c._kept is not None]
    out = _same_scenarios(kept) if len(kept) == len(cases) else []
    if spec.grid and len(kept) != len(cases):
        out += _same_grid_values(spec, source, common, extra)
    unused = dict.fromkeys(w for c in kept for w in unused_keys(c.scenario))
    return out + list(unused)[:_SHOWN_PROBLEMS]


MAX_CASES = 100_000  # default ceiling of a study's number of cases (load_study's max_cases, --max-cases)
_SHOWN_PROBLEMS = 20  # a refusal prints at most these, then the count of the rest


def case_count(spec: StudyFile) -> int:
    """The number of cases a study file expands to (a grid: the product of its lists' lengths)."""
    return len(spec.cases) if spec.cases else math.prod(len(v) for v in spec.grid.values())


def load_study(
    source: str | Path,
    extra: list[str] | None = None,
    *,
    max_cases: int = MAX_CASES,
    progress: Callable[[int, int], None] | None = None,
    workers: int | None = None,
) -> Study:
    """Read a study (a built-in name or a TOML file), expand its cases and validate every one.

    Parameters
    ----------
    source : str or Path
        A built-in study name (:func:`study_names`) or a study TOML file.
    extra : list of str, optional
        ``key=value`` overrides applied to every case after the study's own (``decktow study --set``).
    max_cases : int
        A study with more cases is refused, with its count, before any case is expanded.
    progress : callable, optional
        Called as ``progress(checked, total)`` while the cases are validated (first with 0: the count).
    workers : int, optional
        Processes that check a large study's cases (default: one per CPU this process may use,
        :func:`decktow.budget.available_cpus`; fewer than 1000 cases: this one).

    Raises
    ------
    ScenarioError
        When the study file is not valid, has more than ``max_cases`` cases, or any case is refused (the
        message names the case, the key and the rule; the first 20 problems and the count of the rest).
        Nothing runs before every case is valid.
    """
    spec, where, folder, builtin = _read_study(source)
    total = _case_total(spec, where, max_cases)
    if progress:
        progress(0, total)

    common = [f"{k}={toml_value(v)}" for k, v in spec.set.items()]
    extra = list(extra or [])
    named = _named_cases(spec)
    names = [n for n, _ in named]
    problems = _name_problems(names, where)
    source = _base_source(spec, folder, where)
    named = [(name, common + overrides + extra) for name, overrides in named]
    cases = []
    for (name, overrides), (sc, messages) in zip(named, _check_all(source, named, workers, progress), strict=True):
        if messages:
            problems.extend(f"case {name}: {m}" for m in messages)
            continue
        case = Case(name=name, overrides=overrides)
        case._source, case._kept = source, sc if total <= KEEP_SCENARIOS else None
        cases.append(case)
    problems += _reference_problems(spec, names, where)
    if problems:
        rest = len(problems) - _SHOWN_PROBLEMS
        tail = f"... and {rest:,} more problem(s) ({len(cases):,} of {total:,} cases valid)"
        raise ScenarioError(problems[:_SHOWN_PROBLEMS], count=len(problems), summary=tail)
    return Study(
        warnings=study_warnings(spec, source, common, extra, cases),
        name=spec.name,
        description=spec.description,
        base=str(spec.base),
        cases=cases,
        paper=spec.paper,
        trend=spec.trend,
        figure=spec.figure,
        sweep=spec.sweep,
        grid=spec.grid,
        builtin=builtin,
        extra=list(extra or []),
    )


def _read_study(source: str | Path) -> tuple[StudyFile, str, Path | None, bool]:
    """The study file read and validated: (spec, how messages name it, the folder its base is looked up in
    (None for a built-in study), whether it is built in)."""
    path = Path(source)
    builtin = isinstance(source, str) and source in study_names()
    if builtin:
        text = (_builtin_dir() / f"{source}.toml").read_text(encoding="utf-8")
        where, folder = f"study {source!r}", None
    elif path.is_file():
        text, where, folder = read_toml_text(path, str(path)), str(path), path.parent
    else:
        raise ScenarioError(
            [f"study {str(source)!r}: neither a file nor a built-in study; built-in: {', '.join(study_names())}"]
        )
    raw = parse_toml(text, where)
    try:
        return StudyFile.model_validate(raw), where, folder, builtin
    except ValidationError as exc:
        raise ScenarioError(study_errors(exc, where)) from None


def _case_total(spec: StudyFile, where: str, max_cases: int) -> int:
    """The study's number of cases, refused (with the grid's sizes) above ``max_cases``."""
    total = case_count(spec)
    if total > max_cases:
        sizes = " x ".join(f"{len(v)} ({k})" for k, v in spec.grid.items()) if spec.grid else "named cases"
        raise ScenarioError(
            [
                f"{where}: {total:,} cases ({sizes}); the rule is at most {max_cases:,} cases in one study "
                "(--max-cases, or load_study(..., max_cases=N)); split the study or give fewer values"
            ]
        )
    return total


def _base_source(spec: StudyFile, folder: Path | None, where: str) -> tuple:
    """(the base scenario's raw tables, its name or path): a preset by its name, else a file of that name
    next to the study file, else ``base`` as given."""
    base: str | Path = spec.base
    if folder is not None and spec.base not in preset_names() and (folder / spec.base).is_file():
        base = folder / spec.base
    try:
        return read_raw(base), str(base)
    except ScenarioError as exc:
        raise ScenarioError([f"{where}: base: {m}" for m in exc.messages]) from None


def _named_cases(spec: StudyFile) -> list[tuple[str, list[str]]]:
    """(case name, the case's own ``key=value`` overrides): the named cases, or the grid's product."""
    if spec.cases:
        return [(c.name, [f"{k}={toml_value(v)}" for k, v in c.set.items()]) for c in spec.cases]
    keys = list(spec.grid)
    texts = [[(slug(v), f"{k}={toml_value(v)}") for v in spec.grid[k]] for k in keys]
    short = [".".join(k.split(".")[-2:]) for k in keys]
    return [
        # "ship.roll.amplitude" = "5 deg" -> roll.amplitude=5-deg; several keys joined by "__"
        ("__".join(f"{s}={slug}" for s, (slug, _) in zip(short, combo, strict=True)), [t for _, t in combo])
        for combo in itertools.product(*texts)
    ]


def _name_problems(names: list[str], where: str) -> list[str]:
    """Case names repeated, or not usable as a file name."""
    problems = []
    dup = sorted(n for n, k in Counter(names).items() if k > 1)
    if dup:
        problems.append(f"{where}: case names must be unique, repeated: {dup[:_SHOWN_PROBLEMS]}")
    for n in names:
        if not CASE_NAME.match(n):
            problems.append(f"{where}: case {n!r}: the rule is letters, digits and _ . = + - (a file name)")
    return problems


def _check_all(source: tuple, named: list, workers: int | None, progress) -> list:
    """Every case checked (:func:`_check_cases`), with fresh caches: a data file (RAO, motion) may have
    changed since the last study, and a large study's kept objects and builds are let go after it."""
    global _CHECKER
    _COMPILED.clear()
    _CHECKER = None
    try:
        return _check_cases(source, named, workers, progress)
    finally:
        _CHECKER = None


def _reference_problems(spec: StudyFile, names: list[str], where: str) -> list[str]:
    """Paper values and trends that name a case the study does not have."""
    known = set(names)
    problems = []
    for p in spec.paper:
        for c in (p.case, p.relative_to):
            if c is not None and c not in known:
                problems.append(f"{where}: paper {p.quantity!r}: case {c!r} is not one of {names[:_SHOWN_PROBLEMS]}")
    for t in spec.trend:
        for c in t.cases:
            if c not in known:
                problems.append(f"{where}: trend {t.statement!r}: case {c!r} is not one of {names[:_SHOWN_PROBLEMS]}")
    return problems

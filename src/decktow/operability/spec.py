"""Operability study files: a base scenario, a grid of conditions and a number of random realisations.

An operability study is TOML, validated like a scenario (unknown keys refused)::

    name = "supply-winch-ss4"
    base = "three-winch-irregular"   # a preset or a scenario file (relative to the study file)
    set = { duration = "60 s" }      # overrides for every realisation (optional)
    realisations = 50                # per condition
    seed = 1                         # master seed
    acceptance = 0.05                # go when the upper 95 % bound of P(any violation) is below this

    [conditions]                     # the product of value lists, any scenario keys
    "sea.hs" = ["2 m", "3 m", "4 m"]
    "sea.heading" = ["90 deg", "135 deg", "180 deg"]

    [adaptive]                       # optional: more realisations where undecided
    batch = 25                       # added per round to every undecided condition
    max_realisations = 200           # budget per condition

    [scatter]                        # optional: percentage of time operable
    table = "scatter.csv"            # Hs x Tp probabilities (docs/operability.md), relative to this file
    headings = { "90 deg" = 0.25, "135 deg" = 0.5, "180 deg" = 0.25 }   # or "uniform"

Every condition is expanded and validated (scenario rules, model compiler checks) before anything
runs. A condition's identity is its canonical key: the condition keys with their values in SI
(:func:`condition_key`), which also seeds its realisations (:mod:`decktow.operability.seeds`).
"""

from __future__ import annotations

import itertools
import json
import re
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..scenario.load import ScenarioError, load_scenario, preset_names
from ..scenario.schema import Scenario
from ..studies.spec import _slug, _study_errors, toml_value

__all__ = ["OperabilityStudy", "Condition", "load_operability", "si_value", "condition_key", "short_key", "si_unit"]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Adaptive(_Model):
    batch: int = Field(25, ge=1)
    max_realisations: int = Field(ge=1)


class ScatterSpec(_Model):
    table: str
    headings: dict[str, float] | str = "uniform"


class OperabilityFile(_Model):
    name: str
    description: str = ""
    base: str
    set: dict[str, Any] = Field(default_factory=dict)
    realisations: int = Field(ge=1, le=1_000_000)
    seed: int = Field(ge=0)
    acceptance: float = Field(0.05, gt=0.0, lt=1.0)
    conditions: dict[str, list[Any]] = Field(default_factory=dict)
    adaptive: Adaptive | None = None
    scatter: ScatterSpec | None = None

    @model_validator(mode="after")
    def _check(self):
        for key, values in self.conditions.items():
            if not values:
                raise ValueError(f"conditions.{key}: the rule is a non-empty list of values")
        if self.adaptive is not None and self.adaptive.max_realisations < self.realisations:
            raise ValueError(
                f"adaptive.max_realisations = {self.adaptive.max_realisations}: the rule is at least "
                f"realisations ({self.realisations})"
            )
        return self


class Condition(BaseModel):
    """One condition of the grid: its name, values (as written and in SI), overrides and scenario."""

    model_config = ConfigDict(arbitrary_types_allowed=True)
    index: int
    name: str
    key: str  # canonical: JSON of [[key, SI value], ...] in the study's key order
    values: dict[str, Any]  # as written in the study file
    si: dict[str, Any]  # SI values read back from the validated scenario
    overrides: list[str]
    scenario: Scenario


class OperabilityStudy(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True)
    name: str
    description: str
    base: str
    set: dict[str, Any]
    realisations: int
    seed: int
    acceptance: float
    keys: list[str]
    conditions: list[Condition]
    adaptive: Adaptive | None = None
    scatter: ScatterSpec | None = None
    folder: str | None = None  # the study file's folder (the scatter table is relative to it)
    extra: list[str] = Field(default_factory=list)

    def identity(self) -> dict:
        """What decides every realisation's numbers besides its condition and index (``operability.json``;
        --resume refuses an --out with another). Realisations, acceptance, adaptive budget, scatter and
        the list of conditions may change between runs: finished realisations are kept."""
        return {"base": self.base, "set": self.set, "extra": self.extra, "seed": self.seed, "keys": self.keys}


def short_key(key: str) -> str:
    """A condition key as a column / axis name: "sea.hs" -> "sea_hs", "winches.front.control.speed" ->
    "winches_front_control_speed"."""
    return re.sub(r"[^A-Za-z0-9_]+", "_", key)


def si_value(scenario: Scenario, key: str):
    """The value of ``key`` (a --set path; list items by name or index) in the validated scenario, in SI."""
    node: Any = scenario.model_dump()
    for part in key.split("."):
        if isinstance(node, list):
            named = [i for i, item in enumerate(node) if isinstance(item, dict) and item.get("name") == part]
            node = node[named[0]] if named else node[int(part)]
        else:
            node = node[part]
    if isinstance(node, list | tuple):
        return [float(v) if isinstance(v, int | float) and not isinstance(v, bool) else v for v in node]
    if isinstance(node, bool) or not isinstance(node, int | float):
        return node
    return float(node)


def condition_key(pairs: list[tuple[str, Any]]) -> str:
    """The canonical key of a condition: JSON of ``[[key, SI value], ...]`` (floats as repr, so the
    same condition written "3 m" or "3.0 m" or "300 cm" has one key)."""
    return json.dumps([[k, v] for k, v in pairs], separators=(",", ":"))


def load_operability(source: str | Path, extra: list[str] | None = None, *, compile_check: bool = True):
    """Read an operability study file, expand its conditions and validate every one.

    ``extra``: ``key=value`` overrides for every realisation after the file's own. ``compile_check``:
    also run the model compiler's numeric checks on every condition (as ``decktow study`` does).

    Raises
    ------
    ScenarioError
        The file or a condition is refused (the message names the condition, the key and the rule).
    """
    path = Path(source)
    if not path.is_file():
        raise ScenarioError([f"operability study {str(source)!r}: not a file"])
    where, folder = str(path), path.parent
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError([f"{where}: not valid TOML: {exc}"]) from None
    try:
        spec = OperabilityFile.model_validate(raw)
    except ValidationError as exc:
        raise ScenarioError(_study_errors(exc, where)) from None
    return expand(spec, folder, where, extra=extra, compile_check=compile_check)


def expand(spec: OperabilityFile, folder: Path | None, where: str, *, extra=None, compile_check=True):
    base: str | Path = spec.base
    if folder is not None and spec.base not in preset_names() and (folder / spec.base).is_file():
        base = folder / spec.base
    common = [f"{k}={toml_value(v)}" for k, v in spec.set.items()] + list(extra or [])
    keys = list(spec.conditions)
    problems: list[str] = []
    conditions: list[Condition] = []
    seen: dict[str, str] = {}
    for index, values in enumerate(itertools.product(*(spec.conditions[k] for k in keys))):
        pairs = list(zip(keys, values, strict=True))
        name = "__".join(f"{'.'.join(k.split('.')[-2:])}={_slug(v)}" for k, v in pairs) or "base"
        overrides = common + [f"{k}={toml_value(v)}" for k, v in pairs]
        try:
            sc = load_scenario(base, overrides)
        except ScenarioError as exc:
            problems.extend(f"condition {name}: {m}" for m in exc.messages)
            continue
        if sc.sea is None or sc.sea.motion is not None:
            problems.append(
                f"condition {name}: the scenario has no irregular [sea] (spectrum): the rule is a base with a "
                "[sea] table, e.g. three-winch-irregular, so that realisations differ by their seed"
            )
            continue
        sc = sc.model_copy(update={"name": name})
        if compile_check:
            from ..model.compile import compile_model

            try:
                compile_model(sc)
            except ScenarioError as exc:
                problems.extend(f"condition {name}: {m}" for m in exc.messages)
                continue
        si = {k: si_value(sc, k) for k in keys}
        key = condition_key([(k, si[k]) for k in keys])
        if key in seen:
            problems.append(f"condition {name}: the same condition as {seen[key]} (values in SI: {key})")
            continue
        seen[key] = name
        conditions.append(
            Condition(
                index=index,
                name=name,
                key=key,
                values=dict(pairs),
                si=si,
                overrides=overrides,
                scenario=sc,
            )
        )
    if "sea.seed" in keys:
        problems.append(f"{where}: conditions: sea.seed is set per realisation from the master seed")
    if spec.scatter is not None and "sea.hs" not in keys:
        problems.append(f"{where}: scatter: the rule is a condition grid over sea.hs (the table's rows)")
    if problems:
        raise ScenarioError(problems)
    return OperabilityStudy(
        name=spec.name,
        description=spec.description,
        base=str(spec.base),
        set=spec.set,
        realisations=spec.realisations,
        seed=spec.seed,
        acceptance=spec.acceptance,
        keys=keys,
        conditions=conditions,
        adaptive=spec.adaptive,
        scatter=spec.scatter,
        folder=None if folder is None else str(folder),
        extra=list(extra or []),
    )


def si_unit(key: str) -> str:
    """The SI unit of a condition key's values by its last part ("sea.hs" -> "m"); "SI" when not known."""
    last = key.split(".")[-1]
    for part, unit in (
        ("hs", "m"),
        ("tp", "s"),
        ("t1", "s"),
        ("heading", "rad"),
        ("direction", "rad"),
        ("speed", "m/s"),
        ("duration", "s"),
        ("spreading", "1"),
    ):
        if last == part:
            return unit
    return "SI"

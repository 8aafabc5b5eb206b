"""The docs site's generated references (tools/docs_reference.py) cover the code, and the site builds strictly.

The key, output and exit-code checks walk the code on their own (not through the generator), so a key,
an output, a summary entry, a limit or an exit code that the reference lacks fails here; the committed
pages in docs/reference/ must be what the generator writes now.
"""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import typing
from pathlib import Path

import pytest
from annotated_types import Gt
from pydantic import BaseModel, Field, create_model

import decktow.cli as cli
import docs_reference
from decktow.cf import cf_unit
from decktow.elements import BLOCKS
from decktow.quantities import Q, _Model
from decktow.scenario.schema import Scenario

CHECKOUT = Path(__file__).resolve().parents[1]
DOCS = CHECKOUT / "docs"


def _models(annotation) -> list[type]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for a in typing.get_args(annotation) for m in _models(a)]


def _leaf_names(model: type, prefix: str = "") -> set[str]:
    """Every key of the schema as ``table.key`` with list indices left out (``winches.rope.axial_stiffness``)."""
    names = set()
    for name, field in model.model_fields.items():
        names.add(prefix + name)
        for sub in _models(field.annotation):
            names |= _leaf_names(sub, f"{prefix}{name}.")
    return names


def _reference_keys(text: str) -> set[str]:
    """The keys of the scenario reference's tables, list markers and named-table markers removed."""
    found = re.findall(r'^\| `([\w.\[\]"<>]+)` \|', text, flags=re.M)
    return {m.replace("[]", "").replace(docs_reference.NAMED, "") for m in found}


@pytest.mark.slow
def test_the_committed_reference_pages_are_what_the_generator_writes():
    assert docs_reference.stale(DOCS) == [], "run python tools/docs_reference.py and commit docs/reference/"


def test_every_scenario_key_is_in_the_scenario_reference():
    text = (DOCS / "reference" / "scenario.md").read_text(encoding="utf-8")
    keys = _leaf_names(Scenario)
    assert len(keys) > 150
    missing = sorted(keys - _reference_keys(text))
    assert not missing, f"scenario keys missing from docs/reference/scenario.md: {missing}"
    extra = sorted(_reference_keys(text) - keys)
    assert not extra, f"docs/reference/scenario.md lists keys the schema lacks: {extra}"


def test_a_new_nested_key_reaches_the_reference():
    """A table added to the schema, with a nested quantity, a comment and rules, appears with all of them."""

    class Crane(_Model):
        """A deck crane."""

        reach: Q("m", "cm", Gt(0)) = 2.0  # the jib's reach from the pedestal

    extended = create_model("Extended", __base__=Scenario, cranes=(list[Crane], Field(default_factory=list)))
    keys = {k.path: k for k in docs_reference.scenario_keys(extended)}
    reach = keys["cranes[].reach"]
    assert (reach.si, reach.display, reach.kind) == ("m", "cm", "quantity")
    assert reach.default == "2 m (200 cm)"
    assert reach.doc == "the jib's reach from the pedestal"
    assert keys["cranes"].doc == "A deck crane."
    assert "cranes[].reach" not in _reference_keys((DOCS / "reference" / "scenario.md").read_text(encoding="utf-8"))


def test_the_scenario_reference_gives_units_defaults_rules_and_descriptions():
    keys = {k.path: k for k in docs_reference.scenario_keys()}
    step = keys["time_step"]
    assert (step.si, step.display, step.default) == ("s", "ms", "required")
    assert "<= 0.05 s" in step.constraints
    assert keys["sea.heading"].default == "3.14159 rad (180 deg)"
    assert keys["tie_downs[].stiffness"].display == "N/mm"
    assert "ratio" in keys["aircraft.gears[].tire.friction_lateral"].constraints
    assert "within one turn" in keys["wind.direction"].constraints
    assert keys["limits.tie_down_load"].doc  # the Limit's description
    assert keys["ship.speed"].doc.startswith("the ship's forward speed")  # the model's docstring item
    assert keys["ship.particulars.gm"].doc == "transverse metacentric height"  # the source comment


def test_every_output_summary_entry_and_limit_is_in_the_output_contract():
    text = (DOCS / "reference" / "outputs.md").read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `(\w+)` \|", text, flags=re.M))
    names = {o.name for blk in BLOCKS for o in blk.OUTPUTS}
    summaries = {s.key for blk in BLOCKS for o in blk.OUTPUTS for s in o.summaries}
    criteria = {lim.criterion for blk in BLOCKS for lim in getattr(blk, "LIMITS", ())}
    assert len(names) > 40 and len(summaries) > 30 and len(criteria) > 10
    missing = sorted((names | summaries | criteria) - rows)
    assert not missing, f"missing from docs/reference/outputs.md: {missing}"
    from decktow.result import run_files

    for name in run_files(figures=True):
        assert f"| `{name}` |" in text, name
    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            unit = re.escape(cf_unit(o.units))  # the file's UDUNITS spelling
            assert re.search(rf"^\| `{o.name}` \| \([^)]*\) \| `{unit}` \|", text, flags=re.M), o.name


def test_every_exit_code_is_in_the_reference():
    text = (DOCS / "reference" / "exit-codes.md").read_text(encoding="utf-8")
    codes = {v for k, v in vars(cli).items() if k.startswith("EXIT_") and isinstance(v, int)}
    assert {1, 2, 3, 130} <= codes
    for code in codes | {0}:
        assert re.search(rf"^\| {code} \|", text, flags=re.M), code


def test_an_exit_code_the_cli_does_not_describe_stops_the_generator(monkeypatch):
    monkeypatch.setattr(cli, "EXIT_NEW", 4, raising=False)
    with pytest.raises(SystemExit, match=r"exit codes \[4\]"):
        docs_reference.exit_codes_page()


@pytest.mark.slow
def test_check_mode_finds_a_stale_page_and_write_fixes_it(tmp_path, capsys):
    assert docs_reference.main(["--docs", str(tmp_path), "--check"]) == 1
    assert docs_reference.main(["--docs", str(tmp_path)]) == 0
    assert docs_reference.main(["--docs", str(tmp_path), "--check"]) == 0
    page = tmp_path / "reference" / "outputs.md"
    page.write_text(page.read_text(encoding="utf-8").replace("`rope_tension`", "`rope`"), encoding="utf-8")
    assert docs_reference.main(["--docs", str(tmp_path), "--check"]) == 1
    assert "outputs.md: out of date" in capsys.readouterr().out
    assert docs_reference.write(tmp_path) == [page]
    assert docs_reference.write(tmp_path) == []  # unchanged: nothing rewritten


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("mkdocs") is None, reason="mkdocs not installed: pip install '.[docs]'")
def test_the_site_builds_with_warnings_as_errors(tmp_path):
    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=CHECKOUT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    api = (site / "reference" / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("decktow.load_scenario", "decktow.simulate.simulate", "decktow.Result", "decktow.studies.run_study"):
        assert f'id="{name}"' in api, name
    contributing = (site / "contributing" / "index.html").read_text(encoding="utf-8")
    assert "Adding an element" in contributing and "{{ include" not in contributing
    assert 'id="developer-tools-tools"' in contributing
    for script in sorted((CHECKOUT / "benchmarks").glob("*.py")):
        assert f"benchmarks/{script.name}" in contributing, script.name
    scenario = (site / "reference" / "scenario" / "index.html").read_text(encoding="utf-8")
    assert "winches[].control.max_line_speed" in scenario
    sea = (site / "sea" / "index.html").read_text(encoding="utf-8")
    assert sea.count("<math") >= 10 and "arithmatex" not in sea  # the sea model's formulas, as MathML


#: short runs whose files hold every kind of element between them: winches, a tractor and tow bar, chains and
#: chocks, an irregular sea
RUNS = {
    "three-winch": ["duration=1 s", "traction_start=0.5 s"],
    "rod-traction": ["duration=1 s", "traction_start=0.5 s", "steady_start=0.6 s"],
    "chocked-helicopter": ["duration=1 s", "traction_start=0.5 s"],
    "three-winch-irregular": ["duration=1 s", "traction_start=0.5 s"],
}


@pytest.mark.slow
@pytest.mark.parametrize("preset", sorted(RUNS))
def test_every_variable_and_summary_entry_of_a_run_is_in_the_output_contract(preset):
    import decktow

    result = decktow.simulate(decktow.load_scenario(preset, RUNS[preset]))
    text = (DOCS / "reference" / "outputs.md").read_text(encoding="utf-8")
    variables = text.split("## `results.nc` variables")[1].split("\n## ")[0]
    dims = {
        name: tuple(d.strip() for d in found.split(","))
        for name, found in re.findall(r"^\| `(\w+)` \| \(([^)]*)\)", variables, flags=re.M)
    }
    for name, var in result.data.data_vars.items():
        assert dims.get(name) == var.dims, f"{name}{var.dims}: the output contract says {dims.get(name)}"
    keys = set(re.findall(r"^\| `(\w+)` \|", text, flags=re.M))
    missing = sorted(set(result.summary) - keys)
    assert not missing, f"summary entries of {preset} missing from docs/reference/outputs.md: {missing}"


def _undeclared_attributes(attrs, text: str) -> list[str]:
    """The global attributes in ``attrs`` that the output contract's attribute table (``text``, the page) does
    not name, itself or by its family (a table name ending in ``*``)."""
    section = text.split("## `results.nc` global attributes")[1].split("\n## ")[0]
    names = re.findall(r"^\| `([\w*]+)` \|", section, flags=re.M)
    exact = {n for n in names if not n.endswith("*")}
    families = tuple(n[:-1] for n in names if n.endswith("*"))
    return sorted(k for k in attrs if k not in exact and not str(k).startswith(families))


@pytest.mark.parametrize(
    "preset", [p if p == "three-winch-irregular" else pytest.param(p, marks=pytest.mark.slow) for p in sorted(RUNS)]
)
def test_every_global_attribute_of_a_run_is_in_the_output_contract(preset):
    import decktow

    attrs = decktow.simulate(decktow.load_scenario(preset, RUNS[preset])).data.attrs
    text = (DOCS / "reference" / "outputs.md").read_text(encoding="utf-8")
    assert _undeclared_attributes(attrs, text) == [], f"global attributes of {preset} missing from the contract"
    assert {"limits", "format_version", "history"} <= set(attrs)


def test_an_attribute_the_contract_lacks_is_found():
    text = (DOCS / "reference" / "outputs.md").read_text(encoding="utf-8")
    attrs = {"limits": "{}", "sea_hs_m": 2.0, "manoeuvre_heel_deg": 1.0, "crane_reach_m": 3.0}
    assert _undeclared_attributes(attrs, text) == ["crane_reach_m"]


def test_no_placeholder_of_the_generated_pages_can_be_read_as_an_html_tag():
    """A ``<name>`` outside a code span is an HTML tag to Markdown, and the page loses it: written as entities."""
    import re

    for name, text in docs_reference.pages().items():
        for line in text.splitlines():
            outside = "".join(line.split("`")[0::2])
            assert not re.search(r"<[A-Za-z/]", outside), (name, line)  # an HTML comment is fine


def test_a_table_cell_escapes_angle_brackets_outside_code_only():
    cell = docs_reference._cell("the element label is <body>.<name>, `winches.<name>` and a < b & c")
    assert cell == "the element label is &lt;body&gt;.&lt;name&gt;, `winches.<name>` and a &lt; b &amp; c"

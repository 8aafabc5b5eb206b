"""Fatigue per operation and per year of an operability study: by hand from realisations.parquet and the scatter."""

import csv
import importlib.util
import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from decktow.operability import load_operability, run_operability

pytestmark = pytest.mark.slow  # a scatter of realisations built once for the module

# Hs classes up to 2 m, 4 m and 7 m: the first two are the 3 m and 6 m conditions' (the next condition at or
# above the class's upper edge), the 7 m class has no condition (not done)
SCATTER = "hs_m\\tp_s,8,10\n2,0.3,0.2\n4,0.2,0.1\n7,0.1,0.1\n"
WEIGHTS = {3.0: 0.5, 6.0: 0.3}  # each condition's cells' probabilities (over Tp), by its Hs [m]
OPERATIONS = 400.0


@pytest.fixture(scope="module")
def yearly(tmp_path_factory):
    # this folder's conftest by its path: the name "conftest" is another folder's in a whole-suite run
    spec = importlib.util.spec_from_file_location("operability_conftest", Path(__file__).with_name("conftest.py"))
    here = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(here)
    COMMON, SHORT = here.COMMON, here.SHORT

    folder = tmp_path_factory.mktemp("fatigue_year")
    (folder / "scatter.csv").write_text(SCATTER)
    extra = f'[scatter]\ntable = "scatter.csv"\noperations_per_year = {OPERATIONS:g}\n'
    common = COMMON + ', "limits.design_life" = "25 year", "limits.design_fatigue_factor" = 2'
    hs = '["3 m", "6 m"]'
    text = SHORT.format(common=common, name="f", duration="6 s", realisations=3, seed=1, hs=hs, extra=extra)
    (folder / "study.toml").write_text(text)
    st = load_operability(folder / "study.toml")
    res = run_operability(st, folder / "o", workers=1, figures=True)
    return st, folder / "o", res["records"]


def _csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_the_yearly_damage_is_the_scatter_weighted_mean_of_the_realisations(yearly):
    st, out, _ = yearly
    real = pq.read_table(out / "realisations.parquet").to_pylist()
    cols = sorted(k for k in real[0] if k.startswith("fatigue_damage."))
    assert "fatigue_damage.winch.front" in cols and "fatigue_damage.gear.gear_1" in cols
    decisions = {
        r["condition"]: r["decision"]
        for r in pq.read_table(out / "conditions.parquet").to_pylist()
        if r["criterion"] == "any"
    }
    rows = {r["element"]: r for r in _csv(out / "fatigue.csv")}
    assert set(rows) == {c.removeprefix("fatigue_damage.") for c in cols}
    for col in cols:
        per_op, var = 0.0, 0.0
        for cond in st.conditions:
            if decisions[cond.name] == "no-go":
                continue  # not done: left out of the year
            x = [r[col] for r in real if r["condition"] == cond.name and r["judged"]]
            mean = sum(x) / len(x)
            sd = math.sqrt(sum((v - mean) ** 2 for v in x) / (len(x) - 1))
            w = WEIGHTS[cond.si["sea.hs"]]
            per_op += w * mean
            var += (w * sd / math.sqrt(len(x))) ** 2
        row = rows[col.removeprefix("fatigue_damage.")]
        assert float(row["damage_per_operation"]) == pytest.approx(per_op, rel=1e-9)
        assert float(row["damage_per_year"]) == pytest.approx(OPERATIONS * per_op, rel=1e-9)
        assert float(row["ci_high"]) == pytest.approx(per_op + 1.959963984540054 * math.sqrt(var), rel=1e-9)
        assert float(row["life_years"]) == pytest.approx(1.0 / (OPERATIONS * per_op), rel=1e-9)
        assert float(row["life_operations"]) == pytest.approx(1.0 / per_op, rel=1e-9)
        assert float(row["life_operations_ci_low"]) == pytest.approx(1.0 / float(row["ci_high"]), rel=1e-9)
        skipped = 0.2 + sum(WEIGHTS[c.si["sea.hs"]] for c in st.conditions if decisions[c.name] == "no-go")
        assert float(row["not_done_share"]) == pytest.approx(skipped)
        assert float(row["utilisation"]) == pytest.approx(OPERATIONS * per_op * 25.0 * 2.0, rel=1e-9)


def test_the_damage_by_sea_state_adds_up_and_the_report_says_what_is_left_out(yearly):
    _, out, _ = yearly
    cells = _csv(out / "fatigue_by_sea_state.csv")
    rows = {r["element"]: r for r in _csv(out / "fatigue.csv")}
    for element, row in rows.items():
        mine = [c for c in cells if c["element"] == element]
        assert sum(float(c["damage_per_operation"]) for c in mine) == pytest.approx(float(row["damage_per_operation"]))
        assert {float(c["hs_m"]) for c in mine} <= {2.0, 4.0}  # the 7 m class is not done
    text = (out / "report.md").read_text()
    assert "## Fatigue per operation and per year" in text and "left out of the yearly sum" in text
    assert (out / "figures" / "fatigue_by_sea_state.png").is_file()


def test_a_no_go_condition_is_left_out_of_the_year(yearly):
    from decktow.operability.envelope import condition_rows
    from decktow.operability.fatigue import fatigue_rows

    st, _, records = yearly
    rows = condition_rows(st, records)
    six = next(c.name for c in st.conditions if c.si["sea.hs"] == 6.0)
    both, _ = fatigue_rows(st, records, rows)
    nogo = [{**r, "decision": "no-go"} if r["condition"] == six and r["criterion"] == "any" else r for r in rows]
    only, cells = fatigue_rows(st, records, nogo)
    three = next(c for c in st.conditions if c.si["sea.hs"] == 3.0)
    for a, b in zip(both, only, strict=True):
        x = [records[three.key][i]["metrics"][f"fatigue_damage.{a['element']}"] for i in sorted(records[three.key])]
        assert b["damage_per_operation"] == pytest.approx(0.5 * sum(x) / len(x), rel=1e-12)
        assert b["damage_per_operation"] < a["damage_per_operation"]
        assert b["not_done_share"] == pytest.approx(0.5) and a["not_done_share"] == pytest.approx(0.2)
    assert {c["condition"] for c in cells} == {three.name}


def test_a_runs_verdict_lists_the_design_life_as_not_evaluated():
    import decktow

    sets = ['duration="2 s"', 'traction_start="1 s"', 'limits.design_life="25 year"']
    sc = decktow.load_scenario("three-winch", sets)
    v = decktow.simulate(sc).summary["verdict"]
    [entry] = [x for x in v["not_evaluated"] if x["criterion"] == "design_life"]
    assert "operations_per_year" in entry["reason"]
    assert not any(c["criterion"] == "design_life" for c in v["checks"])


def test_the_html_report_has_the_yearly_fatigue(yearly):
    from decktow.report.operability import operability_sections

    _, out, _ = yearly
    [section] = [s for s in operability_sections(out) if s.id == "fatigue"]
    assert "winch.front" in section.body and "left out of the yearly sum" in section.body
    assert "passed (" in section.body  # limits.design_life with its factor

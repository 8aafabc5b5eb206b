"""Operability studies end to end: reproducible, extendable, resumable; outputs and refusals."""

import json

import pyarrow.parquet as pq
import pytest
import xarray as xr

from decktow.errors import ScenarioError
from decktow.operability import OperabilityError, load_operability, run_operability
from decktow.operability.runner import condition_folder

TABLES = ("conditions.csv", "conditions.parquet", "realisations.parquet", "extremes.csv", "extremes.parquet")


def _bytes(out):
    return {t: (out / t).read_bytes() for t in TABLES}


@pytest.mark.slow
def test_reproducible_extendable_resumable(study_file, tmp_path):
    path = study_file(realisations=3)
    st = load_operability(path)
    a = run_operability(st, tmp_path / "a", workers=1, figures=False)
    run_operability(st, tmp_path / "b", workers=1, figures=False)
    assert _bytes(tmp_path / "a") == _bytes(tmp_path / "b")  # same master seed: same tables bit for bit
    assert a["ran"] == 6

    # more realisations: --resume runs only the new ones, the first three are unchanged
    more = load_operability(study_file(realisations=5, file="more.toml"))
    c = run_operability(more, tmp_path / "a", workers=1, resume=True, figures=False)
    assert c["ran"] == 4
    for cond in st.conditions:
        assert {i: r for i, r in c["records"][cond.key].items() if i < 3} == a["records"][cond.key]
    rows = pq.read_table(tmp_path / "a" / "realisations.parquet").to_pylist()
    first = [r for r in rows if r["realisation"] < 3]
    assert first == pq.read_table(tmp_path / "b" / "realisations.parquet").to_pylist()

    # a lost batch file (a kill in the middle): --resume recomputes it, the tables are identical
    folder = condition_folder(tmp_path / "b", st.conditions[1].key)
    for f in folder.glob("*.json"):
        f.unlink()
    (tmp_path / "b" / "conditions.csv").unlink()
    d = run_operability(st, tmp_path / "b", workers=1, resume=True, figures=False)
    assert d["ran"] == 3
    assert _bytes(tmp_path / "a") != _bytes(tmp_path / "b")  # a has 5 realisations, b 3
    e = run_operability(st, tmp_path / "e", workers=1, figures=False)
    assert e["ran"] == 6 and _bytes(tmp_path / "e") == _bytes(tmp_path / "b")

    # without --resume an --out with realisations is refused; --resume with another master seed too
    with pytest.raises(OperabilityError, match="--resume"):
        run_operability(st, tmp_path / "b", workers=1, figures=False)
    other = load_operability(study_file(seed=2, file="other.toml"))
    with pytest.raises(OperabilityError, match="another study"):
        run_operability(other, tmp_path / "b", workers=1, resume=True, figures=False)


def test_resume_refusals_name_what_differs_and_need_the_identity_file(study_file, tmp_path):
    """--resume names what differs (the master seed, not two dictionaries), says "not recorded" for a
    fingerprint operability.json lacks, and refuses realisations without an operability.json (nothing says
    which study or code computed them); each refusal leaves the folder as it was."""
    st = load_operability(study_file(realisations=1, hs='["3 m"]', duration="5 s"))
    out = tmp_path / "r"
    run_operability(st, out, workers=1, figures=False)

    def refusal(study):
        before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
        with pytest.raises(OperabilityError) as err:
            run_operability(study, out, workers=1, resume=True, figures=False)
        assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
        return str(err.value)

    msg = refusal(load_operability(study_file(seed=2, realisations=1, hs='["3 m"]', duration="5 s", file="o.toml")))
    assert f"--resume: {out} holds a different study: master seed 1 then, 2 now." in msg
    identity = json.loads((out / "operability.json").read_text())
    (out / "operability.json").write_text(json.dumps({k: v for k, v in identity.items() if k != "decktow"}))
    msg = refusal(st)
    assert "the 1 batch file(s) of realisations" in msg and "fingerprint not recorded, this is" in msg
    (out / "operability.json").unlink()
    msg = refusal(st)
    assert f"{out} already holds 1 batch file(s) of realisations but no operability.json" in msg


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_outputs(study_file, tmp_path):
    scatter = tmp_path / "scatter.csv"
    scatter.write_text("hs_m\\tp_s,8,10\n2,0.3,0.2\n4,0.2,0.1\n7,0.1,0.1\n")
    extra = '[scatter]\ntable = "scatter.csv"\n'
    st = load_operability(study_file(realisations=2, extra=extra))
    res = run_operability(st, tmp_path / "o", workers=1, keep_timeseries=1)
    out = tmp_path / "o"
    rows = pq.read_table(out / "conditions.parquet").to_pylist()
    crit = [r["criterion"] for r in rows if r["condition"] == st.conditions[0].name]
    assert crit[-1] == "any" and "overturning" in crit
    cols = set(rows[0])
    need = "condition sea_hs_m criterion violations realisations diverged probability ci_low ci_high decision"
    assert set(need.split()) <= cols  # the key columns name their unit
    assert rows[0]["sea_hs_m"] == 3.0 and rows[0]["realisations"] + rows[0]["diverged"] == 2
    real = pq.read_table(out / "realisations.parquet").to_pylist()
    assert len(real) == 4 and {"seed", "status", "violated_any", "max_rope_tension_N.front"} <= set(real[0])
    env = xr.open_dataset(out / "envelope.nc")
    assert env["decision"].dims == ("criterion", "sea_hs") and env.sizes["sea_hs"] == 2
    assert "extreme_p1e_3" in env
    env.close()
    assert (out / "figures" / "envelope.png").is_file()
    assert any((out / "figures").glob("gumbel_max_rope_tension_N.front.png"))
    assert sorted(p.name for p in (out / "timeseries" / st.conditions[0].name).iterdir()) == ["r000000.nc"]
    oper = (out / "operability.csv").read_text().splitlines()
    assert oper[0] == "operable_percent,undecided_percent,not_operable_percent"
    assert sum(float(v) for v in oper[1].split(",")) == pytest.approx(100.0)
    assert "# Operability study t" in (out / "report.md").read_text()
    assert json.loads((out / "operability.json").read_text())["identity"]["seed"] == 1
    assert res["ran"] == 4


def test_refusals(study_file, tmp_path):
    with pytest.raises(ScenarioError, match="sea.hs"):
        load_operability(study_file(hs='["-1 m"]'))
    with pytest.raises(ScenarioError, match="unknown key"):
        load_operability(study_file(extra="bogus = 1"))
    p = tmp_path / "harm.toml"
    p.write_text('name = "h"\nbase = "three-winch"\nrealisations = 2\nseed = 1\n[conditions]\n"wind.speed" = [1, 2]\n')
    with pytest.raises(ScenarioError, match="irregular"):
        load_operability(p)
    with pytest.raises(ScenarioError, match="same condition"):
        load_operability(study_file(hs='["3 m", "300 cm"]'))


@pytest.mark.slow
def test_adaptive_rounds_and_resume(study_file, tmp_path):
    # Hs 3 m: no violation; 0 of 2 leaves the upper bound at 66 %: undecided, +2, +2 up to the budget of 6
    extra = "[adaptive]\nbatch = 2\nmax_realisations = 6\n"
    st = load_operability(study_file(realisations=2, hs='["3 m"]', extra=extra))
    res = run_operability(st, tmp_path / "a", workers=1, figures=False)
    assert res["targets"] == {st.conditions[0].key: 6} and res["ran"] == 6
    rows = pq.read_table(tmp_path / "a" / "conditions.parquet").to_pylist()
    anyrow = next(r for r in rows if r["criterion"] == "any")
    assert anyrow["realisations"] + anyrow["diverged"] == 6 and anyrow["decision"] == "undecided"
    # interrupted after the first round: the resumed study takes the same rounds, same tables
    plain = load_operability(study_file(realisations=2, hs='["3 m"]', file="plain.toml"))
    run_operability(plain, tmp_path / "b", workers=1, figures=False)
    again = run_operability(st, tmp_path / "b", workers=1, resume=True, figures=False)
    assert again["ran"] == 4
    assert _bytes(tmp_path / "a") == _bytes(tmp_path / "b")


@pytest.mark.slow
def test_dask_client_gives_the_same_tables(study_file, tmp_path):
    from dask.distributed import Client, LocalCluster

    st = load_operability(study_file(realisations=2))
    run_operability(st, tmp_path / "serial", workers=1, figures=False)
    with LocalCluster(n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            res = run_operability(st, tmp_path / "dask", client=client, figures=False)
    assert res["ran"] == 4
    assert _bytes(tmp_path / "serial") == _bytes(tmp_path / "dask")


def test_cli_refusals_exit_2(study_file, tmp_path):
    from typer.testing import CliRunner

    from decktow.cli import app

    bad = study_file(hs='["-1 m"]')
    r = CliRunner().invoke(app, ["operability", str(bad), "--out", str(tmp_path / "o")], catch_exceptions=False)
    assert r.exit_code == 2 and "sea.hs" in " ".join(r.output.split())
    good = study_file(file="good.toml")
    r = CliRunner().invoke(app, ["operability", str(good), "--workers", "0"], catch_exceptions=False)
    assert r.exit_code == 2 and "--workers" in r.output


def test_worker_cache_is_per_scenario(study_file, tmp_path):
    # two studies whose conditions share a key but not a scenario, in one process: no stale model
    a = load_operability(study_file(realisations=1, hs='["3 m"]', duration="6 s", file="a.toml"))
    b = load_operability(study_file(realisations=1, hs='["3 m"]', duration="8 s", file="b.toml"))
    assert a.conditions[0].key == b.conditions[0].key
    ra = run_operability(a, tmp_path / "a", workers=1, write=False)
    rb = run_operability(b, tmp_path / "b", workers=1, write=False)
    assert next(iter(ra["records"][a.conditions[0].key].values()))["final_time_s"] == 6.0
    assert next(iter(rb["records"][b.conditions[0].key].values()))["final_time_s"] == 8.0

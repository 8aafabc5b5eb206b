"""--resume of an operability study keeps a condition's realisations only when they were computed from
the scenario this study gives the condition: an edited base scenario or an edited RAO file is refused,
naming the condition; the unchanged study resumes, and the batch files it kept stay on disk."""

from __future__ import annotations

import json
import shutil

import pytest

from decktow.operability import OperabilityError, load_operability, run_operability
from decktow.operability.runner import condition_folder
from decktow.provenance import scenario_hash
from decktow.sea.rao import packaged

BASE = """
extends = "three-winch-irregular"

[ship]
rao = "ship.nc"

[aircraft]
mass = "13000 kg"
"""

STUDY = """
name = "edited"
base = "base.toml"
set = { traction_start = "4 s", "sea.ramp" = "4 s", "limits.rope_safe_working_load" = "45 kN", duration = "5 s" }
realisations = N
seed = 1
acceptance = 0.05

[conditions]
"sea.hs" = ["3 m"]
"""


def _study(tmp_path, n=1):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.replace("= N", f"= {n}"), encoding="utf-8")
    return load_operability(path)


def _refusal(study, out) -> str:
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    with pytest.raises(OperabilityError) as err:
        run_operability(study, out, workers=1, resume=True, figures=False)
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before  # refused before anything ran
    return " ".join(str(err.value).split())


def test_an_edited_base_or_rao_file_is_refused_on_resume_naming_the_condition(tmp_path):
    shutil.copyfile(packaged("supply"), tmp_path / "ship.nc")
    (tmp_path / "base.toml").write_text(BASE, encoding="utf-8")
    st = _study(tmp_path)
    out = tmp_path / "o"
    run_operability(st, out, workers=1, figures=False)
    cond = st.conditions[0]

    (tmp_path / "base.toml").write_text(BASE.replace("13000 kg", "26000 kg"), encoding="utf-8")
    msg = _refusal(_study(tmp_path, 2), out)
    assert f"1 of the batch file(s) of realisations in {out}" in msg
    assert f"another scenario than this study's ({cond.name})" in msg and "another --out" in msg

    (tmp_path / "base.toml").write_text(BASE, encoding="utf-8")
    original = (tmp_path / "ship.nc").read_bytes()
    (tmp_path / "ship.nc").write_bytes(original + b"\0")  # the RAO file's bytes changed, its path the same
    msg = _refusal(_study(tmp_path, 2), out)
    assert f"({cond.name})" in msg and "ship.rao" in msg

    (tmp_path / "ship.nc").write_bytes(original)
    res = run_operability(_study(tmp_path, 2), out, workers=1, resume=True, figures=False)
    assert res["ran"] == 1
    docs = [json.loads(f.read_text()) for f in condition_folder(out, cond.key).glob("*.json")]
    assert [d["scenario_sha256"] for d in docs] == [scenario_hash(cond.scenario)] * 2  # recorded by the worker
    # the first run's batch file stayed on disk through the resume: a second --resume has nothing to run
    assert run_operability(_study(tmp_path, 2), out, workers=1, resume=True, figures=False)["ran"] == 0

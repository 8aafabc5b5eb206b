"""decktow.studies.run_study writes the folder decktow study writes: cases, tables, figures and the
paper comparison, so the command is a thin shell over the Python API."""

from __future__ import annotations

import json

import pytest

from cli_helpers import invoke
from decktow.io import MANIFEST_NAME
from decktow.studies import load_study, run_study

STUDY = (
    'name = "s"\nbase = "three-winch"\nset = { duration = "2 s", traction_start = "1 s" }\n'
    '[[cases]]\nname = "a"\n[[cases]]\nname = "b"\nset = { "wind.speed" = "3 m/s" }\n'
)


def _files(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


@pytest.mark.slow
def test_run_study_writes_the_folder_decktow_study_writes(tmp_path, monkeypatch):
    (tmp_path / "s.toml").write_text(STUDY)
    outcome = run_study(load_study(str(tmp_path / "s.toml")), tmp_path / "api", workers=1)
    assert outcome["written"] == ["cases.parquet", "cases.csv", "results/", "figures/"]
    assert outcome["comparison"] == []  # this study has no paper values
    result = invoke(["study", "s.toml", "--out", "cli", "--workers", "1", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    api, cli = _files(tmp_path / "api"), _files(tmp_path / "cli")
    assert api == cli
    assert any(f.startswith("figures/") for f in api)
    manifest = json.loads((tmp_path / "api" / MANIFEST_NAME).read_text())
    assert manifest["complete"] is True and sorted(manifest["files"]) == [f for f in api if f != MANIFEST_NAME]


def test_run_study_without_figures_or_time_series_draws_none(tmp_path):
    (tmp_path / "s.toml").write_text(STUDY)
    st = load_study(str(tmp_path / "s.toml"))
    assert "figures/" not in run_study(st, tmp_path / "a", workers=1, figures=False)["written"]
    assert "figures/" not in run_study(st, tmp_path / "b", workers=1, timeseries=False)["written"]
    assert not (tmp_path / "a/figures").exists() and not (tmp_path / "b/figures").exists()

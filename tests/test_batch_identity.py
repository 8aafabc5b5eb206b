"""The one --out identity rule of decktow.batch (check_out) that decktow study and decktow operability
apply: the same refusals in the same words, each command's own file, nouns and error class."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from decktow.batch import IdentityRule, check_out, code_fingerprint, keyed_differences
from decktow.operability import OperabilityError
from decktow.operability.runner import OPERABILITY_IDENTITY
from decktow.studies import StudyError
from decktow.studies.run import STUDY_IDENTITY

RULES = {"study": (STUDY_IDENTITY, StudyError), "operability": (OPERABILITY_IDENTITY, OperabilityError)}
STUDY_A = {"name": "a", "base": "three-winch", "set": [], "cases": {"c": []}, "timeseries": True}
OPER_A = {"format": 1, "name": "a", "identity": {"base": "three-winch-irregular", "set": {}, "extra": [], "seed": 1}}
IDENTITIES = {"study": STUDY_A, "operability": OPER_A}
OTHER = {"study": {**STUDY_A, "name": "b"}, "operability": {**OPER_A, "identity": {**OPER_A["identity"], "seed": 2}}}


def _refusal(tmp_path, command, old, identity, finished, resume, fingerprint="1111111111111111"):
    rule, error = RULES[command]
    out = tmp_path / command
    out.mkdir(exist_ok=True)
    (out / rule.file).unlink(missing_ok=True)
    if old is not None:
        (out / rule.file).write_text(json.dumps(old), encoding="utf-8")
    with pytest.raises(error) as info:
        check_out(out, rule, {**identity, "decktow": fingerprint}, finished, resume, fingerprint)
    return str(info.value).replace(str(out), "OUT")


def _generic(command, text):
    """The message with the command's own words (its file, its jobs, what must stay the same) as placeholders."""
    rule = RULES[command][0]
    return text.replace(rule.file, "FILE").replace(rule.jobs, "JOBS").replace(rule.same, "SAME")


@pytest.mark.parametrize("command", sorted(RULES))
def test_each_refusal_of_the_rule(tmp_path, command):
    rule = RULES[command][0]
    new, other = IDENTITIES[command], OTHER[command]
    msg = _refusal(tmp_path, command, {**new, "decktow": "1111111111111111"}, new, 3, resume=False)
    assert msg.startswith(f"OUT already holds 3 {rule.jobs}; the rule is --resume") and "another --out" in msg
    msg = _refusal(tmp_path, command, {**other, "decktow": "1111111111111111"}, new, 3, resume=True)
    assert msg.startswith("--resume: OUT holds a different study: ") and rule.same in msg
    assert "another study goes into another --out" in msg
    msg = _refusal(tmp_path, command, {**new, "decktow": "2222222222222222"}, new, 3, resume=True)
    assert "other decktow code (fingerprint 2222222222222222, this is 1111111111111111)" in msg
    assert f"the 3 {rule.jobs} in OUT" in msg
    msg = _refusal(tmp_path, command, dict(new), new, 3, resume=True)  # no fingerprint recorded
    assert "(fingerprint not recorded, this is 1111111111111111)" in msg


@pytest.mark.parametrize("resume", [False, True])
@pytest.mark.parametrize("command", sorted(RULES))
def test_finished_jobs_without_an_identity_file_are_refused_even_with_resume(tmp_path, command, resume):
    """Nothing says which study they belong to nor which code computed them: --resume would mix them in."""
    rule = RULES[command][0]
    msg = _refusal(tmp_path, command, None, IDENTITIES[command], 2, resume=resume)
    assert f"OUT already holds 2 {rule.jobs} but no {rule.file}" in msg and "use another --out" in msg
    assert "the rule is --resume" not in msg


def test_both_commands_say_the_same_thing(tmp_path):
    """Every refusal reads the same for both commands once their own nouns are set aside."""
    texts = {}
    for command in RULES:
        new, other, fp = IDENTITIES[command], OTHER[command], "1111111111111111"
        cases = [
            ({**new, "decktow": fp}, 4, False),
            ({**new, "decktow": "2222222222222222"}, 4, True),
            (None, 4, True),
            (None, 4, False),
        ]
        texts[command] = [_generic(command, _refusal(tmp_path, command, *c[:1], new, *c[1:])) for c in cases]
        differs = "; ".join(RULES[command][0].differences(other, new))  # what differs is each command's
        assert differs
        text = _refusal(tmp_path, command, {**other, "decktow": fp}, new, 4, True)
        texts[command].append(_generic(command, text.replace(differs, "DIFFERENCES")))
    assert texts["study"] == texts["operability"]


@pytest.mark.parametrize("command", sorted(RULES))
def test_an_empty_or_matching_out_passes_and_returns_the_earlier_identity(tmp_path, command):
    rule = RULES[command][0]
    new = {**IDENTITIES[command], "decktow": "1111111111111111"}
    out = tmp_path / command
    out.mkdir()
    assert check_out(out, rule, new, 0, resume=False, fingerprint="1111111111111111") is None
    assert check_out(out, rule, new, 0, resume=True, fingerprint="1111111111111111") is None
    (out / rule.file).write_text(json.dumps(new), encoding="utf-8")
    assert check_out(out, rule, new, 5, resume=True, fingerprint="1111111111111111") == new
    assert check_out(out, rule, new, 0, resume=False, fingerprint="1111111111111111") == new  # a fresh start
    # a different study with nothing finished may start afresh; --resume of it is refused
    other = {**OTHER[command], "decktow": "1111111111111111"}
    assert check_out(out, rule, other, 0, resume=False, fingerprint="1111111111111111") == new
    with pytest.raises(RULES[command][1], match="different study"):
        check_out(out, rule, other, 0, resume=True, fingerprint="1111111111111111")


def test_the_fingerprint_defaults_to_this_code(tmp_path):
    rule = IdentityRule(file="id.json", jobs="job(s)", same="input", differences=lambda old, new: [])
    (tmp_path / "id.json").write_text(json.dumps({"decktow": code_fingerprint()}), encoding="utf-8")
    assert check_out(tmp_path, rule, {}, 1, resume=True) == {"decktow": code_fingerprint()}
    (tmp_path / "id.json").write_text(json.dumps({"decktow": "0"}), encoding="utf-8")
    with pytest.raises(ValueError, match=f"fingerprint 0, this is {code_fingerprint()}"):
        check_out(tmp_path, rule, {}, 1, resume=True)


def test_operability_names_what_differs():
    old = {"base": "three-winch-irregular", "set": {}, "extra": [], "seed": 1, "keys": ["sea.hs"]}
    new = {**old, "seed": 2, "extra": ['wind.speed="6 m/s"']}
    assert keyed_differences(old, new, {"seed": "master seed", "extra": "--set", "base": "base"}) == [
        "master seed 1 then, 2 now",
        "--set [] then, ['wind.speed=\"6 m/s\"'] now",
    ]
    differs = OPERABILITY_IDENTITY.differences({"identity": old}, {"identity": new})
    assert differs == ["--set [] then, ['wind.speed=\"6 m/s\"'] now", "master seed 1 then, 2 now"]
    assert OPERABILITY_IDENTITY.differences({}, {"identity": old})[0] == (
        "base not recorded then, 'three-winch-irregular' now"
    )


def _copy_sources(dest):
    import shutil

    import decktow
    from decktow.batch.identity import RESULT_SOURCES

    root = Path(decktow.__file__).parent
    for name in RESULT_SOURCES:
        src = root / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)
    return RESULT_SOURCES


def test_a_byte_changed_in_any_source_that_decides_the_numbers_changes_the_fingerprint(tmp_path):
    sources = _copy_sources(tmp_path)
    assert {"elements", "sea", "operability", "physics", "model", "analysis", "studies/spec.py"} <= set(sources)
    base = code_fingerprint(tmp_path)
    assert base == code_fingerprint()  # the same files: the same fingerprint wherever they lie
    for name in sources:
        path = tmp_path / name
        target = path if path.is_file() else sorted(f for f in path.rglob("*.py"))[0]
        original = target.read_bytes()
        target.write_bytes(original + b"\n")
        assert code_fingerprint(tmp_path) != base, name
        target.write_bytes(original)
    data = tmp_path / "sea" / "data"
    ship = sorted(data.glob("*.nc"))[0]
    ship.write_bytes(ship.read_bytes() + b"\0")  # a ship's RAO data decides the numbers too
    assert code_fingerprint(tmp_path) != base


def test_byte_code_and_numba_caches_leave_the_fingerprint_alone(tmp_path):
    _copy_sources(tmp_path)
    base = code_fingerprint(tmp_path)
    cache = tmp_path / "physics" / "__pycache__"
    cache.mkdir()
    (cache / "body.cpython-311.pyc").write_bytes(b"\0" * 8)
    (cache / "body.rhs-10.py311.nbi").write_bytes(b"\1" * 8)
    (tmp_path / "elements" / "stray.nbc").write_bytes(b"\2")
    (tmp_path / "sea" / "data" / "LICENSE-MSS.txt").write_text("another licence text", encoding="utf-8")
    assert code_fingerprint(tmp_path) == base


def test_the_numerical_libraries_versions_are_in_the_fingerprint(tmp_path, monkeypatch):
    import importlib.metadata

    from decktow.batch.identity import RESULT_LIBRARIES

    _copy_sources(tmp_path)
    base = code_fingerprint(tmp_path)
    real = importlib.metadata.version
    for lib in RESULT_LIBRARIES:
        monkeypatch.setattr(importlib.metadata, "version", lambda name, lib=lib: "0.0" if name == lib else real(name))
        assert code_fingerprint(tmp_path) != base, lib
    monkeypatch.setattr(importlib.metadata, "version", real)
    assert code_fingerprint(tmp_path) == base

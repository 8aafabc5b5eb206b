"""The kernel's native entries (decktow/physics/native.py): the same bits as numba, numba not imported when
every call has one, and numba again whenever an entry is missing, damaged, switched off or cannot take
the arguments."""

from __future__ import annotations

import ctypes
import enum
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import numba
import numpy as np
import pytest
import xarray as xr

import decktow
from decktow.model.compile import compile_model
from decktow.physics import _jit, frames, native
from decktow.physics import integrate as I
from decktow.physics import ship as S
from decktow.simulate import allocate


class Pair(NamedTuple):
    a: np.ndarray
    b: np.ndarray


def _frozen(a):
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


VALUES = [
    1.5,
    np.float64(-2.0),
    3,
    np.int64(-7),
    np.zeros(4),
    np.zeros((3, 2), np.int64),
    np.zeros((3, 2), order="F"),
    np.zeros((4, 6))[:, ::2],
    _frozen(np.ones(3)),
    (1.0, 2.0, 3.0),
    (np.zeros(2), 1, 2.5),
    Pair(np.zeros(2), _frozen(np.zeros((2, 2)))),
]


@pytest.mark.parametrize("value", VALUES, ids=lambda v: type(v).__name__)
def test_a_layout_is_described_as_numba_types_it(value):
    assert native.describe(value) == native.describe_numba(numba.typeof(value))


class Mode(enum.IntEnum):
    A = 1


@pytest.mark.parametrize(
    "value",
    [True, np.float32(1.0), np.zeros(3, np.float32), np.zeros(3, ">f8"), 2**63, "text", None, [1.0]]
    + [np.ma.masked_array(np.zeros(3)), Mode.A, np.bool_(True)],
)
def test_layouts_no_entry_takes_are_left_to_numba(value):
    with pytest.raises(native.Unsupported):
        native.describe(value)


def test_layouts_that_differ_have_different_descriptors():
    a = np.zeros((3, 2))
    descs = {native.describe(v) for v in (a, np.asfortranarray(a), a[:, :1], _frozen(a.copy()), a.astype(np.int64))}
    assert len(descs) == 5


def _entry_for(kernel, args):
    """The native entry of ``kernel`` for ``args`` (written from this process's numba overload if missing)."""
    _jit.realize()
    kernel.dispatcher(*args)  # numba's overload for these arguments, compiled or loaded
    native.record(kernel, kernel.dispatcher, args)
    native._entries.clear()  # look it up again from the file
    return native.call


def test_the_kernel_entry_gives_numbas_bits():
    """rk4_span through its native entry and through numba's dispatcher, from the same start: every sample
    and the final state equal."""
    model = compile_model(decktow.load_scenario("three-winch", ["duration=14"]))
    _jit.realize()
    runs = []
    for use_native in (False, True):
        work, out, rec, rec_state = allocate(model)
        args = (model.arrays, model.y0, 0.0, model.dt, model.nsteps, model.stride, work, out, rec, rec_state)
        if use_native:
            done, ret = _entry_for(I.rk4_span, (*args, 0, 0))(I.rk4_span, (*args, 0, model.nsteps))
            assert done, "no native entry for rk4_span"
        else:
            ret = I.rk4_span.dispatcher(*args, 0, model.nsteps)
        runs.append((ret, [r.tobytes() for r in rec], rec_state.tobytes(), work.rk4_stages.tobytes()))
    assert runs[0][0][1] == 0 and runs[0][0][0] > 100
    assert runs[0] == runs[1]


def test_a_small_function_entry_returns_numbas_tuple():
    ship = compile_model(decktow.load_scenario("three-winch")).arrays.ship
    args = (ship, 1.25)
    _jit.realize()
    expected = S.harmonic_state.dispatcher(*args)
    done, got = _entry_for(S.harmonic_state, args)(S.harmonic_state, args)
    assert done and got == expected


def test_an_entry_lists_only_symbols_this_process_has(tmp_path):
    ship = compile_model(decktow.load_scenario("three-winch")).arrays.ship
    args = (ship, 0.75)
    _entry_for(S.harmonic_state, args)
    key = native._key(S.harmonic_state, native.describe_args(args))
    head, code = native.read_entry(native._path(key), key)
    undefined = native._elf_undefined(code)
    assert undefined == head["externals"] and {"sin", "cos", "sincos"} & set(undefined)
    if shutil.which("nm"):  # the parser against binutils' own reading of the object
        obj = tmp_path / "entry.o"
        obj.write_bytes(code)
        nm = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True).stdout
        assert sorted(line.split()[-1] for line in nm.splitlines() if line.strip()) == undefined
    assert all(native._resolvable(name) for name in undefined)
    assert not native._resolvable("numba_do_raise") and not native._resolvable("no_such_symbol_anywhere")
    assert native._elf_undefined(b"MZ not an ELF object") is None


def test_an_error_status_raises_instead_of_running_the_call_again():
    failing = ctypes.CFUNCTYPE(ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p)(lambda a, r: 1)
    entry = native._Entry(ctypes.cast(failing, ctypes.c_void_p).value, ("t", (("f8",),)), ("f8",), "f")
    with pytest.raises(RuntimeError, match="error status 1"):
        entry((1.0,))


def test_no_entry_is_written_from_sources_changed_under_the_process(monkeypatch):
    from decktow.physics import _cache

    args = ((1, 2, 3), (4, 5, 6))  # integer tuples: a layout no run uses
    _jit.realize()
    desc = native.describe_args(args)
    path = native._path(native._key(frames.vadd, desc))
    path.unlink(missing_ok=True)
    frames.vadd.dispatcher(*args)
    monkeypatch.setattr(_cache, "KERNEL_DIGEST", "the sources this process imported")
    monkeypatch.setattr(native, "_unwritable", False)
    monkeypatch.setattr(native, "_recorded", set())
    native.record(frames.vadd, frames.vadd.dispatcher, args)
    assert not path.exists() and native._unwritable


def test_an_unwritable_folder_is_not_emitted_for(monkeypatch, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setattr(native, "cache_dir", lambda environ=None: blocker / "cache")
    monkeypatch.setattr(native, "_unwritable", False)
    monkeypatch.setattr(native, "_recorded", set())
    monkeypatch.setattr(native, "_emit", lambda *a: pytest.fail("emitted for a folder that cannot be written"))
    _jit.realize()
    native.record(frames.vadd, frames.vadd.dispatcher, ((1.0, 2.0, 3.0), (1.0, 1.0, 1.0)))
    assert native._unwritable


def test_a_folder_the_process_may_not_write_is_not_emitted_for(monkeypatch):
    monkeypatch.setattr(native.os, "access", lambda path, mode: False)  # as a read-only installation answers
    monkeypatch.setattr(native, "_unwritable", False)
    monkeypatch.setattr(native, "_recorded", set())
    monkeypatch.setattr(native, "_emit", lambda *a: pytest.fail("emitted for a folder that cannot be written"))
    args = ((3.0, 2.0, 1.0), (1.0, 1.0, 1.0))
    _jit.realize()
    desc = native.describe_args(args)
    monkeypatch.setattr(native, "_path", lambda key: native.cache_dir() / "decktow-native-not-there.bin")
    native.record(frames.vadd, frames.vadd.dispatcher, args)
    assert native._unwritable and desc


def test_a_changed_numba_setting_writes_no_entry(monkeypatch):
    native._environment_key()
    monkeypatch.setattr(native, "_unwritable", False)
    monkeypatch.setattr(native, "_recorded", set())
    monkeypatch.setenv("NUMBA_OPT", "0")
    monkeypatch.setattr(native, "_emit", lambda *a: pytest.fail("emitted under the key of other settings"))
    _jit.realize()
    native.record(frames.vadd, frames.vadd.dispatcher, ((5.0, 2.0, 1.0), (1.0, 1.0, 1.0)))
    assert native._unwritable


def _fresh(code: str, timeout: float = 120, drop=(), **env) -> str:
    """The standard output of ``code`` run by a fresh interpreter on this one's path, with ``env`` set and
    the variables of ``drop`` unset; it must succeed."""
    full_env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    for name in drop:
        full_env.pop(name, None)
    full_env.update(env)
    res = subprocess.run([sys.executable, "-c", code], env=full_env, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == 0, res.stderr[-3000:]
    return res.stdout


@pytest.mark.slow  # a fresh interpreter
def test_every_kernel_module_is_imported_with_the_package():
    """Imported from the sources the package hashed: none later, from files changed since."""
    code = (
        "import json, sys, decktow.physics; "
        "print(json.dumps([m for m in sys.modules if m.startswith('decktow.physics.')]))"
    )
    kernel_modules = {p.stem for p in Path(I.__file__).parent.glob("*.py")} - {"__init__", "native"}
    assert {m.rsplit(".", 1)[1] for m in json.loads(_fresh(code))} >= kernel_modules


@pytest.mark.slow  # a fresh interpreter
def test_probing_a_kernel_for_attributes_imports_no_numba():
    code = (
        "import sys, rich.pretty; from decktow.physics import integrate as I; rich.pretty.pretty_repr(I.rk4_span); "
        "print(hasattr(I.rk4_span, '_repr_html_'), 'numba' in sys.modules)"
    )
    assert _fresh(code, drop=("DECKTOW_NATIVE",)).split() == ["False", "False"]


def test_a_failed_call_does_not_count_as_loaded():
    before = frames.vadd.calls
    with pytest.raises(TypeError):
        frames.vadd((1.0, 2.0, 3.0))  # one argument short: refused before anything runs
    assert frames.vadd.calls == before


@pytest.mark.slow  # a fresh interpreter, the kernel in Python
def test_numba_running_python_runs_the_kernels(tmp_path):
    code = (
        "import decktow; from decktow.physics import frames; print(frames.vadd((1.0, 2.0, 3.0), (1.0, 1.0, 1.0))); "
        "r = decktow.simulate(decktow.load_scenario('three-winch', ['duration=0.04', 'traction_start=0'])); "
        "print(r.status, r.kernel_compiled)"
    )
    out = _fresh(code, timeout=300, NUMBA_DISABLE_JIT="1")
    assert out.split("\n")[:2] == ["(2.0, 3.0, 4.0)", "complete False"]


def test_a_numba_config_file_turns_entries_off(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    assert native.enabled()
    (tmp_path / ".numba_config.yaml").write_text("opt: 0\n")
    assert not native.enabled()


def test_results_that_are_not_numbers_get_no_entry():
    assert native._scalars(("t", (("i8",), ("f8",), ("t", (("f8",),)))))
    assert not native._scalars(("a", "<f8", 1, "C", False, True))
    assert not native._scalars(("n", "m.P", (("f8",),)))


def test_a_damaged_or_foreign_entry_is_not_loaded(tmp_path):
    ship = compile_model(decktow.load_scenario("three-winch")).arrays.ship
    args = (ship, 0.5)
    desc = native.describe_args(args)
    _entry_for(S.harmonic_state, args)
    key = native._key(S.harmonic_state, desc)
    good = native._path(key).read_bytes()
    assert native._load(native._path(key), key) is not None
    for name, data in [
        ("truncated", good[:-100]),
        ("flipped", good[:-50] + bytes([good[-50] ^ 1]) + good[-49:]),
        ("no magic", b"x" + good),
    ]:
        p = tmp_path / name
        p.write_bytes(data)
        assert native._load(p, key) is None, name
    assert native._load(native._path(key), "0" * 32) is None  # another key's file
    assert native._load(tmp_path / "missing.bin", key) is None


def test_entries_are_off_with_the_switch(monkeypatch):
    monkeypatch.setenv("DECKTOW_NATIVE", "0")
    assert not native.enabled()
    monkeypatch.setenv("DECKTOW_NATIVE", "1")
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "1")
    assert not native.enabled()


def test_kernels_type_and_inline_as_their_dispatchers():
    _jit.realize()
    assert numba.typeof(I.rk4_span) == numba.typeof(I.rk4_span.dispatcher)
    assert I.rk4_span.targetoptions is I.rk4_span.dispatcher.targetoptions
    from decktow.physics import body

    assert body.body_stage.targetoptions["inline"] == "always"


def test_kernels_keep_their_python_function_and_name():
    assert isinstance(I.rk4_span, _jit.Kernel)
    assert I.rk4_span.__name__ == "rk4_span" and I.rk4_span.py_func.__module__ == "decktow.physics.integrate"
    assert I.rk4_span.options["cache"] and I.rk4_span.options["_nrt"] is False
    import pickle

    assert pickle.loads(pickle.dumps(I.rk4_span)) is I.rk4_span


RUN = """
import json, sys
import decktow
r = decktow.simulate(decktow.load_scenario({scenario!r}, {overrides!r}))
r.data.to_netcdf({path!r})
json.dump({{"numba": "numba" in sys.modules, "status": r.status}}, open({path!r} + ".json", "w"))
"""


def _run(tmp_path, scenario, overrides, name, **env):
    path = str(tmp_path / f"{name}.nc")
    code = RUN.format(scenario=scenario, overrides=overrides, path=path)
    _fresh(code, timeout=900, drop=("DECKTOW_NATIVE",), **env)
    with open(path + ".json") as f:
        info = json.load(f)
    with xr.open_dataset(path) as ds:
        return info, {v: ds[v].values.tobytes() for v in ds.variables}


def _same_both_ways(tmp_path, scenario, overrides):
    a_info, a = _run(tmp_path, scenario, overrides, "numba", DECKTOW_NATIVE="0")
    _run(tmp_path, scenario, overrides, "first")  # writes any entry still missing
    b_info, b = _run(tmp_path, scenario, overrides, "native")
    assert a_info["numba"] and not b_info["numba"], "numba imported although every call had an entry"
    assert a_info["status"] == b_info["status"]
    assert sorted(a) == sorted(b)
    assert [v for v in a if a[v] != b[v]] == []


def test_a_run_without_numba_gives_numbas_bits(tmp_path):
    _same_both_ways(tmp_path, "three-winch", ["duration=14"])


@pytest.mark.parametrize("xdg", [None, "/tmp/xdg-cache", ""])
def test_the_user_wide_folder_is_numbas(monkeypatch, xdg):
    from numba.core.caching import UserWideCacheLocator

    from decktow.physics import _cache

    if xdg is None:
        monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    else:
        monkeypatch.setenv("XDG_CACHE_HOME", xdg)
    py_func = I.rk4_span.py_func
    numbas = UserWideCacheLocator(py_func, py_func.__code__.co_filename).get_cache_path()
    assert str(_cache._user_wide_dir(Path(I.__file__).parent, os.environ)) == numbas


@pytest.mark.slow  # fresh interpreters on a copy of the package
def test_a_read_only_installation_keeps_its_entries_in_numbas_user_wide_folder(tmp_path):
    from decktow.physics import _cache

    copy = tmp_path / "site" / "decktow"
    shutil.copytree(Path(decktow.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    # physics/__pycache__ cannot be made (a file is in its place; a read-only folder would not stop root)
    (copy / "physics" / "__pycache__").write_text("")
    cache = tmp_path / "cache"
    user = _cache._user_wide_dir(copy / "physics", {"XDG_CACHE_HOME": str(cache)})
    assert user.parent == cache / "numba"
    # numba's cache of the same sources there, loaded instead of compiled (an entry is written from it)
    user.mkdir(parents=True)
    for f in native.cache_dir().iterdir():
        if f.name == _cache.STAMP or (_cache._NUMBA_CACHE_FILE.match(f.name) and f.name.endswith((".nbi", ".nbc"))):
            shutil.copy2(f, user / f.name)
    env = {"PYTHONPATH": str(tmp_path / "site"), "XDG_CACHE_HOME": str(cache)}
    first, a = _run(tmp_path, "three-winch", ["duration=14"], "read_only_first", **env)
    second, b = _run(tmp_path, "three-winch", ["duration=14"], "read_only_second", **env)
    assert first["numba"] and not second["numba"], "the second process imported numba: no entry was kept"
    assert list(user.glob(f"{native.FILE_PREFIX}*{native.FILE_SUFFIX}"))
    assert (copy / "physics" / "__pycache__").is_file()  # nothing went into the package
    assert [v for v in a if a[v] != b[v]] == [] and sorted(a) == sorted(b)


@pytest.mark.slow
@pytest.mark.parametrize(
    "scenario, overrides",
    [
        ("rod-traction", ["duration=6"]),
        ("secured-helicopter", ["duration=6"]),
        ("chocked-helicopter", ["duration=6"]),
        ("three-winch-irregular", ["duration=14"]),
        (  # a timed event: the kernel in spans, the model's arrays changed between them
            "three-winch",
            [
                'duration="16 s"',
                'events=[{name="slower", element="winches.front", action="set", speed="3 km/h", at="12 s"}]',
            ],
        ),
    ],
)
def test_every_kind_of_run_without_numba_gives_numbas_bits(tmp_path, scenario, overrides):
    _same_both_ways(tmp_path, scenario, overrides)

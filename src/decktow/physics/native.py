"""The kernel's machine code kept beside numba's cache, and loaded without numba.

numba's own cache (``cache=True``) spares the compile, but not numba itself: importing numba and
setting up its CPU target cost about 1 s at the start of every process, ten times the baseline's
whole simulation. So for each kernel function that Python calls (``rk4_span``, the ship motion at the
start, ...) and each argument layout it is called with, decktow also keeps one *native entry*: the
machine code numba made, linked with its callees, and a small entry point with the C calling
convention, ``int32 entry(int64 *arguments, int64 *returns)``. A later process loads it with
llvmlite alone (numba's own code generator, about 0.07 s) and calls it through ``ctypes``; numba is
imported only when a call has no entry.

What is kept is numba's code, not a second compilation of the physics: the entry is emitted from the
optimised module numba linked for that function (``library._get_module_for_linking()``), with the
same target machine, and the functions no entry point reaches (numba's CPython and C wrappers) are
removed before the object is emitted. The results are bit-identical to numba's; tests compare every
output of a run both ways.

An entry is used only when everything that could change the code matches its key: the kernel sources (the
package's hash, as for numba's cache), the function, the exact argument layout (dtype, dimensions, memory
layout, read-only and aligned flags of each array; float or integer scalars; tuples and named tuples),
numba's and llvmlite's versions, the Python version, the CPU (LLVM triple, name and features) and every
``NUMBA_*`` variable; the sources are hashed when the process imports the package, which imports every
kernel module then, and a process whose sources or numba settings changed under it writes no entry. numba's
compiler lock is held around every use of LLVM once numba is imported. The object's undefined symbols (read
from its ELF symbol table: libm's functions) are checked in this process before it is loaded, where an
unresolved one would abort the process inside LLVM; an object that needs numba's own runtime functions
(exceptions, allocation), or that is not ELF, gets no entry. Anything else (a bool or a float32 argument, a
big integer, a masked array, a non-native byte order, an array or a named tuple returned, a folder that
cannot be written) leaves the call to numba. ``DECKTOW_NATIVE=0`` turns entries off (numba runs every call);
``NUMBA_DISABLE_JIT`` and a ``.numba_config.yaml`` in the working folder do too. An entry that returns an
error status raises RuntimeError (numba would have raised; the call is not run again, since it may have
written into its arrays): the physics functions raise nothing (numpy's error model, no ``raise``, no bounds
checks), so their entries never do.

Entries live where numba caches the kernel (``physics/__pycache__``; the package's folder in
``NUMBA_CACHE_DIR`` when that is set; numba's user-wide folder, ``~/.cache/numba/...``, when
``__pycache__`` cannot be written, as in a read-only installation); a change of the sources deletes them
with numba's files (``physics/_cache``).
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import json
import os
import sys
import threading
from pathlib import Path

import numpy as np

MAGIC = b"DECKTOW-NATIVE-1\n"
FILE_PREFIX = "decktow-native-"
FILE_SUFFIX = ".bin"
_HERE = Path(__file__).parent

_lock = threading.RLock()
_entries: dict = {}  # (kernel id, descriptor) -> _Entry or None (no usable entry)
_recorded: set = set()  # (kernel id, descriptor) of the calls already recorded (or found unusable) here
_engine = None  # llvmlite's MCJIT engine holding every loaded object (never freed)
_env_key = None
_unwritable = False  # the entries' folder cannot be written, or the sources changed under this process


class Unsupported(Exception):
    """An argument layout no entry is kept for (numba runs the call)."""


def enabled() -> bool:
    """Native entries are on unless ``DECKTOW_NATIVE=0``, numba runs Python (``NUMBA_DISABLE_JIT``), or a
    ``.numba_config.yaml`` in the working folder sets numba's options (numba reads it; the key could not)."""
    if os.environ.get("DECKTOW_NATIVE", "1").strip() in ("0", "false", "no", "off"):
        return False
    if os.path.exists(".numba_config.yaml"):
        return False
    return os.environ.get("NUMBA_DISABLE_JIT", "0").strip() in ("", "0")


# -- argument layouts ------------------------------------------------------------------------------
# A descriptor is a nested tuple: ("a", dtype, ndim, layout, readonly, aligned) for an array, ("f8",)
# and ("i8",) for scalars, ("t", items) for a tuple, ("n", module.qualname, items) for a named tuple.
# Every leaf of the flat argument buffer is 8 bytes: an array is meminfo, parent, nitems, itemsize,
# data, shape[ndim], strides[ndim] (numba's array structure; meminfo and parent are null without NRT).

_I64_MAX = 2**63


def describe(value):
    """The descriptor of one Python value, as numba would type it; Unsupported if no entry can take it."""
    if type(value) is np.ndarray:  # not a subclass (a masked array), which numba refuses or types otherwise
        if value.dtype not in (np.float64, np.int64) or not value.dtype.isnative:
            raise Unsupported(value.dtype)
        flags = value.flags
        layout = "C" if flags.c_contiguous else "F" if flags.f_contiguous else "A"
        return ("a", value.dtype.str, value.ndim, layout, not flags.writeable, bool(flags.aligned))
    if type(value) in (float, np.float64):  # exact types: a bool, an IntEnum member are numba types of their own
        return ("f8",)
    if type(value) in (int, np.int64):
        if not -_I64_MAX <= int(value) < _I64_MAX:
            raise Unsupported("integer beyond int64")
        return ("i8",)
    if isinstance(value, tuple) and (type(value) is tuple or hasattr(type(value), "_fields")):
        items = tuple(describe(v) for v in value)
        if type(value) is not tuple:
            return ("n", f"{type(value).__module__}.{type(value).__qualname__}", items)
        return ("t", items)
    raise Unsupported(type(value).__name__)


def describe_args(args) -> tuple:
    """The descriptor of a call's arguments (a tuple of them); Unsupported if no entry can take one."""
    return ("t", tuple(describe(a) for a in args))


def describe_numba(ty):
    """The descriptor of a numba type (the same as :func:`describe` of a value numba types so)."""
    from numba.core import types

    if isinstance(ty, types.Array):
        if ty.dtype not in (types.float64, types.int64):
            raise Unsupported(ty)
        return ("a", np.dtype(str(ty.dtype)).str, ty.ndim, ty.layout, not ty.mutable, bool(ty.aligned))
    if ty == types.float64:
        return ("f8",)
    if ty == types.int64:
        return ("i8",)
    if isinstance(ty, types.BaseNamedTuple):
        cls = ty.instance_class
        return ("n", f"{cls.__module__}.{cls.__qualname__}", tuple(describe_numba(t) for t in ty.types))
    if isinstance(ty, types.BaseTuple):
        return ("t", tuple(describe_numba(t) for t in ty.types))
    raise Unsupported(ty)


def _scalars(desc) -> bool:
    """A result the entry can give back: float64 and int64 values, in plain tuples."""
    if desc[0] in ("f8", "i8"):
        return True
    return desc[0] == "t" and all(_scalars(d) for d in desc[1])


def _leaves(desc) -> int:
    kind = desc[0]
    if kind == "a":
        return 5 + 2 * desc[2]
    if kind in ("f8", "i8"):
        return 1
    return sum(_leaves(d) for d in desc[-1])


def _fill(buf: np.ndarray, fbuf: np.ndarray, desc, value, i: int) -> int:
    kind = desc[0]
    if kind == "a":
        nd = desc[2]
        buf[i] = 0
        buf[i + 1] = 0
        buf[i + 2] = value.size
        buf[i + 3] = value.itemsize
        buf[i + 4] = value.ctypes.data
        buf[i + 5 : i + 5 + nd] = value.shape
        buf[i + 5 + nd : i + 5 + 2 * nd] = value.strides
        return i + 5 + 2 * nd
    if kind == "f8":
        fbuf[i] = value
        return i + 1
    if kind == "i8":
        buf[i] = value
        return i + 1
    for d, v in zip(desc[-1], value, strict=True):
        i = _fill(buf, fbuf, d, v, i)
    return i


def _unpack(buf: np.ndarray, fbuf: np.ndarray, desc, i: int):
    kind = desc[0]
    if kind == "f8":
        return float(fbuf[i]), i + 1
    if kind == "i8":
        return int(buf[i]), i + 1
    items = []
    for d in desc[-1]:
        v, i = _unpack(buf, fbuf, d, i)
        items.append(v)
    return tuple(items), i


# -- keys and files --------------------------------------------------------------------------------


def _numba_version() -> str:
    from importlib.metadata import version

    return version("numba")


def _environment_key() -> dict:
    """What the code depends on besides the function and its arguments (computed once per process)."""
    global _env_key
    if _env_key is None:
        import llvmlite
        import llvmlite.binding as ll

        from . import _cache

        _init_llvm()
        _env_key = {
            "kernel": _cache.KERNEL_DIGEST,  # the sources this process runs, hashed when it imported them
            "numba": _numba_version(),
            "llvmlite": llvmlite.__version__,
            "python": sys.version,
            "triple": ll.get_process_triple(),
            "cpu": ll.get_host_cpu_name(),
            "features": ll.get_host_cpu_features().flatten(),
            "env": _numba_environment(),
        }
    return _env_key


def _numba_environment() -> list:
    return sorted([k, v] for k, v in os.environ.items() if k.startswith("NUMBA_"))


def _key(kernel, desc) -> str:
    text = json.dumps([_environment_key(), kernel.__module__, kernel.__qualname__, desc], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def cache_dir(environ=os.environ) -> Path:
    """The folder of the entries: where numba caches this package (``physics/_cache._cache_dirs``)."""
    from ._cache import _cache_dirs

    return _cache_dirs(_HERE, environ)[-1]


def _path(key: str) -> Path:
    return cache_dir() / f"{FILE_PREFIX}{key}{FILE_SUFFIX}"


def _init_llvm() -> None:
    import llvmlite.binding as ll

    ll.initialize_native_target()
    ll.initialize_native_asmprinter()


# -- loading and calling ---------------------------------------------------------------------------


class _Entry:
    def __init__(self, address: int, args_desc, result_desc, function: str):
        self.call_c = ctypes.CFUNCTYPE(ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p)(address)  # releases the GIL
        self.args_desc, self.result_desc, self.function = args_desc, result_desc, function
        self.nargs = _leaves(args_desc)
        self.nresult = 0 if result_desc is None else _leaves(result_desc)

    def __call__(self, args):
        buf = np.empty(max(self.nargs, 1), np.int64)
        _fill(buf, buf.view(np.float64), self.args_desc, args, 0)
        ret = np.zeros(max(self.nresult, 1), np.int64)
        status = self.call_c(buf.ctypes.data, ret.ctypes.data)
        if status != 0:  # not run again in numba: the call may have written into its arrays already
            raise RuntimeError(
                f"{self.function}: its native entry returned the error status {status} (numba would have raised); "
                "run with DECKTOW_NATIVE=0 for numba's own message"
            )
        if self.result_desc is None:
            return None
        return _unpack(ret, ret.view(np.float64), self.result_desc, 0)[0]


def _resolvable(name: str) -> bool:
    """Whether this process has the symbol ``name`` (libm's functions): what the engine links the object to.
    numba's own runtime functions are not (they are registered with LLVM only once numba is imported)."""
    if name.startswith(("numba", "NRT", "_numba")):
        return False
    try:
        return hasattr(ctypes.CDLL(None), name)
    except (OSError, TypeError, ValueError):
        return False


def _elf_undefined(obj: bytes) -> list[str] | None:
    """The undefined symbols of a 64-bit little-endian ELF object (None for any other format)."""
    import struct

    if obj[:4] != b"\x7fELF" or obj[4] != 2 or obj[5] != 1:
        return None
    (shoff,) = struct.unpack_from("<Q", obj, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", obj, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", obj, shoff + i * shentsize) for i in range(shnum)]
    names = set()
    for sh in sections:
        if sh[1] != 2:  # SHT_SYMTAB
            continue
        strings = sections[sh[6]][4]  # its string table's offset
        for k in range(sh[5] // 24):
            st_name, _, _, st_shndx, _, _ = struct.unpack_from("<IBBHQQ", obj, sh[4] + 24 * k)
            if st_shndx == 0 and st_name:  # SHN_UNDEF, named
                start = strings + st_name
                names.add(obj[start : obj.index(b"\0", start)].decode())
    return sorted(names - {"_GLOBAL_OFFSET_TABLE_"})  # the linker's own (RuntimeDyld makes it)


def read_entry(path: Path, key: str):
    """``(header, object code)`` of the entry file ``path`` written under ``key``, or None (missing,
    another key's, damaged). The file: MAGIC, the header's length (8 bytes, little-endian), the header
    (JSON), the object code."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if not data.startswith(MAGIC):
        return None
    try:
        n = int.from_bytes(data[len(MAGIC) : len(MAGIC) + 8], "little")
        start = len(MAGIC) + 8
        head = json.loads(data[start : start + n])
        obj = data[start + n :]
        if head["key"] != key or len(obj) != head["object_bytes"]:
            return None
        if hashlib.sha256(obj).hexdigest() != head["object_sha256"]:
            return None
    except (ValueError, KeyError, TypeError):
        return None
    return head, obj


def _load(path: Path, key: str):
    """The entry in ``path`` loaded into this process's engine, or None (no usable file, see
    :func:`read_entry`, or a symbol this process does not have)."""
    global _engine
    entry = read_entry(path, key)
    if entry is None:
        return None
    head, obj = entry
    undefined = _elf_undefined(obj)
    if undefined is None or any(not _resolvable(name) for name in undefined):
        return None  # an unresolved symbol would abort the process inside LLVM
    import llvmlite.binding as ll

    with _llvm_lock():
        _init_llvm()
        if _engine is None:
            tm = ll.Target.from_default_triple().create_target_machine(jit=True)
            _engine = ll.create_mcjit_compiler(ll.parse_assembly(""), tm)
        _engine.add_object_file(ll.ObjectFileRef.from_data(obj))
        _engine.finalize_object()
        address = _engine.get_function_address(head["symbol"])
    if not address:
        return None
    result = None if head["result"] is None else _untuple(head["result"])
    return _Entry(address, _untuple(head["args"]), result, head["function"])


def _untuple(x):
    return tuple(_untuple(v) for v in x) if isinstance(x, list) else x


def call(kernel, args):
    """``(True, result)`` from the kernel's native entry for these arguments, or ``(False, None)``
    when there is none (the caller runs numba). An entry that reports an error raises RuntimeError."""
    try:
        desc = describe_args(args)
    except Unsupported:
        return False, None
    slot = (id(kernel), desc)
    entry = _entries.get(slot, False)
    if entry is False:
        with _lock:
            entry = _entries.get(slot, False)
            if entry is False:
                try:
                    key = _key(kernel, desc)
                    entry = _load(_path(key), key)
                except Exception:  # an entry is an optimisation: any failure leaves the call to numba
                    entry = None
                _entries[slot] = entry
    if entry is None:
        return False, None
    return True, entry(args)


# -- writing ---------------------------------------------------------------------------------------


def stop_recording() -> None:
    """No entry is written by this process from now on."""
    global _unwritable
    _unwritable = True


def _llvm_lock():
    """numba's compiler lock when numba is imported (LLVM is not thread-safe; the kernels run without the
    GIL, so another thread may be compiling), else nothing to hold."""
    if "numba" in sys.modules:
        from numba.core.compiler_lock import global_compiler_lock

        return global_compiler_lock
    return contextlib.nullcontext()


def record(kernel, dispatcher, args) -> None:
    """Write the native entry of the overload numba ran for ``args``, if there is none yet (numba loaded).
    Nothing is written when the sources on disk are no longer those this process imported (its code would
    be filed under their key) or the folder cannot be written (remembered: no second try). Failures are
    silent: without an entry the next process runs numba, as before."""
    global _unwritable
    if _unwritable:
        return
    try:
        desc = describe_args(args)
    except Unsupported:
        return
    slot = (id(kernel), desc)
    if slot in _recorded:
        return
    _recorded.add(slot)
    try:
        from . import _cache

        if _cache._kernel_digest(_HERE) != _cache.KERNEL_DIGEST:
            _unwritable = True  # the package was edited or reinstalled under this process
            return
        if _numba_environment() != _environment_key()["env"]:
            _unwritable = True  # numba's settings changed after the key's snapshot
            return
        key = _key(kernel, desc)
        path = _path(key)
        if path.exists():
            return
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError:
            _unwritable = True
            return
        if not os.access(path.parent, os.W_OK):
            _unwritable = True  # a read-only installation: no entry, and no emitting for nothing
            return
        sig = tuple(dispatcher.typeof_pyval(a) for a in args)
        cres = dispatcher.overloads.get(sig)
        if cres is None or describe_numba(__import__("numba").types.Tuple(sig)) != desc:
            return
        with _llvm_lock():
            blob = _emit(cres, desc, key)
        if blob is not None:
            from ..io import atomic_write_bytes

            atomic_write_bytes(path, blob)
    except Exception:
        return


def _emit(cres, desc, key: str) -> bytes | None:
    """The entry file for one compiled overload: a header and the object code."""
    import llvmlite.binding as ll
    import llvmlite.ir as ir
    from numba.core import types

    ctx, fndesc = cres.target_context, cres.fndesc
    argtys, resty = list(fndesc.argtypes), fndesc.restype
    result_desc = None if resty == types.none else describe_numba(resty)
    if result_desc is not None and not _scalars(result_desc):
        return None  # an array or a named tuple returned: numba boxes those, the entry does not
    shared = cres.library._get_module_for_linking()
    mod = ll.parse_bitcode(shared.as_bitcode())  # a copy: numba's module is left as it is
    symbol = f"decktow_entry_{key}"

    wrapper = ir.Module("decktow_native_entry")
    wrapper.triple, wrapper.data_layout = mod.triple, str(mod.data_layout)
    callee = ir.Function(wrapper, ctx.call_conv.get_function_type(resty, argtys), fndesc.mangled_name)
    i8p = ir.IntType(8).as_pointer()
    fn = ir.Function(wrapper, ir.FunctionType(ir.IntType(32), [i8p, i8p]), symbol)
    b = ir.IRBuilder(fn.append_basic_block())
    tuple_model = ctx.data_model_manager[types.Tuple(argtys)]
    data_type = tuple_model.get_data_type()
    if ctx.get_abi_sizeof(data_type) != 8 * _leaves(desc):
        return None  # a layout with padding or smaller fields: not the flat 8-byte buffer
    values = tuple_model.load_from_data_pointer(b, b.bitcast(fn.args[0], data_type.as_pointer()))
    status, out = ctx.call_conv.call_function(
        b, callee, resty, argtys, [b.extract_value(values, i) for i in range(len(argtys))]
    )
    with b.if_then(status.is_error, likely=False):
        b.ret(ir.Constant(ir.IntType(32), 1))
    if result_desc is not None:
        result_model = ctx.data_model_manager[resty]
        if ctx.get_abi_sizeof(result_model.get_data_type()) != 8 * _leaves(result_desc):
            return None
        b.store(result_model.as_data(b, out), b.bitcast(fn.args[1], result_model.get_data_type().as_pointer()))
    b.ret(ir.Constant(ir.IntType(32), 0))

    mod.link_in(ll.parse_assembly(str(wrapper)))
    for f in mod.functions:
        if not f.is_declaration and f.name != symbol:
            f.linkage = "internal"
    for g in mod.global_variables:
        if not g.is_declaration:
            g.linkage = "internal"
    tm = ctx.codegen()._tm  # numba's target machine: the same code as numba's own object
    mpm = ll.create_new_module_pass_manager()
    mpm.add_global_dead_code_eliminate_pass()  # only what the entry reaches: no CPython wrapper
    mpm.add_strip_dead_prototype_pass()
    mpm.run(mod, ll.create_pass_builder(tm, ll.create_pipeline_tuning_options()))
    obj = tm.emit_object(mod)
    externals = _elf_undefined(obj)
    if externals is None or any(not _resolvable(n) for n in externals):
        return None  # not ELF, or needs numba's runtime functions (exceptions, allocation): numba runs it
    head = json.dumps(
        {
            "key": key,
            "symbol": symbol,
            "function": f"{fndesc.modname}.{fndesc.qualname}",
            "args": desc,
            "result": result_desc,
            "externals": externals,
            "object_bytes": len(obj),
            "object_sha256": hashlib.sha256(obj).hexdigest(),
            "environment": _environment_key(),
        }
    ).encode()
    return MAGIC + len(head).to_bytes(8, "little") + head + obj

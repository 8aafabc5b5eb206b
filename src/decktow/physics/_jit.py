"""The numba options of every kernel function, in one place, and the decorator that applies them.

``_JIT``: cached, without the GIL, IEEE arithmetic (no fastmath: the results are bit-reproducible),
numpy's error model, and no allocation inside the kernel (``_nrt=False``: without NRT there are no
reference-count operations). ``_STAGE``: an element's stage and the functions it calls, inlined into ``rhs``
(numba IR): as calls they made the rod rhs 13-18 % slower (benchmarks/ab_kernel.py, in-process);
inlined, it is within 1.2 % of the single-function kernel.

``njit(**options)`` makes a :class:`Kernel`: the Python function and its numba options, with numba
imported only when a call needs it. A call from Python first tries the function's native entry for
its argument layout (:mod:`decktow.physics.native`: numba's own machine code, kept beside numba's cache
and loaded without numba); without one, numba is imported, every kernel function gets its numba
dispatcher (compiled or loaded from numba's cache as before), the call runs there, and the entry its
arguments lack is written for the next process (at numba's first call of the function in this process,
and at any call that gave numba a new overload). The module globals of ``decktow.physics`` hold the
Kernel objects; numba types one as its dispatcher (``_numba_type_``) and inlines it by its
``targetoptions`` and ``py_func``, as it does a dispatcher, so what numba compiles, inlines and caches is
what ``numba.njit`` itself would.
"""

from __future__ import annotations

import functools
import importlib
import os
import sys
import threading

_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)
_STAGE = dict(inline="always", **_JIT)

#: what a Kernel forwards to its numba dispatcher before numba is imported (importing it); once numba is
#: imported, every attribute is forwarded (numba may read others of a global it types)
DISPATCHER_API = frozenset(
    "overloads stats signatures nopython_signatures compile recompile typeof_pyval get_compile_result "
    "get_metadata get_call_template inspect_types inspect_llvm inspect_asm inspect_cfg parallel_diagnostics "
    "targetdescr enable_caching disable_compile".split()
)

_KERNELS: list[Kernel] = []
_lock = threading.RLock()
_realized = False


class Kernel:
    """One kernel function: ``py_func`` and its numba ``options``; called like the numba dispatcher."""

    def __init__(self, py_func, options: dict):
        functools.update_wrapper(self, py_func)
        self.py_func = py_func
        self.options = dict(options)
        self.dispatcher = None  # the numba dispatcher once numba is loaded
        self.calls = 0  # calls from Python in this process that returned (native entry or numba)
        self.numba_calls = 0  # of which numba ran

    def __call__(self, *args, **kwargs):
        disp = self.dispatcher
        if disp is None:
            from . import native

            if not kwargs and native.enabled():
                done, value = native.call(self, args)
                if done:
                    self.calls += 1
                    return value
            realize()
            disp = self.dispatcher
        overloads = getattr(disp, "overloads", None)  # None with NUMBA_DISABLE_JIT: the Python function
        n = None if overloads is None else len(overloads)
        value = disp(*args, **kwargs)
        self.calls += 1
        if n is None:
            return value
        first, self.numba_calls = self.numba_calls == 0, self.numba_calls + 1
        if not kwargs and (first or len(disp.overloads) != n):  # the entry for these arguments, if none yet
            from . import native

            if native.enabled():
                native.record(self, disp, args)
        return value

    @property
    def _numba_type_(self):  # numba's type of this object as a global of a jitted function: its dispatcher's
        realize()
        return self.dispatcher._numba_type_

    @property
    def targetoptions(self):  # what numba's inlining pass reads (``inline``)
        realize()
        return self.dispatcher.targetoptions

    def __getattr__(self, name):  # overloads, stats, signatures, inspect_*: numba's dispatcher
        if name.startswith("__") or name in ("dispatcher", "py_func", "options", "calls", "numba_calls"):
            raise AttributeError(name)
        if self.dispatcher is None and name not in DISPATCHER_API and "numba" not in sys.modules:
            raise AttributeError(name)  # a probe (rich's, IPython's) does not import numba
        realize()
        return getattr(self.dispatcher, name)

    def __reduce__(self):  # pickled by name, like a module-level function
        return _by_name, (self.__module__, self.__qualname__)

    def __repr__(self):
        return f"<decktow kernel {self.__module__}.{self.__qualname__}>"


def _by_name(module: str, qualname: str):
    return getattr(importlib.import_module(module), qualname)


def njit(**options):
    """Decorator: a :class:`Kernel` of the function with these numba options (``_JIT`` or ``_STAGE``)."""

    def wrap(py_func):
        k = Kernel(py_func, options)
        with _lock:
            _KERNELS.append(k)
            if _realized:
                _dispatch(k)
        return k

    return wrap


def _dispatch(k: Kernel) -> None:
    import numba

    k.dispatcher = numba.njit(**k.options)(k.py_func)


def realize() -> None:
    """Import numba and give every kernel function its dispatcher (once per process)."""
    global _realized
    if _realized:
        return
    with _lock:
        if _realized:
            return
        if os.path.exists(".numba_config.yaml"):  # numba reads its options from it now: no entry may be
            from . import native  # filed under a key that does not hold them

            native.stop_recording()
        for k in _KERNELS:
            _dispatch(k)
        _realized = True


def loaded(kernel) -> bool:
    """True once a call of the function from Python returned in this process (native entry or numba)."""
    return kernel.calls > 0


def cache_misses(kernel) -> int:
    """numba's count of cache misses (compiles) of the function in this process; 0 before numba loads
    (and with ``NUMBA_DISABLE_JIT``, where numba compiles nothing)."""
    stats = getattr(kernel.dispatcher, "stats", None)
    return 0 if stats is None else sum(stats.cache_misses.values())

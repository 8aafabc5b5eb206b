"""The numba options of every kernel function, in one place, and the decorator that applies them.

``_JIT``: cached, without the GIL, IEEE arithmetic (no fastmath: the results are bit-reproducible),
numpy's error model, and no allocation inside the kernel (``_nrt=False``: without NRT there are no
reference-count operations). ``_STAGE``: an element's stage and the functions it calls, inlined into ``rhs``
(numba IR): as calls they made the rod rhs 13-18 % slower (benchmarks/ab_kernel.py, in-process);
inlined, it is within 1.2 % of the single-function kernel.

``njit(**options)`` makes a :class:`Kernel`: the Python function and its numba options, with numba
imported only when a call needs it. A call from Python first tries the function's native entry for
its argument layout (:mod:`decktow.physics.native`: numba's own machine code, kept beside numba's cache
and loaded without numba); without one, numba is imported, every kernel function becomes a numba
dispatcher (compiled or loaded from numba's cache as before), the call runs there and its entry is
written for the next process (numba's first call of the function in this process, and any call that
gave numba a new overload, writes the entry its arguments lack). The module globals of
``decktow.physics`` keep the Kernel objects: a signature numba has to compile fails to type with them
(a Kernel is no numba type), and is compiled again while the globals hold the dispatchers, so numba
sees, inlines and caches the same functions as with ``numba.njit`` itself.
"""

from __future__ import annotations

import functools
import importlib
import sys
import threading

_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)
_STAGE = dict(inline="always", **_JIT)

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
        self.calls = 0  # calls from Python in this process (native or numba)
        self.numba_calls = 0  # of which numba ran

    def __call__(self, *args):
        self.calls += 1
        disp = self.dispatcher
        if disp is None:
            from . import native

            if native.enabled():
                done, value = native.call(self, args)
                if done:
                    return value
            realize()
            disp = self.dispatcher
        n = len(disp.overloads)
        from numba.core.errors import TypingError

        try:
            value = disp(*args)
        except TypingError:  # a new signature whose callees numba looked up among the module globals
            with _lock, _dispatchers_in_globals():
                disp.compile(tuple(disp.typeof_pyval(a) for a in args))
            value = disp(*args)
        first, self.numba_calls = self.numba_calls == 0, self.numba_calls + 1
        if first or len(disp.overloads) != n:  # its entry, if it has none: the next process runs without numba
            from . import native

            if native.enabled():
                native.record(self, disp, args)
        return value

    def __getattr__(self, name):  # overloads, stats, signatures, inspect_*: numba's dispatcher
        if name.startswith("__") or name in ("dispatcher", "py_func", "options", "calls", "numba_calls"):
            raise AttributeError(name)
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
        for k in _KERNELS:
            _dispatch(k)
        _realized = True


class _dispatchers_in_globals:
    """While numba compiles or loads a function: the globals of decktow.physics hold the dispatchers."""

    def __enter__(self):
        self.swapped = []
        for name, mod in list(sys.modules.items()):
            if name == "decktow.physics" or name.startswith("decktow.physics."):
                g = vars(mod)
                for attr, value in list(g.items()):
                    if isinstance(value, Kernel) and value.dispatcher is not None:
                        g[attr] = value.dispatcher
                        self.swapped.append((g, attr, value))
        return self

    def __exit__(self, *exc):
        for g, attr, value in self.swapped:
            g[attr] = value
        return False


def loaded(kernel) -> bool:
    """True once the function has been called from Python in this process (native entry or numba)."""
    return kernel.calls > 0


def cache_misses(kernel) -> int:
    """numba's count of cache misses (compiles) of the function in this process; 0 before numba loads."""
    if kernel.dispatcher is None:
        return 0
    return sum(kernel.dispatcher.stats.cache_misses.values())

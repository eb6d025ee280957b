"""Run the solve with single-threaded BLAS.

Its dense matrices are small to medium (up to about a thousand columns); OpenBLAS's
threads buy nothing there and, on a loaded machine, cost a factor of 30 or more (a
912 x 912 SVD: 0.26 s single-threaded, 8 s with threads competing for two busy cores;
a symbolic freedom's 378-column null space: 30 ms alone, 1.4 s beside other work).
`single_threaded()` limits the BLAS thread pools of the process for the duration of a
block and restores them afterwards: through threadpoolctl when it is installed,
otherwise through OpenBLAS's own set/get functions found among the libraries loaded at
the time (Linux: numpy's alone for a symbolic solve, which loads nothing more; scipy's
too once the numeric back end has loaded it), otherwise it does nothing.
"""
from __future__ import annotations

import ctypes
import importlib
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager

_NAMES = [
    ("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
    ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
    ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
    ("openblas_set_num_threads", "openblas_get_num_threads"),
]
Setter = Callable[[int], object]
Getter = Callable[[], int]
Limits = Callable[..., AbstractContextManager[object]]
_lock = threading.Lock()
_pools: dict[str, tuple[Setter, Getter] | None] = {}   # by library path (None: no thread setter in it)
_modules_seen = -1            # len(sys.modules) when the libraries were last looked for
_limited: set[int] = set()     # the pools a block now holds at one thread (ids of their setters)
_limits: Limits | None = None
_limits_looked_up = False


def _threadpool_limits() -> Limits | None:
    """threadpoolctl's `threadpool_limits`, or None when it is not installed (it is not a
    dependency); looked up once."""
    global _limits, _limits_looked_up
    if not _limits_looked_up:
        try:
            _limits = importlib.import_module("threadpoolctl").threadpool_limits
        except ImportError:
            _limits = None
        _limits_looked_up = True
    return _limits


def _openblas_pools() -> list[tuple[Setter, Getter]]:
    """The set/get functions of every OpenBLAS loaded now (each library opened once). The
    process's map of libraries is read again only when modules were imported since the
    last reading (a library comes with an import; the reading costs about 1.5 ms)."""
    global _modules_seen
    if len(sys.modules) == _modules_seen:
        return [pool for pool in _pools.values() if pool is not None]
    _modules_seen = len(sys.modules)
    try:
        import numpy  # noqa: F401  (its library first; scipy's is added once something loads it)

        with open("/proc/self/maps") as fh:
            paths = sorted({line.split()[-1] for line in fh
                            if "openblas" in line.lower() and line.split()[-1].startswith("/")})
        for p in paths:
            if p in _pools:
                continue
            _pools[p] = None
            lib = ctypes.CDLL(p)
            for set_name, get_name in _NAMES:
                if hasattr(lib, set_name) and hasattr(lib, get_name):
                    setter, getter = getattr(lib, set_name), getattr(lib, get_name)
                    getter.restype = ctypes.c_int
                    _pools[p] = (setter, getter)
                    break
    except (OSError, AttributeError, IndexError):
        pass
    return [pool for pool in _pools.values() if pool is not None]


@contextmanager
def single_threaded() -> Iterator[None]:
    """Limit the BLAS thread pools to one thread for the block. Nested, an inner block
    limits only the pools loaded since the outer one began (scipy's, say) and gives them
    back at its end; the outer block restores the rest."""
    threadpool_limits = _threadpool_limits()
    if threadpool_limits is not None:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
        return
    saved: list[tuple[Setter, int]] = []
    with _lock:
        for setter, getter in _openblas_pools():
            if id(setter) in _limited:
                continue
            try:
                saved.append((setter, int(getter())))
                setter(1)
                _limited.add(id(setter))
            except (OSError, ValueError):
                pass
    try:
        yield
    finally:
        with _lock:
            for setter, n in saved:
                setter(n)
                _limited.discard(id(setter))

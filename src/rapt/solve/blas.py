"""Run the numeric back end with single-threaded BLAS.

Its dense matrices are small to medium (up to about a thousand columns); OpenBLAS's
threads buy nothing there and, on a loaded machine, cost a factor of 30 or more (a
912 x 912 SVD: 0.26 s single-threaded, 8 s with threads competing for two busy cores).
`single_threaded()` limits the BLAS thread pools of the process for the duration of a
block and restores them afterwards: through threadpoolctl when it is installed,
otherwise through OpenBLAS's own set/get functions found among the loaded libraries
(Linux), otherwise it does nothing.
"""
from __future__ import annotations

import ctypes
import threading
from contextlib import contextmanager
from typing import Iterator

_NAMES = [
    ("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
    ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
    ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
    ("openblas_set_num_threads", "openblas_get_num_threads"),
]
_lock = threading.Lock()
_pools: list[tuple[object, object]] | None = None
_depth = 0


def _openblas_pools() -> list[tuple[object, object]]:
    global _pools
    if _pools is not None:
        return _pools
    found: list[tuple[object, object]] = []
    try:
        import numpy  # noqa: F401  (load the libraries first)
        import scipy.linalg  # noqa: F401

        with open("/proc/self/maps") as fh:
            paths = sorted({line.split()[-1] for line in fh
                            if "openblas" in line.lower() and line.split()[-1].startswith("/")})
        for p in paths:
            lib = ctypes.CDLL(p)
            for set_name, get_name in _NAMES:
                if hasattr(lib, set_name) and hasattr(lib, get_name):
                    setter, getter = getattr(lib, set_name), getattr(lib, get_name)
                    getter.restype = ctypes.c_int
                    found.append((setter, getter))
                    break
    except (OSError, AttributeError, IndexError):
        found = []
    _pools = found
    return found


@contextmanager
def single_threaded() -> Iterator[None]:
    global _depth
    try:
        from threadpoolctl import threadpool_limits  # type: ignore[import-not-found]
    except ImportError:
        threadpool_limits = None
    if threadpool_limits is not None:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
        return
    with _lock:
        _depth += 1
        saved = []
        if _depth == 1:
            for setter, getter in _openblas_pools():
                try:
                    saved.append((setter, int(getter())))  # type: ignore[operator]
                    setter(1)  # type: ignore[operator]
                except (OSError, ValueError):
                    pass
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            for setter, n in saved:
                setter(n)  # type: ignore[operator]

"""numpy's BLAS on one thread while a chunk is traced (worker.trace_chunk).

The wavefront's matrix products are small and wide: the camera's axes and the sky's frame
times (3, N) directions. OpenBLAS splits such a product over all its threads, each waking to
multiply a slice of the columns; on a machine whose cores are busy that costs far more CPU
than one thread would (a (3, 3) @ (3, 65536) float64 product on two cores at load average 24:
2.7-6.3 ms of CPU against 0.25 ms on one thread). One thread computes every column of the
product with the same sum as any slice of a thread's, so images do not change.

The traces of a render run one per core already (worker processes, or threads of one); this
sets OpenBLAS's own thread count to 1 while any of them traces, and gives the previous count
back when the last has finished. Without numpy's OpenBLAS (another BLAS, another platform),
nothing happens.
"""
from __future__ import annotations

import contextlib
import ctypes
import threading

_LOCK = threading.Lock()
_STATE = {"depth": 0, "saved": None}
_UNSET = object()
_LIB = _UNSET


def _openblas():
    """(get, set) of the OpenBLAS that numpy loaded in this process, or None."""
    global _LIB
    if _LIB is not _UNSET:
        return _LIB
    _LIB = None
    try:
        import numpy  # noqa: F401  (its BLAS is mapped once numpy is imported)
        with open("/proc/self/maps") as f:
            paths = {line.split()[-1] for line in f if "openblas" in line.lower() and "/" in line}
    except OSError:
        return None
    for path in sorted(paths):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for get, set_ in (("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
                          ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
                          ("openblas_get_num_threads", "openblas_set_num_threads")):
            if hasattr(lib, get) and hasattr(lib, set_):
                g, s = getattr(lib, get), getattr(lib, set_)
                g.restype, s.argtypes = ctypes.c_int, [ctypes.c_int]
                _LIB = (g, s)
                return _LIB
    return None


@contextlib.contextmanager
def one_thread():
    """OpenBLAS on one thread inside the block (nested and concurrent blocks: the count
    is restored when the last one leaves)."""
    lib = _openblas()
    if lib is None:
        yield
        return
    get, set_ = lib
    with _LOCK:
        if _STATE["depth"] == 0:
            _STATE["saved"] = get()
            set_(1)
        _STATE["depth"] += 1
    try:
        yield
    finally:
        with _LOCK:
            _STATE["depth"] -= 1
            if _STATE["depth"] == 0:
                set_(_STATE["saved"])

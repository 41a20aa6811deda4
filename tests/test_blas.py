"""renderer.blas: numpy's OpenBLAS on one thread while chunks are traced, the same products."""
import threading

import numpy as np

from renderer import blas


def _numpy_blas() -> str:
    deps = np.show_config(mode="dicts").get("Build Dependencies", {})
    return str(deps.get("blas", {}).get("name", "")).lower()


def test_one_thread_sets_and_restores_the_count():
    lib = blas._openblas()
    if "openblas" not in _numpy_blas():
        assert lib is None or lib[0]() >= 1        # another BLAS: found or not, nothing breaks
        with blas.one_thread():
            pass
        return
    assert lib is not None, "numpy's OpenBLAS was not found in /proc/self/maps"
    get, set_ = lib
    before = get()
    set_(2)
    try:
        with blas.one_thread():
            assert get() == 1
            with blas.one_thread():                # nested: still one, and kept after it
                assert get() == 1
            assert get() == 1
        assert get() == 2
    finally:
        set_(before)


def test_concurrent_blocks_restore_once_the_last_leaves():
    lib = blas._openblas()
    if lib is None:
        return
    get, set_ = lib
    before = get()
    set_(2)
    inside, leave = threading.Barrier(3), threading.Event()
    seen = []

    def trace():
        with blas.one_thread():
            inside.wait()
            leave.wait()
            seen.append(get())

    try:
        threads = [threading.Thread(target=trace) for _ in range(2)]
        for t in threads:
            t.start()
        inside.wait()
        assert get() == 1
        leave.set()
        for t in threads:
            t.join()
        assert seen == [1, 1] and get() == 2
    finally:
        set_(before)


def test_the_products_are_the_same_on_one_thread():
    """What the tracer multiplies ((3, 3) frames times (3, N) directions, (N, 3) points times
    a transform), bit for bit on one BLAS thread and on the default count."""
    rng = np.random.default_rng(7)
    a, b = rng.normal(size=(3, 3)), rng.normal(size=(3, 200_003))
    p, m = rng.normal(size=(150_001, 3)), rng.normal(size=(3, 3))
    free = (a @ b, a.T @ b, p @ m.T)
    with blas.one_thread():
        one = (a @ b, a.T @ b, p @ m.T)
    for x, y in zip(free, one):
        assert x.tobytes() == y.tobytes()

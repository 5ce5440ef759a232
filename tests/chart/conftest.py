"""Chart-layer tests: single-threaded BLAS and a non-interactive matplotlib backend.

Small batched matrix products are many times slower with competing BLAS threads on a shared
machine. The environment variables below work when numpy is not loaded yet (``pytest tests/chart``);
when another folder's tests loaded it first, the fixture sets the thread count of the OpenBLAS
libraries bundled with the numpy and scipy wheels directly (best effort, restored afterwards).
"""

import ctypes
import glob
import os

import pytest

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")


def _openblas_controls():
    """(get, set) function pairs of the OpenBLAS copies inside the numpy and scipy wheels."""
    import numpy
    import scipy

    out = []
    for mod in (numpy, scipy):
        libdir = os.path.join(os.path.dirname(os.path.dirname(mod.__file__)), f"{mod.__name__}.libs")
        for path in glob.glob(os.path.join(libdir, "*openblas*.so*")):
            lib = ctypes.CDLL(path)
            for suffix in ("64_", ""):
                get = getattr(lib, f"scipy_openblas_get_num_threads{suffix}", None)
                put = getattr(lib, f"scipy_openblas_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    out.append((get, put))
                    break
    return out


@pytest.fixture(autouse=True, scope="module")
def _single_blas_thread():
    controls = _openblas_controls()
    before = [get() for get, _ in controls]
    for _, put in controls:
        put(1)
    yield
    for (_, put), n in zip(controls, before):
        put(n)

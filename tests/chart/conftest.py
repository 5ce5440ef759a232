"""Chart-layer tests: single-threaded BLAS and a non-interactive matplotlib backend.

Small batched matrix products are many times slower with competing BLAS threads on a shared
machine. The environment variables below work when numpy is not loaded yet (``pytest tests/chart``);
when another folder's tests loaded it first, the fixture limits the OpenBLAS bundled with the numpy
and scipy wheels directly (:func:`instab.sweep.blas_threads`, restored afterwards).
"""

import os

import pytest

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(autouse=True, scope="module")
def _single_blas_thread():
    from instab.sweep import blas_threads

    with blas_threads(1):
        yield

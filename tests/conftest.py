"""Settings for the whole test run: single-threaded BLAS and a non-interactive matplotlib backend.

The engine works on many small matrices (batched 6x6..100x100 ``expm``, small ``eigh``); on a shared 2-core
machine multi-threaded OpenBLAS made a batch of 256 6x6 ``expm`` about 200x slower (0.8 s vs 0.0034 s under
load). This root conftest is imported before any test module, so numpy has not loaded its BLAS yet;
values the user set are kept.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")

"""Chart-layer tests: single-threaded BLAS and a non-interactive matplotlib backend.

The BLAS variables only take effect if numpy has not been loaded yet (``pytest tests/chart``); small
batched matrix products are many times slower with competing BLAS threads on a shared machine.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")

"""Test settings for this tier: single-threaded BLAS and a non-interactive matplotlib backend.

The engine works on many small matrices; on a shared 2-core machine multi-threaded OpenBLAS makes a
batch of 6x6 ``expm`` about 200x slower (measured 0.8 s vs 0.0034 s for 256 matrices under load). The
variables only take effect if numpy is not imported yet; a value set by the user is kept.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")

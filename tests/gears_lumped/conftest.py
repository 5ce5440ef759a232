import os

# Small dense eigenproblems (<100 DOF) run ~50x slower with 2 BLAS threads on this shared 2-core machine than
# with one; pin before numpy is first imported (no effect if another conftest imported it already).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib

matplotlib.use("Agg")

"""Export a model's matrices (M, G, K0, K_L, DOF labels) to NumPy ``.npz`` or MATLAB ``.mat``.

Keys: ``M``, ``G``, ``K0`` (real n x n), ``K_L`` (complex H x n x n, per unit eps: the physical stiffness is
``K0 + eps * sum_L 2 Re(K_L e^{j L w_m t})``), ``labels`` (n strings), ``name``. With a LumpedModel also
``carrier_speed_rad_s`` and, for a single stage, ``R`` (cyclic symmetry operator).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.io import savemat

from .lumped.assembly import LumpedModel

__all__ = ["export_matrices", "matrices_dict", "write_matrices"]


def matrices_dict(model_or_system) -> dict:
    """The arrays written by :func:`export_matrices` (a LumpedModel or any PeriodicSystem)."""
    system = model_or_system.system() if isinstance(model_or_system, LumpedModel) else model_or_system
    n = system.n_dof
    KL = np.array(system.harmonics, dtype=complex).reshape(len(system.harmonics), n, n)
    out = {"M": system.M, "G": system.G, "K0": system.K0, "K_L": KL,
           "labels": np.array(system.labels, dtype=str), "name": np.array(system.name)}
    if isinstance(model_or_system, LumpedModel):
        out["carrier_speed_rad_s"] = np.array(model_or_system.carrier_speed)
        if model_or_system.symmetry is not None:
            out["R"] = model_or_system.symmetry_operator()
    return out


def export_matrices(model_or_system, path) -> Path:
    """Write the matrices to ``path`` (``.npz`` or ``.mat``, chosen by the suffix); returns the path."""
    return write_matrices(matrices_dict(model_or_system), path)


def write_matrices(data: dict, path) -> Path:
    """Write a dict of arrays (the keys above, plus any model-specific ones) to ``.npz`` or MATLAB ``.mat``."""
    path = Path(path)
    data = dict(data)
    if path.suffix == ".npz":
        np.savez(path, **data)
    elif path.suffix == ".mat":
        data["labels"] = np.array(list(data["labels"]), dtype=object)
        savemat(path, data, do_compression=True)
    else:
        raise ValueError(f"output file {str(path)!r}: suffix must be .npz or .mat")
    return path

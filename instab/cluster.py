"""Chunk sizes for sweeps on a cluster: enough work per task that scheduling and transfer do not dominate.

A dask.distributed task costs milliseconds of scheduling and the pickled system and method travel with it, so a
task should hold about a second of monodromies or more. :func:`cluster_chunk_size` times a few points of the
sweep with the method it will run and returns the points per chunk for ``task_seconds`` of work; pass it as
``chunk_size`` to :func:`instab.stability_chart` (or :func:`instab.sweep.run_points`) together with
``executor=client.get_executor()``. The chunk size does not change the results (see :mod:`instab.sweep`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .floquet import monodromy

__all__ = ["cluster_chunk_size"]


def cluster_chunk_size(system, omega_m, eps, method=None, task_seconds: float = 1.0, pilot_points: int = 4,
                       max_chunk: int = 100_000) -> int:
    """Points per chunk so that one task holds about ``task_seconds`` of monodromies.

    Parameters
    ----------
    system : PeriodicSystem or PiecewiseSystem
    omega_m, eps : array_like
        The sweep's points (broadcast together); the pilot uses ``pilot_points`` of them, spread over the sweep
        (the step count of a Magnus method grows with ``rho T``, so the slowest points are included).
    method : monodromy method, optional
        The method the sweep will run (default: the core's fast one).
    task_seconds : float
        Target work per task, seconds (> 0).
    pilot_points : int
        Points timed (>= 1), after one warm-up point (a method may build and cache an engine on first use).
    max_chunk : int
        Upper bound on the result.

    Returns
    -------
    int
        ``ceil(task_seconds / seconds per point)``, at least 1 and at most ``max_chunk``.
    """
    if not task_seconds > 0:
        raise ValueError(f"task_seconds must be positive; got {task_seconds!r}")
    if int(pilot_points) != pilot_points or pilot_points < 1:
        raise ValueError(f"pilot_points must be a positive integer; got {pilot_points!r}")
    w, e = (np.ravel(a) for a in np.broadcast_arrays(np.asarray(omega_m, float), np.asarray(eps, float)))
    if w.size == 0:
        raise ValueError("the sweep has no points (omega_m and eps broadcast to an empty shape)")
    pick = np.unique(np.linspace(0, w.size - 1, int(pilot_points)).round().astype(int))
    monodromy(system, w[pick[:1]], e[pick[:1]], method=method)
    t0 = time.perf_counter()
    monodromy(system, w[pick], e[pick], method=method)
    per_point = max((time.perf_counter() - t0) / pick.size, 1e-9)
    return int(min(max(math.ceil(task_seconds / per_point), 1), max_chunk))

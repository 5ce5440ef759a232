"""A chart through a dask.distributed LocalCluster (2 worker processes) equals the serial chart bit for bit."""

import numpy as np
import pytest

from instab import random_gyroscopic_system, stability_chart

SYSTEM = random_gyroscopic_system(3, n_harmonics=2, seed=5)
OMEGA = np.linspace(2.0, 12.0, 40)
EPS = np.linspace(0.0, 0.3, 5)


def test_local_cluster_two_workers_bit_identical():
    distributed = pytest.importorskip("distributed")
    serial = stability_chart(SYSTEM, OMEGA, EPS, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        other = stability_chart(SYSTEM, OMEGA, EPS, executor=client.get_executor(), chunk_size=16, progress=False)
    for name in ("growth_rate", "spectral_radius", "unstable", "tongue_index", "label", "dominant_modes",
                 "participation", "liouville_defect", "symplectic_defect"):
        np.testing.assert_array_equal(getattr(serial, name), getattr(other, name), err_msg=name)
    assert other.cost["chunks"] > 2  # the work was split over the workers

"""The built-in elastic-ring charts (Wang & Parker 2021 Cases I, II) have no unstable point at eps = 0."""

import numpy as np
import pytest

from instab.chart import stability_chart


@pytest.mark.parametrize("case", ["I", "II"])
def test_catalog_case_stable_at_eps0(wp_spec, case):
    spec = wp_spec(case)
    chart = stability_chart(spec.system, np.linspace(*spec.omega_window, 24), [0.0], method=spec.method,
                            progress=False)
    assert not chart.unstable.any(), chart.spectral_radius.max() - 1

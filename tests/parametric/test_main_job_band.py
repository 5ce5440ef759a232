"""The main job's retained band on its default grid, as the README states it (issue 9 item 5)."""

import numpy as np

from instab.catalog.elastic import band_method, window_band


def test_main_job_band_is_the_one_the_readme_states(wp_case, wp_spec):
    """README: on the default grid the widening test accepts band 16 (94 modes + 5 Ritz vectors), confirmed by
    24 and 32 (instab.catalog.elastic.window_band, the call the main job makes)."""
    c, spec = wp_case("I"), wp_spec("I")
    u = c.model.omega_scale
    w = np.linspace(*spec.omega_window, spec.grid[0])
    methods = {}
    check = window_band(c, c.system, w, [spec.eps_max], 0.0, 3.0, methods=methods)
    assert check.converged and check.band == 16 * u and check.confirmed_by == (24 * u, 32 * u)
    assert c.band(check.band).size == 94
    # the chart that follows takes the widening test's method for the band (static correction built once)
    assert {key[0] for key in methods} == {b * u for b in (3, 4, 6, 8, 12, 16, 24, 32)}
    assert band_method(c, check.band, 0.0, None, methods) is methods[(check.band, (0.0,), None)]

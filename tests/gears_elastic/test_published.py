"""Published tier: Wang & Parker (2021) Table 2 and the Fig. 3/4 values and statements."""

import numpy as np
import pytest

from instab.gears.elastic.compare import fig3_statements, table2_comparison
from instab.gears.elastic.loci import speed_loci
from instab.gears.elastic.modelfile import load_builtin
from instab.gears.elastic.paper import FIG4


@pytest.fixture(scope="module")
def table2():
    # the model file's truncation (60): mode 18 converges from above (+2.50 % at 30, +2.29 % at 60)
    return table2_comparison(load_builtin("wang_parker_2021_table1"))


def test_table2_categories_and_multiplicities(table2):
    assert (table2.multiplicity == table2.paper_multiplicity).all()


def test_table2_deviation(table2):
    """Issue 4 acceptance: RMS <= 1 %, every mode within 2.5 %.

    Known misses over 1 % (docs/theory/elastic_ring.md, "Table 2"): translational modes 14 and 18 (+2.1 %,
    +2.3 %), ring-dominated (nodal diameters 4 and 5); no modelling choice justified by the paper's text closes them.
    """
    dev = table2.deviation_pct
    assert table2.rms_pct <= 1.0
    assert np.max(np.abs(dev)) <= 2.5
    within_half = np.flatnonzero(np.abs(dev) <= 0.5) + 1
    assert set(range(1, 20)) - set(within_half.tolist()) == {12, 14, 16, 18}


def test_table2_misses_are_the_m1_extension_modes(table2):
    """Where the misses live (docs/theory/elastic_ring.md, "Table 2"): the four translational modes over 0.5 % are
    exactly those storing the most potential energy in the ring's harmonic-1 extension (8-57 %); every mode below
    5 % matches within 0.5 %."""
    share = table2.m1_extension_fraction
    trans = table2.category == "T"
    top4 = table2.index[trans][np.argsort(share[trans])[-4:]]
    assert set(top4.tolist()) == {12, 14, 16, 18}
    assert np.all(share[[11, 13, 15, 17]] > 0.05)
    assert np.all(np.abs(table2.deviation_pct[share < 0.05]) <= 0.5)


@pytest.fixture(scope="module")
def fig3():
    model = load_builtin("wang_parker_2021_table3").with_(truncation=30)
    return speed_loci(model, [-0.05, -0.02, 0.0, 0.02, 0.05], n_curves=30)


def test_fig4_values(fig3):
    """omega18 = 0.990 (R), omega9 = 0.738 (T, d = 5), omega10 = 0.633 (P, d = 2) at speed -0.05, each within 1 %."""
    row = fig3.at(FIG4["speed_dimless"])
    for cat, idx, d, ref in FIG4["modes"]:
        assert fig3.category[row, idx - 1] == cat
        assert fig3.phase_index[idx - 1] == d
        assert abs(fig3.omega[row, idx - 1] / ref - 1) < 0.01


def test_fig3_statements(fig3):
    failed = [text for text, ok in fig3_statements(fig3) if not ok]
    assert not failed


def test_fig7_mode_types_five_planets():
    """Fig. 7 caption and Sec. 3.2 text (Cases I/II, five planets, speed -0.05): omega29, omega30 translational,
    omega31, omega32 planet, omega33 rotational; the Case II single-mode tongues name omega32 type 3 (L = 1) and
    omega29 type 1 (L = 2)."""
    model = load_builtin("wang_parker_2021_case_II").with_(truncation=30)
    loci = speed_loci(model, [-0.05, 0.0], n_curves=33)
    cats = loci.category[0, 28:33].tolist()
    assert cats == ["translational", "translational", "planet", "planet", "rotational"]
    assert loci.phase_index[31] == 3 and loci.phase_index[28] == 1
    w0 = loci.omega[1]
    assert abs(w0[29] - w0[28]) < 1e-6 * w0[28] and abs(w0[31] - w0[30]) < 1e-6 * w0[30]  # degenerate at rest

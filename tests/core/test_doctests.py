"""The ``Examples`` sections of the generic entry points run and print what they say (doctest)."""

import doctest
import importlib

import pytest

MODULES = ["instab.perturbation", "instab.floquet.monodromy", "instab.floquet.cyclic", "instab.chart",
           "instab.refine"]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no doctested Examples"
    assert result.failed == 0

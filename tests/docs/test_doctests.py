"""The ``Examples`` sections of every public module run and print what they show (doctest)."""

import doctest
import importlib
import importlib.util
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _public_modules():
    spec = importlib.util.spec_from_file_location("instab_docs_conf_doctest", DOCS / "conf.py")
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    return conf.public_modules()


#: The entry points whose docstrings must carry an example (issue 8 item 7; the other entry points are tested
#: the same way once their examples exist).
REQUIRED = ("instab.modal.modes", "instab.perturbation.tongues", "instab.floquet.monodromy.monodromy",
            "instab.floquet.cyclic.cyclic_modal_floquet", "instab.chart.stability_chart",
            "instab.refine.refine_boundaries", "instab.gears.lumped.stage.stage_model",
            "instab.gears.lumped.multistage.train_model", "instab.gears.elastic.model.ElasticPlanetary",
            "instab.gears.contract.GearModel")


@pytest.mark.parametrize("name", _public_modules())
def test_module_examples(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name, module=module):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} doctest examples of {name} failed"


@pytest.mark.parametrize("qualname", REQUIRED)
def test_entry_points_have_examples(qualname):
    module, _, attr = qualname.rpartition(".")
    doc = getattr(importlib.import_module(module), attr).__doc__
    assert "Examples\n" in doc and ">>> " in doc, f"{qualname} has no doctested Examples section"

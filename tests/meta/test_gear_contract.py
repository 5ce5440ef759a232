"""Every shipped gear model satisfies the gear-model contract of :mod:`instab.gears.contract`."""

import inspect

import numpy as np
import pytest

from instab.errors import ModelError
from instab.gears.contract import GearModel
from instab.gears.cyclic import symmetry_defect
from instab.gears.elastic.modelfile import load_builtin
from instab.gears.helical import eritenel_parker_2009, helical_model
from instab.gears.lumped.components import Teeth
from instab.gears.lumped.examples import lin_parker_stage, zhang_2016_train
from instab.gears.lumped.multistage import train_model
from instab.gears.lumped.stage import stage_model

SYMMETRIC = {
    "lumped stage": lambda: stage_model(lin_parker_stage(n_planets=4)),
    "lumped stage, spinning carrier": lambda: stage_model(lin_parker_stage(n_planets=5), carrier_speed=50.0),
    "elastic ring (Table 3)": lambda: load_builtin("wang_parker_2021_table3"),
    "helical 3-D stage": lambda: helical_model(eritenel_parker_2009(n_planets=4)),
    "helical 3-D, spinning carrier": lambda: helical_model(eritenel_parker_2009(5), carrier_speed=50.0),
}
TRAIN = {"lumped two-stage train": lambda: train_model(zhang_2016_train())}
MODELS = {**SYMMETRIC, **TRAIN}


@pytest.fixture(scope="module", params=sorted(MODELS))
def named_model(request):
    return request.param, MODELS[request.param]()


def test_structural_type(named_model):
    _, model = named_model
    assert isinstance(model, GearModel)


def test_system_signature_and_labels(named_model):
    _, model = named_model
    params = list(inspect.signature(model.system).parameters.values())
    assert [p.name for p in params[:2]] == ["carrier_speed", "ring_speed"]
    assert all(p.default is not inspect.Parameter.empty for p in params)
    s = model.system(carrier_speed=0.0, ring_speed=0.0)
    assert tuple(s.labels) == tuple(model.labels) and s.n_dof == len(model.labels)
    assert model.system(0.0, 0.0).n_dof == s.n_dof  # by position too


def test_mesh_rows(named_model):
    name, model = named_model
    Bs, Br = model.mesh_rows()
    n_meshes = 3 + 4 if name in TRAIN else model.n_planets
    assert Bs.shape == Br.shape == (n_meshes, len(model.labels))
    assert np.all(np.linalg.norm(Bs, axis=1) > 0) and np.all(np.linalg.norm(Br, axis=1) > 0)


@pytest.mark.parametrize("name", sorted(SYMMETRIC))
def test_symmetry_operator(name):
    model = SYMMETRIC[name]()
    R, N = model.symmetry_operator(), model.n_planets
    s = model.system(model.carrier_speed if hasattr(model, "carrier_speed") else 0.0)
    assert symmetry_defect(s, R) < 1e-10
    np.testing.assert_allclose(np.linalg.matrix_power(R, N), np.eye(R.shape[0]), atol=1e-10)
    for B in model.mesh_rows():  # the rotated system's mesh n is mesh n + 1
        np.testing.assert_allclose(B @ R, np.roll(B, -1, axis=0), atol=1e-12 * np.abs(B).max())


def test_train_has_no_symmetry_and_no_speed():
    model = TRAIN["lumped two-stage train"]()
    assert model.n_planets is None
    with pytest.raises(ModelError, match="symmetry"):
        model.symmetry_operator()
    with pytest.raises(ModelError, match="carrier_speed=1.0"):
        model.system(carrier_speed=1.0)


def test_lumped_ring_speed_that_reverses_the_phasing_is_refused():
    stage = lin_parker_stage(n_planets=5, teeth=Teeth(sun=30, ring=70))
    model = stage_model(stage, carrier_speed=0.0, ring_speed=-10.0, n_harmonics=2)
    assert model.system(ring_speed=-20.0).harmonics  # same direction: fine
    with pytest.raises(ModelError, match="ring_speed=10.0"):
        model.system(ring_speed=10.0)

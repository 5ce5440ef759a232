"""Model catalog: built-ins, and .toml model files dispatched through LOADERS."""

import pytest

from instab import ModelError, catalog


def _toy_loader(data, path):  # referenced as "test_catalog:_toy_loader"
    spec = catalog.get("mathieu")
    return catalog.ChartSpec(name=data["model"]["name"], system=spec.system, omega_window=(1.0, 3.0), eps_max=0.2)


def test_builtins():
    assert catalog.DEFAULT in catalog.names()
    for name in catalog.names():
        spec = catalog.get(name)
        lo, hi = spec.omega_window
        assert 0 < lo < hi and spec.eps_max > 0 and spec.description
    with pytest.raises(ValueError, match="gyro3"):
        catalog.get("nope")


def test_toml_dispatch(tmp_path, monkeypatch):
    f = tmp_path / "m.toml"
    f.write_text('[model]\ntype = "toy"\nname = "my toy"\n')
    with pytest.raises(ModelError, match="none registered yet|known types"):
        catalog.load(f)
    monkeypatch.setitem(catalog.LOADERS, "toy", "test_catalog:_toy_loader")
    assert catalog.load(f).name == "my toy"
    g = tmp_path / "bad.toml"
    g.write_text('[model]\nname = "x"\n')
    with pytest.raises(ModelError, match="no \\[model\\] type"):
        catalog.load(g)
    with pytest.raises(FileNotFoundError):
        catalog.load(tmp_path / "absent.toml")

"""Multi-stage trains: stages composed with inter-stage springs and rigid connections.

* Coupling springs (Zhang et al. 2016 Eqs. 10-11): between central members ``a`` and ``b`` of (possibly
  different) stages, ``delta_x = x_a - x_b``, ``delta_y = y_a - y_b`` and the twist
  ``delta_u = u_a - (r_a / r_b) u_b = r_a (theta_a - theta_b)``. Zhang et al. write ``u_a - u_b``; the two agree
  for equal radii, and only the angle form lets the connected members turn together as a rigid body.
* Rigid connections (Xiao et al. 2016: ``x_s^II = x_c^I``, ...): ``x_b = x_a``, ``y_b = y_a``,
  ``u_b = (r_b / r_a) u_a`` (equal angles), eliminating b's coordinates.

Labels are prefixed with the stage name (``stage1.sun.x``, ``stage2.planet3.u``). The translations of different
stages are written in their own carrier frames, so coupling translational springs between stages is exact only
for a stationary train; train models are therefore built without carrier-speed terms. Mesh fluctuations of
one stage (``excited_stage``) can be included: different stages mesh at different frequencies, so a single
periodic system carries one stage's harmonics.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ...errors import ModelError
from .assembly import Builder, LumpedModel
from .components import Stage
from .stage import CENTRAL, add_stage

__all__ = ["Connection", "Coupling", "Train", "train_model"]

_MEMBER = re.compile(r"^(?P<stage>[A-Za-z_][\w-]*)\.(?P<member>sun|carrier|ring)$")


def _parse(ref: str):
    m = _MEMBER.match(str(ref))
    if not m:
        raise ModelError(f"member reference {ref!r} must look like 'stage1.carrier' (stage name . sun|carrier|ring)")
    return m.group("stage"), m.group("member")


@dataclass(frozen=True)
class Coupling:
    """Springs between central members ``a`` and ``b`` (``"stage1.carrier"``), N/m each (twist on ``u_a``)."""

    a: str
    b: str
    kx: float = 0.0
    ky: float = 0.0
    ku: float = 0.0

    def __post_init__(self):
        _parse(self.a)
        _parse(self.b)
        for n in ("kx", "ky", "ku"):
            v = float(getattr(self, n))
            if not v >= 0:
                raise ModelError(f"coupling {self.a}-{self.b}: {n} must be a stiffness >= 0 N/m; got {v!r}")
            object.__setattr__(self, n, v)


@dataclass(frozen=True)
class Connection:
    """Rigid connection: member ``b`` moves with member ``a`` (b's coordinates are eliminated)."""

    a: str
    b: str
    coords: tuple = ("x", "y", "u")

    def __post_init__(self):
        _parse(self.a)
        _parse(self.b)
        bad = [c for c in self.coords if c not in ("x", "y", "u")]
        if bad:
            raise ModelError(f"connection {self.a}-{self.b}: unknown coordinate(s) {bad}")
        object.__setattr__(self, "coords", tuple(self.coords))


@dataclass(frozen=True)
class Train:
    """Stages (named ``stage1``, ``stage2``, ... in order unless ``names`` is given) and their connections."""

    stages: tuple
    couplings: tuple = ()
    connections: tuple = ()
    names: tuple | None = None
    name: str = ""
    _index: dict = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        stages = tuple(self.stages)
        if not stages or not all(isinstance(s, Stage) for s in stages):
            raise ModelError("Train.stages must be a non-empty sequence of Stage objects")
        names = tuple(self.names) if self.names is not None else tuple(f"stage{i + 1}" for i in range(len(stages)))
        if len(names) != len(stages) or len(set(names)) != len(names):
            raise ModelError(f"Train.names must give one unique name per stage; got {names}")
        object.__setattr__(self, "stages", stages)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "couplings", tuple(self.couplings))
        object.__setattr__(self, "connections", tuple(self.connections))
        object.__setattr__(self, "_index", dict(zip(names, stages)))
        for ref in [c.a for c in self.couplings + self.connections] + [c.b for c in self.couplings + self.connections]:
            if _parse(ref)[0] not in self._index:
                raise ModelError(f"member reference {ref!r}: no stage named {_parse(ref)[0]!r} (stages: {names})")

    def member(self, ref: str):
        st, mem = _parse(ref)
        return getattr(self._index[st], mem)


def train_model(train: Train, n_harmonics: int = 0, excited_stage: str | None = None,
                rotation: int = +1) -> LumpedModel:
    """Assemble a train (stationary; see the module docstring).

    Parameters
    ----------
    train : Train
    n_harmonics : int
        Mesh harmonics of ``excited_stage`` to build.
    excited_stage : str, optional
        Stage whose mesh fluctuations enter K_L (required when n_harmonics > 0).
    rotation : {+1, -1}
        Phasing direction of that stage (Wang & Parker 2021 Eqs. 25/26).

    Returns
    -------
    LumpedModel
        Labels prefixed by stage name; no cyclic symmetry (``n_planets`` is None).

    Examples
    --------
    >>> from instab.gears.lumped.examples import zhang_2016_train
    >>> model = train_model(zhang_2016_train())
    >>> model.system().n_dof, model.labels[:2], model.n_planets
    (39, ('stage1.sun.x', 'stage1.sun.y'), None)
    """
    if n_harmonics and excited_stage not in train.names:
        raise ModelError(f"excited_stage must name one of the stages {train.names} when n_harmonics > 0; "
                         f"got {excited_stage!r}")
    b = Builder()
    info = {"stages": {}}
    for name, st in zip(train.names, train.stages):
        info["stages"][name] = add_stage(b, st, f"{name}.", n_harmonics if name == excited_stage else 0, rotation)
    for c in train.couplings:
        ra, rb = train.member(c.a).radius, train.member(c.b).radius
        b.add_spring(c.kx, {f"{c.a}.x": 1.0, f"{c.b}.x": -1.0})
        b.add_spring(c.ky, {f"{c.a}.y": 1.0, f"{c.b}.y": -1.0})
        b.add_spring(c.ku, {f"{c.a}.u": 1.0, f"{c.b}.u": -ra / rb})
    for c in train.connections:
        ra, rb = train.member(c.a).radius, train.member(c.b).radius
        for q in c.coords:
            if f"{c.b}.{q}" in b.constraints and f"{c.a}.{q}" in b.constraints:
                continue  # both already held (e.g. translations of a torsional model): nothing to connect
            b.constrain(f"{c.b}.{q}", {f"{c.a}.{q}": (rb / ra if q == "u" else 1.0)})
    info["central_members"] = CENTRAL
    info["stationary"] = True
    return b.finish(name=train.name or f"{len(train.stages)}-stage train", info=info)

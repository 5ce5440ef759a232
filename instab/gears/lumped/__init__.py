"""Lumped (rigid-ring) planetary gear models.

Rigid-body components as frozen dataclasses (:mod:`~instab.gears.lumped.components`), a labelled assembly of
springs and constraints (:mod:`~instab.gears.lumped.assembly`), the single-stage planetary of Lin & Parker 1999
(:mod:`~instab.gears.lumped.stage`), multi-stage trains (:mod:`~instab.gears.lumped.multistage`), their TOML
model files (:mod:`~instab.gears.lumped.modelfile`), canonical example stages
(:mod:`~instab.gears.lumped.examples`) and the forced time response (:mod:`~instab.gears.lumped.response`).
"""

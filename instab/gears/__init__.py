"""Gear layer: builds :class:`~instab.system.PeriodicSystem` objects for planetary gear models."""

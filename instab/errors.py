"""Exceptions raised by instab. Each message names the parameter, the value and the rule broken."""

__all__ = ["AccuracyWarning", "InstabError", "ModelError", "SystemDefinitionError"]


class InstabError(Exception):
    """Base class of instab's own errors."""


class SystemDefinitionError(InstabError, ValueError):
    """A periodic system's matrices have the wrong shape, symmetry or definiteness."""


class ModelError(InstabError, ValueError):
    """A gear model (dataclasses or model file) is invalid."""


class AccuracyWarning(UserWarning):
    """A computed result failed one of its own accuracy self-checks."""

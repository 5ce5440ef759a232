"""Exceptions raised by instab. Each message names the parameter, the value and the rule broken."""

__all__ = ["AccuracyWarning", "InstabError", "ModelError", "SweepInterrupted", "SystemDefinitionError"]


class InstabError(Exception):
    """Base class of instab's own errors."""


class SystemDefinitionError(InstabError, ValueError):
    """A periodic system's matrices have the wrong shape, symmetry or definiteness."""


class ModelError(InstabError, ValueError):
    """A gear model (dataclasses or model file) is invalid."""


class AccuracyWarning(UserWarning):
    """A computed result failed one of its own accuracy self-checks."""


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by an interrupt (Ctrl-C, or SIGTERM through the CLI) after its pending work was cancelled.

    A ``KeyboardInterrupt``, so code that does not know it still stops. ``done`` of ``total`` points were
    finished; with a store they are kept in ``store`` (a path) for a resumed run.
    """

    def __init__(self, done: int, total: int, store=None):
        self.done, self.total, self.store = int(done), int(total), store
        kept = f"; kept in {store}" if store is not None else ""
        super().__init__(f"{self.done} of {self.total} points done{kept}")

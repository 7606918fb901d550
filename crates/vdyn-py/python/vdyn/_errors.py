"""vdyn's exceptions. Every error vdyn raises is a `VdynError`; errors whose cause is the input
(a bad value, unit, name, shape or file) are also `ValueError`s, so `except ValueError` catches
them as it would for any Python library. The messages are the command-line tool's one-liners."""


class VdynError(Exception):
    """Base class of every vdyn error."""


class InputError(VdynError, ValueError):
    """The input is at fault: a value, unit, name, shape or file."""


class UnitError(InputError):
    """A quantity could not be parsed, or has the wrong dimension (``"60 kg"`` for a speed)."""


class VehicleError(InputError):
    """An unknown preset, an unreadable vehicle file, a missing or impossible parameter."""


class ParameterError(InputError):
    """A CommonRoad parameter object lacks a value the called function reads."""


class ModelError(InputError):
    """An unknown model name, or a state or input vector of the wrong length."""


class ScenarioError(InputError):
    """A scenario or sweep description that cannot be run as written."""


class ColumnError(InputError, KeyError):
    """A run has no column of the name asked for (``run["speeed"]``); the message lists them."""

    def __str__(self):
        # KeyError quotes its message; this one is a sentence.
        return str(self.args[0]) if self.args else ""


class SimulationError(VdynError):
    """A run failed part-way (the state became non-finite, the step size collapsed). The
    message names the time and the state; ``partial`` holds the run up to the fault, if any."""

    partial = None


class SweepWarning(UserWarning):
    """Some runs of a sweep failed; their rows have ``error: ...`` as their status."""

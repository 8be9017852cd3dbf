"""What nefsim.nengo raises: Nengo's own exception types, so that a script's ``except`` and
Nengo's tests see what ``nengo.Simulator`` raises."""

import contextlib

import nefsim

from nengo import exceptions


class Unsupported(exceptions.BuildError):
    """A Nengo object, or a setting of one, that nefsim does not run."""

    def __init__(self, obj, what):
        super().__init__(f"{obj}: {what} is not supported by nefsim")


# nefsim's exception -> Nengo's, in the order tried (a ModelFileError is a ValidationError).
_AS_NENGO = (
    (nefsim.SimulationError, exceptions.SimulationError),
    (nefsim.BuildError, exceptions.BuildError),
    (nefsim.ValidationError, exceptions.BuildError),
)


@contextlib.contextmanager
def as_nengo_errors():
    """Raises nefsim's build and simulation errors as Nengo's types, with nefsim's message
    (which names the nefsim object; the translation names objects after Nengo's)."""
    try:
        yield
    except tuple(n for n, _ in _AS_NENGO) as e:
        for ours, theirs in _AS_NENGO:
            if isinstance(e, ours):
                raise theirs(str(e)) from e

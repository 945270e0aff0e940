"""opapack's error kinds as Python exceptions (docs/python.md, "Errors").

Every error the C++ library reports is one of these. Each is also a standard exception, so
``except ValueError`` catches bad arguments and bad input files alike. ``kind`` is the
library's error kind and ``exit_code`` the code the ``opapack`` command exits with for it
(from the C++ library's table).
"""

from ._opapack import exit_codes as _exit_codes


class Error(Exception):
    """Base of every opapack error. ``str(e)`` is one line naming the file, field and value."""

    kind = "internal"
    exit_code = _exit_codes["internal"]


class UsageError(Error, ValueError):
    """A bad argument: an unknown method or subset, a value out of range."""

    kind = "usage"
    exit_code = _exit_codes["usage"]


class InputError(Error, ValueError):
    """A bad input file or value: a mesh, a CSV, a catalog or rules file, a model file."""

    kind = "input"
    exit_code = _exit_codes["input"]


class OutputError(Error, OSError):
    """An output could not be written."""

    kind = "output"
    exit_code = _exit_codes["output"]


class UnavailableError(Error, ConnectionError):
    """A remote service opapack was told to use did not answer or refused."""

    kind = "unavailable"
    exit_code = _exit_codes["unavailable"]


class InternalError(Error, RuntimeError):
    """A broken invariant inside opapack: please report it."""

    kind = "internal"
    exit_code = _exit_codes["internal"]

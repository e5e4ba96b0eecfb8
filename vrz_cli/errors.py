"""The vrz exception hierarchy and the exit codes of the ``vrz`` command.

Every error a user can cause is a :class:`VrzError`. Each class carries a fixed
exit code. The CLI turns one into a single stderr line
``vrz <cmd>: error: <what> (<where>)`` and exits with its code; a traceback is
shown only with ``--debug``.

==== =====================================================================
code meaning
==== =====================================================================
0    success
1    bad data: an input is malformed, inconsistent or unsupported
     (:class:`BadDataError`, :class:`ParseError`, :class:`ValidationError`);
     an external tool failed (:class:`ExternalToolError`); ``validate``
     found errors; files of a batch failed
2    bad usage (:class:`UsageError`, :class:`LayerPermissionError`, click's
     usage errors): a bad option value, a missing input, an output that
     exists without ``force``, a file or folder the user may not read or
     write (permission denied)
3    internal error: a bug in vrz (any other exception); the message asks
     to rerun with ``--debug``
130  interrupted (Ctrl-C)
==== =====================================================================

Every subcommand uses the same codes: "output exists" is always 2, and so is
a permission error on an input or output path.

``where`` is a location a person can open: ``file:line`` for text formats,
``file#/json/pointer`` for glTF, or a USD prim path.

Messages name library parameters, not command-line flags: a library caller
reads ``use force=True to replace it``. ``parameters`` lists the parameter
names a message mentions, so the CLI can show its own flag for each
(``use --force to replace it``).
"""

from __future__ import annotations

import os

EXIT_OK = 0
EXIT_BAD_DATA = 1
EXIT_USAGE = 2
EXIT_INTERNAL = 3
EXIT_INTERRUPTED = 130


class VrzError(Exception):
    """Base of every error vrz reports to the user.

    ``parameters``: names of library parameters the message mentions (for
    the CLI's parameter → flag wording).
    """

    exit_code = EXIT_BAD_DATA

    def __init__(self, message: str, where: str | os.PathLike | None = None, line: int | None = None,
                 *, parameters: tuple[str, ...] = ()):
        super().__init__(message)
        self.message = message
        self.parameters = tuple(parameters)
        where_text = os.fspath(where) if where is not None else None
        if where_text is not None and line is not None:
            where_text = f"{where_text}:{line}"
        self.where = where_text

    def __str__(self) -> str:
        if self.where:
            return f"{self.message} ({self.where})"
        return self.message


class BadDataError(VrzError):
    """An input file is malformed, inconsistent or unsupported (exit 1)."""

    exit_code = EXIT_BAD_DATA


class ParseError(BadDataError):
    """A text or binary format could not be parsed at a given location."""


class ValidationError(BadDataError):
    """An asset or file failed validation."""


class UsageError(VrzError):
    """The call was wrong: bad option values, missing paths, an existing output, no permission (exit 2)."""

    exit_code = EXIT_USAGE


class LayerPermissionError(VrzError):
    """A step tried to write a layer that belongs to another step (exit 2).

    This is a programming or usage mistake, not bad data: the step asked for
    something the layer model forbids.
    """

    exit_code = EXIT_USAGE


class ExternalToolError(VrzError):
    """An external component (glTF-Validator, a TTS engine, a C++ compiler) is missing or failed (exit 1)."""

    exit_code = EXIT_BAD_DATA


def output_exists_error(where: str | os.PathLike, what: str = "output exists") -> UsageError:
    """The one "output exists" error of every step: exit 2, naming the ``force`` parameter."""
    return UsageError(f"{what} (use force=True to replace it)", where=where, parameters=("force",))

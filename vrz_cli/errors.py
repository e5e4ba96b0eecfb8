"""The vrz exception hierarchy.

Every error a user can cause is a :class:`VrzError`. Each class carries a fixed
exit code: 1 for bad data, 2 for bad usage. The CLI turns one into a single
stderr line ``vrz <cmd>: error: <what> (<where>)`` and exits with its code; a
traceback is shown only with ``--debug``.

``where`` is a location a person can open: ``file:line`` for text formats,
``file#/json/pointer`` for glTF, or a USD prim path.
"""

from __future__ import annotations

import os


class VrzError(Exception):
    """Base of every error vrz reports to the user."""

    exit_code = 1

    def __init__(self, message: str, where: str | os.PathLike | None = None, line: int | None = None):
        super().__init__(message)
        self.message = message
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

    exit_code = 1


class ParseError(BadDataError):
    """A text or binary format could not be parsed at a given location."""


class ValidationError(BadDataError):
    """An asset or file failed validation."""


class UsageError(VrzError):
    """The command was called wrongly: bad option values, missing paths (exit 2)."""

    exit_code = 2


class LayerPermissionError(VrzError):
    """A step tried to write a layer that belongs to another step (exit 2).

    This is a programming or usage mistake, not bad data: the step asked for
    something the layer model forbids.
    """

    exit_code = 2


class ExternalToolError(VrzError):
    """An external component (glTF-Validator, a TTS engine, a C++ compiler) is missing or failed."""

    exit_code = 1

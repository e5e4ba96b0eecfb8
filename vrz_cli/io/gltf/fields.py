"""Checked access to glTF JSON fields for the character reader: every fault names its JSON pointer.

Each helper raises :class:`~vrz_cli.errors.ParseError` (structure) or
:class:`~vrz_cli.errors.BadDataError` (values) whose ``where`` is
``<file>#/json/pointer``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from vrz_cli.errors import BadDataError, ParseError
from vrz_cli.io.gltf.read import GltfDocument, accessor_array, json_pointer
from vrz_cli.core.names import make_identifier, unique_names

__all__ = ["float_accessor", "json_array", "json_index", "json_numbers", "json_object", "unique_identifiers"]


def json_array(document: Mapping[str, Any], name: str, source: str) -> list:
    value = document.get(name, [])
    if not isinstance(value, list):
        raise ParseError(f"{name!r} must be an array, got {type(value).__name__}", where=json_pointer(source, name))
    return value


def json_index(value: Any, length: int, what: str, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < length:
        raise ParseError(f"{what} index {value!r} is out of range ({length} {what}s)", where=where)
    return value


def json_object(value: Any, where: str) -> dict:
    if not isinstance(value, dict):
        raise ParseError(f"expected a JSON object, got {type(value).__name__}", where=where)
    return value


def json_numbers(value: Any, count: int, default: Sequence[float], where: str) -> np.ndarray:
    if value is None:
        return np.array(default, dtype=np.float64)
    if not isinstance(value, list) or len(value) != count or not all(
        isinstance(item, (int, float)) and not isinstance(item, bool) for item in value
    ):
        raise ParseError(f"expected {count} numbers, got {value!r}", where=where)
    result = np.array(value, dtype=np.float64)
    if not np.all(np.isfinite(result)):
        raise ParseError(f"numbers must be finite, got {value!r}", where=where)
    return result


def float_accessor(doc: GltfDocument, index: Any, where: str, components: int | None = None) -> np.ndarray:
    """An accessor as float64, (N,) or (N, components); NaN and infinity are refused."""
    index = json_index(index, len(json_array(doc.json, "accessors", doc.source)), "accessor", where)
    values = np.asarray(accessor_array(doc, index), dtype=np.float64)
    accessor_where = json_pointer(doc.source, "accessors", index)
    if components is not None:
        width = 1 if values.ndim == 1 else int(np.prod(values.shape[1:]))
        if width != components:
            raise ParseError(f"accessor has {width} components per element, expected {components}", where=accessor_where)
        values = values.reshape(len(values), components) if components > 1 else values.reshape(-1)
    if not np.all(np.isfinite(values)):
        bad = int(np.flatnonzero(~np.isfinite(values.reshape(len(values), -1)).all(axis=1))[0])
        raise BadDataError(f"accessor holds NaN or infinite values (element {bad})", where=accessor_where)
    return values


def unique_identifiers(names: Sequence[str], prefix: str, taken: set[str] | None = None) -> list[str]:
    """USD identifiers for ``names`` (see :func:`~vrz_cli.core.names.make_identifier`), made unique with ``_2``, ``_3`` … against ``taken``, which grows."""
    return unique_names((make_identifier(name, prefix) for name in names), taken)

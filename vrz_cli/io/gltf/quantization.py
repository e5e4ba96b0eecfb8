"""``KHR_mesh_quantization``: which component types each attribute may use, and dequantization.

Quantized attributes (``KHR_mesh_quantization``) need no decoding beyond the
normalized-integer rule, see :func:`dequantize`. The dequantization *scale and
offset* are not in the accessor: for a mesh without skin they are the mesh
node's transform, for a skinned mesh they are folded into the skin's
``inverseBindMatrices``. An importer must therefore apply node transforms
(static meshes) and inverse bind matrices (skinned meshes) to quantized
positions; reading the accessor alone gives values in [-1, 1] or integer grid
units, not metres.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from vrz_cli.errors import ParseError
from vrz_cli.io.gltf.read import COMPONENT_DTYPES

__all__ = ["check_quantized_attribute", "dequantize"]


def _fail(message: str, where: str | None) -> ParseError:
    return ParseError(message, where=where)


_FLOAT = 5126
_BYTE, _UNSIGNED_BYTE, _SHORT, _UNSIGNED_SHORT = 5120, 5121, 5122, 5123
_ANY_INTEGER = {(_BYTE, False), (_BYTE, True), (_UNSIGNED_BYTE, False), (_UNSIGNED_BYTE, True),
                (_SHORT, False), (_SHORT, True), (_UNSIGNED_SHORT, False), (_UNSIGNED_SHORT, True)}
_SIGNED_NORMALIZED = {(_BYTE, True), (_SHORT, True)}
_UNSIGNED_NORMALIZED = {(_UNSIGNED_BYTE, True), (_UNSIGNED_SHORT, True)}
# Allowed (componentType, normalized) per attribute with KHR_mesh_quantization, plus the core types.
_MESH_ATTRIBUTES: dict[str, tuple[tuple[str, ...], set[tuple[int, bool]]]] = {
    "POSITION": (("VEC3",), {(_FLOAT, False)} | _ANY_INTEGER),
    "NORMAL": (("VEC3",), {(_FLOAT, False)} | _SIGNED_NORMALIZED),
    "TANGENT": (("VEC4",), {(_FLOAT, False)} | _SIGNED_NORMALIZED),
    "TEXCOORD": (("VEC2",), {(_FLOAT, False)} | _ANY_INTEGER),
    "COLOR": (("VEC3", "VEC4"), {(_FLOAT, False)} | _UNSIGNED_NORMALIZED),
    "JOINTS": (("VEC4",), {(_UNSIGNED_BYTE, False), (_UNSIGNED_SHORT, False)}),
    "WEIGHTS": (("VEC4",), {(_FLOAT, False)} | _UNSIGNED_NORMALIZED),
}
_TARGET_ATTRIBUTES: dict[str, tuple[tuple[str, ...], set[tuple[int, bool]]]] = {
    "POSITION": (("VEC3",), {(_FLOAT, False), (_BYTE, False), (_BYTE, True), (_SHORT, False), (_SHORT, True)}),
    "NORMAL": (("VEC3",), {(_FLOAT, False)} | _SIGNED_NORMALIZED),
    "TANGENT": (("VEC3",), {(_FLOAT, False)} | _SIGNED_NORMALIZED),
    "TEXCOORD": (("VEC2",), {(_FLOAT, False)} | _ANY_INTEGER),
    "COLOR": (("VEC3", "VEC4"), {(_FLOAT, False)} | _UNSIGNED_NORMALIZED),
}


def check_quantized_attribute(semantic: str, accessor: Mapping[str, Any], *, morph_target: bool = False, where: str | None = None) -> None:
    """Raise :class:`ParseError` unless the accessor's type is allowed for ``semantic``.

    The allowed types are core glTF 2.0 plus ``KHR_mesh_quantization`` (for
    mesh attributes and for morph-target attributes, ``morph_target=True``).
    ``TEXCOORD_0``, ``COLOR_1`` … are looked up by their prefix; application
    attributes (``_NAME``) accept anything.
    """
    if semantic.startswith("_"):
        return
    base = semantic.split("_", 1)[0] if semantic.split("_", 1)[0] in ("TEXCOORD", "COLOR", "JOINTS", "WEIGHTS") else semantic
    table = _TARGET_ATTRIBUTES if morph_target else _MESH_ATTRIBUTES
    if base not in table:
        raise _fail(f"attribute {semantic!r} is not allowed{' in a morph target' if morph_target else ''}", where)
    types, components = table[base]
    accessor_type = accessor.get("type")
    if accessor_type not in types:
        raise _fail(f"attribute {semantic!r} must have type {' or '.join(types)}, got {accessor_type!r}", where)
    key = (accessor.get("componentType"), bool(accessor.get("normalized", False)))
    if key not in components:
        raise _fail(
            f"attribute {semantic!r} cannot use componentType {key[0]!r} with normalized={key[1]!r}"
            f"{' in a morph target' if morph_target else ''} (core glTF and KHR_mesh_quantization)",
            where,
        )


def dequantize(values: np.ndarray, accessor: Mapping[str, Any]) -> np.ndarray:
    """float32 values of a (possibly quantized) accessor, by the glTF normalization rule.

    ``values`` are the accessor's stored values, e.g. from
    ``accessor_array(doc, i, raw=True)``. For ``normalized`` integers:
    ``max(c / 127, -1)`` (BYTE), ``c / 255`` (UNSIGNED_BYTE),
    ``max(c / 32767, -1)`` (SHORT), ``c / 65535`` (UNSIGNED_SHORT). Integers
    that are not normalized are converted as they are (grid units). Float
    input is returned as float32 unchanged, so values that were already
    normalized by ``accessor_array`` pass through.

    This is *not* the full dequantization of positions: the scale and offset
    live in the node transform (static meshes) or the inverse bind matrices
    (skinned meshes), which the importer must apply.
    """
    values = np.asarray(values)
    component_type = accessor.get("componentType")
    if component_type not in COMPONENT_DTYPES:
        raise _fail(f"unknown componentType {component_type!r}", None)
    if values.dtype.kind == "f":
        return values.astype(np.float32)
    expected = COMPONENT_DTYPES[component_type].newbyteorder("=")
    if values.dtype.newbyteorder("=") != expected:
        raise _fail(f"values have dtype {values.dtype!r} but the accessor's componentType {component_type!r} stores {expected!r}", None)
    if not accessor.get("normalized", False):
        return values.astype(np.float32)
    scale = np.float32(np.iinfo(values.dtype).max)
    result = values.astype(np.float32) / scale
    if values.dtype.kind == "i":
        result = np.maximum(result, np.float32(-1.0))
    return result.astype(np.float32)

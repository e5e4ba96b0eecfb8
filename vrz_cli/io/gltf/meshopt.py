"""``EXT_meshopt_compression`` / ``KHR_meshopt_compression``: decoding on import, encoding on export.

glTF files written by gltfpack or glTF-Transform often compress their buffer
views with the meshoptimizer codecs; ``export-gltf --compress meshopt`` writes
such files. The codecs themselves are meshoptimizer's own C++ encoder and
decoder through the PyPI package ``meshopt`` (``import meshopt``); this module
adds what glTF needs around them:

* :func:`decode_meshopt_document` returns a copy of a
  :class:`~vrz_cli.io.gltf.read.GltfDocument` in which every compressed buffer
  view has been decoded into one extra in-memory buffer, so that
  :func:`vrz_cli.io.gltf.read.accessor_array` reads it like any other view.
  Every property of the extension is checked first and a malformed stream is
  one :class:`~vrz_cli.errors.ParseError` naming the view.
* :func:`compress_document` rewrites a finished glTF document and its binary
  buffer: vertex attributes, animation keys and inverse bind matrices become
  mode ``ATTRIBUTES``, triangle lists ``TRIANGLES``, other index data
  ``INDICES``, all lossless (no filter), in a fallback buffer that holds no
  data, as the extension allows when it is required.

Modes: ``ATTRIBUTES`` (vertex codec, versions 0 and 1), ``TRIANGLES`` (index
codec ``0xe0``/``0xe1``), ``INDICES`` (index sequence ``0xd0``/``0xd1``).
Filters on decoding: ``NONE``, ``OCTAHEDRAL``, ``QUATERNION``,
``EXPONENTIAL``, and ``COLOR`` (``KHR_meshopt_compression`` only).

Quantized attributes (``KHR_mesh_quantization``) are checked and dequantized
in :mod:`vrz_cli.io.gltf.quantization`.
"""

from __future__ import annotations

import copy
import logging
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from vrz_cli.errors import ParseError
from vrz_cli.io.gltf.read import COMPONENT_DTYPES, TYPE_COMPONENT_COUNTS, GltfDocument, json_pointer

logger = logging.getLogger(__name__)

__all__ = [
    "COMPRESSION_CHOICES",
    "FILTERS",
    "MESHOPT_EXTENSION",
    "MESHOPT_EXTENSIONS",
    "MODES",
    "compress_document",
    "decode_buffer_view",
    "decode_index_buffer",
    "decode_index_sequence",
    "decode_meshopt_document",
    "decode_vertex_buffer",
    "is_compressed",
]

MESHOPT_EXTENSION = "EXT_meshopt_compression"
MESHOPT_EXTENSIONS = (MESHOPT_EXTENSION, "KHR_meshopt_compression")
MODES = ("ATTRIBUTES", "TRIANGLES", "INDICES")
FILTERS = ("NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL", "COLOR")
COMPRESSION_CHOICES = ("none", "meshopt")
"""``export-gltf --compress`` values: plain buffer views, or EXT_meshopt_compression."""

_ARRAY_BUFFER = 34962
_ELEMENT_ARRAY_BUFFER = 34963
_TRIANGLES_MODE = 4
# meshoptimizer's vertex codec effort, 0…3 (version 0 streams come out the same at 2 and 3).
_ENCODE_LEVEL = 2
# What meshoptimizer's decoders return for a stream they refuse.
_DECODER_ERRORS = {
    -1: "its header names a codec version this decoder does not know",
    -2: "it is truncated or malformed",
    -3: "it does not end where its data ends (extra or missing bytes)",
}


def _fail(message: str, where: str | None) -> ParseError:
    return ParseError(message, where=where)


def _codec():
    import meshopt as codec

    return codec


def _decoder_failure(kind: str, error: ValueError, where: str | None) -> ParseError:
    text = str(error)
    code = text.rsplit(":", 1)[-1].strip()
    reason = _DECODER_ERRORS.get(int(code)) if code.lstrip("-").isdigit() else None
    return _fail(f"{kind} cannot be decoded: {reason or text}", where)


# ---------------------------------------------------------------------------
# Streams


def _check_count(count: int, where: str | None) -> None:
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise _fail(f"compressed view needs count >= 1, got {count!r}", where)


def decode_vertex_buffer(stream_bytes: bytes, count: int, byte_stride: int, filter_name: str = "NONE", *,
                         where: str | None = None) -> np.ndarray:
    """Decode a vertex stream (mode ``ATTRIBUTES``) into ``(count, byte_stride)`` uint8 element bytes.

    ``byte_stride`` must be a multiple of 4 up to 256. The bytes are
    little-endian, as glTF stores them, with ``filter_name`` undone
    (``OCTAHEDRAL`` / ``COLOR`` need 4 or 8 bytes, ``QUATERNION`` 8,
    ``EXPONENTIAL`` a multiple of 4). Raises :class:`ParseError` (``where``
    names the view) on a malformed stream.
    """
    _check_count(count, where)
    if isinstance(byte_stride, bool) or not isinstance(byte_stride, int) or not 4 <= byte_stride <= 256 or byte_stride % 4:
        raise _fail(f"ATTRIBUTES byteStride must be a multiple of 4 in [4, 256], got {byte_stride!r}", where)
    if filter_name not in FILTERS:
        raise _fail(f"unknown meshopt filter {filter_name!r}; expected one of {FILTERS!r}", where)
    if filter_name in ("OCTAHEDRAL", "COLOR") and byte_stride not in (4, 8):
        raise _fail(f"{filter_name} filter needs byteStride 4 or 8, got {byte_stride!r}", where)
    if filter_name == "QUATERNION" and byte_stride != 8:
        raise _fail(f"QUATERNION filter needs byteStride 8, got {byte_stride!r}", where)
    try:
        decoded = _codec().decode_vertex_buffer(bytes(stream_bytes), count, byte_stride,
                                                None if filter_name == "NONE" else filter_name)
    except ValueError as error:
        raise _decoder_failure("vertex stream", error, where) from None
    return np.ascontiguousarray(decoded, dtype=np.uint8).reshape(count, byte_stride)


def decode_index_buffer(stream_bytes: bytes, count: int, byte_stride: int, *, where: str | None = None) -> np.ndarray:
    """Decode a triangle index stream (mode ``TRIANGLES``) into ``count`` uint16/uint32 indices."""
    _check_count(count, where)
    if byte_stride not in (2, 4):
        raise _fail(f"TRIANGLES byteStride must be 2 or 4, got {byte_stride!r}", where)
    if count % 3:
        raise _fail(f"TRIANGLES count must be a multiple of 3, got {count!r}", where)
    try:
        indices = _codec().decode_index_buffer(bytes(stream_bytes), count, byte_stride)
    except ValueError as error:
        raise _decoder_failure("triangle index stream", error, where) from None
    return np.array(indices, dtype=np.uint16 if byte_stride == 2 else np.uint32)


def decode_index_sequence(stream_bytes: bytes, count: int, byte_stride: int, *, where: str | None = None) -> np.ndarray:
    """Decode an index sequence (mode ``INDICES``) into ``count`` uint16/uint32 indices."""
    _check_count(count, where)
    if byte_stride not in (2, 4):
        raise _fail(f"INDICES byteStride must be 2 or 4, got {byte_stride!r}", where)
    try:
        indices = _codec().decode_index_sequence(bytes(stream_bytes), count, byte_stride)
    except ValueError as error:
        raise _decoder_failure("index sequence", error, where) from None
    return np.array(indices, dtype=np.uint16 if byte_stride == 2 else np.uint32)


def decode_buffer_view(encoded: bytes, *, count: int, byte_stride: int, mode: str, filter_name: str = "NONE",
                       where: str | None = None) -> bytes:
    """The plain bytes (``count × byte_stride``) of one compressed buffer view."""
    if mode == "ATTRIBUTES":
        return decode_vertex_buffer(encoded, count, byte_stride, filter_name, where=where).tobytes()
    if filter_name != "NONE":
        raise _fail(f"mode {mode!r} takes no filter, got {filter_name!r}", where)
    if mode == "TRIANGLES":
        return decode_index_buffer(encoded, count, byte_stride, where=where).tobytes()
    if mode == "INDICES":
        return decode_index_sequence(encoded, count, byte_stride, where=where).tobytes()
    raise _fail(f"unknown meshopt mode {mode!r}; expected one of {MODES!r}", where)


# ---------------------------------------------------------------------------
# Documents: decoding


def _extension_int(extension: Mapping[str, Any], key: str, *, where: str, default: int | None = None) -> int:
    value = extension.get(key, default)
    if value is None:
        raise _fail(f"required property {key!r} is missing", where)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise _fail(f"property {key!r} must be a non-negative integer, got {value!r}", f"{where}/{key}")
    return value


def is_compressed(document: Mapping[str, Any]) -> bool:
    """Whether any buffer view of a glTF JSON document is meshopt-compressed."""
    views = document.get("bufferViews")
    if not isinstance(views, list):
        return False
    return any(isinstance(view, dict) and isinstance(view.get("extensions"), dict)
               and any(name in view["extensions"] for name in MESHOPT_EXTENSIONS) for view in views)


def decode_meshopt_document(doc: GltfDocument) -> GltfDocument:
    """A copy of ``doc`` in which every meshopt-compressed buffer view is plain.

    The decoded bytes of all compressed views go, in view order and 16-byte
    aligned, into one new buffer appended to ``doc.buffers`` (its JSON entry
    has only a ``byteLength``); each such view then points into it and loses
    its compression extension. Fallback buffers stay as they are (``None``
    data). ``EXT_meshopt_compression`` / ``KHR_meshopt_compression`` are
    removed from ``extensionsRequired`` (the copy no longer needs a decoder)
    but kept in ``extensionsUsed``, since fallback buffers still carry the
    extension tag. A document without compressed views is returned as is.

    The compressed bytes come from the extension's ``buffer``, never from the
    view's own buffer, which may be an empty placeholder.
    """
    views = doc.json.get("bufferViews", [])
    if not isinstance(views, list):
        raise _fail(f"'bufferViews' must be an array, got {type(views).__name__}", json_pointer(doc.source, "bufferViews"))
    compressed: list[tuple[int, str, dict[str, Any]]] = []
    for view_index, view in enumerate(views):
        extensions = view.get("extensions") if isinstance(view, dict) else None
        if not isinstance(extensions, dict):
            continue
        names = [name for name in MESHOPT_EXTENSIONS if name in extensions]
        if len(names) > 1:
            raise _fail("bufferView uses both EXT_ and KHR_meshopt_compression", json_pointer(doc.source, "bufferViews", view_index, "extensions"))
        if names:
            extension = extensions[names[0]]
            if not isinstance(extension, dict):
                raise _fail(f"{names[0]} must be an object, got {extension!r}", json_pointer(doc.source, "bufferViews", view_index, "extensions", names[0]))
            compressed.append((view_index, names[0], extension))
    if not compressed:
        return doc

    started = time.perf_counter()
    document = copy.deepcopy(doc.json)
    decoded_parts: list[bytes] = []
    decoded_length = 0
    new_buffer_index = len(doc.buffers)
    for view_index, name, extension in compressed:
        where = json_pointer(doc.source, "bufferViews", view_index, "extensions", name)
        view = document["bufferViews"][view_index]
        buffer_index = extension.get("buffer")
        if isinstance(buffer_index, bool) or not isinstance(buffer_index, int) or not 0 <= buffer_index < len(doc.buffers):
            raise _fail(f"compressed data refers to buffer {buffer_index!r}, which does not exist", f"{where}/buffer")
        source_buffer = doc.buffers[buffer_index]
        if source_buffer is None:
            raise _fail(f"compressed data refers to buffer {buffer_index!r}, a fallback buffer that holds no data", f"{where}/buffer")
        offset = _extension_int(extension, "byteOffset", where=where, default=0)
        length = _extension_int(extension, "byteLength", where=where)
        byte_stride = _extension_int(extension, "byteStride", where=where)
        count = _extension_int(extension, "count", where=where)
        mode = extension.get("mode")
        filter_name = extension.get("filter", "NONE")
        if mode not in MODES:
            raise _fail(f"unknown meshopt mode {mode!r}; expected one of {MODES!r}", f"{where}/mode")
        allowed_filters = FILTERS if name == "KHR_meshopt_compression" else FILTERS[:4]
        if filter_name not in allowed_filters:
            raise _fail(f"unknown {name} filter {filter_name!r}; expected one of {allowed_filters!r}", f"{where}/filter")
        if offset + length > len(source_buffer):
            raise _fail(
                f"compressed data spans bytes [{offset}, {offset + length}) of buffer {buffer_index}, which has {len(source_buffer)}",
                where,
            )
        view_length = view.get("byteLength")
        if view_length != byte_stride * count:
            raise _fail(f"bufferView byteLength {view_length!r} is not byteStride × count = {byte_stride * count}", where)
        parent_stride = view.get("byteStride")
        if parent_stride is not None and parent_stride != byte_stride:
            raise _fail(f"bufferView byteStride {parent_stride!r} differs from the extension's {byte_stride!r}", where)
        plain = decode_buffer_view(
            source_buffer[offset : offset + length], count=count, byte_stride=byte_stride, mode=mode, filter_name=filter_name, where=where
        )
        padding = (-decoded_length) % 16
        decoded_parts.append(b"\0" * padding)
        decoded_length += padding
        view["buffer"] = new_buffer_index
        view["byteOffset"] = decoded_length
        decoded_parts.append(plain)
        decoded_length += len(plain)
        del view["extensions"][name]
        if not view["extensions"]:
            del view["extensions"]
    document.setdefault("buffers", []).append({"byteLength": decoded_length})
    required = document.get("extensionsRequired")
    if isinstance(required, list):
        remaining = [item for item in required if item not in MESHOPT_EXTENSIONS]
        if remaining:
            document["extensionsRequired"] = remaining
        else:
            del document["extensionsRequired"]
    logger.debug("%s: decoded %d meshopt views, %d bytes, in %.3f s", doc.source, len(compressed), decoded_length, time.perf_counter() - started)
    return GltfDocument(json=document, buffers=[*doc.buffers, b"".join(decoded_parts)], path=doc.path, source=doc.source,
                        base_dir=doc.base_dir, allow_outside=doc.allow_outside)


# ---------------------------------------------------------------------------
# Documents: encoding


def _view_uses(document: Mapping[str, Any]) -> dict[int, list[tuple[str, dict[str, Any]]]]:
    """Per buffer view index, how it is used: ("accessor", accessor), ("sparse-indices", …), ("image", …)."""
    uses: dict[int, list[tuple[str, dict[str, Any]]]] = {}
    for accessor in document.get("accessors", []):
        if "bufferView" in accessor:
            uses.setdefault(int(accessor["bufferView"]), []).append(("accessor", accessor))
        sparse = accessor.get("sparse")
        if sparse:
            uses.setdefault(int(sparse["indices"]["bufferView"]), []).append(("sparse-indices", sparse["indices"]))
            uses.setdefault(int(sparse["values"]["bufferView"]), []).append(("sparse-values", accessor))
    for image in document.get("images", []):
        if "bufferView" in image:
            uses.setdefault(int(image["bufferView"]), []).append(("image", image))
    return uses


def _triangle_index_accessors(document: Mapping[str, Any]) -> set[int]:
    """Accessors used as indices of triangle-list primitives only (TRIANGLES mode needs whole triangles)."""
    triangles: set[int] = set()
    other: set[int] = set()
    for mesh in document.get("meshes", []):
        for primitive in mesh.get("primitives", []):
            if "indices" in primitive:
                (triangles if primitive.get("mode", _TRIANGLES_MODE) == _TRIANGLES_MODE else other).add(int(primitive["indices"]))
    return triangles - other


def _element_size(accessor: Mapping[str, Any]) -> int:
    dtype = COMPONENT_DTYPES[accessor["componentType"]]
    accessor_type = accessor["type"]
    components = TYPE_COMPONENT_COUNTS[accessor_type]
    if accessor_type in ("MAT2", "MAT3") and dtype.itemsize < 4:
        # Matrix columns of 1- and 2-byte components are padded to 4 bytes.
        columns = int(accessor_type[-1])
        return columns * (-(-columns * dtype.itemsize // 4) * 4)
    return components * dtype.itemsize


def _plan(view: Mapping[str, Any], uses: list[tuple[str, dict[str, Any]]],
          triangle_accessors: set[int], accessor_index: dict[int, int]) -> tuple[str, int, int] | None:
    """``(mode, byte_stride, count)`` to compress a view with, or None to leave it plain."""
    if len(uses) != 1:
        return None
    kind, item = uses[0]
    length = int(view["byteLength"])
    if kind == "sparse-indices":
        size = COMPONENT_DTYPES[item["componentType"]].itemsize
        return ("INDICES", size, length // size) if size in (2, 4) and length % size == 0 else None
    if kind not in ("accessor", "sparse-values") or int(item.get("byteOffset", 0)) != 0:
        return None
    if kind == "accessor" and id(item) in accessor_index and accessor_index[id(item)] in triangle_accessors \
            and item["type"] == "SCALAR" and item["componentType"] in (5123, 5125) and int(item["count"]) % 3 == 0:
        size = COMPONENT_DTYPES[item["componentType"]].itemsize
        return ("TRIANGLES", size, int(item["count"])) if length == size * int(item["count"]) else None
    if view.get("target") == _ELEMENT_ARRAY_BUFFER:
        if item["type"] == "SCALAR" and item["componentType"] in (5123, 5125):
            size = COMPONENT_DTYPES[item["componentType"]].itemsize
            return ("INDICES", size, int(item["count"])) if length == size * int(item["count"]) else None
        return None
    stride = int(view.get("byteStride") or _element_size(item))
    count = length // stride if stride else 0
    if stride % 4 or not 4 <= stride <= 256 or count < 1 or count * stride != length:
        return None
    return "ATTRIBUTES", stride, count


def compress_document(document: Mapping[str, Any], binary: bytes) -> tuple[dict[str, Any], bytes]:
    """``document`` and its one binary buffer with every compressible buffer view meshopt-compressed.

    ``document`` must use one buffer (index 0, the GLB BIN chunk ``binary``),
    as :class:`~vrz_cli.io.gltf.write.GltfBuilder` writes it. The result has
    buffer 0 with the compressed streams and whatever stayed plain (images,
    views of elements that are not a multiple of 4 bytes), 4-byte aligned,
    and buffer 1, the fallback buffer: ``byteLength`` only, marked
    ``{"EXT_meshopt_compression": {"fallback": true}}``, with every
    compressed view pointing into it at the size of its plain data. The
    extension is in ``extensionsUsed`` and ``extensionsRequired`` (the
    fallback holds no data, so a loader without a decoder cannot read the
    file). Encoding is lossless: decoding gives the input bytes back.
    A document with nothing to compress is returned unchanged.
    """
    original = document
    document = copy.deepcopy(dict(document))
    binary = bytes(binary)
    buffers = document.get("buffers", [])
    views = document.get("bufferViews", [])
    if len(buffers) != 1 or any(int(view.get("buffer", 0)) != 0 for view in views):
        raise ParseError(f"compress_document needs a document with exactly one buffer, got {len(buffers)}", where=None)
    codec = _codec()
    uses = _view_uses(document)
    triangle_accessors = _triangle_index_accessors(document)
    accessor_index = {id(accessor): index for index, accessor in enumerate(document.get("accessors", []))}
    packed = bytearray()
    fallback_length = 0
    compressed = 0
    for view_index, view in enumerate(views):
        start = int(view.get("byteOffset", 0))
        data = binary[start:start + int(view["byteLength"])]
        plan = _plan(view, uses.get(view_index, []), triangle_accessors, accessor_index)
        packed += b"\0" * ((-len(packed)) % 4)
        if plan is None:
            view["byteOffset"] = len(packed)
            packed += data
            continue
        mode, stride, count = plan
        if mode == "ATTRIBUTES":
            # EXT_meshopt_compression allows vertex codec version 0 only (0xa0).
            stream = codec.encode_vertex_buffer_level(np.frombuffer(data, dtype=np.uint8).reshape(count, stride),
                                                      _ENCODE_LEVEL, 0)
        else:
            indices = np.frombuffer(data, dtype="<u2" if stride == 2 else "<u4").astype(np.uint32)
            stream = codec.encode_index_buffer(indices) if mode == "TRIANGLES" else codec.encode_index_sequence(indices)
        fallback_length += (-fallback_length) % 16
        extension = {"buffer": 0, "byteOffset": len(packed), "byteLength": len(stream), "byteStride": stride,
                     "count": count, "mode": mode}
        packed += stream
        view["buffer"] = 1
        view["byteOffset"] = fallback_length
        view.setdefault("extensions", {})[MESHOPT_EXTENSION] = extension
        fallback_length += len(data)
        compressed += 1
    if not compressed:
        return copy.deepcopy(dict(original)), binary
    for view in views:
        if view.get("byteOffset") == 0:
            del view["byteOffset"]
    document["buffers"] = [{"byteLength": len(packed)},
                           {"byteLength": fallback_length, "extensions": {MESHOPT_EXTENSION: {"fallback": True}}}]
    document["extensionsUsed"] = sorted({*document.get("extensionsUsed", []), MESHOPT_EXTENSION})
    document["extensionsRequired"] = sorted({*document.get("extensionsRequired", []), MESHOPT_EXTENSION})
    logger.debug("meshopt: %d of %d buffer views compressed, %d bytes of %d", compressed, len(views), len(packed), len(binary))
    return document, bytes(packed)

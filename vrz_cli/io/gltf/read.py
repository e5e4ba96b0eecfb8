"""glTF 2.0 reading (GLB and ``.gltf`` with data URIs or files beside it), with numpy as the only dependency.

Conventions of every glTF file vrz reads (and writes, see
:mod:`vrz_cli.io.gltf.write`):

* Y is up, units are metres, the coordinate system is right-handed and a
  character faces +Z.
* Quaternions are stored **x, y, z, w (w last)**, the layout vrz uses
  everywhere (see :mod:`vrz_cli.core.quat`).
* Matrices act on column vectors. In the JSON and in the binary buffer they
  are stored **column-major**; in numpy they are ``(…, 4, 4)`` arrays indexed
  ``[row, column]``, and the reader transposes at the edge.
* Animation times are in **seconds**.

Reading returns plain dicts (the glTF JSON) plus the raw buffers;
:func:`accessor_array` decodes one accessor into a numpy array (sparse
substitution applied). Every structural fault raises
:class:`vrz_cli.errors.ParseError` whose ``where`` is
``<file>#/json/pointer`` (for example ``model.glb#/accessors/12``) or
``<file>#chunk1`` for faults in the GLB container itself.
"""

from __future__ import annotations

import base64
import binascii
import json
import logging
import os
import struct
import urllib.parse
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from vrz_cli.errors import ParseError, UsageError
from vrz_cli.io.inputs import contained_path, read_regular_file

logger = logging.getLogger(__name__)

__all__ = [
    "COMPONENT_DTYPES",
    "GltfDocument",
    "accessor_array",
    "document_from_bytes",
    "json_pointer",
    "pointer_token",
    "read_glb",
    "read_gltf",
]

GLB_MAGIC = b"glTF"
GLB_VERSION = 2
GLB_HEADER_BYTES = 12
CHUNK_HEADER_BYTES = 8
CHUNK_TYPE_JSON = 0x4E4F534A
CHUNK_TYPE_BIN = 0x004E4942

# Largest .glb/.gltf file read: a GLB's length field is 32 bits.
MAX_GLTF_BYTES = (1 << 32) - 1

# Largest accessor decoded without a buffer view (all zeros plus sparse values).
MAX_UNBACKED_ACCESSOR_BYTES = 1 << 30

COMPONENT_DTYPES: dict[int, np.dtype] = {
    5120: np.dtype("<i1"),
    5121: np.dtype("<u1"),
    5122: np.dtype("<i2"),
    5123: np.dtype("<u2"),
    5125: np.dtype("<u4"),
    5126: np.dtype("<f4"),
}

TYPE_COMPONENT_COUNTS: dict[str, int] = {
    "SCALAR": 1,
    "VEC2": 2,
    "VEC3": 3,
    "VEC4": 4,
    "MAT2": 4,
    "MAT3": 9,
    "MAT4": 16,
}
MATRIX_SIZES = {"MAT2": 2, "MAT3": 3, "MAT4": 4}

# Buffer-view extensions whose payload is compressed: the bytes in the buffer
# are not the accessor's values, so decoding them would return garbage.
_COMPRESSION_EXTENSIONS = ("EXT_meshopt_compression", "KHR_meshopt_compression")


def align4(length: int) -> int:
    """``length`` rounded up to a multiple of 4 (GLB chunks, buffer views, matrix columns)."""
    return (length + 3) & ~3

@dataclass
class GltfDocument:
    """A parsed glTF asset: the JSON document and the bytes of each buffer.

    ``buffers[i]`` is ``None`` for a buffer that carries no data of its own
    (an ``EXT_meshopt_compression`` fallback buffer). ``source`` is the name
    used in error locations. External files (buffers, images) are resolved
    against ``base_dir`` and must lie inside it or inside one of the
    ``allow_outside`` folders (see :func:`read_external`).
    """

    json: dict[str, Any]
    buffers: list[bytes | None] = field(default_factory=list)
    path: Path | None = None
    source: str = "<bytes>"
    base_dir: Path | None = None
    allow_outside: tuple[Path, ...] = ()

    def accessor(self, index: int, *, raw: bool = False) -> np.ndarray:
        return accessor_array(self, index, raw=raw)


def _printable(text: str) -> str:
    # Keys come from the file: a control character (a bone named "tail\n\0")
    # would break the one-line error, so it is shown as its escape.
    if text.isprintable():
        return text
    return "".join(character if character.isprintable() else character.encode("unicode_escape").decode("ascii")
                   for character in text)


def pointer_token(part: object) -> str:
    """One JSON-pointer reference token: ``~`` and ``/`` escaped (RFC 6901), control characters as escapes."""
    return _printable(str(part).replace("~", "~0").replace("/", "~1"))


def json_pointer(source: str, *parts: object) -> str:
    """``<source>#/a/b``: the JSON pointer to ``parts`` in ``source``, printable on one line."""
    return f"{_printable(str(source))}#/" + "/".join(pointer_token(part) for part in parts)


def read_glb(data: bytes, *, source: str = "<bytes>") -> tuple[dict[str, Any], bytes | None]:
    """Split a GLB container into its JSON document and BIN chunk (None if absent).

    Chunks of unknown type are skipped, as the specification requires.
    """
    data = bytes(data)
    if len(data) < GLB_HEADER_BYTES:
        raise ParseError(f"truncated GLB: {len(data)} bytes, the header alone needs {GLB_HEADER_BYTES}", where=source)
    magic, version, declared_length = struct.unpack_from("<4sII", data, 0)
    if magic != GLB_MAGIC:
        raise ParseError(f"not a GLB file: magic is {magic!r}, expected {GLB_MAGIC!r}", where=source)
    if version != GLB_VERSION:
        raise ParseError(f"unsupported GLB version {version!r}, only version 2 is glTF 2.0", where=source)
    if declared_length > len(data):
        raise ParseError(f"truncated GLB: header declares {declared_length} bytes, the file has {len(data)}", where=source)
    if declared_length < len(data):
        logger.warning("%s: %d bytes after the declared GLB length %d are ignored", source, len(data) - declared_length, declared_length)
    offset = GLB_HEADER_BYTES
    document: dict[str, Any] | None = None
    binary: bytes | None = None
    chunk_number = 0
    while offset < declared_length:
        chunk_where = f"{source}#chunk{chunk_number}"
        if offset + CHUNK_HEADER_BYTES > declared_length:
            raise ParseError(f"truncated GLB: chunk header at byte {offset} runs past the end ({declared_length} bytes)", where=chunk_where)
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        start = offset + CHUNK_HEADER_BYTES
        end = start + chunk_length
        if end > declared_length:
            raise ParseError(
                f"chunk at byte {offset} declares {chunk_length} bytes, beyond the end of the file ({declared_length - start} left)",
                where=chunk_where,
            )
        if chunk_number == 0:
            if chunk_type != CHUNK_TYPE_JSON:
                raise ParseError(f"first GLB chunk must be JSON, got type 0x{chunk_type:08X}", where=chunk_where)
            document = _parse_json_bytes(data[start:end], where=chunk_where)
        elif chunk_type == CHUNK_TYPE_BIN:
            if binary is not None:
                raise ParseError("GLB has more than one BIN chunk", where=chunk_where)
            binary = data[start:end]
        elif chunk_type == CHUNK_TYPE_JSON:
            raise ParseError("GLB has more than one JSON chunk", where=chunk_where)
        offset = end
        chunk_number += 1
    if document is None:
        raise ParseError("GLB has no JSON chunk", where=source)
    return document, binary


def _parse_json_bytes(raw: bytes, *, where: str) -> dict[str, Any]:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ParseError(f"glTF JSON is not UTF-8: {error}", where=where) from None
    try:
        document = json.loads(text.lstrip("\ufeff"))
    except json.JSONDecodeError as error:
        raise ParseError(f"glTF JSON does not parse: {error.msg} at line {error.lineno} column {error.colno}", where=where) from None
    except RecursionError:
        raise ParseError("glTF JSON is nested too deeply to parse", where=where) from None
    if not isinstance(document, dict):
        raise ParseError(f"glTF JSON must be an object, got {type(document).__name__}", where=where)
    return document


def read_gltf(path: str | os.PathLike, *, allow_outside: Iterable[str | os.PathLike] = ()) -> GltfDocument:
    """Read a ``.glb`` or ``.gltf`` file with all its buffers (GLB BIN, data URIs, files beside it).

    Only a regular file is read (a FIFO or device is refused without
    blocking), at most :data:`MAX_GLTF_BYTES`. Buffer and image URIs must
    stay inside the file's folder or one of the ``allow_outside`` folders.
    """
    path = Path(path)
    data = read_regular_file(path, what="glTF file", max_bytes=MAX_GLTF_BYTES, error=UsageError)
    document = document_from_bytes(data, source=str(path), base_dir=path.parent, allow_outside=allow_outside)
    document.path = path
    return document


def document_from_bytes(data: bytes, *, source: str = "<bytes>", base_dir: str | os.PathLike | None = None,
                        allow_outside: Iterable[str | os.PathLike] = ()) -> GltfDocument:
    """Parse GLB or glTF JSON bytes; external buffers are resolved against ``base_dir`` (see :func:`read_external`)."""
    data = bytes(data)
    if data[:4] == GLB_MAGIC:
        document, binary = read_glb(data, source=source)
        is_glb = True
    else:
        document, binary = _parse_json_bytes(data, where=source), None
        is_glb = False
    doc = GltfDocument(json=document, source=source, base_dir=None if base_dir is None else Path(base_dir),
                       allow_outside=tuple(Path(folder) for folder in allow_outside))
    doc.buffers = _load_buffers(doc, binary, is_glb=is_glb)
    return doc


def _load_buffers(doc: GltfDocument, binary: bytes | None, *, is_glb: bool) -> list[bytes | None]:
    document, source = doc.json, doc.source
    buffer_list = document.get("buffers", [])
    if not isinstance(buffer_list, list):
        raise ParseError(f"'buffers' must be an array, got {type(buffer_list).__name__}", where=json_pointer(source, "buffers"))
    buffers: list[bytes | None] = []
    for index, buffer in enumerate(buffer_list):
        where = json_pointer(source, "buffers", index)
        if not isinstance(buffer, dict):
            raise ParseError(f"buffer must be an object, got {type(buffer).__name__}", where=where)
        byte_length = _int_field(buffer, "byteLength", where=where, minimum=1)
        uri = buffer.get("uri")
        if uri is None:
            if is_glb and index == 0 and binary is not None:
                content: bytes | None = binary
            elif buffer.get("extensions"):
                buffers.append(None)
                continue
            else:
                reason = "the GLB has no BIN chunk" if is_glb else "only the first buffer of a GLB may omit it"
                raise ParseError(f"buffer {index} has no uri and {reason}", where=where)
        elif not isinstance(uri, str):
            raise ParseError(f"buffer uri must be a string, got {uri!r}", where=json_pointer(source, "buffers", index, "uri"))
        elif uri.startswith("data:"):
            content = decode_data_uri(uri, where=json_pointer(source, "buffers", index, "uri"))
        else:
            # One byte beyond byteLength tells a longer file from an exact one
            # without reading an unbounded file.
            content = read_external(doc, uri, "buffer", where=where, max_bytes=byte_length + 1, truncate=True,
                                    uri_where=json_pointer(source, "buffers", index, "uri"))
            if len(content) > byte_length:
                logger.warning("%s: the file of buffer %d is longer than its byteLength %d; the rest is ignored",
                               where, index, byte_length)
                content = content[:byte_length]
        if len(content) < byte_length:
            raise ParseError(
                f"buffer {index} holds {len(content)} bytes but declares byteLength {byte_length}",
                where=json_pointer(source, "buffers", index, "byteLength"),
            )
        buffers.append(content)
    return buffers


def decode_data_uri(uri: str, *, where: str) -> bytes:
    header, comma, payload = uri.partition(",")
    if not comma:
        raise ParseError(f"data URI has no ',' separator: {uri[:40]!r}", where=where)
    if header.endswith(";base64"):
        try:
            return base64.b64decode(payload, validate=True)
        except (binascii.Error, ValueError) as error:
            raise ParseError(f"data URI is not valid base64: {error}", where=where) from None
    return urllib.parse.unquote_to_bytes(payload)


def read_external(doc: GltfDocument, uri: str, kind: str, *, where: str, max_bytes: int, truncate: bool = False,
                  uri_where: str | None = None) -> bytes:
    """The bytes of the file that the relative ``uri`` of a ``kind`` (``"buffer"``, ``"image"``) names.

    The URI is percent-decoded and resolved against ``doc.base_dir``; its real
    path must stay inside that folder or one of ``doc.allow_outside``
    (absolute paths, ``..`` out of it and symbolic links out of it are
    refused). Only a regular file is read, of at most ``max_bytes`` bytes
    (with ``truncate``: its first ``max_bytes`` bytes, the caller decides
    what a longer file means). Remote URIs are not fetched.
    Every fault is a :class:`ParseError` / :class:`BadDataError` at ``where``;
    a URI that leaves the allowed folders at ``uri_where`` (default ``where``).
    """
    scheme = urllib.parse.urlsplit(uri).scheme
    if len(scheme) > 1:
        raise ParseError(f"{kind} uri {uri!r} is not a relative file reference; remote {kind}s are not fetched", where=where)
    if doc.base_dir is None:
        raise ParseError(f"external {kind} {uri!r} cannot be resolved for in-memory data (no base folder)", where=where)
    location = contained_path(urllib.parse.unquote(uri), doc.base_dir, allow_outside=doc.allow_outside,
                              what=f"{kind} uri", where=uri_where or where, shown=uri)
    try:
        return read_regular_file(location, what=f"external {kind} {uri!r}", max_bytes=max_bytes, where=where,
                                 error=ParseError, missing_error=ParseError, truncate=truncate)
    except UsageError as error:  # permission denied on a referenced file is the file's fault, not the call's
        raise ParseError(error.message, where=where) from None


def _int_field(obj: Mapping[str, Any], key: str, *, where: str, default: int | None = None, minimum: int = 0) -> int:
    value = obj.get(key, default)
    if value is None:
        raise ParseError(f"required property {key!r} is missing", where=where)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParseError(f"property {key!r} must be an integer, got {value!r}", where=f"{where}/{key}")
    if value < minimum:
        raise ParseError(f"property {key!r} must be >= {minimum}, got {value!r}", where=f"{where}/{key}")
    return value


def _object_at(document: Mapping[str, Any], array_name: str, index: Any, *, source: str) -> dict[str, Any]:
    items = document.get(array_name, [])
    where = json_pointer(source, array_name, index)
    if not isinstance(items, list):
        raise ParseError(f"{array_name!r} must be an array, got {type(items).__name__}", where=json_pointer(source, array_name))
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(items):
        raise ParseError(f"{array_name} index {index!r} out of range ({len(items)} {array_name})", where=where)
    item = items[index]
    if not isinstance(item, dict):
        raise ParseError(f"{array_name} entry must be an object, got {type(item).__name__}", where=where)
    return item


def _read_elements(
    doc: GltfDocument,
    view_index: Any,
    byte_offset: int,
    count: int,
    dtype: np.dtype,
    element_shape: tuple[int, ...],
    column_bytes: int | None,
    *,
    use_stride: bool,
    where: str,
) -> np.ndarray:
    """``count`` elements from a buffer view as a fresh array (count, *element_shape).

    Matrix elements come back as stored, ``[column, row]``; ``column_bytes``
    is the padded size of one column.
    """
    source = doc.source
    view = _object_at(doc.json, "bufferViews", view_index, source=source)
    view_where = json_pointer(source, "bufferViews", view_index)
    buffer_index = view.get("buffer")
    view_length = _int_field(view, "byteLength", where=view_where, minimum=1)
    view_offset = _int_field(view, "byteOffset", where=view_where, default=0)
    if isinstance(buffer_index, bool) or not isinstance(buffer_index, int) or not 0 <= buffer_index < len(doc.buffers):
        raise ParseError(f"bufferView refers to buffer {buffer_index!r}, which does not exist", where=f"{view_where}/buffer")
    buffer = doc.buffers[buffer_index]
    extensions = view.get("extensions") or {}
    if not isinstance(extensions, dict):
        raise ParseError(f"bufferView extensions must be an object, got {extensions!r}", where=f"{view_where}/extensions")
    compressed = [name for name in sorted(extensions) if name in _COMPRESSION_EXTENSIONS]
    if buffer is None:
        needed = compressed or sorted(extensions) or ["an extension"]
        raise ParseError(f"bufferView {view_index} requires extension {needed[0]}, not supported here", where=view_where)
    if view_offset + view_length > len(buffer):
        raise ParseError(
            f"bufferView spans bytes [{view_offset}, {view_offset + view_length}) of buffer {buffer_index}, which has {len(buffer)}",
            where=view_where,
        )
    itemsize = dtype.itemsize
    if column_bytes is None:
        element_bytes = int(np.prod(element_shape, dtype=np.int64)) * itemsize
        inner_strides: tuple[int, ...] = (itemsize,) if element_shape else ()
    else:
        element_bytes = element_shape[0] * column_bytes
        inner_strides = (column_bytes, itemsize)
    stride = element_bytes
    if use_stride and "byteStride" in view:
        stride = _int_field(view, "byteStride", where=view_where, minimum=1)
        if stride < element_bytes:
            raise ParseError(f"byteStride {stride} is smaller than one element ({element_bytes} bytes)", where=f"{view_where}/byteStride")
    needed_end = byte_offset + stride * (count - 1) + element_bytes
    if needed_end > view_length:
        raise ParseError(
            f"accessor needs bytes [{byte_offset}, {needed_end}) of bufferView {view_index}, which has {view_length}",
            where=where,
        )
    elements = np.ndarray(
        shape=(count, *element_shape),
        dtype=dtype,
        buffer=buffer,
        offset=view_offset + byte_offset,
        strides=(stride, *inner_strides),
    )
    return np.array(elements, dtype=dtype.newbyteorder("="), copy=True)


def accessor_array(doc: GltfDocument, index: int, *, raw: bool = False) -> np.ndarray:
    """Decode accessor ``index`` into a numpy array.

    Shapes: SCALAR ``(N,)``, VECn ``(N, n)``, MATn ``(N, n, n)`` indexed
    ``[row, column]`` (transposed from glTF's column-major storage). Values
    keep their component dtype; normalized integers become float32 in
    [0, 1] or [-1, 1] unless ``raw=True``. Sparse substitution is applied.
    Compressed buffer views (``EXT_meshopt_compression`` …) raise ParseError.
    """
    source = doc.source
    accessor = _object_at(doc.json, "accessors", index, source=source)
    where = json_pointer(source, "accessors", index)
    component_type = accessor.get("componentType")
    if isinstance(component_type, bool) or not isinstance(component_type, int) or component_type not in COMPONENT_DTYPES:
        raise ParseError(f"unknown componentType {component_type!r}", where=f"{where}/componentType")
    accessor_type = accessor.get("type")
    if not isinstance(accessor_type, str) or accessor_type not in TYPE_COMPONENT_COUNTS:
        raise ParseError(f"unknown accessor type {accessor_type!r}", where=f"{where}/type")
    count = _int_field(accessor, "count", where=where, minimum=1)
    normalized = accessor.get("normalized", False)
    if not isinstance(normalized, bool):
        raise ParseError(f"'normalized' must be a boolean, got {normalized!r}", where=f"{where}/normalized")
    dtype = COMPONENT_DTYPES[component_type]
    if accessor_type in MATRIX_SIZES:
        size = MATRIX_SIZES[accessor_type]
        element_shape: tuple[int, ...] = (size, size)
        # Matrix columns start on 4-byte boundaries (matters for 1- and 2-byte components).
        column_bytes: int | None = align4(size * dtype.itemsize)
    else:
        components = TYPE_COMPONENT_COUNTS[accessor_type]
        element_shape = () if components == 1 else (components,)
        column_bytes = None
    if "bufferView" in accessor:
        byte_offset = _int_field(accessor, "byteOffset", where=where, default=0)
        values = _read_elements(
            doc, accessor["bufferView"], byte_offset, count, dtype, element_shape, column_bytes, use_stride=True, where=where
        )
    else:
        extensions_used = doc.json.get("extensionsUsed")
        if "sparse" not in accessor and isinstance(extensions_used, list) and "KHR_draco_mesh_compression" in extensions_used:
            raise ParseError(f"accessor {index} requires extension KHR_draco_mesh_compression, not supported here", where=where)
        # Without a buffer view nothing bounds the count by real data, so a
        # damaged count could ask for gigabytes of zeros.
        zero_bytes = count * int(np.prod(element_shape, dtype=np.int64)) * dtype.itemsize
        if zero_bytes > MAX_UNBACKED_ACCESSOR_BYTES:
            raise ParseError(
                f"accessor without bufferView declares {count} elements ({zero_bytes} bytes), more than the "
                f"{MAX_UNBACKED_ACCESSOR_BYTES} bytes accepted",
                where=f"{where}/count",
            )
        values = np.zeros((count, *element_shape), dtype=dtype.newbyteorder("="))
    if "sparse" in accessor:
        _apply_sparse(doc, accessor["sparse"], values, dtype, element_shape, column_bytes, where=f"{where}/sparse")
    if accessor_type in MATRIX_SIZES:
        values = np.ascontiguousarray(values.transpose(0, 2, 1))
    if normalized and not raw and dtype.kind in "iu":
        scale = float(np.iinfo(dtype).max)
        values = (values.astype(np.float32) / np.float32(scale)).astype(np.float32)
        if dtype.kind == "i":
            values = np.maximum(values, np.float32(-1.0))
    return values


def _apply_sparse(
    doc: GltfDocument,
    sparse: Any,
    values: np.ndarray,
    dtype: np.dtype,
    element_shape: tuple[int, ...],
    column_bytes: int | None,
    *,
    where: str,
) -> None:
    if not isinstance(sparse, dict):
        raise ParseError(f"sparse must be an object, got {type(sparse).__name__}", where=where)
    sparse_count = _int_field(sparse, "count", where=where, minimum=1)
    if sparse_count > len(values):
        raise ParseError(f"sparse count {sparse_count} exceeds the accessor count {len(values)}", where=f"{where}/count")
    indices_info, values_info = sparse.get("indices"), sparse.get("values")
    if not isinstance(indices_info, dict) or not isinstance(values_info, dict):
        raise ParseError("sparse needs 'indices' and 'values' objects", where=where)
    index_type = indices_info.get("componentType")
    if isinstance(index_type, bool) or index_type not in (5121, 5123, 5125):
        raise ParseError(f"sparse indices componentType must be 5121, 5123 or 5125, got {index_type!r}", where=f"{where}/indices/componentType")
    indices = _read_elements(
        doc,
        indices_info.get("bufferView"),
        _int_field(indices_info, "byteOffset", where=f"{where}/indices", default=0),
        sparse_count,
        COMPONENT_DTYPES[index_type],
        (),
        None,
        use_stride=False,
        where=f"{where}/indices",
    )
    if int(indices.max()) >= len(values):
        raise ParseError(f"sparse index {int(indices.max())} is out of range for {len(values)} elements", where=f"{where}/indices")
    substitutes = _read_elements(
        doc,
        values_info.get("bufferView"),
        _int_field(values_info, "byteOffset", where=f"{where}/values", default=0),
        sparse_count,
        dtype,
        element_shape,
        column_bytes,
        use_stride=False,
        where=f"{where}/values",
    )
    values[indices.astype(np.int64)] = substitutes

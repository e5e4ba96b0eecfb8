"""Decoding of ``EXT_meshopt_compression`` / ``KHR_meshopt_compression`` and ``KHR_mesh_quantization`` helpers.

glTF files written by gltfpack or glTF-Transform often compress their buffer
views with the meshoptimizer codecs. The bytes in the buffer are then not the
accessor values; :func:`decode_meshopt_document` returns a copy of a
:class:`~vrz_cli.io.gltf.read.GltfDocument` in which every compressed buffer view has
been decoded into one extra in-memory buffer, so that
:func:`vrz_cli.io.gltf.read.accessor_array` reads it like any other view.

The bitstreams are implemented from the extension specifications (Khronos
``EXT_meshopt_compression`` and its successor ``KHR_meshopt_compression``):

* mode ``ATTRIBUTES``: the vertex codec, versions 0 (header ``0xa0``) and 1
  (``0xa1``, control modes and 16-bit / XOR channel deltas);
* mode ``TRIANGLES``: the triangle index codec (``0xe1``, and the older ``0xe0``);
* mode ``INDICES``: the index sequence codec (``0xd1``, and ``0xd0``);
* filters ``NONE``, ``OCTAHEDRAL``, ``QUATERNION``, ``EXPONENTIAL`` and ``COLOR``.

Decoding is vectorised with numpy. The vertex codec stores byte groups of
variable length back to back, so finding where each group starts is a chain of
dependent reads; it is resolved with a table of "where does a data block end
if it starts here" computed for every byte position at once, which leaves a
Python loop over data blocks (one per byte of the element per 256 elements),
not over groups or elements. The triangle codec keeps two FIFOs whose state
depends on every previous triangle, so it is a loop over triangles.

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
from vrz_cli.io.gltf.read import GltfDocument, json_pointer

logger = logging.getLogger(__name__)

__all__ = [
    "FILTERS",
    "MESHOPT_EXTENSIONS",
    "MODES",
    "apply_filter",
    "decode_buffer_view",
    "decode_index_buffer",
    "decode_index_sequence",
    "decode_meshopt_document",
    "decode_vertex_buffer",
]

MESHOPT_EXTENSIONS = ("EXT_meshopt_compression", "KHR_meshopt_compression")
MODES = ("ATTRIBUTES", "TRIANGLES", "INDICES")
FILTERS = ("NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL", "COLOR")

_VERTEX_HEADER = 0xA0
_TRIANGLE_HEADER = 0xE0
_SEQUENCE_HEADER = 0xD0
_BLOCK_BYTES = 8192
_BLOCK_MAX_ELEMENTS = 256
_GROUP = 16
_TAIL_MIN = {0: 32, 1: 24}
# A data block started at the last real byte reads and ends at most
# 4 header bytes + 16 groups × 24 bytes further; the padding covers that.
_STREAM_PAD = 512

# Bit widths selected by a group's 2-bit header, per codec version and
# (version 1) per control mode of the byte position.
_BITS_V0 = (0, 2, 4, 8)
_BITS_V1 = {0: (0, 1, 2, 4), 1: (1, 2, 4, 8)}

_BYTE_VALUES = np.arange(256, dtype=np.int64)
# Sentinels (all bits set) per byte for 1-, 2- and 4-bit packing.
_SENTINELS_PER_BYTE = {
    1: np.array([bin(value).count("1") for value in range(256)], dtype=np.int32),
    2: sum(((_BYTE_VALUES >> shift) & 3) == 3 for shift in (0, 2, 4, 6)).astype(np.int32),
    4: (((_BYTE_VALUES & 15) == 15).astype(np.int32) + ((_BYTE_VALUES >> 4) == 15)).astype(np.int32),
}
_GROUPS_PER_BATCH = 1 << 16


def _fail(message: str, where: str | None) -> ParseError:
    return ParseError(message, where=where)


# ---------------------------------------------------------------------------
# Mode ATTRIBUTES: the vertex codec


def _block_elements(byte_stride: int) -> int:
    return min((_BLOCK_BYTES // byte_stride) & ~(_GROUP - 1), _BLOCK_MAX_ELEMENTS)


def _group_sizes(stream: np.ndarray, bits: int) -> np.ndarray:
    """int32 byte length of a group packed with ``bits`` bits per delta, starting at each position."""
    length = len(stream)
    if bits == 0:
        return np.zeros(length, dtype=np.int32)
    if bits == 8:
        return np.full(length, _GROUP, dtype=np.int32)
    fixed = _GROUP * bits // 8
    prefix = np.zeros(length + 1, dtype=np.int32)
    np.cumsum(_SENTINELS_PER_BYTE[bits][stream], out=prefix[1:])
    positions = np.arange(length)
    window_end = np.minimum(positions + fixed, length)
    return (fixed + prefix[window_end] - prefix[positions]).astype(np.int32)


class _VertexStream:
    """A padded vertex-codec stream and the tables for chasing its group boundaries.

    The stream is padded with zeros far enough that a data block started at
    any byte up to the end of the real data never reads or points outside it,
    so no step needs clipping; real streams are checked afterwards by where
    the chain of blocks ends.
    """

    def __init__(self, stream: np.ndarray, body_end: int):
        self.stream = stream
        self.length = len(stream)
        self.body_end = body_end
        # The 2-bit header code of a group, by its slot (0..3) within a header byte.
        self.codes = [((stream >> np.uint8(2 * slot)) & np.uint8(3)).astype(np.int32) for slot in range(4)]
        self._sizes: dict[int, np.ndarray] = {}
        self._code_tables: dict[tuple[int, ...], np.ndarray] = {}
        self._end_tables: dict[tuple[tuple[int, ...], int], list[int]] = {}

    def _code_table(self, widths: tuple[int, ...]) -> np.ndarray:
        """Flat int32 table, ``[position * 4 + code]`` → size of the group there."""
        table = self._code_tables.get(widths)
        if table is None:
            for bits in widths:
                if bits not in self._sizes:
                    self._sizes[bits] = _group_sizes(self.stream, bits)
            table = np.stack([self._sizes[bits] for bits in widths], axis=1).reshape(-1)
            self._code_tables[widths] = table
        return table

    def group_starts(self, headers: np.ndarray, widths: tuple[int, ...], group_count: int) -> tuple[np.ndarray, np.ndarray]:
        """Start and bit width of every group of the data blocks whose headers sit at ``headers`` (N, G)."""
        table = self._code_table(widths)
        width_values = np.array(widths, dtype=np.int64)
        headers = np.asarray(headers, dtype=np.int64)
        position = headers + (group_count + 3) // 4
        starts = np.empty((len(headers), group_count), dtype=np.int64)
        group_widths = np.empty((len(headers), group_count), dtype=np.int64)
        for group in range(group_count):
            code = self.codes[group % 4][headers + group // 4]
            starts[:, group] = position
            group_widths[:, group] = width_values[code]
            position = position + table[position * 4 + code]
        return starts, group_widths

    def end_table(self, widths: tuple[int, ...], group_count: int) -> list[int]:
        """For every header position up to the tail, where a data block of ``group_count`` groups ends."""
        key = (widths, group_count)
        ends = self._end_tables.get(key)
        if ends is None:
            table = self._code_table(widths)
            candidates = self.body_end + 1
            position = np.arange((group_count + 3) // 4, candidates + (group_count + 3) // 4, dtype=np.int32)
            for group in range(group_count):
                offset = group // 4
                position += table[position * 4 + self.codes[group % 4][offset : offset + candidates]]
            ends = position.tolist()
            self._end_tables[key] = ends
        return ends

    def block_end(self, header: int, widths: tuple[int, ...], group_count: int) -> int:
        """Where one data block starting at ``header`` ends (for the short last block)."""
        table = self._code_table(widths)
        position = header + (group_count + 3) // 4
        for group in range(group_count):
            position += int(table[position * 4 + int(self.codes[group % 4][header + group // 4])])
        return position


def _unpack_groups(stream: np.ndarray, starts: np.ndarray, bits: int) -> np.ndarray:
    """(N, 16) zigzagged byte deltas of groups packed with ``bits`` bits per delta."""
    lanes = np.arange(_GROUP)
    if bits == 0:
        return np.zeros((len(starts), _GROUP), dtype=np.uint8)
    if bits == 8:
        return stream[starts[:, None] + lanes]
    per_byte = 8 // bits
    byte_index = lanes // per_byte
    if bits == 1:
        # 1-bit deltas are packed least significant bit first, unlike 2 and 4 bits.
        shifts = lanes % 8
    else:
        shifts = 8 - bits * (1 + lanes % per_byte)
    sentinel_value = (1 << bits) - 1
    fields = (stream[starts[:, None] + byte_index] >> shifts.astype(np.uint8)) & np.uint8(sentinel_value)
    is_sentinel = fields == sentinel_value
    rank = np.cumsum(is_sentinel, axis=1) - 1
    extra = stream[starts[:, None] + (_GROUP * bits // 8) + np.maximum(rank, 0)]
    return np.where(is_sentinel, extra, fields)


def _unzigzag(values: np.ndarray) -> np.ndarray:
    one = values.dtype.type(1)
    return (values >> one) ^ np.negative(values & one)


def decode_vertex_buffer(stream_bytes: bytes, count: int, byte_stride: int, *, where: str | None = None) -> np.ndarray:
    """Decode a meshoptimizer vertex stream (mode ``ATTRIBUTES``) into ``(count, byte_stride)`` bytes.

    ``byte_stride`` must be a multiple of 4 up to 256. The result is the raw
    element bytes (little-endian, as glTF stores them), before any filter.
    Raises :class:`ParseError` (``where`` names the view) on a malformed stream.
    """
    if count < 1:
        raise _fail(f"compressed view needs count >= 1, got {count!r}", where)
    if byte_stride < 4 or byte_stride > 256 or byte_stride % 4:
        raise _fail(f"ATTRIBUTES byteStride must be a multiple of 4 in [4, 256], got {byte_stride!r}", where)
    encoded = np.frombuffer(bytes(stream_bytes), dtype=np.uint8)
    if len(encoded) < 1 or (int(encoded[0]) & 0xF0) != _VERTEX_HEADER:
        header = int(encoded[0]) if len(encoded) else None
        raise _fail(f"vertex stream header is {header!r}, expected 0xa0 or 0xa1", where)
    version = int(encoded[0]) & 0x0F
    if version not in _TAIL_MIN:
        raise _fail(f"vertex stream version {version!r} is not supported (0 and 1 are)", where)
    tail_size = byte_stride + (byte_stride // 4 if version else 0)
    tail_padded = max(tail_size, _TAIL_MIN[version])
    if len(encoded) < 1 + tail_padded:
        raise _fail(f"vertex stream of {len(encoded)} bytes is shorter than its {tail_padded}-byte tail", where)
    baseline = encoded[len(encoded) - tail_size : len(encoded) - tail_size + byte_stride]
    channels = encoded[len(encoded) - byte_stride // 4 :] if version else np.zeros(byte_stride // 4, dtype=np.uint8)
    body_end = len(encoded) - tail_padded
    stream = np.concatenate((encoded, np.zeros(_STREAM_PAD, dtype=np.uint8)))
    chaser = _VertexStream(stream, body_end)

    block_elements = _block_elements(byte_stride)
    block_count = -(-count // block_elements)
    control_bytes = byte_stride // 4 if version else 0
    padded_rows = (block_count - 1) * block_elements + -(-(count - (block_count - 1) * block_elements) // _GROUP) * _GROUP

    # Per (bit-width set, group count): header positions, first rows and byte columns of the data blocks.
    block_records: dict[tuple[tuple[int, ...], int], tuple[list[int], list[int], list[int]]] = {}
    literal_records: list[tuple[int, int, int, int]] = []
    position = 1
    full_blocks = count // block_elements
    if version == 0 and full_blocks:
        # Hot path: every data block of every full block has the same shape,
        # so the chain is one table lookup per data block.
        ends = chaser.end_table(_BITS_V0, block_elements // _GROUP)
        headers: list[int] = []
        append = headers.append
        try:
            for _ in range(full_blocks * byte_stride):
                append(position)
                position = ends[position]
        except IndexError:
            raise _fail(f"vertex stream ends inside data block {len(headers) - 1} of {full_blocks * byte_stride}", where) from None
        rows = np.repeat(np.arange(full_blocks) * block_elements, byte_stride).tolist()
        columns = np.tile(np.arange(byte_stride), full_blocks).tolist()
        block_records[(_BITS_V0, block_elements // _GROUP)] = (headers, rows, columns)
    first_block = full_blocks if version == 0 else 0
    for block in range(first_block, block_count):
        first_row = block * block_elements
        elements = min(block_elements, count - first_row)
        group_count = -(-elements // _GROUP)
        full = elements == block_elements
        if version:
            if position + control_bytes > body_end:
                raise _fail(f"vertex stream ends inside the control header of block {block}", where)
            controls = stream[position : position + control_bytes].tolist()
            position += control_bytes
        for column in range(byte_stride):
            control = (controls[column // 4] >> (2 * (column % 4))) & 3 if version else 0
            if version and control == 3:
                literal_records.append((position, first_row, elements, column))
                position += elements
                continue
            if version and control == 2:
                continue
            widths = _BITS_V1[control] if version else _BITS_V0
            if position > body_end:
                raise _fail(f"vertex stream ends inside block {block} (byte {column})", where)
            record = block_records.setdefault((widths, group_count), ([], [], []))
            record[0].append(position)
            record[1].append(first_row)
            record[2].append(column)
            if full:
                position = chaser.end_table(widths, group_count)[position]
            else:
                position = chaser.block_end(position, widths, group_count)
    if position != body_end:
        raise _fail(
            f"vertex stream is inconsistent: its blocks end at byte {position}, the tail starts at byte {body_end}", where
        )

    # Deltas laid out (byte column, row) so each group fills 16 contiguous bytes.
    deltas = np.zeros((byte_stride, padded_rows), dtype=np.uint8)
    flat_deltas = deltas.reshape(-1)
    lanes = np.arange(_GROUP)
    for (widths, group_count), (headers, first_rows, columns) in block_records.items():
        starts, group_widths = chaser.group_starts(np.array(headers, dtype=np.int64), widths, group_count)
        first_rows_array = np.array(first_rows, dtype=np.int64)[:, None]
        columns_array = np.array(columns, dtype=np.int64)[:, None]
        destinations = (columns_array * padded_rows + first_rows_array + _GROUP * np.arange(group_count)).reshape(-1)
        starts = starts.reshape(-1)
        group_widths = group_widths.reshape(-1)
        for bits in sorted(set(widths)):
            if bits == 0:
                continue
            selected = np.flatnonzero(group_widths == bits)
            for batch in range(0, len(selected), _GROUPS_PER_BATCH):
                chosen = selected[batch : batch + _GROUPS_PER_BATCH]
                flat_deltas[destinations[chosen][:, None] + lanes] = _unpack_groups(stream, starts[chosen], bits)
    for start, first_row, elements, column in literal_records:
        deltas[column, first_row : first_row + elements] = stream[start : start + elements]

    values = np.empty_like(deltas)
    for channel_index in range(byte_stride // 4):
        channel = int(channels[channel_index])
        columns = slice(4 * channel_index, 4 * channel_index + 4)
        kind = channel & 3
        if kind in (0, 1) and channel >> 4:
            raise _fail(f"vertex stream channel {channel_index} has mode byte 0x{channel:02x}; modes 0 and 1 take no rotation", where)
        if kind == 0:
            values[columns] = np.cumsum(_unzigzag(deltas[columns]), axis=1, dtype=np.uint8) + baseline[columns, None]
        elif kind == 1:
            wide = np.ascontiguousarray(deltas[columns].T).view("<u2").T
            base = baseline[columns].view("<u2")
            decoded = np.cumsum(_unzigzag(wide.astype(np.uint16)), axis=1, dtype=np.uint16) + base[:, None]
            values[columns] = np.ascontiguousarray(decoded.T).view(np.uint8).T
        elif kind == 2:
            words = np.ascontiguousarray(deltas[columns].T).view("<u4")[:, 0].astype(np.uint32)
            rotation = np.uint32((32 - (channel >> 4)) & 31)
            if rotation:
                words = (words << rotation) | (words >> np.uint32(32 - int(rotation)))
            base = baseline[columns].view("<u4").astype(np.uint32)[0]
            decoded = np.bitwise_xor.accumulate(words) ^ base
            values[columns] = decoded.astype("<u4").view(np.uint8).reshape(-1, 4).T
        else:
            raise _fail(f"vertex stream channel {channel_index} has invalid mode byte 0x{channel:02x}", where)
    return np.ascontiguousarray(values.T[:count])


# ---------------------------------------------------------------------------
# Mode TRIANGLES and INDICES: the index codecs


def decode_index_buffer(stream_bytes: bytes, count: int, byte_stride: int, *, where: str | None = None) -> np.ndarray:
    """Decode a meshoptimizer triangle index stream (mode ``TRIANGLES``) into ``count`` indices.

    Returns uint16 (``byte_stride`` 2) or uint32 (4) indices, three per
    triangle, in the encoded order.
    """
    if byte_stride not in (2, 4):
        raise _fail(f"TRIANGLES byteStride must be 2 or 4, got {byte_stride!r}", where)
    if count < 3 or count % 3:
        raise _fail(f"TRIANGLES count must be a positive multiple of 3, got {count!r}", where)
    encoded = bytes(stream_bytes)
    triangle_count = count // 3
    if len(encoded) < 1 + triangle_count + 16:
        raise _fail(f"triangle stream of {len(encoded)} bytes is too short for {triangle_count} triangles", where)
    if encoded[0] & 0xF0 != _TRIANGLE_HEADER or encoded[0] & 0x0F > 1:
        raise _fail(f"triangle stream header is 0x{encoded[0]:02x}, expected 0xe0 or 0xe1", where)
    version = encoded[0] & 0x0F
    # Version 1 spends the vertex-FIFO codes 13 and 14 on "last -1 / last +1".
    fifo_codes = 13 if version >= 1 else 15
    code_aux = encoded[len(encoded) - 16 :]
    data_end = len(encoded) - 16
    data_position = 1 + triangle_count

    edge_a = [-1] * 16
    edge_b = [-1] * 16
    vertex_fifo = [-1] * 16
    edge_offset = 0
    vertex_offset = 0
    next_index = 0
    last = 0
    output = [0] * count

    def read_varint() -> int:
        nonlocal data_position
        result = 0
        shift = 0
        for _ in range(5):
            if data_position >= data_end:
                raise _fail("triangle stream ends inside an index", where)
            byte = encoded[data_position]
            data_position += 1
            result |= (byte & 127) << shift
            shift += 7
            if byte < 128:
                break
        return result & 0xFFFFFFFF

    def zigzag_delta(value: int) -> int:
        return -(value >> 1) - 1 if value & 1 else value >> 1

    out = 0
    for code in encoded[1 : 1 + triangle_count]:
        if code < 0xF0:
            slot = (edge_offset - 1 - (code >> 4)) & 15
            a = edge_a[slot]
            b = edge_b[slot]
            vertex_code = code & 15
            if vertex_code == 0:
                c = next_index
                next_index += 1
                vertex_fifo[vertex_offset] = c
                vertex_offset = (vertex_offset + 1) & 15
            elif vertex_code < fifo_codes:
                c = vertex_fifo[(vertex_offset - 1 - vertex_code) & 15]
            else:
                if vertex_code == 15:
                    c = (last + zigzag_delta(read_varint())) & 0xFFFFFFFF
                else:
                    c = (last + (vertex_code * 2 - 27)) & 0xFFFFFFFF
                last = c
                vertex_fifo[vertex_offset] = c
                vertex_offset = (vertex_offset + 1) & 15
            edge_a[edge_offset], edge_b[edge_offset] = c, b
            edge_offset = (edge_offset + 1) & 15
            edge_a[edge_offset], edge_b[edge_offset] = a, c
            edge_offset = (edge_offset + 1) & 15
        else:
            if code < 0xFE:
                aux = code_aux[code & 15]
                explicit_a = False
            else:
                if data_position >= data_end:
                    raise _fail("triangle stream ends inside a triangle", where)
                aux = encoded[data_position]
                data_position += 1
                explicit_a = code == 0xFF
                if aux == 0:
                    next_index = 0
            code_b = aux >> 4
            code_c = aux & 15
            if explicit_a:
                a = 0
            else:
                a = next_index
                next_index += 1
            if code_b == 0:
                b = next_index
                next_index += 1
            elif code_b < 15:
                b = vertex_fifo[(vertex_offset - code_b) & 15]
            if code_c == 0:
                c = next_index
                next_index += 1
            elif code_c < 15:
                c = vertex_fifo[(vertex_offset - code_c) & 15]
            if explicit_a:
                last = a = (last + zigzag_delta(read_varint())) & 0xFFFFFFFF
            if code_b == 15:
                if code < 0xFE:
                    raise _fail(f"triangle stream code table entry 0x{aux:02x} uses the reserved nibble 0xf", where)
                last = b = (last + zigzag_delta(read_varint())) & 0xFFFFFFFF
            if code_c == 15:
                if code < 0xFE:
                    raise _fail(f"triangle stream code table entry 0x{aux:02x} uses the reserved nibble 0xf", where)
                last = c = (last + zigzag_delta(read_varint())) & 0xFFFFFFFF
            vertex_fifo[vertex_offset] = a
            vertex_offset = (vertex_offset + 1) & 15
            if code_b == 0 or code_b == 15:
                vertex_fifo[vertex_offset] = b
                vertex_offset = (vertex_offset + 1) & 15
            if code_c == 0 or code_c == 15:
                vertex_fifo[vertex_offset] = c
                vertex_offset = (vertex_offset + 1) & 15
            edge_a[edge_offset], edge_b[edge_offset] = b, a
            edge_offset = (edge_offset + 1) & 15
            edge_a[edge_offset], edge_b[edge_offset] = c, b
            edge_offset = (edge_offset + 1) & 15
            edge_a[edge_offset], edge_b[edge_offset] = a, c
            edge_offset = (edge_offset + 1) & 15
        output[out] = a
        output[out + 1] = b
        output[out + 2] = c
        out += 3
    if data_position != data_end:
        raise _fail(f"triangle stream has {data_end - data_position} unread bytes before its code table", where)
    indices = np.array(output, dtype=np.int64)
    if indices.min() < 0:
        raise _fail("triangle stream reads a FIFO entry that was never written", where)
    dtype = np.uint16 if byte_stride == 2 else np.uint32
    if int(indices.max()) > np.iinfo(dtype).max:
        raise _fail(f"triangle stream index {int(indices.max())} does not fit byteStride {byte_stride}", where)
    return indices.astype(dtype)


def decode_index_sequence(stream_bytes: bytes, count: int, byte_stride: int, *, where: str | None = None) -> np.ndarray:
    """Decode a meshoptimizer index sequence (mode ``INDICES``) into ``count`` uint16/uint32 indices.

    Fully vectorised: varints are split at their terminating bytes, and the
    two delta baselines are two independent cumulative sums (mod 2³²).
    """
    if byte_stride not in (2, 4):
        raise _fail(f"INDICES byteStride must be 2 or 4, got {byte_stride!r}", where)
    if count < 1:
        raise _fail(f"INDICES count must be >= 1, got {count!r}", where)
    encoded = np.frombuffer(bytes(stream_bytes), dtype=np.uint8)
    if len(encoded) < 1 + count + 4:
        raise _fail(f"index sequence of {len(encoded)} bytes is too short for {count} indices", where)
    if int(encoded[0]) & 0xF0 != _SEQUENCE_HEADER or int(encoded[0]) & 0x0F > 1:
        raise _fail(f"index sequence header is 0x{int(encoded[0]):02x}, expected 0xd0 or 0xd1", where)
    body = encoded[1 : len(encoded) - 4].astype(np.uint64)
    terminators = np.flatnonzero(body < 128)
    if len(terminators) != count or terminators[-1] != len(body) - 1:
        raise _fail(f"index sequence holds {len(terminators)} complete varints over {len(body)} bytes, expected {count}", where)
    starts = np.concatenate(([0], terminators[:-1] + 1))
    lengths = terminators - starts + 1
    if int(lengths.max()) > 5:
        raise _fail(f"index sequence has a varint of {int(lengths.max())} bytes; at most 5 are allowed", where)
    byte_position = np.arange(len(body)) - np.repeat(starts, lengths)
    shifted = (body & np.uint64(127)) << (np.uint64(7) * byte_position.astype(np.uint64))
    varints = (np.add.reduceat(shifted, starts) & np.uint64(0xFFFFFFFF)).astype(np.uint32)
    baseline = varints & np.uint32(1)
    zigzag = varints >> np.uint32(1)
    deltas = _unzigzag(zigzag)
    indices = np.empty(count, dtype=np.uint32)
    for which in (0, 1):
        chosen = baseline == which
        indices[chosen] = np.cumsum(deltas[chosen], dtype=np.uint32)
    dtype = np.uint16 if byte_stride == 2 else np.uint32
    if byte_stride == 2 and int(indices.max()) > 0xFFFF:
        raise _fail(f"index sequence value {int(indices.max())} does not fit byteStride 2", where)
    return indices.astype(dtype)


# ---------------------------------------------------------------------------
# Filters


def _round_away(values: np.ndarray) -> np.ndarray:
    """Round half away from zero in float32, then truncate, as the reference decoder does."""
    half = np.where(values >= 0, np.float32(0.5), np.float32(-0.5)).astype(np.float32)
    return np.trunc(values + half)


def apply_filter(rows: np.ndarray, filter_name: str, *, where: str | None = None) -> np.ndarray:
    """Undo a compression filter on decoded ``(count, byte_stride)`` element bytes.

    * ``OCTAHEDRAL``: 4 × int8 or 4 × int16 octahedral unit vectors → normalized
      x, y, z (the 4th component passes through).
    * ``QUATERNION``: 4 × int16 "smallest three" → int16 normalized quaternion
      **x, y, z, w** (glTF order, w last).
    * ``EXPONENTIAL``: int32 ``exponent << 24 | mantissa`` → float32 ``m · 2^e``.
    * ``COLOR``: YCoCg + alpha in 4 × uint8 / uint16 → normalized RGBA.

    Returns new bytes of the same shape. Arithmetic is float32, as in the
    reference decoder, so results agree to the last unit.
    """
    rows = np.ascontiguousarray(rows, dtype=np.uint8)
    if rows.ndim != 2:
        raise _fail(f"filter input must be (count, byte_stride) bytes, got shape {rows.shape!r}", where)
    # Zero-length vectors and zero alpha scales are undefined input; let them
    # produce whatever the float arithmetic gives instead of warnings.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _apply_filter(rows, filter_name, where=where)


def _apply_filter(rows: np.ndarray, filter_name: str, *, where: str | None) -> np.ndarray:
    count, byte_stride = rows.shape
    if filter_name == "NONE":
        return rows.copy()
    if filter_name == "OCTAHEDRAL":
        if byte_stride not in (4, 8):
            raise _fail(f"OCTAHEDRAL filter needs byteStride 4 or 8, got {byte_stride!r}", where)
        dtype = np.int8 if byte_stride == 4 else np.dtype("<i2")
        components = rows.view(dtype).reshape(count, 4)
        limit = np.float32(127.0 if byte_stride == 4 else 32767.0)
        x = components[:, 0].astype(np.float32)
        y = components[:, 1].astype(np.float32)
        z = components[:, 2].astype(np.float32) - np.abs(x) - np.abs(y)
        fold = np.minimum(z, np.float32(0.0))
        x = x + np.where(x >= 0, fold, -fold)
        y = y + np.where(y >= 0, fold, -fold)
        scale = limit / np.sqrt(x * x + y * y + z * z)
        result = components.copy()
        for axis, value in enumerate((x, y, z)):
            result[:, axis] = _round_away(value * scale).astype(np.int64).astype(dtype)
        return result.view(np.uint8).reshape(count, byte_stride)
    if filter_name == "QUATERNION":
        if byte_stride != 8:
            raise _fail(f"QUATERNION filter needs byteStride 8, got {byte_stride!r}", where)
        components = rows.view("<i2").reshape(count, 4).astype(np.int32)
        one = (components[:, 3] | 3).astype(np.float32)
        x, y, z = (components[:, axis].astype(np.float32) for axis in range(3))
        ww = one * one * np.float32(2.0) - x * x - y * y - z * z
        w = np.sqrt(np.maximum(ww, np.float32(0.0)))
        scale = np.float32(32767.0) / np.sqrt(np.float32(2.0)) / one
        largest = components[:, 3] & 3
        result = np.empty((count, 4), dtype="<i2")
        rows_index = np.arange(count)
        for offset, value in ((1, x), (2, y), (3, z)):
            result[rows_index, (largest + offset) & 3] = _round_away(value * scale).astype(np.int64)
        result[rows_index, largest] = np.trunc(w * scale + np.float32(0.5)).astype(np.int64)
        return result.view(np.uint8).reshape(count, byte_stride)
    if filter_name == "EXPONENTIAL":
        if byte_stride % 4:
            raise _fail(f"EXPONENTIAL filter needs byteStride divisible by 4, got {byte_stride!r}", where)
        words = rows.view("<i4").astype(np.int32)
        exponents = words >> 24
        mantissas = (words << 8) >> 8
        # The specification leaves exponents outside [-100, 100] undefined;
        # ldexp gives the mathematically exact value, as the reference does in range.
        values = np.ldexp(mantissas.astype(np.float32), exponents).astype("<f4")
        return values.view(np.uint8).reshape(count, byte_stride)
    if filter_name == "COLOR":
        if byte_stride not in (4, 8):
            raise _fail(f"COLOR filter needs byteStride 4 or 8, got {byte_stride!r}", where)
        unsigned = np.uint8 if byte_stride == 4 else np.dtype("<u2")
        signed = np.int8 if byte_stride == 4 else np.dtype("<i2")
        raw = rows.view(unsigned).reshape(count, 4).astype(np.int64)
        signed_values = rows.view(signed).reshape(count, 4).astype(np.int64)
        limit = np.float32(255.0 if byte_stride == 4 else 65535.0)
        alpha_bits = raw[:, 3].copy()
        for shift in (1, 2, 4, 8):
            alpha_bits |= alpha_bits >> shift
        luma, chroma_orange, chroma_green = raw[:, 0], signed_values[:, 1], signed_values[:, 2]
        red = luma + chroma_orange - chroma_green
        green = luma + chroma_green
        blue = luma - chroma_orange - chroma_green
        alpha = ((raw[:, 3] << 1) & alpha_bits) | (raw[:, 3] & 1)
        scale = limit / alpha_bits.astype(np.float32)
        result = np.empty((count, 4), dtype=unsigned)
        for axis, value in enumerate((red, green, blue, alpha)):
            result[:, axis] = np.trunc(value.astype(np.float32) * scale + np.float32(0.5)).astype(np.int64).astype(unsigned)
        return result.view(np.uint8).reshape(count, byte_stride)
    raise _fail(f"unknown meshopt filter {filter_name!r}; expected one of {FILTERS!r}", where)


# ---------------------------------------------------------------------------
# Buffer views and documents


def decode_buffer_view(
    encoded: bytes,
    *,
    count: int,
    byte_stride: int,
    mode: str,
    filter_name: str = "NONE",
    where: str | None = None,
) -> bytes:
    """The plain bytes (``count × byte_stride``) of one compressed buffer view."""
    if mode == "ATTRIBUTES":
        rows = decode_vertex_buffer(encoded, count, byte_stride, where=where)
        if filter_name != "NONE":
            rows = apply_filter(rows, filter_name, where=where)
        return rows.tobytes()
    if filter_name != "NONE":
        raise _fail(f"mode {mode!r} takes no filter, got {filter_name!r}", where)
    if mode == "TRIANGLES":
        return decode_index_buffer(encoded, count, byte_stride, where=where).tobytes()
    if mode == "INDICES":
        return decode_index_sequence(encoded, count, byte_stride, where=where).tobytes()
    raise _fail(f"unknown meshopt mode {mode!r}; expected one of {MODES!r}", where)


def _extension_int(extension: Mapping[str, Any], key: str, *, where: str, default: int | None = None) -> int:
    value = extension.get(key, default)
    if value is None:
        raise _fail(f"required property {key!r} is missing", where)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise _fail(f"property {key!r} must be a non-negative integer, got {value!r}", f"{where}/{key}")
    return value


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

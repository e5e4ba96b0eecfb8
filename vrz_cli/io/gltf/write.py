"""glTF 2.0 writing: a GLB builder and encoder, with numpy as the only dependency.

The conventions are those of :mod:`vrz_cli.io.gltf.read`: Y up, metres,
right-handed, quaternions **x, y, z, w**, numpy matrices ``[row, column]``
for column vectors (written column-major), animation times in **seconds**.

vrz writes its own GLB instead of using pygltflib: it needs full control of
accessor ``min``/``max``, of buffer-view alignment and of byte-identical,
deterministic JSON, which a generic object model does not give. It also keeps
the package free of one more dependency for a format whose container is a
few hundred lines of code.
"""

from __future__ import annotations

import json
import logging
import math
import os
import struct
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.io.gltf.read import (
    CHUNK_TYPE_BIN,
    CHUNK_TYPE_JSON,
    COMPONENT_DTYPES,
    GLB_HEADER_BYTES,
    GLB_MAGIC,
    GLB_VERSION,
    MATRIX_SIZES,
    TYPE_COMPONENT_COUNTS,
    align4,
)

logger = logging.getLogger(__name__)

__all__ = [
    "ARRAY_BUFFER",
    "ELEMENT_ARRAY_BUFFER",
    "AnimationChannel",
    "GltfBuilder",
    "dumps_json",
    "encode_glb",
]

ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

_DTYPE_COMPONENT = {dtype.newbyteorder("="): code for code, dtype in COMPONENT_DTYPES.items()}
_VECTOR_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}

ANIMATION_PATHS = ("translation", "rotation", "scale", "weights")
INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")

_NODE_FIELDS = frozenset(
    {"name", "children", "mesh", "skin", "camera", "matrix", "translation", "rotation", "scale", "weights", "extras", "extensions"}
)


def _json_value(value: Any, *, what: str) -> Any:
    """Plain JSON data from numpy arrays and scalars; non-finite floats are refused."""
    if isinstance(value, np.ndarray):
        return _json_value(value.tolist(), what=what)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            raise BadDataError(f"{what} holds a non-finite number {number!r}; glTF JSON cannot store it")
        return number
    if isinstance(value, str) or value is None:
        return value
    if isinstance(value, Mapping):
        return {str(key): _json_value(item, what=what) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_value(item, what=what) for item in value]
    raise BadDataError(f"{what} holds {value!r} of type {type(value).__name__}, which is not JSON data")


def dumps_json(document: Mapping[str, Any]) -> bytes:
    """Deterministic UTF-8 JSON: sorted keys, compact separators, shortest round-trip floats.

    Python's ``json`` writes floats with ``float.__repr__``, the shortest text
    that parses back to the same double, so equal documents give equal bytes.
    """
    try:
        text = json.dumps(document, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    except ValueError as error:
        raise BadDataError(f"glTF JSON holds a non-finite number: {error}") from None
    return text.encode("utf-8")


def encode_glb(document: Mapping[str, Any], binary: bytes | None = None) -> bytes:
    """A GLB container from a glTF JSON document and its BIN chunk payload.

    The JSON chunk is padded with spaces and the BIN chunk with zeros to a
    multiple of 4 bytes, as the GLB specification requires. ``binary=None`` or
    empty bytes writes no BIN chunk.
    """
    json_bytes = dumps_json(document)
    json_bytes += b" " * (align4(len(json_bytes)) - len(json_bytes))
    chunks = [struct.pack("<II", len(json_bytes), CHUNK_TYPE_JSON), json_bytes]
    if binary:
        binary_bytes = bytes(binary) + b"\0" * (align4(len(binary)) - len(binary))
        chunks += [struct.pack("<II", len(binary_bytes), CHUNK_TYPE_BIN), binary_bytes]
    body = b"".join(chunks)
    return struct.pack("<4sII", GLB_MAGIC, GLB_VERSION, GLB_HEADER_BYTES + len(body)) + body


@dataclass(frozen=True)
class AnimationChannel:
    """One animation sampler plus the node property it drives.

    ``input`` and ``output`` are accessor indices (times in seconds, values);
    made by :meth:`GltfBuilder.add_sampler_channel`.
    """

    input: int
    output: int
    node: int
    path: str
    interpolation: str = "LINEAR"


class GltfBuilder:
    """Accumulates one binary buffer and a glTF 2.0 JSON document, then writes a GLB.

    Every ``add_*`` method returns the index of the object it created in its
    top-level glTF array. Arrays go into the single buffer, each in its own
    buffer view starting on a 4-byte boundary. Input arrays are cast to the
    glTF component types: float64 becomes float32.
    """

    def __init__(self) -> None:
        self._arrays: dict[str, list[dict[str, Any]]] = {
            name: []
            for name in (
                "accessors",
                "animations",
                "bufferViews",
                "images",
                "materials",
                "meshes",
                "nodes",
                "samplers",
                "scenes",
                "skins",
                "textures",
            )
        }
        self._binary = bytearray()
        # Accessor bounds are computed for every accessor but written only
        # where glTF requires them or where the caller asked for them.
        self._accessor_bounds: list[tuple[list[float], list[float]] | None] = []
        self._accessor_bounds_mode: list[bool | None] = []
        self._time_accessors: dict[bytes, int] = {}
        self._default_scene: int | None = None
        self._extensions_used: set[str] = set()
        self._extensions_required: set[str] = set()
        self._root_extras: Any = None

    # -- binary data -------------------------------------------------------

    def add_buffer_view(self, payload: bytes, *, target: int | None = None, byte_stride: int | None = None, name: str | None = None) -> int:
        """Append ``payload`` to the buffer on a 4-byte boundary and describe it by a buffer view."""
        if len(payload) == 0:
            raise BadDataError(f"refusing to write an empty buffer view (name {name!r}); glTF needs byteLength >= 1")
        if target not in (None, ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER):
            raise UsageError(f"buffer view target must be {ARRAY_BUFFER}, {ELEMENT_ARRAY_BUFFER} or None, got {target!r}")
        self._binary += b"\0" * (align4(len(self._binary)) - len(self._binary))
        view: dict[str, Any] = {"buffer": 0, "byteLength": len(payload)}
        if self._binary:
            view["byteOffset"] = len(self._binary)
        if byte_stride is not None:
            view["byteStride"] = int(byte_stride)
        if target is not None:
            view["target"] = int(target)
        if name is not None:
            view["name"] = name
        self._binary += payload
        self._arrays["bufferViews"].append(view)
        return len(self._arrays["bufferViews"]) - 1

    def add_accessor(
        self,
        values: np.ndarray,
        *,
        kind: str | None = None,
        target: int | None = None,
        normalized: bool = False,
        min_max: bool | None = None,
        component_type: int | None = None,
        name: str | None = None,
        sparse: bool = False,
        base: np.ndarray | None = None,
    ) -> int:
        """Store ``values`` in a new buffer view and describe them by an accessor.

        The accessor ``type`` comes from the shape: ``(N,)`` SCALAR, ``(N, 2…4)``
        VEC2…VEC4, ``(N, n, n)`` MATn (numpy ``[row, column]`` matrices for
        column vectors, written column-major). ``kind`` names the type
        explicitly; with ``kind="MAT4"`` an ``(N, 16)`` array is taken as
        already column-major. ``componentType`` comes from the dtype
        (float32, uint8, uint16, uint32, int8, int16; float64 is cast to
        float32) unless ``component_type`` is given; integer values must fit it.

        ``target`` is :data:`ARRAY_BUFFER` for vertex attributes (each element
        is padded to 4 bytes and ``byteStride`` set when needed) or
        :data:`ELEMENT_ARRAY_BUFFER` for indices. ``min_max``: ``None`` writes
        ``min``/``max`` only where glTF requires them (POSITION attributes and
        morph targets, animation sampler inputs), ``True`` always, ``False``
        never (for deliberately incomplete test files).

        ``sparse=True`` stores only the elements that differ from ``base``
        (same shape), which is written as a dense buffer view; without a
        ``base`` the base is all zeros and takes no space, which suits
        morph-target deltas. The builder finds the differing elements itself.
        """
        if base is not None and not sparse:
            raise UsageError("base is only used by sparse accessors (sparse=True)")
        accessor_type, stored = self._prepare_values(values, kind=kind, target=target, component_type=component_type, normalized=normalized)
        if sparse:
            accessor = self._sparse_fields(stored, accessor_type, base, target=target, normalized=normalized)
        else:
            payload, byte_stride = _encode_elements(stored, accessor_type, vertex_attribute=target == ARRAY_BUFFER)
            view = self.add_buffer_view(payload, target=target, byte_stride=byte_stride)
            accessor = {"bufferView": view, **_accessor_fields(stored, accessor_type)}
        return self._append_accessor(accessor, stored, accessor_type, normalized=normalized, name=name, min_max=min_max)

    def _sparse_fields(self, stored: np.ndarray, accessor_type: str, base: np.ndarray | None, *, target: int | None,
                       normalized: bool) -> dict[str, Any]:
        """The fields of a sparse accessor of ``stored`` over ``base`` (zeros when None), its buffer views added."""
        accessor = _accessor_fields(stored, accessor_type)
        if base is not None:
            base_type, stored_base = self._prepare_values(
                base, kind=accessor_type, target=target, component_type=accessor["componentType"], normalized=normalized
            )
            if stored_base.shape != stored.shape:
                raise BadDataError(f"sparse accessor base has shape {stored_base.shape!r}, values have {stored.shape!r}")
            payload, byte_stride = _encode_elements(stored_base, base_type, vertex_attribute=target == ARRAY_BUFFER)
            accessor["bufferView"] = self.add_buffer_view(payload, target=target, byte_stride=byte_stride)
        else:
            stored_base = np.zeros_like(stored)
        differs = np.any((stored != stored_base).reshape(len(stored), -1), axis=1)
        indices = np.flatnonzero(differs)
        if len(indices):
            index_type = 5121 if len(stored) <= 0x100 else 5123 if len(stored) <= 0x10000 else 5125
            index_bytes = indices.astype(COMPONENT_DTYPES[index_type]).tobytes()
            value_bytes, _ = _encode_elements(stored[indices], accessor_type, vertex_attribute=False)
            accessor["sparse"] = {
                "count": int(len(indices)),
                "indices": {"bufferView": self.add_buffer_view(index_bytes), "componentType": index_type},
                "values": {"bufferView": self.add_buffer_view(value_bytes)},
            }
        return accessor

    def _append_accessor(self, accessor: dict[str, Any], stored: np.ndarray, accessor_type: str, *, normalized: bool,
                         name: str | None, min_max: bool | None) -> int:
        """Add the optional fields to ``accessor``, store it with the bounds of ``stored``; its index."""
        if normalized:
            accessor["normalized"] = True
        if name is not None:
            accessor["name"] = name
        self._arrays["accessors"].append(accessor)
        self._accessor_bounds.append(_bounds(stored, accessor_type))
        self._accessor_bounds_mode.append(min_max)
        return len(self._arrays["accessors"]) - 1

    def _prepare_values(
        self, values: np.ndarray, *, kind: str | None, target: int | None, component_type: int | None, normalized: bool
    ) -> tuple[str, np.ndarray]:
        """The accessor type and the values cast to their component type, (N, components…)."""
        values = np.asarray(values)
        if values.ndim == 0 or values.shape[0] == 0 or values.size == 0:
            raise BadDataError(f"an accessor needs at least one element, got shape {values.shape!r}")
        accessor_type = _infer_type(values.shape, kind)
        if accessor_type in MATRIX_SIZES and values.ndim == 2:
            # (N, n*n) rows are already column-major; keep them in the
            # [row, column] layout used everywhere else until encoding.
            size = MATRIX_SIZES[accessor_type]
            values = values.reshape(len(values), size, size).transpose(0, 2, 1)
        if target == ELEMENT_ARRAY_BUFFER:
            if accessor_type != "SCALAR":
                raise BadDataError(f"index data must be SCALAR, got shape {values.shape!r}")
            if normalized:
                raise BadDataError("index data cannot be normalized")
            if component_type is None and values.dtype.kind in "iu":
                largest = int(values.max()) if values.size else 0
                component_type = 5121 if largest < 0xFF else 5123 if largest < 0xFFFF else 5125
        if component_type is None:
            component_type = _component_from_dtype(values.dtype)
        if component_type not in COMPONENT_DTYPES:
            raise UsageError(f"unknown glTF componentType {component_type!r}")
        dtype = COMPONENT_DTYPES[component_type]
        if component_type == 5125 and target != ELEMENT_ARRAY_BUFFER:
            raise BadDataError("componentType UNSIGNED_INT (5125) is allowed only for index data (target=34963)")
        if normalized and dtype.kind == "f":
            raise BadDataError("normalized accessors need integer components, got float32")
        if target == ELEMENT_ARRAY_BUFFER and dtype.kind != "u":
            raise BadDataError(f"index data must be unsigned, got {dtype.name!r}")
        if accessor_type in MATRIX_SIZES and dtype.kind != "f":
            raise BadDataError(f"matrix accessors are written as float32 only, got {dtype.name!r}")
        return accessor_type, _cast_values(values, dtype)

    # -- document objects --------------------------------------------------

    def _append(self, array: str, item: dict[str, Any]) -> int:
        self._arrays[array].append(item)
        return len(self._arrays[array]) - 1

    def add_node(self, **fields: Any) -> int:
        """A node from glTF node properties (``name``, ``children``, ``mesh``, ``skin``,
        ``translation``, ``rotation`` x y z w, ``scale``, ``matrix`` column-major, ``weights``, ``extras``)."""
        unknown = sorted(set(fields) - _NODE_FIELDS)
        if unknown:
            raise UsageError(f"unknown glTF node properties {unknown!r}")
        node = {key: _json_value(value, what=f"node property {key!r}") for key, value in fields.items() if value is not None}
        return self._append("nodes", node)

    def add_children(self, parent: int, children: Iterable[int]) -> None:
        """Append ``children`` to the ``children`` list of node ``parent``."""
        node = self._node(parent)
        existing = node.setdefault("children", [])
        for child in children:
            child = int(child)
            self._node(child)
            if child == parent or child in existing:
                raise BadDataError(f"node {child!r} cannot be added as a child of node {parent!r} twice or to itself")
            existing.append(child)

    def _node(self, index: int) -> dict[str, Any]:
        nodes = self._arrays["nodes"]
        if not 0 <= int(index) < len(nodes):
            raise UsageError(f"node index {index!r} out of range ({len(nodes)} nodes)")
        return nodes[int(index)]

    def add_mesh(
        self,
        primitives: Sequence[Mapping[str, Any]],
        name: str | None = None,
        weights: Sequence[float] | np.ndarray | None = None,
        extras: Any = None,
    ) -> int:
        """A mesh from primitive dicts (``attributes``, ``indices``, ``material``, ``mode``, ``targets``).

        ``weights`` are the default morph weights, one per morph target.
        Morph-target names conventionally go to ``extras={"targetNames": [...]}``.
        """
        if not primitives:
            raise BadDataError(f"mesh {name!r} has no primitives")
        mesh: dict[str, Any] = {"primitives": []}
        for number, primitive in enumerate(primitives):
            converted = _json_value(dict(primitive), what=f"mesh {name!r} primitive {number}")
            if not converted.get("attributes"):
                raise BadDataError(f"mesh {name!r} primitive {number} has no attributes")
            mesh["primitives"].append(converted)
        target_counts = {len(primitive.get("targets", ())) for primitive in mesh["primitives"]}
        if len(target_counts) > 1:
            raise BadDataError(f"mesh {name!r} primitives have different morph target counts {sorted(target_counts)!r}")
        if weights is not None:
            weights = _json_value(np.asarray(weights, dtype=np.float64).reshape(-1), what=f"mesh {name!r} weights")
            target_count = target_counts.pop()
            if len(weights) != target_count:
                raise BadDataError(f"mesh {name!r} has {len(weights)} default weights for {target_count} morph targets")
            mesh["weights"] = weights
        if name is not None:
            mesh["name"] = name
        if extras is not None:
            mesh["extras"] = _json_value(extras, what=f"mesh {name!r} extras")
        return self._append("meshes", mesh)

    def add_skin(
        self,
        joints: Sequence[int],
        inverse_bind_matrices: np.ndarray,
        skeleton: int | None = None,
        name: str | None = None,
    ) -> int:
        """A skin over node indices ``joints``.

        ``inverse_bind_matrices`` (J, 4, 4) map model space to each joint's
        bind-pose local space, ``[row, column]`` matrices for column vectors;
        they are written column-major as glTF requires.
        """
        joints = [int(joint) for joint in joints]
        matrices = np.asarray(inverse_bind_matrices, dtype=np.float64)
        if matrices.shape != (len(joints), 4, 4):
            raise BadDataError(f"skin {name!r} has {len(joints)} joints but inverse bind matrices of shape {matrices.shape!r}")
        if len(set(joints)) != len(joints):
            raise BadDataError(f"skin {name!r} lists a joint twice: {joints!r}")
        for joint in joints:
            self._node(joint)
        skin: dict[str, Any] = {"joints": joints, "inverseBindMatrices": self.add_accessor(matrices)}
        if skeleton is not None:
            skin["skeleton"] = int(skeleton)
        if name is not None:
            skin["name"] = name
        return self._append("skins", skin)

    def add_sampler_channel(
        self,
        times_seconds: np.ndarray,
        values: np.ndarray,
        node: int,
        path: str,
        interpolation: str = "LINEAR",
    ) -> AnimationChannel:
        """Accessors for one animation sampler; pass the result to :meth:`add_animation`.

        ``times_seconds`` (K,) must be strictly increasing and non-negative.
        ``values`` are (K, 3) for translation and scale, (K, 4) x y z w for
        rotation (normalised here), (K, T) for the weights of T morph
        targets. CUBICSPLINE takes 3K rows: in-tangent, value, out-tangent per
        key. Identical time arrays share one accessor.
        """
        if path not in ANIMATION_PATHS:
            raise UsageError(f"animation path must be one of {ANIMATION_PATHS!r}, got {path!r}")
        if interpolation not in INTERPOLATIONS:
            raise UsageError(f"interpolation must be one of {INTERPOLATIONS!r}, got {interpolation!r}")
        self._node(node)
        times = np.asarray(times_seconds, dtype=np.float64).reshape(-1)
        if times.size == 0:
            raise BadDataError(f"animation channel for node {node!r} {path!r} has no keys")
        if not np.all(np.isfinite(times)) or times.min() < 0.0:
            raise BadDataError(f"animation times must be finite and >= 0 s, got min {times.min()!r}")
        times32 = times.astype(np.float32)
        if np.any(np.diff(times32) <= 0.0):
            first = int(np.flatnonzero(np.diff(times32) <= 0.0)[0])
            raise BadDataError(
                f"animation times must be strictly increasing as float32, key {first + 1} is {float(times32[first + 1])!r} "
                f"after {float(times32[first])!r}"
            )
        width = {"translation": 3, "scale": 3, "rotation": 4}.get(path)
        values = np.asarray(values, dtype=np.float64)
        if path == "weights" and values.ndim == 1:
            values = values[:, None]
        rows = 3 * len(times) if interpolation == "CUBICSPLINE" else len(times)
        if values.ndim != 2 or values.shape[0] != rows or (width is not None and values.shape[1] != width):
            expected = f"({rows}, {width if width is not None else 'targets'})"
            raise BadDataError(f"animation {path!r} values have shape {values.shape!r}, expected {expected}")
        if path == "rotation":
            norms = np.linalg.norm(values, axis=1, keepdims=True)
            if np.any(norms == 0.0):
                raise BadDataError("animation rotation values contain a zero quaternion")
            values = values / norms
        key = times32.tobytes()
        input_accessor = self._time_accessors.get(key)
        if input_accessor is None:
            input_accessor = self.add_accessor(times32)
            self._time_accessors[key] = input_accessor
        output_values = values.reshape(-1) if path == "weights" else values
        output_accessor = self.add_accessor(output_values.astype(np.float32))
        return AnimationChannel(input_accessor, output_accessor, int(node), path, interpolation)

    def add_animation(self, name: str | None, channels: Sequence[AnimationChannel]) -> int:
        """An animation made of the given channels, one sampler each."""
        if not channels:
            raise BadDataError(f"animation {name!r} has no channels")
        seen: set[tuple[int, str]] = set()
        animation: dict[str, Any] = {"channels": [], "samplers": []}
        for channel in channels:
            if (channel.node, channel.path) in seen:
                raise BadDataError(f"animation {name!r} drives node {channel.node!r} {channel.path!r} twice")
            seen.add((channel.node, channel.path))
            animation["samplers"].append({"input": channel.input, "output": channel.output, "interpolation": channel.interpolation})
            animation["channels"].append({"sampler": len(animation["samplers"]) - 1, "target": {"node": channel.node, "path": channel.path}})
        if name is not None:
            animation["name"] = name
        return self._append("animations", animation)

    def add_material(
        self,
        name: str | None = None,
        *,
        base_color_factor: Sequence[float] | None = None,
        base_color_texture: int | None = None,
        base_color_tex_coord: int = 0,
        metallic_factor: float | None = None,
        roughness_factor: float | None = None,
        emissive_factor: Sequence[float] | None = None,
        double_sided: bool | None = None,
        alpha_mode: str | None = None,
        alpha_cutoff: float | None = None,
        extensions: Mapping[str, Any] | None = None,
        extras: Any = None,
    ) -> int:
        """A metallic-roughness material; ``base_color_factor`` is linear RGBA."""
        pbr: dict[str, Any] = {}
        if base_color_factor is not None:
            pbr["baseColorFactor"] = _json_value(list(base_color_factor), what="baseColorFactor")
        if base_color_texture is not None:
            pbr["baseColorTexture"] = {"index": int(base_color_texture)}
            if base_color_tex_coord:
                pbr["baseColorTexture"]["texCoord"] = int(base_color_tex_coord)
        if metallic_factor is not None:
            pbr["metallicFactor"] = float(metallic_factor)
        if roughness_factor is not None:
            pbr["roughnessFactor"] = float(roughness_factor)
        material: dict[str, Any] = {}
        if pbr:
            material["pbrMetallicRoughness"] = pbr
        if emissive_factor is not None:
            material["emissiveFactor"] = _json_value(list(emissive_factor), what="emissiveFactor")
        if double_sided is not None:
            material["doubleSided"] = bool(double_sided)
        if alpha_mode is not None:
            if alpha_mode not in ("OPAQUE", "MASK", "BLEND"):
                raise UsageError(f"alpha_mode must be OPAQUE, MASK or BLEND, got {alpha_mode!r}")
            material["alphaMode"] = alpha_mode
        if alpha_cutoff is not None:
            material["alphaCutoff"] = float(alpha_cutoff)
        if extensions:
            material["extensions"] = _json_value(dict(extensions), what="material extensions")
            self._extensions_used.update(material["extensions"])
        if name is not None:
            material["name"] = name
        if extras is not None:
            material["extras"] = _json_value(extras, what="material extras")
        return self._append("materials", material)

    def add_image_png(self, png_bytes: bytes, name: str | None = None) -> int:
        """An image stored in the buffer, ``image/png``."""
        png_bytes = bytes(png_bytes)
        if not png_bytes.startswith(PNG_SIGNATURE):
            raise BadDataError(f"image {name!r} is not PNG data (starts with {png_bytes[:8]!r})")
        image: dict[str, Any] = {"bufferView": self.add_buffer_view(png_bytes), "mimeType": "image/png"}
        if name is not None:
            image["name"] = name
        return self._append("images", image)

    def add_texture_sampler(self, *, mag_filter: int = 9729, min_filter: int = 9987, wrap_s: int = 10497, wrap_t: int = 10497) -> int:
        """A texture sampler; the defaults are linear, trilinear mipmapped, repeat."""
        return self._append("samplers", {"magFilter": int(mag_filter), "minFilter": int(min_filter), "wrapS": int(wrap_s), "wrapT": int(wrap_t)})

    def add_texture(self, source: int, *, sampler: int | None = None, name: str | None = None) -> int:
        """A texture reading image ``source`` through ``sampler``."""
        texture: dict[str, Any] = {"source": int(source)}
        if sampler is not None:
            texture["sampler"] = int(sampler)
        if name is not None:
            texture["name"] = name
        return self._append("textures", texture)

    def image_mime_type(self, image: int) -> str | None:
        """The ``mimeType`` of image ``image``."""
        return self._arrays["images"][image].get("mimeType")

    def set_texture_source_extension(self, texture: int, extension: str) -> None:
        """Move texture ``texture``'s ``source`` into ``extensions[extension]`` (e.g. ``EXT_texture_webp``), required."""
        item = self._arrays["textures"][texture]
        item.setdefault("extensions", {})[extension] = {"source": item.pop("source")}
        self.use_extension(extension, required=True)

    def add_scene(self, nodes: Sequence[int], name: str | None = None) -> int:
        """A scene with root ``nodes``; the first scene added becomes the default scene."""
        scene: dict[str, Any] = {"nodes": [int(node) for node in nodes]}
        if name is not None:
            scene["name"] = name
        index = self._append("scenes", scene)
        if self._default_scene is None:
            self._default_scene = index
        return index

    def set_extras(self, extras: Any, *, on: str | None = None, index: int | None = None) -> None:
        """Set ``extras`` of the document (``on=None``) or of ``<on>[index]``, e.g. ``on="nodes"``."""
        value = _json_value(extras, what="extras")
        if on is None:
            self._root_extras = value
            return
        items = self._arrays.get(on)
        if items is None or index is None or not 0 <= index < len(items):
            raise UsageError(f"no glTF object {on!r}[{index!r}] to attach extras to")
        items[index]["extras"] = value

    def use_extension(self, name: str, *, required: bool = False) -> None:
        """Declare an extension in ``extensionsUsed`` (and ``extensionsRequired``)."""
        self._extensions_used.add(name)
        if required:
            self._extensions_required.add(name)

    # -- output ------------------------------------------------------------

    def _accessors_needing_bounds(self) -> set[int]:
        required: set[int] = set()
        for mesh in self._arrays["meshes"]:
            for primitive in mesh["primitives"]:
                for attributes in [primitive.get("attributes", {}), *primitive.get("targets", ())]:
                    if "POSITION" in attributes:
                        required.add(int(attributes["POSITION"]))
        for animation in self._arrays["animations"]:
            required.update(int(sampler["input"]) for sampler in animation["samplers"])
        return required

    def to_json(self) -> dict[str, Any]:
        """The glTF JSON document (a fresh copy; editing it does not change the builder)."""
        from vrz_cli import __version__

        document: dict[str, Any] = {"asset": {"version": "2.0", "generator": f"vrz {__version__}"}}
        required_bounds = self._accessors_needing_bounds()
        for array_name, items in self._arrays.items():
            if not items:
                continue
            copied = json.loads(json.dumps(items))
            if array_name == "accessors":
                for index, accessor in enumerate(copied):
                    mode = self._accessor_bounds_mode[index]
                    bounds = self._accessor_bounds[index]
                    if bounds is not None and (mode is True or (mode is None and index in required_bounds)):
                        accessor["min"], accessor["max"] = list(bounds[0]), list(bounds[1])
            document[array_name] = copied
        if self._binary:
            document["buffers"] = [{"byteLength": len(self._binary)}]
        if self._default_scene is not None:
            document["scene"] = self._default_scene
        if self._extensions_used:
            document["extensionsUsed"] = sorted(self._extensions_used)
        if self._extensions_required:
            document["extensionsRequired"] = sorted(self._extensions_required)
        if self._root_extras is not None:
            document["extras"] = json.loads(json.dumps(self._root_extras))
        return document

    @property
    def binary(self) -> bytes:
        """The buffer's bytes as they go into the GLB BIN chunk (before padding)."""
        return bytes(self._binary)

    def to_glb(self, *, compress: str = "none") -> bytes:
        """The GLB file; identical builder input gives byte-identical output.

        ``compress="meshopt"`` writes the buffer views with
        ``EXT_meshopt_compression`` (:func:`vrz_cli.io.gltf.meshopt.compress_document`).
        """
        if compress == "meshopt":
            from vrz_cli.io.gltf.meshopt import compress_document

            return encode_glb(*compress_document(self.to_json(), bytes(self._binary)))
        if compress != "none":
            raise UsageError(f"compress must be 'none' or 'meshopt', got {compress!r}", parameters=("compress",))
        return encode_glb(self.to_json(), bytes(self._binary))

    def write_glb(self, path: str | os.PathLike) -> Path:
        """Write the GLB atomically: a temporary file in the same folder, then ``os.replace``."""
        from vrz_cli.io.atomic import write_bytes

        destination = Path(path)
        glb = self.to_glb()
        write_bytes(destination, glb)
        logger.debug("wrote %s (%d bytes)", destination, len(glb))
        return destination


def _infer_type(shape: tuple[int, ...], kind: str | None) -> str:
    if len(shape) == 1:
        inferred = "SCALAR"
    elif len(shape) == 2 and shape[1] in _VECTOR_TYPES:
        inferred = _VECTOR_TYPES[shape[1]]
    elif len(shape) == 3 and shape[1] == shape[2] and shape[1] in (2, 3, 4):
        inferred = f"MAT{shape[1]}"
    else:
        inferred = None
    if kind is None:
        if inferred is None:
            raise BadDataError(f"cannot store an array of shape {shape!r} in a glTF accessor")
        return inferred
    if kind not in TYPE_COMPONENT_COUNTS:
        raise UsageError(f"unknown glTF accessor type {kind!r}")
    if kind == inferred:
        return kind
    if kind in MATRIX_SIZES and len(shape) == 2 and shape[1] == TYPE_COMPONENT_COUNTS[kind]:
        return kind
    raise BadDataError(f"an array of shape {shape!r} cannot be a glTF {kind} accessor")


def _component_from_dtype(dtype: np.dtype) -> int:
    if dtype.kind == "f":
        return 5126
    native = dtype.newbyteorder("=")
    if native in _DTYPE_COMPONENT and native.kind in "iu":
        return _DTYPE_COMPONENT[native]
    raise BadDataError(f"no glTF componentType for dtype {dtype.name!r}; pass component_type or cast the array")


def _cast_values(values: np.ndarray, dtype: np.dtype) -> np.ndarray:
    if dtype.kind == "f":
        stored = values.astype(dtype)
        if not np.all(np.isfinite(stored)):
            raise BadDataError(f"accessor values must be finite as float32, got {values[~np.isfinite(stored)][:3].tolist()!r}")
        return np.ascontiguousarray(stored)
    if values.dtype.kind == "f" and not np.all(values == np.round(values)):
        raise BadDataError(f"values for an integer accessor ({dtype.name}) must be whole numbers")
    if values.dtype.kind not in "iuf" and values.dtype.kind != "b":
        raise BadDataError(f"cannot store dtype {values.dtype.name!r} as {dtype.name!r}")
    limits = np.iinfo(dtype)
    low, high = values.min(), values.max()
    if low < limits.min or high > limits.max:
        raise BadDataError(f"values from {low!r} to {high!r} do not fit componentType {dtype.name!r}")
    return np.ascontiguousarray(values.astype(dtype))


def _accessor_fields(stored: np.ndarray, accessor_type: str) -> dict[str, Any]:
    """``componentType``, ``count`` and ``type`` of an accessor for values cast by ``_prepare_values``."""
    return {"componentType": _DTYPE_COMPONENT[stored.dtype.newbyteorder("=")], "count": int(stored.shape[0]), "type": accessor_type}


def _bounds(stored: np.ndarray, accessor_type: str) -> tuple[list[float], list[float]]:
    """Per-component min and max in glTF component order (matrices column-major)."""
    if accessor_type in MATRIX_SIZES:
        flat = stored.transpose(0, 2, 1).reshape(len(stored), -1)
    else:
        flat = stored.reshape(len(stored), -1)
    lows, highs = flat.min(axis=0), flat.max(axis=0)
    if stored.dtype.kind == "f":
        return [float(value) for value in lows], [float(value) for value in highs]
    return [int(value) for value in lows], [int(value) for value in highs]


def _encode_elements(stored: np.ndarray, accessor_type: str, *, vertex_attribute: bool) -> tuple[bytes, int | None]:
    """Little-endian element bytes and the byteStride to declare (None when tightly packed)."""
    if accessor_type in MATRIX_SIZES:
        column_major = np.ascontiguousarray(stored.transpose(0, 2, 1)).reshape(len(stored), -1)
        return column_major.astype(stored.dtype.newbyteorder("<")).tobytes(), None
    rows = stored.reshape(len(stored), -1).astype(stored.dtype.newbyteorder("<"))
    element_bytes = rows.shape[1] * rows.dtype.itemsize
    if not vertex_attribute or element_bytes % 4 == 0:
        return rows.tobytes(), None
    # Vertex attribute elements must start on 4-byte boundaries, so short
    # elements (e.g. three int8 normals) get padding and an explicit stride.
    stride = align4(element_bytes)
    padded = np.zeros((len(rows), stride), dtype=np.uint8)
    padded[:, :element_bytes] = rows.view(np.uint8).reshape(len(rows), element_bytes)
    return padded.tobytes(), stride

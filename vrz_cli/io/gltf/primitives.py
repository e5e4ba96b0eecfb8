"""Mesh primitives of a glTF character: attributes, indices, morph targets, Draco, and merging into one mesh.

Primitives are read in glTF's space (metres, Y up, UV origin top left);
:func:`merge_primitives` places them in skel space at the bind pose with one
matrix ``G`` per skin and flips UVs to USD's ``st`` (origin bottom left).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np

from vrz_cli.errors import BadDataError, ParseError
from vrz_cli.io.gltf.fields import float_accessor, json_array, json_index, json_object
from vrz_cli.io.gltf.quantization import check_quantized_attribute
from vrz_cli.io.gltf.read import GltfDocument, json_pointer, pointer_token

logger = logging.getLogger(__name__)

__all__ = ["Primitive", "merge_primitives", "read_primitive", "target_names"]


@dataclass(eq=False)
class Primitive:
    points: np.ndarray
    normals: np.ndarray | None
    uvs: list[np.ndarray]
    joints: list[np.ndarray]
    weights: list[np.ndarray]
    triangles: np.ndarray
    targets: list[tuple[np.ndarray, np.ndarray | None]]
    material: int
    key: tuple


def _triangles_for_mode(mode: int, indices: np.ndarray, where: str) -> np.ndarray:
    if mode == 4:
        if len(indices) % 3:
            raise ParseError(f"TRIANGLES primitive has {len(indices)} indices, not a multiple of 3", where=where)
        return indices.reshape(-1, 3)
    if mode == 5:
        if len(indices) < 3:
            return np.zeros((0, 3), np.int64)
        first = np.arange(len(indices) - 2)
        even = first % 2 == 0
        # Every other strip triangle is reversed to keep the winding.
        corners = np.stack((indices[first], np.where(even, indices[first + 1], indices[first + 2]),
                            np.where(even, indices[first + 2], indices[first + 1])), axis=-1)
        return corners
    if mode == 6:
        if len(indices) < 3:
            return np.zeros((0, 3), np.int64)
        second = np.arange(1, len(indices) - 1)
        return np.stack((np.full(len(second), indices[0]), indices[second], indices[second + 1]), axis=-1)
    raise ParseError(f"primitive mode {mode!r} is not a triangle mode", where=where)


def _decode_draco(doc: GltfDocument, primitive: dict, where: str) -> dict[str, np.ndarray]:
    """Attributes and indices of a ``KHR_draco_mesh_compression`` primitive, decoded with DracoPy."""
    extension = json_object(primitive["extensions"]["KHR_draco_mesh_compression"], f"{where}/extensions/KHR_draco_mesh_compression")
    ext_where = f"{where}/extensions/KHR_draco_mesh_compression"
    try:
        import DracoPy
    except ImportError:
        raise BadDataError("Draco-compressed meshes (KHR_draco_mesh_compression) are unsupported here: "
                           "install the DracoPy package (pip install DracoPy) to decode them", where=ext_where) from None
    views = json_array(doc.json, "bufferViews", doc.source)
    view_index = json_index(extension.get("bufferView"), len(views), "bufferView", f"{ext_where}/bufferView")
    view = json_object(views[view_index], json_pointer(doc.source, "bufferViews", view_index))
    buffer_index = json_index(view.get("buffer"), len(doc.buffers), "buffer", json_pointer(doc.source, "bufferViews", view_index, "buffer"))
    buffer = doc.buffers[buffer_index]
    offset, length = view.get("byteOffset", 0), view.get("byteLength")
    if buffer is None or not isinstance(offset, int) or not isinstance(length, int) or offset < 0 or offset + length > len(buffer):
        raise ParseError("Draco bufferView lies outside its buffer", where=json_pointer(doc.source, "bufferViews", view_index))
    try:
        decoded = DracoPy.decode(bytes(buffer[offset: offset + length]))
    except Exception as error:  # DracoPy raises its own types and RuntimeError for corrupt data
        raise ParseError(f"Draco data does not decode: {error}", where=ext_where) from None
    result: dict[str, np.ndarray] = {}
    faces = getattr(decoded, "faces", None)
    if faces is not None:
        result["indices"] = np.asarray(faces, dtype=np.int64).reshape(-1)
    attributes = json_object(extension.get("attributes", {}), f"{ext_where}/attributes")
    accessors = json_array(doc.json, "accessors", doc.source)
    for semantic, unique_id in attributes.items():
        attribute = decoded.get_attribute_by_unique_id(unique_id) if isinstance(unique_id, int) else None
        if attribute is None:
            raise ParseError(f"Draco data has no attribute {unique_id!r} for {semantic}", where=f"{ext_where}/attributes/{semantic}")
        data = np.asarray(attribute["data"])
        accessor_index = primitive.get("attributes", {}).get(semantic)
        accessor = accessors[accessor_index] if isinstance(accessor_index, int) and 0 <= accessor_index < len(accessors) else {}
        if isinstance(accessor, dict) and accessor.get("normalized") and data.dtype.kind in "iu":
            data = data.astype(np.float64) / float(np.iinfo(data.dtype).max)
        result[semantic] = data.astype(np.float64) if data.dtype.kind == "f" or semantic.startswith("WEIGHTS") else data
    return result


def read_primitive(doc: GltfDocument, mesh_index: int, primitive_index: int, primitive: dict) -> Primitive | None:
    source = doc.source
    where = json_pointer(source, "meshes", mesh_index, "primitives", primitive_index)
    mode = primitive.get("mode", 4)
    if isinstance(mode, bool) or not isinstance(mode, int):
        raise ParseError(f"primitive mode must be an integer, got {mode!r}", where=f"{where}/mode")
    if mode in (0, 1, 2, 3):
        logger.warning("%s: primitive is points or lines (mode %d); skipped", where, mode)
        return None
    attributes = json_object(primitive.get("attributes"), f"{where}/attributes")
    if "POSITION" not in attributes:
        raise ParseError("primitive has no POSITION attribute", where=f"{where}/attributes")
    accessors = json_array(doc.json, "accessors", source)
    draco = None
    if isinstance(primitive.get("extensions"), dict) and "KHR_draco_mesh_compression" in primitive["extensions"]:
        draco = _decode_draco(doc, primitive, where)
    for semantic, accessor_index in attributes.items():
        accessor_index = json_index(accessor_index, len(accessors), "accessor", f"{where}/attributes/{pointer_token(semantic)}")
        check_quantized_attribute(semantic, _accessor_header(doc, accessor_index), where=json_pointer(source, "accessors", accessor_index))

    def attribute(semantic: str, components: int) -> np.ndarray:
        if draco is not None and semantic in draco:
            values = np.asarray(draco[semantic], dtype=np.float64).reshape(len(draco[semantic]), -1)
            if values.shape[1] != components or not np.all(np.isfinite(values)):
                raise BadDataError(f"decoded Draco {semantic} has shape {values.shape!r} or non-finite values", where=f"{where}/attributes/{semantic}")
            return values
        return float_accessor(doc, attributes[semantic], f"{where}/attributes/{semantic}", components)

    points = attribute("POSITION", 3)
    count = len(points)
    if draco is None and "POSITION" in attributes:
        position_accessor = accessors[attributes["POSITION"]]
        if isinstance(position_accessor, dict) and position_accessor.get("count") != count:
            raise ParseError("POSITION count does not match its data", where=json_pointer(source, "accessors", attributes["POSITION"]))

    def same_count(values: np.ndarray, semantic: str) -> np.ndarray:
        if len(values) != count:
            raise ParseError(f"{semantic} has {len(values)} elements, POSITION has {count}", where=f"{where}/attributes/{semantic}")
        return values

    normals = same_count(attribute("NORMAL", 3), "NORMAL") if "NORMAL" in attributes else None
    uvs = []
    for set_index in range(8):
        semantic = f"TEXCOORD_{set_index}"
        if semantic not in attributes:
            break
        uvs.append(same_count(attribute(semantic, 2), semantic))
    joints, weights = [], []
    for set_index in range(8):
        joint_name, weight_name = f"JOINTS_{set_index}", f"WEIGHTS_{set_index}"
        if joint_name not in attributes and weight_name not in attributes:
            break
        if (joint_name in attributes) != (weight_name in attributes):
            raise ParseError(f"{joint_name} and {weight_name} must come together", where=f"{where}/attributes")
        joint_values = same_count(attribute(joint_name, 4), joint_name)
        if np.any(joint_values < 0) or np.any(joint_values != np.round(joint_values)):
            raise ParseError(f"{joint_name} holds values that are not joint indices", where=f"{where}/attributes/{joint_name}")
        joints.append(joint_values.astype(np.int64))
        weights.append(same_count(attribute(weight_name, 4), weight_name))
    if draco is not None and "indices" in draco:
        indices = draco["indices"]
    elif "indices" in primitive:
        index_values = float_accessor(doc, primitive["indices"], f"{where}/indices", 1)
        indices = index_values.astype(np.int64)
    else:
        indices = np.arange(count, dtype=np.int64)
    if len(indices) and (indices.min() < 0 or indices.max() >= count):
        raise ParseError(f"index {int(indices.max())} is out of range for {count} vertices", where=f"{where}/indices")
    triangles = _triangles_for_mode(mode, indices, where)
    targets = []
    raw_targets = primitive.get("targets", [])
    if not isinstance(raw_targets, list):
        raise ParseError("primitive targets must be an array", where=f"{where}/targets")
    for target_index, target in enumerate(raw_targets):
        target = json_object(target, f"{where}/targets/{target_index}")
        for semantic, accessor_index in target.items():
            accessor_index = json_index(accessor_index, len(accessors), "accessor",
                                        f"{where}/targets/{target_index}/{pointer_token(semantic)}")
            check_quantized_attribute(semantic, _accessor_header(doc, accessor_index), morph_target=True,
                                      where=json_pointer(source, "accessors", accessor_index))

        def delta(semantic: str) -> np.ndarray | None:
            if semantic not in target:
                return None
            values = float_accessor(doc, target[semantic], f"{where}/targets/{target_index}/{semantic}", 3)
            if len(values) != count:
                raise ParseError(f"morph target {semantic} has {len(values)} elements for {count} vertices",
                                 where=f"{where}/targets/{target_index}/{semantic}")
            return values

        position_delta = delta("POSITION")
        targets.append((position_delta if position_delta is not None else np.zeros((count, 3)), delta("NORMAL")))
    material = primitive.get("material", -1)
    if material != -1:
        material = json_index(material, len(json_array(doc.json, "materials", source)), "material", f"{where}/material")
    key = tuple(sorted((name, value) for name, value in attributes.items())) + (("targets", repr(raw_targets)),)
    return Primitive(points, normals, uvs, joints, weights, triangles, targets, material, key if draco is None else (id(primitive),))


def _accessor_header(doc: GltfDocument, index: int) -> dict:
    """The accessor object with its ``componentType``, ``type`` and ``normalized`` checked for their JSON types."""
    where = json_pointer(doc.source, "accessors", index)
    accessor = json_object(json_array(doc.json, "accessors", doc.source)[index], where)
    component_type = accessor.get("componentType")
    if isinstance(component_type, bool) or not isinstance(component_type, int):
        raise ParseError(f"componentType must be an integer, got {component_type!r}", where=f"{where}/componentType")
    if not isinstance(accessor.get("type"), str):
        raise ParseError(f"accessor type must be a string, got {accessor.get('type')!r}", where=f"{where}/type")
    if not isinstance(accessor.get("normalized", False), bool):
        raise ParseError(f"'normalized' must be a boolean, got {accessor.get('normalized')!r}", where=f"{where}/normalized")
    return accessor


def _linear_and_normal(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    linear = matrix[:3, :3]
    determinant = np.linalg.det(linear)
    normal = np.linalg.inv(linear).T if abs(determinant) > 1e-300 else linear
    return linear, normal


def _unit(vectors: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return np.where(length > 0.0, vectors / np.where(length > 0.0, length, 1.0), 0.0)


def target_names(doc: GltfDocument, mesh: dict, count: int) -> list[str]:
    names = None
    extras = mesh.get("extras")
    if isinstance(extras, dict) and isinstance(extras.get("targetNames"), list):
        names = extras["targetNames"]
    else:
        for primitive in mesh.get("primitives", []):
            primitive_extras = primitive.get("extras") if isinstance(primitive, dict) else None
            if isinstance(primitive_extras, dict) and isinstance(primitive_extras.get("targetNames"), list):
                names = primitive_extras["targetNames"]
                break
    if names is None or len(names) != count or not all(isinstance(name, str) and name for name in names):
        if names is not None:
            logger.warning("%s: targetNames has %d entries for %d morph targets; using target_<i>", doc.source, len(names), count)
        return [f"target_{index}" for index in range(count)]
    return list(names)


def merge_primitives(doc: GltfDocument, primitives: list[Primitive], mesh_index: int, node_index: int, skin_index: int | None,
                      joint_map: np.ndarray | None, rigid_joint: int | None, geometry: np.ndarray,
                      max_influences: int) -> dict[str, Any]:
    """One mesh from a mesh node's primitives, in skel space at the bind pose."""
    from vrz_cli.core.skinning import normalize_influences

    source = doc.source
    groups: dict[tuple, int] = {}
    vertex_blocks: list[Primitive] = []
    starts: list[int] = []
    triangles, face_material_indices, materials = [], [], []
    total = 0
    for primitive in primitives:
        if primitive.key not in groups:
            groups[primitive.key] = len(vertex_blocks)
            vertex_blocks.append(primitive)
            starts.append(total)
            total += len(primitive.points)
        block = groups[primitive.key]
        triangles.append(primitive.triangles + starts[block])
        face_material_indices += [primitive.material] * len(primitive.triangles)
        materials.append(primitive.material)
    points = np.concatenate([block.points for block in vertex_blocks])
    linear, normal_matrix = _linear_and_normal(geometry)
    skel_points = points @ linear.T + geometry[:3, 3]
    if not np.all(np.isfinite(skel_points)):
        raise BadDataError("vertex positions overflow when placed in skel space (huge transforms)", where=json_pointer(source, "meshes", mesh_index))
    normals = None
    if all(block.normals is not None for block in vertex_blocks):
        normals = _unit(np.concatenate([block.normals for block in vertex_blocks]) @ normal_matrix.T)
    uv_sets = min(len(block.uvs) for block in vertex_blocks)
    # USD's st origin is bottom left, glTF's UV origin top left.
    uvs = [np.concatenate([block.uvs[set_index] for block in vertex_blocks]) * [1.0, -1.0] + [0.0, 1.0] for set_index in range(uv_sets)]
    where = json_pointer(source, "meshes", mesh_index)
    if skin_index is not None:
        set_count = min(len(block.joints) for block in vertex_blocks)
        if set_count == 0:
            raise ParseError(f"mesh node {node_index} has a skin but the mesh has no JOINTS_0/WEIGHTS_0", where=where)
        joint_sets = [np.concatenate([block.joints[i] for block in vertex_blocks]) for i in range(set_count)]
        weight_sets = [np.concatenate([block.weights[i] for block in vertex_blocks]) for i in range(set_count)]
        for joints, weights in zip(joint_sets, weight_sets):
            bad = (weights > 0.0) & (joints >= len(joint_map))
            if np.any(bad):
                raise ParseError(f"JOINTS value {int(joints[bad][0])} is out of range for the skin's {len(joint_map)} joints", where=where)
        try:
            skin_indices, skin_weights = normalize_influences(
                [np.where(w > 0.0, j, 0) for j, w in zip(joint_sets, weight_sets)], weight_sets, max_influences=max_influences)
        except BadDataError as error:
            raise BadDataError(error.message, where=where) from None
        joint_indices = joint_map[skin_indices].astype(np.int32)
        joint_weights = skin_weights
    else:
        joint_indices = np.full((total, 1), rigid_joint, dtype=np.int32)
        joint_weights = np.ones((total, 1), dtype=np.float32)
    target_count = len(vertex_blocks[0].targets)
    offsets = normal_offsets = None
    if target_count:
        offsets = np.concatenate([np.stack([t[0] for t in block.targets]) for block in vertex_blocks], axis=1) @ linear.T
        if any(t[1] is not None for block in vertex_blocks for t in block.targets):
            normal_offsets = np.concatenate(
                [np.stack([t[1] if t[1] is not None else np.zeros((len(block.points), 3)) for t in block.targets]) for block in vertex_blocks],
                axis=1) @ normal_matrix.T
    return {
        "points": skel_points,
        "normals": normals,
        "uvs": uvs,
        "triangles": np.concatenate(triangles).astype(np.int64),
        "face_material_indices": face_material_indices,
        "materials": materials,
        "joint_indices": joint_indices,
        "joint_weights": joint_weights,
        "offsets": offsets,
        "normal_offsets": normal_offsets,
    }

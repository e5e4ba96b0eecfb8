"""The ``import-character`` step: skinned glTF/GLB characters and VRM avatars into a layered asset.

The file is read into a pure-numpy :class:`Character` (:func:`read_character`)
and then written layer by layer through the asset's controllers:

* **skeleton**: one UsdSkel Skeleton at ``/<Root>/Skeleton`` from the union
  of all skins (RobotExpressive and the VALID avatars have one skin per mesh
  over the same joints), plus the VRM humanoid-bone nodes and the nodes that
  carry rigid meshes. Nodes between joints join the skeleton; nodes above the
  top joints (armatures, a scale on the root) are folded into the roots.
  Joints are ordered parents first; names are sanitised path tokens and the
  originals stay in ``hanim:sourceJointNames``. VRM files whose humanoid
  bones are plain nodes without a skin (``debug_robot.vrm``) get their
  skeleton from those nodes' hierarchy. H-Anim names come from the VRM
  humanoid map (VRM 0.x ``VRM.humanoid``, VRM 1.0 ``VRMC_vrm.humanoid``) or
  from a preset / mapping file; ``_tip`` sites sit at the leaf joints.
* **integument**: one UsdGeom Mesh per mesh node under ``/<Root>/Geometry``
  (primitives merged, materials as GeomSubsets), UsdPreviewSurface materials
  under ``/<Root>/Materials``, textures in ``<asset>/textures/`` and a
  thumbnail of each base colour map; morph targets as BlendShapes; a
  VisemeSetAPI mapping when the targets (or VRM expressions) look like
  visemes; LODs as the variant set ``lod``.
* **motion**: one SkelAnimation per glTF animation under ``/<Root>/Motion``,
  resampled onto the stage's time-code grid (one time code per frame).

Spaces and units. glTF is metres, Y up, right-handed; the stage keeps that
(``metersPerUnit = 1``, ``upAxis = Y``) and **skel space is glTF's scene
space**. Quaternions are x, y, z, w. UsdSkel skins with
``jointSkel · bindTransform⁻¹ · point`` and glTF with
``jointWorld · inverseBindMatrix · vertex``; points are written as
``G · vertex`` with one matrix ``G`` per skin and bind transforms
``G · inverseBindMatrix⁻¹``, which makes the two agree exactly, also when the
bind pose differs from the rest pose and when ``KHR_mesh_quantization``
hides the dequantisation in the inverse bind matrices. A uniform, constant
scale on a joint or above the roots (an armature's 100 or 0.01) is pushed
into the translations below it, because SkelAnimation stores scales as
half floats; the skinning is unchanged by that.

Time: glTF animation times are seconds; samples are authored at time codes
``0 … F-1`` with ``timeCodesPerSecond`` chosen so that every keyframe falls on
a frame (24, 25, 30, 48, 50, 60 or 120 fps, otherwise 60).

Bad input raises :class:`~vrz_cli.errors.ParseError` /
:class:`~vrz_cli.errors.BadDataError` whose ``where`` is
``<file>#/json/pointer``.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, ParseError, UsageError
from vrz_cli.io.gltf.codec import GltfDocument, accessor_array, read_gltf
from vrz_cli.usd.humanoid import Naming, Site, apply_humanoid_api, resolve_naming, site_names_for_tips, write_sites
from vrz_cli.usd.integument import GeometryLevel, MaterialData, SkinnedMesh, TextureData
from vrz_cli.core.skeleton import Skeleton, depth_levels, local_to_world_matrices, trs_matrices
from vrz_cli.usd.stage import Asset, StageSettings, make_identifier
from vrz_cli.usd.skel import MOTION_SCOPE, SKELETON_PRIM, decompose_matrices

logger = logging.getLogger(__name__)

__all__ = [
    "Character",
    "CharacterClip",
    "CharacterSkeleton",
    "ImportCharacterOptions",
    "ImportCharacterResult",
    "LodReport",
    "import_character",
    "read_character",
]

GEOMETRY_SCOPE = "Geometry"
MATERIALS_SCOPE = "Materials"
TEXTURES_FOLDER = "textures"
MAX_JOINTS = 1 << 20
FRAME_RATES = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0)
DEFAULT_FRAME_RATE = 60.0
THUMBNAIL_SIZE = 128
# Above this many joint samples (frames × joints, all clips) the motion layer is crate.
_USDC_THRESHOLD = 50_000
# Relative spread under which a scale counts as uniform / constant.
_UNIFORM_TOLERANCE = 1e-5
# LOD decimation is skipped for meshes this small; they are kept whole.
_MIN_LOD_TRIANGLES = 16
_HAUSDORFF_SAMPLES = 10_000

SUPPORTED_EXTENSIONS = frozenset({
    "KHR_mesh_quantization",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
    "EXT_texture_webp",
    "KHR_texture_transform",
    "KHR_materials_unlit",
    "KHR_materials_emissive_strength",
    "KHR_draco_mesh_compression",
    "VRM",
    "VRMC_vrm",
    "VRMC_springBone",
    "VRMC_materials_mtoon",
    "VRMC_node_constraint",
})

_WRAP_MODES = {33071: "clamp", 33648: "mirror", 10497: "repeat"}
_VRM_REQUIRED_BONES = {
    0: ("hips", "spine", "chest", "neck", "head", "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm",
        "rightLowerArm", "rightHand", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg", "rightLowerLeg",
        "rightFoot"),
    1: ("hips", "spine", "head", "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm", "rightLowerArm",
        "rightHand", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg", "rightLowerLeg", "rightFoot"),
}


# ---------------------------------------------------------------------------
# Options, results and the in-memory character


@dataclass(frozen=True)
class ImportCharacterOptions:
    """Options of ``vrz import-character``.

    ``convention``/``mapping_file``: H-Anim naming (preset name or TOML file);
    by default VRM files use their humanoid map and other files are detected.
    ``max_texture``: downscale textures whose longer side exceeds this many
    pixels. ``lod``: decimation ratios in (0, 1) for the ``lod`` variant set
    (e.g. ``(0.5, 0.2)``). ``uv``: ``"keep"`` or ``"auto"`` (xatlas UVs for
    meshes that have none). ``frames_per_second``: the time-code grid
    (default: the rate the keyframes fall on). ``layer_format``: motion layer
    ``usda``, ``usdc`` or ``auto``. ``max_influences``: joints kept per vertex.
    """

    convention: str | None = None
    mapping_file: str | None = None
    max_texture: int | None = None
    lod: tuple[float, ...] = ()
    uv: str = "keep"
    frames_per_second: float | None = None
    layer_format: str = "auto"
    max_influences: int = 8
    force: bool = False


@dataclass(frozen=True)
class LodReport:
    """One level of detail: ``triangles`` of ``source_triangles`` kept, the
    worst per-mesh Hausdorff distance to the full meshes (metres, bind pose)
    and the seconds it took."""

    name: str
    ratio: float
    triangles: int
    source_triangles: int
    hausdorff: float
    seconds: float


@dataclass(frozen=True)
class ImportCharacterResult:
    asset_path: Path
    joints: int
    meshes: int
    vertices: int
    triangles: int
    blend_shapes: int
    materials: int
    textures: int
    clips: tuple[str, ...]
    frames_per_second: float
    convention: str
    hanim_mapped: int
    viseme_sets: tuple[str, ...]
    lods: tuple[LodReport, ...] = ()


@dataclass(frozen=True)
class CharacterSkeleton:
    """The skeleton in skel space (= glTF scene space, metres).

    ``skeleton`` holds names, parents and the joint-local rest translation and
    rotation (x y z w) *after* uniform scales were pushed down;
    ``rest_scales`` (J, 3) is the joint-local scale that is left.
    ``bind_transforms`` (J, 4, 4) are skel-space column-vector matrices.
    ``nodes[i]`` is the glTF node of joint ``i``. ``tips`` are
    ``(joint, offset)`` end sites in the joint's frame.
    """

    skeleton: Skeleton
    rest_scales: np.ndarray
    bind_transforms: np.ndarray
    nodes: tuple[int, ...]
    naming: Naming
    tips: tuple[tuple[int, np.ndarray], ...]


@dataclass(frozen=True)
class CharacterClip:
    """One animation on the frame grid: ``translations`` (F, J, 3), ``rotations``
    (F, J, 4, x y z w), ``scales`` (F, J, 3) joint-local; ``blend_shape_weights``
    (F, S) for the character's blend-shape tokens (all meshes, in order)."""

    name: str
    source_name: str
    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray
    blend_shape_weights: np.ndarray | None

    @property
    def frame_count(self) -> int:
        return int(self.translations.shape[0])


@dataclass(frozen=True)
class ImageData:
    """One image to write into the asset: ``stem`` (file name without extension), bytes, MIME type."""

    stem: str
    data: bytes
    mime: str | None
    color_space: str
    file: str


@dataclass(frozen=True)
class VisemeMapping:
    """A VisemeSetAPI mapping: parallel viseme ``names``, blend-shape ``targets``, ``weights``."""

    vocabulary: str
    source: str
    names: tuple[str, ...]
    targets: tuple[str, ...]
    weights: tuple[float, ...]


@dataclass(frozen=True)
class Character:
    """Everything :func:`import_character` writes, as plain data."""

    source: str
    skeleton: CharacterSkeleton
    meshes: tuple[SkinnedMesh, ...]
    materials: tuple[MaterialData, ...]
    images: tuple[ImageData, ...]
    clips: tuple[CharacterClip, ...]
    frames_per_second: float
    visemes: Mapping[str, VisemeMapping] = field(default_factory=dict)
    expressions: Mapping[str, tuple[tuple[str, str, float], ...]] = field(default_factory=dict)

    @property
    def blend_shape_tokens(self) -> tuple[str, ...]:
        return tuple(token for mesh in self.meshes for token in mesh.blend_shape_names)


# ---------------------------------------------------------------------------
# Small JSON helpers: every fault names its JSON pointer


def _where(source: str, *parts: object) -> str:
    escaped = [str(part).replace("~", "~0").replace("/", "~1") for part in parts]
    return f"{source}#/" + "/".join(escaped)


def _array(document: Mapping[str, Any], name: str, source: str) -> list:
    value = document.get(name, [])
    if not isinstance(value, list):
        raise ParseError(f"{name!r} must be an array, got {type(value).__name__}", where=_where(source, name))
    return value


def _index(value: Any, length: int, what: str, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < length:
        raise ParseError(f"{what} index {value!r} is out of range ({length} {what}s)", where=where)
    return value


def _object(value: Any, where: str) -> dict:
    if not isinstance(value, dict):
        raise ParseError(f"expected a JSON object, got {type(value).__name__}", where=where)
    return value


def _numbers(value: Any, count: int, default: Sequence[float], where: str) -> np.ndarray:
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


def _float_accessor(doc: GltfDocument, index: Any, where: str, components: int | None = None) -> np.ndarray:
    """An accessor as float64, (N,) or (N, components); NaN and infinity are refused."""
    index = _index(index, len(_array(doc.json, "accessors", doc.source)), "accessor", where)
    values = np.asarray(accessor_array(doc, index), dtype=np.float64)
    accessor_where = _where(doc.source, "accessors", index)
    if components is not None:
        width = 1 if values.ndim == 1 else int(np.prod(values.shape[1:]))
        if width != components:
            raise ParseError(f"accessor has {width} components per element, expected {components}", where=accessor_where)
        values = values.reshape(len(values), components) if components > 1 else values.reshape(-1)
    if not np.all(np.isfinite(values)):
        bad = int(np.flatnonzero(~np.isfinite(values.reshape(len(values), -1)).all(axis=1))[0])
        raise BadDataError(f"accessor holds NaN or infinite values (element {bad})", where=accessor_where)
    return values


# ---------------------------------------------------------------------------
# Reading the document


def _load_document(path: Path) -> GltfDocument:
    from vrz_cli.io.gltf.meshopt import decode_meshopt_document

    doc = read_gltf(path)
    source = doc.source
    asset = doc.json.get("asset")
    if not isinstance(asset, dict) or not isinstance(asset.get("version"), str) or not asset["version"].startswith("2."):
        raise ParseError(f"not a glTF 2.0 document (asset.version is {asset.get('version') if isinstance(asset, dict) else asset!r})",
                         where=_where(source, "asset", "version"))
    required = doc.json.get("extensionsRequired", [])
    if not isinstance(required, list):
        raise ParseError("'extensionsRequired' must be an array", where=_where(source, "extensionsRequired"))
    for position, name in enumerate(required):
        if name not in SUPPORTED_EXTENSIONS:
            raise BadDataError(f"the file requires extension {name!r}, which vrz does not support",
                               where=_where(source, "extensionsRequired", position))
    return decode_meshopt_document(doc)


def _node_graph(doc: GltfDocument) -> tuple[list[dict], np.ndarray, list[int]]:
    """Nodes, the parent of each (-1 for roots) and all nodes in parents-first order."""
    source = doc.source
    nodes = _array(doc.json, "nodes", source)
    parents = np.full(len(nodes), -1, dtype=np.int64)
    for index, node in enumerate(nodes):
        node = _object(node, _where(source, "nodes", index))
        children = node.get("children", [])
        if not isinstance(children, list):
            raise ParseError("node children must be an array", where=_where(source, "nodes", index, "children"))
        for position, child in enumerate(children):
            child = _index(child, len(nodes), "node", _where(source, "nodes", index, "children", position))
            if parents[child] >= 0 or child == index:
                raise ParseError(f"node {child} has more than one parent (or is its own child)",
                                 where=_where(source, "nodes", index, "children", position))
            parents[child] = index
    order: list[int] = []
    scene_roots: list[int] = []
    for scene in _array(doc.json, "scenes", source):
        if isinstance(scene, dict) and isinstance(scene.get("nodes"), list):
            scene_roots += [node for node in scene["nodes"] if isinstance(node, int) and 0 <= node < len(nodes)]
    roots = list(dict.fromkeys([node for node in scene_roots if parents[node] < 0] + [i for i in range(len(nodes)) if parents[i] < 0]))
    seen = np.zeros(len(nodes), dtype=bool)
    stack = list(reversed(roots))
    while stack:
        index = stack.pop()
        if seen[index]:
            continue
        seen[index] = True
        order.append(index)
        stack.extend(reversed([child for child in nodes[index].get("children", [])]))
    if not np.all(seen):
        raise ParseError(f"node {int(np.flatnonzero(~seen)[0])} lies on a cycle of children", where=_where(source, "nodes"))
    return nodes, parents, order


def _node_trs(doc: GltfDocument, nodes: list[dict]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local translation (N, 3), rotation (N, 4, x y z w) and scale (N, 3) of every node."""
    source = doc.source
    count = len(nodes)
    translations = np.zeros((count, 3))
    rotations = np.tile(quat.IDENTITY, (count, 1))
    scales = np.ones((count, 3))
    for index, node in enumerate(nodes):
        if "matrix" in node:
            matrix = _numbers(node["matrix"], 16, (), _where(source, "nodes", index, "matrix")).reshape(4, 4).T
            translation, rotation, scale = decompose_matrices(matrix)
            if not np.allclose(trs_matrices(translation, rotation, scale), matrix, atol=1e-6 * max(1.0, np.abs(matrix).max())):
                logger.warning("%s: node %d has a sheared matrix; approximated by translation, rotation and scale", source, index)
            translations[index], rotations[index], scales[index] = translation, rotation, scale
            continue
        translations[index] = _numbers(node.get("translation"), 3, (0.0, 0.0, 0.0), _where(source, "nodes", index, "translation"))
        rotation = _numbers(node.get("rotation"), 4, (0.0, 0.0, 0.0, 1.0), _where(source, "nodes", index, "rotation"))
        if np.linalg.norm(rotation) < 1e-6:
            raise ParseError(f"node rotation {rotation.tolist()!r} is not a unit quaternion", where=_where(source, "nodes", index, "rotation"))
        rotations[index] = quat.normalize(rotation)
        scales[index] = _numbers(node.get("scale"), 3, (1.0, 1.0, 1.0), _where(source, "nodes", index, "scale"))
    return translations, rotations, scales


# ---------------------------------------------------------------------------
# Humanoid maps (VRM)


def _vrm_humanoid(doc: GltfDocument, node_count: int) -> tuple[int | None, dict[int, str]]:
    """``(vrm_version, {node: bone})`` from ``VRM.humanoid`` (0.x) or ``VRMC_vrm.humanoid`` (1.0)."""
    source = doc.source
    extensions = doc.json.get("extensions") or {}
    if not isinstance(extensions, dict):
        return None, {}
    if "VRMC_vrm" in extensions:
        version, base = 1, ("extensions", "VRMC_vrm", "humanoid", "humanBones")
        humanoid = _object(extensions["VRMC_vrm"], _where(source, *base[:2])).get("humanoid")
    elif "VRM" in extensions:
        version, base = 0, ("extensions", "VRM", "humanoid", "humanBones")
        humanoid = _object(extensions["VRM"], _where(source, *base[:2])).get("humanoid")
    else:
        return None, {}
    if not isinstance(humanoid, dict) or "humanBones" not in humanoid:
        raise ParseError("broken VRM humanoid map: no humanBones", where=_where(source, *base[:3]))
    bones = humanoid["humanBones"]
    entries: list[tuple[str, Any, tuple]] = []
    if version == 1:
        if not isinstance(bones, dict):
            raise ParseError("broken VRM humanoid map: VRMC_vrm humanBones must be an object", where=_where(source, *base))
        for bone, entry in bones.items():
            node = entry.get("node") if isinstance(entry, dict) else None
            entries.append((bone, node, (*base, bone, "node")))
    else:
        if not isinstance(bones, list):
            raise ParseError("broken VRM humanoid map: VRM humanBones must be an array", where=_where(source, *base))
        for position, entry in enumerate(bones):
            bone = entry.get("bone") if isinstance(entry, dict) else None
            node = entry.get("node") if isinstance(entry, dict) else None
            if not isinstance(bone, str):
                raise ParseError(f"broken VRM humanoid map: bone name {bone!r}", where=_where(source, *base, position, "bone"))
            entries.append((bone, node, (*base, position, "node")))
    from vrz_cli.hanim import names as hanim

    known = set(hanim.PRESETS["vrm" if version == 1 else "vrm0"].joints)
    bone_of_node: dict[int, str] = {}
    node_of_bone: dict[str, int] = {}
    for bone, node, pointer in entries:
        where = _where(source, *pointer)
        if bone not in known:
            raise ParseError(f"broken VRM humanoid map: unknown bone {bone!r}", where=where)
        if isinstance(node, bool) or not isinstance(node, int) or not 0 <= node < node_count:
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} refers to node {node!r} ({node_count} nodes)", where=where)
        if bone in node_of_bone:
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} is listed twice", where=where)
        if node in bone_of_node:
            raise ParseError(f"broken VRM humanoid map: node {node} is both {bone_of_node[node]!r} and {bone!r}", where=where)
        bone_of_node[node] = bone
        node_of_bone[bone] = node
    missing = [bone for bone in _VRM_REQUIRED_BONES[version] if bone not in node_of_bone]
    if missing:
        raise ParseError(f"broken VRM humanoid map: required bones missing: {', '.join(missing)}", where=_where(source, *base))
    return version, bone_of_node


def _check_humanoid_hierarchy(doc: GltfDocument, bone_of_node: dict[int, str], parents: np.ndarray, version: int) -> None:
    """Every humanoid bone but the hips must lie below the hips node."""
    hips = next(node for node, bone in bone_of_node.items() if bone == "hips")
    for node, bone in bone_of_node.items():
        if node == hips:
            continue
        ancestor = parents[node]
        while ancestor >= 0 and ancestor != hips:
            ancestor = parents[ancestor]
        if ancestor != hips:
            base = ("extensions", "VRMC_vrm" if version == 1 else "VRM", "humanoid", "humanBones")
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} (node {node}) is not below the hips (node {hips})",
                             where=_where(doc.source, *base))


# ---------------------------------------------------------------------------
# The skeleton


def _skins(doc: GltfDocument, node_count: int) -> list[tuple[list[int], np.ndarray]]:
    """Joint nodes and (J, 4, 4) inverse bind matrices of every skin."""
    source = doc.source
    result = []
    for skin_index, skin in enumerate(_array(doc.json, "skins", source)):
        where = _where(source, "skins", skin_index)
        skin = _object(skin, where)
        joints = skin.get("joints")
        if not isinstance(joints, list) or not joints:
            raise ParseError("skin has no joints array", where=f"{where}/joints")
        if len(joints) > MAX_JOINTS:
            raise BadDataError(f"skin has {len(joints)} joints, more than the {MAX_JOINTS} (2^20) accepted", where=f"{where}/joints")
        joint_nodes = [_index(node, node_count, "node", f"{where}/joints/{position}") for position, node in enumerate(joints)]
        if len(set(joint_nodes)) != len(joint_nodes):
            raise ParseError("skin lists a joint twice", where=f"{where}/joints")
        if "inverseBindMatrices" in skin:
            matrices = _float_accessor(doc, skin["inverseBindMatrices"], f"{where}/inverseBindMatrices")
            if matrices.shape[1:] != (4, 4):
                raise ParseError(f"inverseBindMatrices must be MAT4, got shape {matrices.shape[1:]!r}", where=f"{where}/inverseBindMatrices")
            if len(matrices) < len(joint_nodes):
                raise ParseError(f"{len(matrices)} inverse bind matrices for {len(joint_nodes)} joints", where=f"{where}/inverseBindMatrices")
            matrices = matrices[: len(joint_nodes)]
            if np.any(np.abs(np.linalg.det(matrices[:, :3, :3])) < 1e-30):
                raise BadDataError("an inverse bind matrix is singular", where=f"{where}/inverseBindMatrices")
        else:
            matrices = np.tile(np.eye(4), (len(joint_nodes), 1, 1))
        result.append((joint_nodes, matrices))
    return result


def _joint_nodes(nodes: list[dict], parents: np.ndarray, order: list[int], skins, humanoid_nodes) -> list[int]:
    """The nodes that become joints, parents first (see the module docstring)."""
    members = set()
    for joint_nodes, _ in skins:
        members.update(joint_nodes)
    members.update(humanoid_nodes)

    def has_joint_ancestor_or_self(index: int) -> bool:
        while index >= 0:
            if index in members:
                return True
            index = int(parents[index])
        return False

    for index in order:
        node = nodes[index]
        if "mesh" in node and "skin" not in node and not has_joint_ancestor_or_self(index):
            members.add(index)
    if not members:
        return []
    changed = True
    while changed:
        changed = False
        for index in list(members):
            path = []
            ancestor = int(parents[index])
            while ancestor >= 0 and ancestor not in members:
                path.append(ancestor)
                ancestor = int(parents[ancestor])
            if ancestor >= 0 and path:
                members.update(path)
                changed = True
    return [index for index in order if index in members]


def _animated_scales(doc: GltfDocument) -> dict[int, list[np.ndarray]]:
    """Scale keyframe values per node, from every animation (for the uniform-scale test)."""
    result: dict[int, list[np.ndarray]] = {}
    for animation in _array(doc.json, "animations", doc.source):
        if not isinstance(animation, dict):
            continue
        samplers = animation.get("samplers") if isinstance(animation.get("samplers"), list) else []
        for channel in animation.get("channels", []) if isinstance(animation.get("channels"), list) else []:
            target = channel.get("target") if isinstance(channel, dict) else None
            if not isinstance(target, dict) or target.get("path") != "scale":
                continue
            sampler = channel.get("sampler")
            if isinstance(sampler, int) and not isinstance(sampler, bool) and 0 <= sampler < len(samplers) and isinstance(samplers[sampler], dict):
                output = samplers[sampler].get("output")
                try:
                    values = _float_accessor(doc, output, _where(doc.source, "animations"), 3)
                except (ParseError, BadDataError):
                    # Broken channels are reported with their pointer when the clips are read.
                    continue
                node = target.get("node")
                if isinstance(node, int) and not isinstance(node, bool):
                    result.setdefault(node, []).append(values)
    return result


def _uniform(values: np.ndarray) -> float | None:
    """The common value of a (…, 3) array of positive scales if all agree within the tolerance."""
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0 or np.any(values <= 0.0):
        return None
    mean = float(values.mean())
    if np.max(np.abs(values - mean)) > _UNIFORM_TOLERANCE * mean:
        return None
    return mean


@dataclass(frozen=True)
class _ScalePlan:
    """How node TRS becomes joint TRS: ancestors folded into roots, uniform scales pushed down.

    ``fold`` (J, 4, 4): for roots, the world matrix of the non-joint ancestors
    without their uniform scale; identity elsewhere. ``parent_scale`` (J,):
    the uniform scale carried from above (multiplies the joint's translation).
    ``pushed`` (J,): the joint's own uniform scale moved to its children.
    ``carried`` (J,) = parent_scale · pushed.
    """

    fold: np.ndarray
    parent_scale: np.ndarray
    pushed: np.ndarray
    carried: np.ndarray
    is_root: np.ndarray

    def apply(self, translations: np.ndarray, rotations: np.ndarray, scales: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint-local TRS (…, J, ·) from node-local TRS, vectorised over leading axes."""
        new_translations = translations * self.parent_scale[:, None]
        new_scales = scales / self.pushed[:, None]
        new_rotations = np.array(rotations, dtype=np.float64, copy=True)
        roots = np.flatnonzero(self.is_root & ~np.all(np.isclose(self.fold, np.eye(4)), axis=(1, 2)))
        if len(roots):
            local = trs_matrices(new_translations[..., roots, :], rotations[..., roots, :], new_scales[..., roots, :])
            folded = self.fold[roots] @ local
            root_translations, root_rotations, root_scales = decompose_matrices(folded)
            new_translations[..., roots, :] = root_translations
            new_rotations[..., roots, :] = root_rotations
            new_scales[..., roots, :] = root_scales
        return new_translations, quat.normalize(new_rotations), new_scales


def _scale_plan(joint_nodes: list[int], joint_parents: np.ndarray, parents: np.ndarray, node_local: np.ndarray,
                node_scales: np.ndarray, animated_scales: dict[int, list[np.ndarray]], source: str) -> _ScalePlan:
    count = len(joint_nodes)
    fold = np.tile(np.eye(4), (count, 1, 1))
    parent_scale = np.ones(count)
    pushed = np.ones(count)
    is_root = joint_parents < 0
    for joint, node in enumerate(joint_nodes):
        samples = [node_scales[node][None]] + animated_scales.get(node, [])
        own = _uniform(np.concatenate(samples))
        pushed[joint] = own if own is not None else 1.0
        if joint_parents[joint] >= 0:
            continue
        ancestors = np.eye(4)
        ancestor = int(parents[node])
        while ancestor >= 0:
            ancestors = node_local[ancestor] @ ancestors
            ancestor = int(parents[ancestor])
        basis = ancestors[:3, :3]
        column_scales = np.linalg.norm(basis, axis=0)
        uniform = _uniform(column_scales) if np.linalg.det(basis) > 0 else None
        if uniform is not None:
            parent_scale[joint] = uniform
            fold[joint] = ancestors @ np.diag([1.0 / uniform] * 3 + [1.0])
        else:
            logger.warning("%s: the nodes above joint node %d scale non-uniformly or mirror; folded approximately", source, node)
            fold[joint] = ancestors
    carried = np.ones(count)
    for level in depth_levels(joint_parents):
        level_parents = joint_parents[level]
        above = np.where(level_parents >= 0, carried[np.maximum(level_parents, 0)], parent_scale[level])
        parent_scale[level] = above
        carried[level] = above * pushed[level]
    return _ScalePlan(fold=fold, parent_scale=parent_scale, pushed=pushed, carried=carried, is_root=is_root)


def _tips(skeleton: Skeleton) -> tuple[tuple[int, np.ndarray], ...]:
    """End sites at leaf joints: the last bone continued once, in the leaf's own frame."""
    children = skeleton.children()
    world_rotations, world_positions = _rest_world(skeleton)
    tips = []
    for joint in range(skeleton.joint_count):
        if children[joint]:
            continue
        parent = skeleton.parents[joint]
        if parent < 0:
            tips.append((joint, np.zeros(3)))
            continue
        bone = world_positions[joint] - world_positions[parent]
        tips.append((joint, quat.rotate(quat.conjugate(world_rotations[joint]), bone)))
    return tuple(tips)


def _rest_world(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    from vrz_cli.core.skeleton import forward_kinematics

    rotations, positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    return rotations[0], positions[0]


def _joint_names(nodes: list[dict], joint_nodes: list[int]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Sanitised unique joint names and the source names (``node<N>`` for unnamed nodes)."""
    from vrz_cli.io.bvh import sanitize_joint_names

    source_names = []
    for node in joint_nodes:
        name = nodes[node].get("name")
        source_names.append(name if isinstance(name, str) and name else f"node{node}")
    return tuple(sanitize_joint_names(source_names)), tuple(source_names)


# ---------------------------------------------------------------------------
# Meshes


@dataclass
class _Primitive:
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
    extension = _object(primitive["extensions"]["KHR_draco_mesh_compression"], f"{where}/extensions/KHR_draco_mesh_compression")
    ext_where = f"{where}/extensions/KHR_draco_mesh_compression"
    try:
        import DracoPy
    except ImportError:
        raise BadDataError("Draco-compressed meshes (KHR_draco_mesh_compression) are unsupported here: "
                           "install the DracoPy package (pip install DracoPy) to decode them", where=ext_where) from None
    views = _array(doc.json, "bufferViews", doc.source)
    view_index = _index(extension.get("bufferView"), len(views), "bufferView", f"{ext_where}/bufferView")
    view = _object(views[view_index], _where(doc.source, "bufferViews", view_index))
    buffer_index = _index(view.get("buffer"), len(doc.buffers), "buffer", _where(doc.source, "bufferViews", view_index, "buffer"))
    buffer = doc.buffers[buffer_index]
    offset, length = view.get("byteOffset", 0), view.get("byteLength")
    if buffer is None or not isinstance(offset, int) or not isinstance(length, int) or offset < 0 or offset + length > len(buffer):
        raise ParseError("Draco bufferView lies outside its buffer", where=_where(doc.source, "bufferViews", view_index))
    try:
        decoded = DracoPy.decode(bytes(buffer[offset: offset + length]))
    except Exception as error:  # DracoPy raises its own types and RuntimeError for corrupt data
        raise ParseError(f"Draco data does not decode: {error}", where=ext_where) from None
    result: dict[str, np.ndarray] = {}
    faces = getattr(decoded, "faces", None)
    if faces is not None:
        result["indices"] = np.asarray(faces, dtype=np.int64).reshape(-1)
    attributes = _object(extension.get("attributes", {}), f"{ext_where}/attributes")
    accessors = _array(doc.json, "accessors", doc.source)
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


def _read_primitive(doc: GltfDocument, mesh_index: int, primitive_index: int, primitive: dict) -> _Primitive | None:
    from vrz_cli.io.gltf.meshopt import check_quantized_attribute

    source = doc.source
    where = _where(source, "meshes", mesh_index, "primitives", primitive_index)
    mode = primitive.get("mode", 4)
    if isinstance(mode, bool) or not isinstance(mode, int):
        raise ParseError(f"primitive mode must be an integer, got {mode!r}", where=f"{where}/mode")
    if mode in (0, 1, 2, 3):
        logger.warning("%s: primitive is points or lines (mode %d); skipped", where, mode)
        return None
    attributes = _object(primitive.get("attributes"), f"{where}/attributes")
    if "POSITION" not in attributes:
        raise ParseError("primitive has no POSITION attribute", where=f"{where}/attributes")
    accessors = _array(doc.json, "accessors", source)
    draco = None
    if isinstance(primitive.get("extensions"), dict) and "KHR_draco_mesh_compression" in primitive["extensions"]:
        draco = _decode_draco(doc, primitive, where)
    for semantic, accessor_index in attributes.items():
        accessor_index = _index(accessor_index, len(accessors), "accessor", f"{where}/attributes/{semantic}")
        check_quantized_attribute(semantic, _accessor_header(doc, accessor_index), where=_where(source, "accessors", accessor_index))

    def attribute(semantic: str, components: int) -> np.ndarray:
        if draco is not None and semantic in draco:
            values = np.asarray(draco[semantic], dtype=np.float64).reshape(len(draco[semantic]), -1)
            if values.shape[1] != components or not np.all(np.isfinite(values)):
                raise BadDataError(f"decoded Draco {semantic} has shape {values.shape!r} or non-finite values", where=f"{where}/attributes/{semantic}")
            return values
        return _float_accessor(doc, attributes[semantic], f"{where}/attributes/{semantic}", components)

    points = attribute("POSITION", 3)
    count = len(points)
    if draco is None and "POSITION" in attributes:
        position_accessor = accessors[attributes["POSITION"]]
        if isinstance(position_accessor, dict) and position_accessor.get("count") != count:
            raise ParseError("POSITION count does not match its data", where=_where(source, "accessors", attributes["POSITION"]))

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
        index_values = _float_accessor(doc, primitive["indices"], f"{where}/indices", 1)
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
        target = _object(target, f"{where}/targets/{target_index}")
        for semantic, accessor_index in target.items():
            accessor_index = _index(accessor_index, len(accessors), "accessor", f"{where}/targets/{target_index}/{semantic}")
            check_quantized_attribute(semantic, _accessor_header(doc, accessor_index), morph_target=True,
                                      where=_where(source, "accessors", accessor_index))

        def delta(semantic: str) -> np.ndarray | None:
            if semantic not in target:
                return None
            values = _float_accessor(doc, target[semantic], f"{where}/targets/{target_index}/{semantic}", 3)
            if len(values) != count:
                raise ParseError(f"morph target {semantic} has {len(values)} elements for {count} vertices",
                                 where=f"{where}/targets/{target_index}/{semantic}")
            return values

        position_delta = delta("POSITION")
        targets.append((position_delta if position_delta is not None else np.zeros((count, 3)), delta("NORMAL")))
    material = primitive.get("material", -1)
    if material != -1:
        material = _index(material, len(_array(doc.json, "materials", source)), "material", f"{where}/material")
    key = tuple(sorted((name, value) for name, value in attributes.items())) + (("targets", repr(raw_targets)),)
    return _Primitive(points, normals, uvs, joints, weights, triangles, targets, material, key if draco is None else (id(primitive),))


def _accessor_header(doc: GltfDocument, index: int) -> dict:
    """The accessor object with its ``componentType``, ``type`` and ``normalized`` checked for their JSON types."""
    where = _where(doc.source, "accessors", index)
    accessor = _object(_array(doc.json, "accessors", doc.source)[index], where)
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


def _target_names(doc: GltfDocument, mesh: dict, count: int) -> list[str]:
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


def _unique_identifiers(names: Sequence[str], prefix: str, taken: set[str] | None = None) -> list[str]:
    taken = set() if taken is None else taken
    result = []
    for name in names:
        base = make_identifier(name, prefix)
        candidate, suffix = base, 2
        while candidate in taken:
            candidate = f"{base}_{suffix}"
            suffix += 1
        taken.add(candidate)
        result.append(candidate)
    return result


# ---------------------------------------------------------------------------
# Materials and images


def _texture_info(doc: GltfDocument, info: Any, where: str, images: _ImageTable, color_space: str) -> TextureData | None:
    if info is None:
        return None
    info = _object(info, where)
    textures = _array(doc.json, "textures", doc.source)
    texture_index = _index(info.get("index"), len(textures), "texture", f"{where}/index")
    texture = _object(textures[texture_index], _where(doc.source, "textures", texture_index))
    image_index = texture.get("source")
    extensions = texture.get("extensions") if isinstance(texture.get("extensions"), dict) else {}
    for name in ("EXT_texture_webp", "KHR_texture_basisu", "MSFT_texture_dds"):
        if isinstance(extensions.get(name), dict) and "source" in extensions[name]:
            image_index = extensions[name]["source"]
            break
    if image_index is None:
        logger.warning("%s: texture %d has no image; ignored", doc.source, texture_index)
        return None
    image_index = _index(image_index, len(images), "image", _where(doc.source, "textures", texture_index, "source"))
    wrap_s = wrap_t = "repeat"
    sampler_index = texture.get("sampler")
    if sampler_index is not None:
        samplers = _array(doc.json, "samplers", doc.source)
        sampler = _object(samplers[_index(sampler_index, len(samplers), "sampler", _where(doc.source, "textures", texture_index, "sampler"))],
                          _where(doc.source, "samplers", sampler_index))
        wrap_s = _WRAP_MODES.get(sampler.get("wrapS", 10497), "repeat")
        wrap_t = _WRAP_MODES.get(sampler.get("wrapT", 10497), "repeat")
    texcoord = info.get("texCoord", 0)
    if isinstance(texcoord, bool) or not isinstance(texcoord, int) or not 0 <= texcoord < 8:
        raise ParseError(f"texCoord must be 0…7, got {texcoord!r}", where=f"{where}/texCoord")
    offset = scale = None
    rotation = 0.0
    info_extensions = info.get("extensions") if isinstance(info.get("extensions"), dict) else {}
    transform = info_extensions.get("KHR_texture_transform")
    if isinstance(transform, dict):
        transform_where = f"{where}/extensions/KHR_texture_transform"
        offset = tuple(_numbers(transform.get("offset"), 2, (0.0, 0.0), f"{transform_where}/offset").tolist())
        scale = tuple(_numbers(transform.get("scale"), 2, (1.0, 1.0), f"{transform_where}/scale").tolist())
        rotation = float(_numbers([transform.get("rotation", 0.0)], 1, (0.0,), f"{transform_where}/rotation")[0])
        if "texCoord" in transform:
            texcoord = transform["texCoord"]
            if isinstance(texcoord, bool) or not isinstance(texcoord, int) or not 0 <= texcoord < 8:
                raise ParseError(f"texCoord must be 0…7, got {texcoord!r}", where=f"{transform_where}/texCoord")
    file_name = images.use(image_index, color_space)
    return TextureData(file=file_name, texcoord=texcoord, wrap_s=wrap_s, wrap_t=wrap_t, offset=offset, rotation=rotation, scale=scale)


class _ImageTable:
    """Images of the document, loaded when a used texture first refers to them.

    Each image gets a unique file stem; PNG and JPEG keep their format, every
    other format (WebP …) is converted to PNG, so the asset path is known as
    soon as the bytes are (the format is sniffed from them, as
    :func:`vrz_cli.io.textures.convert_for_usd` does).
    """

    def __init__(self, doc: GltfDocument) -> None:
        self._doc = doc
        self._images = _array(doc.json, "images", doc.source)
        self._loaded: dict[int, ImageData] = {}
        self._stems = _unique_identifiers([self._stem_source(index) for index in range(len(self._images))], "image_")

    def __len__(self) -> int:
        return len(self._images)

    def _stem_source(self, index: int) -> str:
        image = self._images[index] if isinstance(self._images[index], dict) else {}
        name = image.get("name")
        if isinstance(name, str) and name:
            return name
        uri = image.get("uri")
        if isinstance(uri, str) and uri and not uri.startswith("data:"):
            return Path(uri.split("?")[0]).stem or f"image{index}"
        return f"image{index}"

    def use(self, index: int, color_space: str) -> str:
        """The asset path of image ``index``, loading it; any colour use makes it ``srgb``."""
        from vrz_cli.io.textures import sniff_mime_type

        if index not in self._loaded:
            data, mime = _image_bytes(self._doc, index)
            effective = sniff_mime_type(data) or mime
            extension = ".jpg" if effective == "image/jpeg" else ".png"
            stem = self._stems[index]
            self._loaded[index] = ImageData(stem, data, mime, color_space, f"./{TEXTURES_FOLDER}/{stem}{extension}")
        elif color_space == "srgb" and self._loaded[index].color_space != "srgb":
            self._loaded[index] = replace(self._loaded[index], color_space="srgb")
        return self._loaded[index].file

    def loaded(self) -> tuple[ImageData, ...]:
        return tuple(self._loaded[index] for index in sorted(self._loaded))


def _image_bytes(doc: GltfDocument, index: int) -> tuple[bytes, str | None]:
    from vrz_cli.io.gltf.codec import _decode_data_uri, _read_external

    where = _where(doc.source, "images", index)
    image = _object(_array(doc.json, "images", doc.source)[index], where)
    mime = image.get("mimeType") if isinstance(image.get("mimeType"), str) else None
    if "bufferView" in image:
        views = _array(doc.json, "bufferViews", doc.source)
        view_index = _index(image["bufferView"], len(views), "bufferView", f"{where}/bufferView")
        view = _object(views[view_index], _where(doc.source, "bufferViews", view_index))
        buffer_index = view.get("buffer")
        if isinstance(buffer_index, bool) or not isinstance(buffer_index, int) or not 0 <= buffer_index < len(doc.buffers) or doc.buffers[buffer_index] is None:
            raise ParseError(f"image bufferView refers to buffer {buffer_index!r}, which holds no data", where=_where(doc.source, "bufferViews", view_index))
        offset, length = view.get("byteOffset", 0), view.get("byteLength")
        buffer = doc.buffers[buffer_index]
        if isinstance(offset, bool) or not isinstance(offset, int) or not isinstance(length, int) or offset < 0 or length < 1 or offset + length > len(buffer):
            raise ParseError("image bufferView lies outside its buffer", where=_where(doc.source, "bufferViews", view_index))
        return bytes(buffer[offset: offset + length]), mime
    uri = image.get("uri")
    if not isinstance(uri, str):
        raise ParseError("image has neither a uri nor a bufferView", where=where)
    if uri.startswith("data:"):
        return _decode_data_uri(uri, where=f"{where}/uri"), mime
    base_dir = doc.path.parent if doc.path is not None else None
    try:
        return _read_external(uri, base_dir, where=f"{where}/uri"), mime
    except ParseError as error:
        raise ParseError(error.message.replace("external buffer", "external image"), where=f"{where}/uri") from None


def _materials(doc: GltfDocument, used: set[int], images: _ImageTable) -> dict[int, MaterialData]:
    """MaterialData per used glTF material index (-1: the glTF default material)."""
    source = doc.source
    materials = _array(doc.json, "materials", source)
    names = _unique_identifiers(
        [(m.get("name") if isinstance(m, dict) and isinstance(m.get("name"), str) and m.get("name") else f"material{i}")
         for i, m in enumerate(materials)] + ["DefaultMaterial"], "material_")
    result: dict[int, MaterialData] = {}
    for index in sorted(used):
        if index < 0:
            result[index] = MaterialData(name=names[-1])
            continue
        where = _where(source, "materials", index)
        material = _object(materials[index], where)
        pbr = material.get("pbrMetallicRoughness") or {}
        pbr = _object(pbr, f"{where}/pbrMetallicRoughness")
        pbr_where = f"{where}/pbrMetallicRoughness"
        alpha_mode = material.get("alphaMode", "OPAQUE")
        if alpha_mode not in ("OPAQUE", "MASK", "BLEND"):
            raise ParseError(f"unknown alphaMode {alpha_mode!r}", where=f"{where}/alphaMode")
        extensions = material.get("extensions") if isinstance(material.get("extensions"), dict) else {}
        emissive = _numbers(material.get("emissiveFactor"), 3, (0.0, 0.0, 0.0), f"{where}/emissiveFactor")
        strength = extensions.get("KHR_materials_emissive_strength")
        if isinstance(strength, dict) and isinstance(strength.get("emissiveStrength"), (int, float)):
            emissive = emissive * float(strength["emissiveStrength"])
        normal_info = material.get("normalTexture")
        occlusion_info = material.get("occlusionTexture")
        result[index] = MaterialData(
            name=names[index],
            base_color_factor=tuple(_numbers(pbr.get("baseColorFactor"), 4, (1.0, 1.0, 1.0, 1.0), f"{pbr_where}/baseColorFactor").tolist()),
            base_color_texture=_texture_info(doc, pbr.get("baseColorTexture"), f"{pbr_where}/baseColorTexture", images, "srgb"),
            metallic_factor=float(_numbers([pbr.get("metallicFactor", 1.0)], 1, (1.0,), f"{pbr_where}/metallicFactor")[0]),
            roughness_factor=float(_numbers([pbr.get("roughnessFactor", 1.0)], 1, (1.0,), f"{pbr_where}/roughnessFactor")[0]),
            metallic_roughness_texture=_texture_info(doc, pbr.get("metallicRoughnessTexture"), f"{pbr_where}/metallicRoughnessTexture",
                                                     images, "raw"),
            normal_texture=_texture_info(doc, normal_info, f"{where}/normalTexture", images, "raw"),
            normal_scale=float(normal_info.get("scale", 1.0)) if isinstance(normal_info, dict) else 1.0,
            occlusion_texture=_texture_info(doc, occlusion_info, f"{where}/occlusionTexture", images, "raw"),
            occlusion_strength=float(occlusion_info.get("strength", 1.0)) if isinstance(occlusion_info, dict) else 1.0,
            emissive_factor=tuple(emissive.tolist()),
            emissive_texture=_texture_info(doc, material.get("emissiveTexture"), f"{where}/emissiveTexture", images, "srgb"),
            alpha_mode=alpha_mode,
            alpha_cutoff=float(material.get("alphaCutoff", 0.5)) if isinstance(material.get("alphaCutoff", 0.5), (int, float)) else 0.5,
            double_sided=bool(material.get("doubleSided", False)),
            unlit="KHR_materials_unlit" in extensions,
        )
    return result


# ---------------------------------------------------------------------------
# Animations


def _frame_rate(doc: GltfDocument, requested: float | None) -> float:
    if requested is not None:
        if isinstance(requested, bool) or not isinstance(requested, (int, float)) or not math.isfinite(requested) or requested <= 0:
            raise UsageError(f"frames per second must be a positive number, got {requested!r}")
        return float(requested)
    times = []
    for animation_index, animation in enumerate(_array(doc.json, "animations", doc.source)):
        samplers = animation.get("samplers") if isinstance(animation, dict) else None
        for sampler_index, sampler in enumerate(samplers if isinstance(samplers, list) else []):
            if isinstance(sampler, dict) and "input" in sampler:
                times.append(_float_accessor(doc, sampler["input"], _where(doc.source, "animations", animation_index, "samplers", sampler_index, "input"), 1))
    if not times:
        return DEFAULT_FRAME_RATE
    all_times = np.concatenate(times)
    for rate in FRAME_RATES:
        frames = all_times * rate
        if np.max(np.abs(frames - np.round(frames))) < 1e-2:
            return rate
    return DEFAULT_FRAME_RATE


def _sample(times: np.ndarray, values: np.ndarray, interpolation: str, grid: np.ndarray, rotation: bool) -> np.ndarray:
    """Values (K, C) of one sampler at the grid times (F,) in seconds: (F, C)."""
    key_count = len(times)
    if interpolation == "CUBICSPLINE":
        in_tangents, points, out_tangents = values[0::3], values[1::3], values[2::3]
    else:
        points = values
    if key_count == 1:
        result = np.repeat(points[:1], len(grid), axis=0)
        return quat.normalize(result) if rotation else result
    segment = np.clip(np.searchsorted(times, grid, side="right") - 1, 0, key_count - 2)
    start, end = times[segment], times[segment + 1]
    duration = end - start
    local = np.clip((grid - start) / np.where(duration > 0, duration, 1.0), 0.0, 1.0)
    before, after = grid <= times[0], grid >= times[-1]
    if interpolation == "STEP":
        result = points[np.where(after, key_count - 1, segment)]
    elif interpolation == "CUBICSPLINE":
        s = local[:, None]
        s2, s3 = s * s, s * s * s
        span = duration[:, None]
        result = ((2 * s3 - 3 * s2 + 1) * points[segment] + (s3 - 2 * s2 + s) * span * out_tangents[segment]
                  + (-2 * s3 + 3 * s2) * points[segment + 1] + (s3 - s2) * span * in_tangents[segment + 1])
    elif rotation:
        result = quat.slerp(points[segment], points[segment + 1], local)
    else:
        result = points[segment] + local[:, None] * (points[segment + 1] - points[segment])
    result = np.where(before[:, None], points[0], np.where(after[:, None], points[-1], result))
    return quat.normalize(result) if rotation else result


def _read_clips(doc: GltfDocument, joint_of_node: dict[int, int], node_trs, plan: _ScalePlan, joint_nodes: list[int],
                mesh_weight_slots: dict[int, tuple[int, int]], default_weights: np.ndarray, frames_per_second: float) -> list[CharacterClip]:
    """Every glTF animation sampled on the frame grid, in joint order."""
    source = doc.source
    node_translations, node_rotations, node_scales = node_trs
    nodes_json = _array(doc.json, "nodes", source)
    clips = []
    names_taken: set[str] = set()
    warned: set[int] = set()
    for animation_index, animation in enumerate(_array(doc.json, "animations", source)):
        where = _where(source, "animations", animation_index)
        animation = _object(animation, where)
        samplers = animation.get("samplers")
        channels = animation.get("channels")
        if not isinstance(samplers, list) or not isinstance(channels, list):
            raise ParseError("animation needs samplers and channels arrays", where=where)
        parsed = []
        duration = 0.0
        for channel_index, channel in enumerate(channels):
            channel_where = f"{where}/channels/{channel_index}"
            channel = _object(channel, channel_where)
            target = _object(channel.get("target"), f"{channel_where}/target")
            path = target.get("path")
            if path not in ("translation", "rotation", "scale", "weights"):
                if isinstance(path, str):
                    logger.warning("%s: animation path %r is not supported; ignored", channel_where, path)
                    continue
                raise ParseError(f"channel target path {path!r} is not a glTF path", where=f"{channel_where}/target/path")
            if "node" not in target:
                continue
            node = _index(target.get("node"), len(nodes_json), "node", f"{channel_where}/target/node")
            sampler_index = _index(channel.get("sampler"), len(samplers), "sampler", f"{channel_where}/sampler")
            sampler_where = f"{where}/samplers/{sampler_index}"
            sampler = _object(samplers[sampler_index], sampler_where)
            interpolation = sampler.get("interpolation", "LINEAR")
            if interpolation not in ("LINEAR", "STEP", "CUBICSPLINE"):
                raise ParseError(f"unknown interpolation {interpolation!r}", where=f"{sampler_where}/interpolation")
            times = _float_accessor(doc, sampler.get("input"), f"{sampler_where}/input", 1)
            if len(times) == 0 or np.any(np.diff(times) <= 0.0) or times[0] < 0.0:
                raise ParseError("animation input times must be >= 0 and strictly increasing", where=f"{sampler_where}/input")
            output = _float_accessor(doc, sampler.get("output"), f"{sampler_where}/output")
            rows = 3 * len(times) if interpolation == "CUBICSPLINE" else len(times)
            if path == "weights":
                if node not in mesh_weight_slots:
                    continue
                first, count = mesh_weight_slots[node]
                values = output.reshape(-1)
                if len(values) != rows * count:
                    raise ParseError(f"weights output has {len(values)} values for {rows} keys × {count} targets", where=f"{sampler_where}/output")
                values = values.reshape(rows, count)
            else:
                width = 4 if path == "rotation" else 3
                values = output.reshape(len(output), -1)
                if values.shape != (rows, width):
                    raise ParseError(f"{path} output has shape {values.shape!r}, expected ({rows}, {width})", where=f"{sampler_where}/output")
                if node not in joint_of_node:
                    if node not in warned:
                        logger.warning("%s: animation drives node %d, which is not part of the skeleton; ignored", channel_where, node)
                        warned.add(node)
                    continue
            duration = max(duration, float(times[-1]))
            parsed.append((node, path, times, values, interpolation))
        frame_count = int(round(duration * frames_per_second)) + 1
        grid = np.arange(frame_count) / frames_per_second
        joint_count = len(joint_nodes)
        translations = np.broadcast_to(node_translations[joint_nodes], (frame_count, joint_count, 3)).copy()
        rotations = np.broadcast_to(node_rotations[joint_nodes], (frame_count, joint_count, 4)).copy()
        scales = np.broadcast_to(node_scales[joint_nodes], (frame_count, joint_count, 3)).copy()
        weights = np.broadcast_to(default_weights, (frame_count, len(default_weights))).copy() if len(default_weights) else None
        for node, path, times, values, interpolation in parsed:
            sampled = _sample(times, values, interpolation, grid, rotation=path == "rotation")
            if path == "weights":
                first, count = mesh_weight_slots[node]
                weights[:, first: first + count] = sampled
            elif path == "translation":
                translations[:, joint_of_node[node]] = sampled
            elif path == "rotation":
                rotations[:, joint_of_node[node]] = sampled
            else:
                scales[:, joint_of_node[node]] = sampled
        translations, rotations, scales = plan.apply(translations, rotations, scales)
        if not (np.all(np.isfinite(translations)) and np.all(np.isfinite(rotations)) and np.all(np.isfinite(scales))):
            raise BadDataError("animation values overflow (huge translations or scales)", where=where)
        source_name = animation.get("name") if isinstance(animation.get("name"), str) and animation.get("name") else f"animation{animation_index}"
        name = _unique_identifiers([source_name], "clip_", names_taken)[0]
        clips.append(CharacterClip(name, source_name, translations, quat.make_continuous(rotations), scales, weights))
    return clips


# ---------------------------------------------------------------------------
# Visemes and expressions


def _as_list(value: Any) -> list:
    return value if isinstance(value, list) else []


def _as_dict(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _bind_weight(value: Any, default: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return default
    return float(value)


def _vrm_expressions(doc: GltfDocument, mesh_of_gltf_mesh: dict[int, list[int]], mesh_of_node: dict[int, int],
                     tokens: list[list[str]]) -> dict[int, dict[str, list[tuple[str, float]]]]:
    """VRM expressions per character mesh: ``{mesh: {expression: [(token, weight 0…1)]}}`` (also empty ones).

    Expressions are optional metadata: malformed entries are skipped, not fatal.
    """
    extensions = _as_dict(doc.json.get("extensions"))
    result: dict[int, dict[str, list[tuple[str, float]]]] = {}
    expressions: list[tuple[str, list[tuple[list[int], int, float]]]] = []
    if isinstance(extensions.get("VRMC_vrm"), dict):
        table = _as_dict(extensions["VRMC_vrm"].get("expressions"))
        for group in ("preset", "custom"):
            for name, expression in _as_dict(table.get(group)).items():
                binds = []
                for bind in _as_list(_as_dict(expression).get("morphTargetBinds")):
                    bind = _as_dict(bind)
                    node, index = bind.get("node"), bind.get("index")
                    if isinstance(node, int) and isinstance(index, int) and not isinstance(node, bool):
                        meshes = [mesh_of_node[node]] if node in mesh_of_node else []
                        binds.append((meshes, index, _bind_weight(bind.get("weight"), 1.0)))
                expressions.append((str(name), binds))
    elif isinstance(extensions.get("VRM"), dict):
        master = _as_dict(extensions["VRM"].get("blendShapeMaster"))
        for group in _as_list(master.get("blendShapeGroups")):
            group = _as_dict(group)
            preset = group.get("presetName")
            name = preset if isinstance(preset, str) and preset and preset != "unknown" else group.get("name")
            if not isinstance(name, str) or not name:
                continue
            binds = []
            for bind in _as_list(group.get("binds")):
                bind = _as_dict(bind)
                mesh, index = bind.get("mesh"), bind.get("index")
                if isinstance(mesh, int) and isinstance(index, int) and not isinstance(mesh, bool):
                    # VRM 0.x weights are percentages.
                    binds.append((mesh_of_gltf_mesh.get(mesh, []), index, _bind_weight(bind.get("weight"), 100.0) / 100.0))
            expressions.append((name, binds))
    for name, binds in expressions:
        for meshes, target, weight in binds:
            for mesh in meshes:
                if 0 <= target < len(tokens[mesh]):
                    result.setdefault(mesh, {}).setdefault(name, []).append((tokens[mesh][target], weight))
    if expressions:
        for mesh in range(len(tokens)):
            if tokens[mesh]:
                table = result.setdefault(mesh, {})
                for name, _ in expressions:
                    table.setdefault(name, [])
    return result


def _viseme_mapping(source_names: Sequence[str], tokens: Sequence[str], expressions: Mapping[str, list[tuple[str, float]]]) -> VisemeMapping | None:
    """The 15-viseme mapping of one mesh, from its target names or its VRM expressions."""
    from vrz_cli.speech.visemes import viseme_mapping_for

    expression_names = list(expressions)
    candidates = expression_names + [name for name in source_names if name not in expressions]
    vocabulary, mapping, _missing = viseme_mapping_for(candidates)
    if vocabulary == "none":
        return None
    token_of = dict(zip(source_names, tokens))
    names, targets, weights = [], [], []
    for viseme, entries in mapping.items():
        combined: dict[str, float] = {}
        for name, weight in entries:
            if name in expressions:
                for token, bind_weight in expressions[name]:
                    combined[token] = max(combined.get(token, 0.0), float(weight) * bind_weight)
            elif name in token_of:
                combined[token_of[name]] = max(combined.get(token_of[name], 0.0), float(weight))
        for token in sorted(combined):
            if combined[token] > 0.0:
                names.append(viseme)
                targets.append(token)
                weights.append(combined[token])
    if not names:
        return None
    return VisemeMapping("oculus15", vocabulary, tuple(names), tuple(targets), tuple(weights))


# ---------------------------------------------------------------------------
# The whole character


def read_character(path: str | os.PathLike, options: ImportCharacterOptions = ImportCharacterOptions()) -> Character:
    """Read a glTF/GLB/VRM file into a :class:`Character` (no files are written).

    Every fault in the file raises a VrzError naming its JSON pointer.
    """
    # Hostile numbers overflow inside numpy; the results are checked for
    # finiteness where they matter, so the floating-point warnings are noise.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _read_character(Path(path), options)


def _read_character(path: Path, options: ImportCharacterOptions) -> Character:
    doc = _load_document(path)
    source = doc.source
    nodes, parents, order = _node_graph(doc)
    node_translations, node_rotations, node_scales = _node_trs(doc, nodes)
    node_local = trs_matrices(node_translations, node_rotations, node_scales)
    vrm_version, bone_of_node = _vrm_humanoid(doc, len(nodes))
    if vrm_version is not None:
        _check_humanoid_hierarchy(doc, bone_of_node, parents, vrm_version)
    skins = _skins(doc, len(nodes))
    joint_nodes = _joint_nodes(nodes, parents, order, skins, bone_of_node)
    if not joint_nodes:
        raise BadDataError("the file has no skin, no humanoid bones and no mesh: nothing to import", where=_where(source, "nodes"))
    joint_of_node = {node: joint for joint, node in enumerate(joint_nodes)}
    joint_parents = np.array([joint_of_node.get(int(parents[node]), -1) for node in joint_nodes], dtype=np.int64)
    plan = _scale_plan(joint_nodes, joint_parents, parents, node_local, node_scales, _animated_scales(doc), source)
    rest_translations, rest_rotations, rest_scales = plan.apply(node_translations[joint_nodes], node_rotations[joint_nodes], node_scales[joint_nodes])
    rest_world = local_to_world_matrices(joint_parents, trs_matrices(rest_translations, rest_rotations, rest_scales))
    if not np.all(np.isfinite(rest_world)):
        node = joint_nodes[int(np.flatnonzero(~np.all(np.isfinite(rest_world), axis=(1, 2)))[0])]
        raise BadDataError(f"the rest pose of joint node {node} overflows (huge translations or scales)", where=_where(source, "nodes", node))

    # Bind transforms: one matrix G per skin makes UsdSkel's skinning equal glTF's.
    bind = np.full((len(joint_nodes), 4, 4), np.nan)
    skin_geometry: list[np.ndarray] = []
    skin_joint_maps: list[np.ndarray] = []
    for skin_index, (skin_nodes, inverse_bind) in enumerate(skins):
        joints = np.array([joint_of_node[node] for node in skin_nodes], dtype=np.int64)
        # glTF's joint world matrices carry the pushed scales; ours do not.
        carried = np.tile(np.eye(4), (len(joints), 1, 1))
        carried[:, :3, :3] *= plan.carried[joints][:, None, None]
        inverse_bind = carried @ inverse_bind
        assigned = np.flatnonzero(~np.isnan(bind[joints, 0, 0]))
        if len(assigned):
            reference = int(assigned[0])
            geometry = bind[joints[reference]] @ inverse_bind[reference]
        else:
            depth = np.array([_depth(joint_parents, joint) for joint in joints])
            reference = int(np.argmin(depth))
            geometry = rest_world[joints[reference]] @ inverse_bind[reference]
        try:
            candidates = geometry[None] @ np.linalg.inv(inverse_bind)
        except np.linalg.LinAlgError:
            raise BadDataError("an inverse bind matrix is singular", where=_where(source, "skins", skin_index, "inverseBindMatrices")) from None
        fresh = np.isnan(bind[joints, 0, 0])
        if np.any(~fresh):
            existing = bind[joints[~fresh]]
            scale = max(1.0, float(np.abs(existing[:, :3, 3]).max()))
            deviation = float(np.abs(candidates[~fresh] - existing).max())
            if deviation > 1e-4 * scale:
                logger.warning("%s: skin %d disagrees with an earlier skin on shared bind poses (by %.3g); its meshes are skinned "
                               "with the first skin's bind pose", source, skin_index, deviation)
        bind[joints[fresh]] = candidates[fresh]
        skin_geometry.append(geometry)
        skin_joint_maps.append(joints)
    unbound = np.isnan(bind[:, 0, 0])
    bind[unbound] = rest_world[unbound]
    determinants = np.linalg.det(bind[:, :3, :3]) if np.all(np.isfinite(bind)) else np.zeros(len(bind))
    bad = np.flatnonzero(~np.isfinite(determinants) | (np.abs(determinants) < 1e-30))
    if len(bad):
        node = joint_nodes[int(bad[0])]
        raise BadDataError(f"joint node {node} has a singular or non-finite bind transform (zero or huge scale)",
                           where=_where(source, "nodes", node))

    joint_names, source_names = _joint_names(nodes, joint_nodes)
    skeleton = Skeleton(joint_names, joint_parents, rest_translations, rest_rotations, source_names=source_names)

    # Meshes: one per mesh node, primitives merged.
    gltf_meshes = _array(doc.json, "meshes", source)
    mesh_names_taken: set[str] = set()
    token_names_taken: set[str] = set()
    built: list[dict[str, Any]] = []
    used_materials: set[int] = set()
    for node_index in order:
        node = nodes[node_index]
        if "mesh" not in node:
            continue
        mesh_index = _index(node["mesh"], len(gltf_meshes), "mesh", _where(source, "nodes", node_index, "mesh"))
        mesh_json = _object(gltf_meshes[mesh_index], _where(source, "meshes", mesh_index))
        primitives_json = mesh_json.get("primitives")
        if not isinstance(primitives_json, list) or not primitives_json:
            raise ParseError("mesh has no primitives", where=_where(source, "meshes", mesh_index, "primitives"))
        primitives = [p for p in (_read_primitive(doc, mesh_index, i, _object(pj, _where(source, "meshes", mesh_index, "primitives", i)))
                                  for i, pj in enumerate(primitives_json)) if p is not None]
        if not primitives:
            continue
        target_counts = {len(p.targets) for p in primitives}
        if len(target_counts) > 1:
            raise ParseError(f"primitives have different numbers of morph targets {sorted(target_counts)}",
                             where=_where(source, "meshes", mesh_index, "primitives"))
        if "skin" in node:
            skin_index = _index(node["skin"], len(skins), "skin", _where(source, "nodes", node_index, "skin"))
            geometry = skin_geometry[skin_index]
            joint_map = skin_joint_maps[skin_index]
            rigid_joint = None
        else:
            skin_index = None
            ancestor = node_index
            while ancestor not in joint_of_node:
                ancestor = int(parents[ancestor])
            rigid_joint = joint_of_node[ancestor]
            # The product of the locals below the joint, not world⁻¹ · world: a zero scale
            # somewhere above must not make it singular.
            between = np.eye(4)
            step = node_index
            while step != ancestor:
                between = node_local[step] @ between
                step = int(parents[step])
            carried = np.diag([plan.carried[rigid_joint]] * 3 + [1.0])
            geometry = bind[rigid_joint] @ carried @ between
            joint_map = None
        merged = _merge_primitives(doc, primitives, mesh_index, node_index, skin_index, joint_map, rigid_joint, geometry, options)
        name_source = node.get("name") if isinstance(node.get("name"), str) and node.get("name") else mesh_json.get("name")
        name = _unique_identifiers([name_source if isinstance(name_source, str) and name_source else f"mesh{mesh_index}"], "mesh_", mesh_names_taken)[0]
        target_count = target_counts.pop()
        target_source = _target_names(doc, mesh_json, target_count)
        tokens = _unique_identifiers(target_source, "shape_", token_names_taken)
        defaults = np.zeros(target_count)
        for holder, holder_where in ((mesh_json, _where(source, "meshes", mesh_index, "weights")), (node, _where(source, "nodes", node_index, "weights"))):
            if "weights" in holder:
                defaults = _numbers(holder["weights"], target_count, (), holder_where)
        used_materials.update(merged["materials"])
        built.append(dict(merged, name=name, tokens=tokens, target_source=target_source, defaults=defaults,
                          node=node_index, gltf_mesh=mesh_index))

    weighted = np.zeros(len(joint_nodes), dtype=bool)
    for entry in built:
        weighted[np.asarray(entry["joint_indices"])[np.asarray(entry["joint_weights"]) > 0.0]] = True
    naming = _naming(skeleton, joint_nodes, bone_of_node, vrm_version, options, weighted)
    character_skeleton = CharacterSkeleton(skeleton, rest_scales, bind, tuple(joint_nodes), naming, _tips(skeleton))
    image_table = _ImageTable(doc)
    materials_by_index = _materials(doc, used_materials, image_table)
    images = image_table.loaded()

    meshes = []
    for entry in built:
        slots = sorted(set(entry["materials"]))
        slot_of = {material: slot for slot, material in enumerate(slots)}
        face_materials = np.array([slot_of[m] for m in entry["face_material_indices"]], dtype=np.int64)
        materials = tuple(materials_by_index[m] for m in slots)
        thumbnail = next((f"./{TEXTURES_FOLDER}/{Path(m.base_color_texture.file).stem}_thumb.png" for m in materials
                          if m.base_color_texture is not None), None)
        mesh = SkinnedMesh(
            entry["name"], entry["points"], entry["normals"], entry["triangles"], entry["joint_indices"], entry["joint_weights"],
            entry["uvs"][0] if entry["uvs"] else None,
            display_color=tuple(float(c) for c in materials[0].base_color_factor[:3]) if materials else None,
            blend_shape_names=tuple(entry["tokens"]),
            blend_shape_offsets=entry["offsets"],
            blend_shape_normal_offsets=entry["normal_offsets"],
            blend_shape_source_names=tuple(entry["target_source"]),
            default_blend_shape_weights=entry["defaults"] if len(entry["tokens"]) else None,
            materials=materials,
            face_materials=face_materials,
            extra_uvs=tuple(entry["uvs"][1:]),
            double_sided=any(m.double_sided for m in materials),
            thumbnail=thumbnail,
            custom_data={"vrz:sourceNode": int(entry["node"]), "vrz:sourceMesh": int(entry["gltf_mesh"])},
        )
        if options.uv == "auto" and mesh.uvs is None and len(mesh.triangles):
            mesh = _atlas(mesh)
        meshes.append(mesh)

    # Blend-shape weights of every mesh, side by side, for the clips.
    default_weights = np.concatenate([entry["defaults"] for entry in built]) if built else np.zeros(0)
    weight_slots: dict[int, tuple[int, int]] = {}
    first = 0
    for entry in built:
        weight_slots[entry["node"]] = (first, len(entry["tokens"]))
        first += len(entry["tokens"])
    frames_per_second = _frame_rate(doc, options.frames_per_second)
    clips = _read_clips(doc, joint_of_node, (node_translations, node_rotations, node_scales), plan, joint_nodes,
                        {node: slot for node, slot in weight_slots.items() if slot[1]}, default_weights, frames_per_second)

    mesh_of_gltf_mesh: dict[int, list[int]] = {}
    mesh_of_node: dict[int, int] = {}
    for position, entry in enumerate(built):
        mesh_of_gltf_mesh.setdefault(entry["gltf_mesh"], []).append(position)
        mesh_of_node[entry["node"]] = position
    expressions = _vrm_expressions(doc, mesh_of_gltf_mesh, mesh_of_node, [list(entry["tokens"]) for entry in built])
    visemes: dict[str, VisemeMapping] = {}
    expression_table: dict[str, tuple[tuple[str, str, float], ...]] = {}
    for position, entry in enumerate(built):
        if not entry["tokens"]:
            continue
        mesh_expressions = expressions.get(position, {})
        mapping = _viseme_mapping(entry["target_source"], entry["tokens"], mesh_expressions)
        if mapping is not None:
            visemes[meshes[position].name] = mapping
        if mesh_expressions:
            expression_table[meshes[position].name] = tuple(
                (name, token, weight) for name, binds in mesh_expressions.items() for token, weight in binds)
    return Character(
        source=path.name,
        skeleton=character_skeleton,
        meshes=tuple(meshes),
        materials=tuple(materials_by_index[index] for index in sorted(materials_by_index)),
        images=tuple(images),
        clips=tuple(clips),
        frames_per_second=frames_per_second,
        visemes=visemes,
        expressions=expression_table,
    )


def _depth(parents: np.ndarray, joint: int) -> int:
    depth = 0
    while parents[joint] >= 0:
        joint = int(parents[joint])
        depth += 1
    return depth


def _naming(skeleton: Skeleton, joint_nodes: list[int], bone_of_node: dict[int, str], vrm_version: int | None,
            options: ImportCharacterOptions, weighted: np.ndarray) -> Naming:
    """H-Anim names: the VRM humanoid map, an explicit preset or mapping file, else detection.

    Character rigs carry helper leaves (``HeadEnd_end``, twist bones) that no
    preset knows; when detection over all joints fails it is tried again
    over the joints that move vertices, and the preset found is applied to all.
    """
    from vrz_cli.hanim import names as hanim

    explicit = options.mapping_file is not None or options.convention not in (None, "auto")
    if vrm_version is not None and not explicit:
        preset = "vrm" if vrm_version == 1 else "vrm0"
        bones = [bone_of_node.get(node, "") for node in joint_nodes]
        return Naming(preset, tuple(hanim.map_joint_names(bones, preset)))
    naming = resolve_naming(skeleton.source_names, convention=options.convention, mapping_file=options.mapping_file)
    if explicit or naming.convention or not np.any(weighted):
        return naming
    detected, _ = hanim.detect_convention([name for name, used in zip(skeleton.source_names, weighted) if used])
    if detected is None:
        return naming
    return resolve_naming(skeleton.source_names, convention=detected)


def _merge_primitives(doc: GltfDocument, primitives: list[_Primitive], mesh_index: int, node_index: int, skin_index: int | None,
                      joint_map: np.ndarray | None, rigid_joint: int | None, geometry: np.ndarray,
                      options: ImportCharacterOptions) -> dict[str, Any]:
    """One mesh from a mesh node's primitives, in skel space at the bind pose."""
    from vrz_cli.core.skinning import normalize_influences

    source = doc.source
    groups: dict[tuple, int] = {}
    vertex_blocks: list[_Primitive] = []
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
        raise BadDataError("vertex positions overflow when placed in skel space (huge transforms)", where=_where(source, "meshes", mesh_index))
    normals = None
    if all(block.normals is not None for block in vertex_blocks):
        normals = _unit(np.concatenate([block.normals for block in vertex_blocks]) @ normal_matrix.T)
    uv_sets = min(len(block.uvs) for block in vertex_blocks)
    # USD's st origin is bottom left, glTF's UV origin top left.
    uvs = [np.concatenate([block.uvs[set_index] for block in vertex_blocks]) * [1.0, -1.0] + [0.0, 1.0] for set_index in range(uv_sets)]
    where = _where(source, "meshes", mesh_index)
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
                [np.where(w > 0.0, j, 0) for j, w in zip(joint_sets, weight_sets)], weight_sets, max_influences=options.max_influences)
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


def _atlas(mesh: SkinnedMesh) -> SkinnedMesh:
    """Give a mesh without UVs an xatlas atlas; seams split vertices, so every per-vertex array is remapped."""
    from vrz_cli.core.mannequin import atlas_uvs

    mapping, new_triangles, uvs = atlas_uvs(mesh.points, mesh.triangles)
    logger.info("mesh %s: generated UVs (%d → %d vertices)", mesh.name, len(mesh.points), len(mapping))
    return replace(
        mesh,
        points=mesh.points[mapping],
        normals=None if mesh.normals is None else mesh.normals[mapping],
        triangles=new_triangles,
        joint_indices=mesh.joint_indices[mapping],
        joint_weights=mesh.joint_weights[mapping],
        uvs=uvs,
        blend_shape_offsets=None if mesh.blend_shape_offsets is None else mesh.blend_shape_offsets[:, mapping],
        blend_shape_normal_offsets=None if mesh.blend_shape_normal_offsets is None else mesh.blend_shape_normal_offsets[:, mapping],
        extra_uvs=tuple(values[mapping] for values in mesh.extra_uvs),
    )


# ---------------------------------------------------------------------------
# Levels of detail


def _lod_mesh(mesh: SkinnedMesh, ratio: float, max_influences: int, *, measure: bool = True) -> tuple[SkinnedMesh, float]:
    """A decimated copy of ``mesh`` with every attribute transferred, and its Hausdorff distance (metres, 0 unless ``measure``)."""
    from vrz_cli.core.lod import build_lod, closest_points, hausdorff_distance

    if len(mesh.triangles) < _MIN_LOD_TRIANGLES:
        return mesh, 0.0
    attributes: dict[str, np.ndarray] = {}
    if mesh.uvs is not None:
        attributes["st"] = mesh.uvs
    for set_index, values in enumerate(mesh.extra_uvs, start=1):
        attributes[f"st{set_index}"] = values
    if mesh.blend_shape_normal_offsets is not None:
        attributes["normal_offsets"] = np.swapaxes(mesh.blend_shape_normal_offsets, 0, 1)
    level = build_lod(
        mesh.points, mesh.triangles, ratio, normals=mesh.normals, joint_indices=mesh.joint_indices,
        joint_weights=mesh.joint_weights, blend_shape_offsets=mesh.blend_shape_offsets, attributes=attributes,
        max_influences=max_influences,
    )
    face_materials = None
    if mesh.face_materials is not None and len(np.unique(mesh.face_materials)) > 1:
        # A new triangle takes the material of the source triangle under its centroid.
        centroids = level.points[level.triangles].mean(axis=1)
        source_triangles, _, _ = closest_points(mesh.points, mesh.triangles, centroids)
        face_materials = np.asarray(mesh.face_materials)[source_triangles]
    elif mesh.face_materials is not None:
        face_materials = np.full(len(level.triangles), int(np.asarray(mesh.face_materials).flat[0]) if len(mesh.face_materials) else 0)
    samples = min(_HAUSDORFF_SAMPLES, 4 * len(mesh.triangles))
    distance = hausdorff_distance(mesh.points, mesh.triangles, level.points, level.triangles, samples=samples) if measure else 0.0
    normal_offsets = level.attributes.get("normal_offsets")
    reduced = replace(
        mesh,
        points=level.points,
        normals=level.normals,
        triangles=level.triangles,
        joint_indices=level.joint_indices,
        joint_weights=level.joint_weights,
        uvs=level.attributes.get("st"),
        extra_uvs=tuple(level.attributes[f"st{i}"] for i in range(1, len(mesh.extra_uvs) + 1)),
        blend_shape_offsets=level.blend_shape_offsets,
        blend_shape_normal_offsets=None if normal_offsets is None else np.swapaxes(normal_offsets, 0, 1),
        face_materials=face_materials,
    )
    return reduced, distance


def _geometry_levels(character: Character, options: ImportCharacterOptions) -> tuple[list[GeometryLevel], list[LodReport]]:
    source_triangles = sum(len(mesh.triangles) for mesh in character.meshes)
    levels = [GeometryLevel("lod0", character.meshes, {"ratio": 1.0, "triangles": source_triangles})] if options.lod else \
        [GeometryLevel("lod0", character.meshes)]
    reports = []
    for number, ratio in enumerate(options.lod, start=1):
        if isinstance(ratio, bool) or not isinstance(ratio, (int, float)) or not 0.0 < float(ratio) < 1.0:
            raise UsageError(f"--lod ratios must lie in (0, 1), got {ratio!r}")
        started = time.perf_counter()
        reduced, distances = [], []
        for mesh in character.meshes:
            lod_mesh, distance = _lod_mesh(mesh, float(ratio), options.max_influences)
            reduced.append(lod_mesh)
            distances.append(distance)
        triangles = sum(len(mesh.triangles) for mesh in reduced)
        seconds = time.perf_counter() - started
        hausdorff = max(distances, default=0.0)
        name = f"lod{number}"
        levels.append(GeometryLevel(name, tuple(reduced), {"ratio": float(ratio), "triangles": triangles, "hausdorff": hausdorff}))
        reports.append(LodReport(name, float(ratio), triangles, source_triangles, hausdorff, seconds))
        logger.info("%s: %d of %d triangles (ratio %g), Hausdorff distance %.4g m", name, triangles, source_triangles,
                    ratio, hausdorff)
        logger.debug("%s built in %.2f s", name, seconds)
    return levels, reports


# ---------------------------------------------------------------------------
# Writing the layers


def _column_to_usd(matrices: np.ndarray):
    from pxr import Vt

    return Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(np.swapaxes(matrices, -1, -2)))


def write_skeleton_layer(asset: Asset, character: Character) -> None:
    from pxr import Sdf, Vt

    from vrz_cli.usd.skel import write_skeleton

    skeleton_data = character.skeleton
    skeleton = skeleton_data.skeleton
    root_path = asset.default_prim.GetPath()
    skel_path = root_path.AppendChild(SKELETON_PRIM)
    with asset.controller("skeleton") as controller:
        stage = controller.stage
        skel = write_skeleton(stage, skel_path, skeleton)
        skel.GetRestTransformsAttr().Set(_column_to_usd(trs_matrices(skeleton.rest_translations, skeleton.rest_rotations, skeleton_data.rest_scales)))
        skel.GetBindTransformsAttr().Set(_column_to_usd(skeleton_data.bind_transforms))
        prim = skel.GetPrim()
        apply_humanoid_api(prim, skeleton_data.naming, skeleton.source_names)
        prim.CreateAttribute("vrz:sourceNodes", Sdf.ValueTypeNames.IntArray, custom=True, variability=Sdf.VariabilityUniform).Set(
            Vt.IntArray(list(skeleton_data.nodes)))
        prim.SetCustomDataByKey("vrz:source", character.source)
        joint_tips = [joint for joint, _ in skeleton_data.tips]
        site_names = site_names_for_tips(skeleton.joint_names, skeleton_data.naming.hanim_joints, joint_tips)
        sites = [Site(name, joint, offset) for name, (joint, offset) in zip(site_names, skeleton_data.tips)]
        write_sites(stage, root_path, skel_path, skeleton.joint_names, skeleton_data.naming.segments(), sites)


def write_integument_layer(asset: Asset, character: Character, options: ImportCharacterOptions) -> list[LodReport]:
    from pxr import Sdf, UsdGeom, Vt

    from vrz_cli.usd.integument import write_geometry, write_material
    from vrz_cli.usd.schemas import VISEME_SET_API
    from vrz_cli.io.textures import convert_for_usd, thumbnail

    levels, reports = _geometry_levels(character, options)
    root_path = asset.default_prim.GetPath()
    texture_folder = asset.folder / TEXTURES_FOLDER
    written: dict[str, Path] = {}
    for image in character.images:
        target = convert_for_usd(image.data, image.mime, texture_folder, image.stem, max_size=options.max_texture,
                                 color_space=image.color_space)
        written[image.file] = target
        if f"./{TEXTURES_FOLDER}/{target.name}" != image.file:
            raise BadDataError(f"texture {image.stem!r} was written as {target.name!r}, expected {Path(image.file).name!r}")
    for mesh in character.meshes:
        if mesh.thumbnail is None:
            continue
        texture = next(m.base_color_texture for m in mesh.materials if m.base_color_texture is not None)
        thumb_path = asset.folder / mesh.thumbnail
        if texture.file in written and not thumb_path.is_file():
            thumbnail(written[texture.file], thumb_path, size=THUMBNAIL_SIZE)

    def decorate(prim, mesh: SkinnedMesh) -> None:
        mapping = character.visemes.get(mesh.name)
        if mapping is not None:
            prim.ApplyAPI(VISEME_SET_API)
            prim.GetAttribute("viseme:set").Set(mapping.vocabulary)
            prim.GetAttribute("viseme:names").Set(Vt.TokenArray(list(mapping.names)))
            prim.GetAttribute("viseme:targets").Set(Vt.TokenArray(list(mapping.targets)))
            prim.GetAttribute("viseme:targetWeights").Set(Vt.FloatArray(list(mapping.weights)))
            prim.SetCustomDataByKey("vrz:visemeSource", mapping.source)
        expressions = character.expressions.get(mesh.name)
        if expressions:
            for attribute_name, type_name, values in (
                ("vrz:expressionNames", Sdf.ValueTypeNames.TokenArray, Vt.TokenArray([e[0] for e in expressions])),
                ("vrz:expressionTargets", Sdf.ValueTypeNames.TokenArray, Vt.TokenArray([e[1] for e in expressions])),
                ("vrz:expressionWeights", Sdf.ValueTypeNames.FloatArray, Vt.FloatArray([e[2] for e in expressions])),
            ):
                prim.CreateAttribute(attribute_name, type_name, custom=True, variability=Sdf.VariabilityUniform).Set(values)

    with asset.controller("integument") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(MATERIALS_SCOPE))
        material_paths = {}
        for material in character.materials:
            usd_material = write_material(stage, root_path.AppendChild(MATERIALS_SCOPE).AppendChild(material.name), material)
            material_paths[material.name] = usd_material.GetPath()
        write_geometry(stage, root_path.AppendChild(GEOMETRY_SCOPE), root_path.AppendChild(SKELETON_PRIM), levels, material_paths,
                       on_mesh=decorate)
    return reports


def write_motion_layer(asset: Asset, character: Character) -> None:
    from pxr import Sdf, UsdGeom, UsdSkel, Vt

    from vrz_cli.usd.skel import write_animation

    root_path = asset.default_prim.GetPath()
    joint_paths = character.skeleton.skeleton.joint_paths()
    tokens = list(character.blend_shape_tokens)
    with asset.controller("motion") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(MOTION_SCOPE))
        first_clip = None
        for clip in character.clips:
            clip_path = root_path.AppendChild(MOTION_SCOPE).AppendChild(clip.name)
            animation = write_animation(stage, clip_path, joint_paths, clip.translations, clip.rotations, clip.scales)
            if tokens and clip.blend_shape_weights is not None:
                animation.CreateBlendShapesAttr(Vt.TokenArray(tokens))
                weights_attribute = animation.CreateBlendShapeWeightsAttr()
                weights32 = np.ascontiguousarray(clip.blend_shape_weights, dtype=np.float32)
                for frame in range(clip.frame_count):
                    weights_attribute.Set(Vt.FloatArray.FromNumpy(weights32[frame]), float(frame))
            prim = animation.GetPrim()
            prim.SetCustomDataByKey("vrz:source", character.source)
            prim.SetCustomDataByKey("vrz:sourceName", clip.source_name)
            prim.SetCustomDataByKey("vrz:framesPerSecond", float(character.frames_per_second))
            prim.SetCustomDataByKey("vrz:frameCount", int(clip.frame_count))
            first_clip = first_clip or clip_path
        if first_clip is not None:
            skel_prim = stage.OverridePrim(root_path.AppendChild(SKELETON_PRIM))
            UsdSkel.BindingAPI.Apply(skel_prim)
            UsdSkel.BindingAPI(skel_prim).CreateAnimationSourceRel().SetTargets([Sdf.Path(first_clip)])


def _layer_format(options: ImportCharacterOptions, character: Character) -> str:
    if options.layer_format in ("usda", "usdc"):
        return options.layer_format
    if options.layer_format != "auto":
        raise UsageError(f"--format must be usda, usdc or auto, got {options.layer_format!r}")
    samples = sum(clip.frame_count for clip in character.clips) * character.skeleton.skeleton.joint_count
    return "usdc" if samples > _USDC_THRESHOLD else "usda"


def _check_options(options: ImportCharacterOptions) -> None:
    if options.uv not in ("keep", "auto"):
        raise UsageError(f"--uv must be keep or auto, got {options.uv!r}")
    if options.max_texture is not None and (isinstance(options.max_texture, bool) or not isinstance(options.max_texture, int)
                                            or options.max_texture < 1):
        raise UsageError(f"--max-texture must be a positive number of pixels, got {options.max_texture!r}")
    if isinstance(options.max_influences, bool) or not isinstance(options.max_influences, int) or not 1 <= options.max_influences <= 8:
        raise UsageError(f"max influences must be 1…8, got {options.max_influences!r}")
    for ratio in options.lod:
        if isinstance(ratio, bool) or not isinstance(ratio, (int, float)) or not 0.0 < float(ratio) < 1.0:
            raise UsageError(f"--lod ratios must lie in (0, 1), got {ratio!r}")


# Meshes with more values than this (points and blend-shape offsets) go into a
# crate integument layer: as text they run to tens of MB and parse slowly.
_INTEGUMENT_USDC_VALUES = 300_000


def _integument_samples(character) -> int:
    total = 0
    for mesh in character.meshes:
        total += int(np.size(mesh.points))
        if mesh.blend_shape_offsets is not None:
            total += int(np.size(mesh.blend_shape_offsets))
    return total


def import_character(path: str | os.PathLike, output: str | os.PathLike,
                     options: ImportCharacterOptions = ImportCharacterOptions()) -> ImportCharacterResult:
    """Import a ``.glb``/``.gltf``/``.vrm`` character as the new asset folder ``output``."""
    _check_options(options)
    started = time.perf_counter()
    character = read_character(path, options)
    folder = Path(output)
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=character.frames_per_second,
                             motion_format=_layer_format(options, character))
    with Asset.create(folder, settings, force=options.force) as asset:
        write_skeleton_layer(asset, character)
        if _integument_samples(character) > _INTEGUMENT_USDC_VALUES:
            asset.set_layer_format("integument", "usdc")
        reports = write_integument_layer(asset, character, options)
        if character.clips:
            write_motion_layer(asset, character)
            asset.update_time_range(0, max(clip.frame_count for clip in character.clips) - 1)
        root_name = asset.root_path.name
    naming = character.skeleton.naming
    result = ImportCharacterResult(
        asset_path=folder / root_name,
        joints=character.skeleton.skeleton.joint_count,
        meshes=len(character.meshes),
        vertices=sum(len(mesh.points) for mesh in character.meshes),
        triangles=sum(len(mesh.triangles) for mesh in character.meshes),
        blend_shapes=len(character.blend_shape_tokens),
        materials=len(character.materials),
        textures=len(character.images),
        clips=tuple(clip.name for clip in character.clips),
        frames_per_second=character.frames_per_second,
        convention=naming.convention,
        hanim_mapped=sum(1 for name in naming.hanim_joints if name),
        viseme_sets=tuple(sorted({mapping.source for mapping in character.visemes.values()})),
        lods=tuple(reports),
    )
    logger.debug("%s: imported in %.2f s", path, time.perf_counter() - started)
    return result

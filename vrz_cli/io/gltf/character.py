"""Skinned glTF/GLB characters and VRM avatars read into a pure-numpy :class:`Character`.

:func:`read_character` reads the whole file and writes nothing; the
``import-character`` step writes the result as layers (see
:mod:`vrz_cli.import_character` and :mod:`vrz_cli.usd.character`).

* **Skeleton** (:mod:`vrz_cli.io.gltf.skeleton`): the union of all skins
  (RobotExpressive and the VALID avatars have one skin per mesh over the same
  joints), plus the VRM humanoid-bone nodes and the nodes that carry rigid
  meshes. Nodes between joints join the skeleton; nodes above the top joints
  (armatures, a scale on the root) are folded into the roots. Joints are
  ordered parents first; names are sanitised path tokens and the originals
  are kept as source names. VRM files whose humanoid bones are plain nodes
  without a skin (``debug_robot.vrm``) get their skeleton from those nodes'
  hierarchy. H-Anim names come from the VRM humanoid map
  (:mod:`vrz_cli.io.gltf.vrm`) or from a preset / mapping file; ``_tip``
  sites sit at the leaf joints.
* **Meshes** (:mod:`vrz_cli.io.gltf.primitives`): one
  :class:`~vrz_cli.core.mesh.SkinnedMesh` per mesh node, primitives merged,
  materials as slots (:mod:`vrz_cli.io.gltf.materials`), morph targets as
  blend shapes; viseme mappings where the targets (or VRM expressions) look
  like visemes.
* **Clips** (:mod:`vrz_cli.io.gltf.animation`): one per glTF animation,
  resampled onto the frame grid; animations on one timeline that drive
  different nodes are merged (``merge_animations``).

Spaces and units. glTF is metres, Y up, right-handed, and **skel space is
glTF's scene space**. Quaternions are x, y, z, w. UsdSkel skins with
``jointSkel · bindTransform⁻¹ · point`` and glTF with
``jointWorld · inverseBindMatrix · vertex``; points are placed as
``G · vertex`` with one matrix ``G`` per skin and bind transforms
``G · inverseBindMatrix⁻¹``, which makes the two agree exactly, also when the
bind pose differs from the rest pose and when ``KHR_mesh_quantization``
hides the dequantisation in the inverse bind matrices. A uniform, constant
scale on a joint or above the roots (an armature's 100 or 0.01) is pushed
into the translations below it, because SkelAnimation stores scales as
half floats; the skinning is unchanged by that.

Time: glTF animation times are seconds; clips are sampled at frames
``0 … F-1`` with a frame rate chosen so that every keyframe falls on a frame
(24, 25, 30, 48, 50, 60 or 120 fps, otherwise 60).

Bad input raises :class:`~vrz_cli.errors.ParseError` /
:class:`~vrz_cli.errors.BadDataError` whose ``where`` is
``<file>#/json/pointer``.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from vrz_cli.core.mesh import BlendShapes, MaterialData, SkinnedMesh, with_generated_uvs
from vrz_cli.core.skeleton import Skeleton, local_to_world_matrices, trs_matrices
from vrz_cli.errors import BadDataError, ParseError
from vrz_cli.io.gltf.animation import CharacterClip, frame_rate, read_clips
from vrz_cli.io.gltf.fields import json_array, json_index, json_numbers, json_object, unique_identifiers
from vrz_cli.io.gltf.materials import TEXTURES_FOLDER, ImageData, ImageTable, read_materials
from vrz_cli.io.image_headers import MAX_IMAGE_PIXELS
from vrz_cli.io.gltf.primitives import merge_primitives, read_primitive, target_names
from vrz_cli.io.gltf.read import GltfDocument, json_pointer, read_gltf
from vrz_cli.io.gltf.skeleton import (
    animated_scales,
    joint_names_of,
    leaf_tips,
    node_graph,
    node_trs,
    read_skins,
    scale_plan,
    select_joint_nodes,
)
from vrz_cli.io.gltf.vrm import VisemeMapping, check_humanoid_hierarchy, viseme_mapping, vrm_expressions, vrm_humanoid
from vrz_cli.hanim.naming import Naming, resolve_naming

logger = logging.getLogger(__name__)

__all__ = ["Character", "CharacterClip", "CharacterSkeleton", "ReadOptions", "read_character"]


@dataclass(frozen=True)
class ReadOptions:
    """How :func:`read_character` reads a file.

    ``convention``/``mapping_file``: H-Anim naming (preset name or TOML file);
    by default VRM files use their humanoid map and other files are detected.
    ``frames_per_second``: the frame grid of the clips (default: the rate the
    keyframes fall on). ``max_influences``: joints kept per vertex (1…8).
    ``uv``: ``"keep"`` or ``"auto"`` (xatlas UVs for meshes that have none).
    ``allow_outside``: folders besides the file's own from which buffer and
    image URIs may be read (by default a URI that leaves the file's folder,
    by an absolute path, ``..`` or a symbolic link, is refused).
    ``max_image_pixels``: the most pixels (width × height) an image may
    declare in its header (default 8192 × 8192). ``merge_animations``:
    ``auto`` merges animations that share one time span and drive different
    nodes into one clip, ``never`` keeps one clip per animation, ``all``
    makes one clip of all (:func:`vrz_cli.io.gltf.animation.animation_groups`).
    """

    convention: str | None = None
    mapping_file: str | None = None
    frames_per_second: float | None = None
    max_influences: int = 8
    uv: str = "keep"
    allow_outside: tuple[Path, ...] = ()
    max_image_pixels: int = MAX_IMAGE_PIXELS
    merge_animations: str = "auto"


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


@dataclass(frozen=True, eq=False)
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
class Character:
    """A character as plain data: what the ``import-character`` step writes."""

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


def _load_document(path: Path, allow_outside: tuple[Path, ...] = ()) -> GltfDocument:
    from vrz_cli.io.gltf.meshopt import decode_meshopt_document

    doc = read_gltf(path, allow_outside=allow_outside)
    source = doc.source
    asset = doc.json.get("asset")
    if not isinstance(asset, dict) or not isinstance(asset.get("version"), str) or not asset["version"].startswith("2."):
        raise ParseError(f"not a glTF 2.0 document (asset.version is {asset.get('version') if isinstance(asset, dict) else asset!r})",
                         where=json_pointer(source, "asset", "version"))
    required = doc.json.get("extensionsRequired", [])
    if not isinstance(required, list):
        raise ParseError("'extensionsRequired' must be an array", where=json_pointer(source, "extensionsRequired"))
    for position, name in enumerate(required):
        if name not in SUPPORTED_EXTENSIONS:
            raise BadDataError(f"the file requires extension {name!r}, which vrz does not support",
                               where=json_pointer(source, "extensionsRequired", position))
    return decode_meshopt_document(doc)


def read_character(path: str | os.PathLike, options: ReadOptions | None = None) -> Character:
    """Read a glTF/GLB/VRM file into a :class:`Character` (no files are written).

    Every fault in the file raises a VrzError naming its JSON pointer.
    """
    # Hostile numbers overflow inside numpy; the results are checked for
    # finiteness where they matter, so the floating-point warnings are noise.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _read_character(Path(path), options or ReadOptions())


def _read_character(path: Path, options: ReadOptions) -> Character:
    doc = _load_document(path, tuple(options.allow_outside))
    source = doc.source
    nodes, parents, order = node_graph(doc)
    node_translations, node_rotations, node_scales = node_trs(doc, nodes)
    node_local = trs_matrices(node_translations, node_rotations, node_scales)
    vrm_version, bone_of_node = vrm_humanoid(doc, len(nodes))
    if vrm_version is not None:
        check_humanoid_hierarchy(doc, bone_of_node, parents, vrm_version)
    skins = read_skins(doc, len(nodes))
    joint_nodes = select_joint_nodes(nodes, parents, order, skins, bone_of_node)
    if not joint_nodes:
        raise BadDataError("the file has no skin, no humanoid bones and no mesh: nothing to import", where=json_pointer(source, "nodes"))
    joint_of_node = {node: joint for joint, node in enumerate(joint_nodes)}
    joint_parents = np.array([joint_of_node.get(int(parents[node]), -1) for node in joint_nodes], dtype=np.int64)
    plan = scale_plan(joint_nodes, joint_parents, parents, node_local, node_scales, animated_scales(doc), source)
    rest_translations, rest_rotations, rest_scales = plan.apply(node_translations[joint_nodes], node_rotations[joint_nodes], node_scales[joint_nodes])
    rest_world = local_to_world_matrices(joint_parents, trs_matrices(rest_translations, rest_rotations, rest_scales))
    if not np.all(np.isfinite(rest_world)):
        node = joint_nodes[int(np.flatnonzero(~np.all(np.isfinite(rest_world), axis=(1, 2)))[0])]
        raise BadDataError(f"the rest pose of joint node {node} overflows (huge translations or scales)", where=json_pointer(source, "nodes", node))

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
            raise BadDataError("an inverse bind matrix is singular", where=json_pointer(source, "skins", skin_index, "inverseBindMatrices")) from None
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
                           where=json_pointer(source, "nodes", node))

    joint_names, source_names = joint_names_of(nodes, joint_nodes)
    skeleton = Skeleton(joint_names, joint_parents, rest_translations, rest_rotations, source_names=source_names)

    # Meshes: one per mesh node, primitives merged.
    gltf_meshes = json_array(doc.json, "meshes", source)
    mesh_names_taken: set[str] = set()
    token_names_taken: set[str] = set()
    built: list[dict[str, Any]] = []
    used_materials: set[int] = set()
    for node_index in order:
        node = nodes[node_index]
        if "mesh" not in node:
            continue
        mesh_index = json_index(node["mesh"], len(gltf_meshes), "mesh", json_pointer(source, "nodes", node_index, "mesh"))
        mesh_json = json_object(gltf_meshes[mesh_index], json_pointer(source, "meshes", mesh_index))
        primitives_json = mesh_json.get("primitives")
        if not isinstance(primitives_json, list) or not primitives_json:
            raise ParseError("mesh has no primitives", where=json_pointer(source, "meshes", mesh_index, "primitives"))
        primitives = [p for p in (read_primitive(doc, mesh_index, i, json_object(pj, json_pointer(source, "meshes", mesh_index, "primitives", i)))
                                  for i, pj in enumerate(primitives_json)) if p is not None]
        if not primitives:
            continue
        target_counts = {len(p.targets) for p in primitives}
        if len(target_counts) > 1:
            raise ParseError(f"primitives have different numbers of morph targets {sorted(target_counts)}",
                             where=json_pointer(source, "meshes", mesh_index, "primitives"))
        if "skin" in node:
            skin_index = json_index(node["skin"], len(skins), "skin", json_pointer(source, "nodes", node_index, "skin"))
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
        merged = merge_primitives(doc, primitives, mesh_index, node_index, skin_index, joint_map, rigid_joint, geometry, options.max_influences)
        name_source = node.get("name") if isinstance(node.get("name"), str) and node.get("name") else mesh_json.get("name")
        name = unique_identifiers([name_source if isinstance(name_source, str) and name_source else f"mesh{mesh_index}"], "mesh_", mesh_names_taken)[0]
        target_count = target_counts.pop()
        target_source = target_names(doc, mesh_json, target_count)
        tokens = unique_identifiers(target_source, "shape_", token_names_taken)
        defaults = np.zeros(target_count)
        for holder, holder_where in ((mesh_json, json_pointer(source, "meshes", mesh_index, "weights")), (node, json_pointer(source, "nodes", node_index, "weights"))):
            if "weights" in holder:
                defaults = json_numbers(holder["weights"], target_count, (), holder_where)
        used_materials.update(merged["materials"])
        built.append(dict(merged, name=name, tokens=tokens, target_source=target_source, defaults=defaults,
                          node=node_index, gltf_mesh=mesh_index))

    weighted = np.zeros(len(joint_nodes), dtype=bool)
    for entry in built:
        weighted[np.asarray(entry["joint_indices"])[np.asarray(entry["joint_weights"]) > 0.0]] = True
    naming = _naming(skeleton, joint_nodes, bone_of_node, vrm_version, options, weighted)
    character_skeleton = CharacterSkeleton(skeleton, rest_scales, bind, tuple(joint_nodes), naming, leaf_tips(skeleton))
    image_table = ImageTable(doc, options.max_image_pixels)
    materials_by_index = read_materials(doc, used_materials, image_table)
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
            blend_shapes=BlendShapes(tuple(entry["tokens"]), entry["offsets"], entry["normal_offsets"], tuple(entry["target_source"]),
                                     entry["defaults"]) if entry["tokens"] else None,
            materials=materials,
            face_materials=face_materials,
            extra_uvs=tuple(entry["uvs"][1:]),
            double_sided=any(m.double_sided for m in materials),
            thumbnail=thumbnail,
            custom_data={"vrz:sourceNode": int(entry["node"]), "vrz:sourceMesh": int(entry["gltf_mesh"])},
        )
        if options.uv == "auto" and mesh.uvs is None and len(mesh.triangles):
            mesh = with_generated_uvs(mesh)
        meshes.append(mesh)

    # Blend-shape weights of every mesh, side by side, for the clips.
    default_weights = np.concatenate([entry["defaults"] for entry in built]) if built else np.zeros(0)
    weight_slots: dict[int, tuple[int, int]] = {}
    first = 0
    for entry in built:
        weight_slots[entry["node"]] = (first, len(entry["tokens"]))
        first += len(entry["tokens"])
    frames_per_second = frame_rate(doc, options.frames_per_second)
    clips = read_clips(doc, joint_of_node, (node_translations, node_rotations, node_scales), plan, joint_nodes,
                        {node: slot for node, slot in weight_slots.items() if slot[1]}, default_weights, frames_per_second,
                        merge=options.merge_animations, joint_parents=skeleton.parents)

    mesh_of_gltf_mesh: dict[int, list[int]] = {}
    mesh_of_node: dict[int, int] = {}
    for position, entry in enumerate(built):
        mesh_of_gltf_mesh.setdefault(entry["gltf_mesh"], []).append(position)
        mesh_of_node[entry["node"]] = position
    expressions = vrm_expressions(doc, mesh_of_gltf_mesh, mesh_of_node, [list(entry["tokens"]) for entry in built])
    visemes: dict[str, VisemeMapping] = {}
    expression_table: dict[str, tuple[tuple[str, str, float], ...]] = {}
    for position, entry in enumerate(built):
        if not entry["tokens"]:
            continue
        mesh_expressions = expressions.get(position, {})
        mapping = viseme_mapping(entry["target_source"], entry["tokens"], mesh_expressions)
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
            options: ReadOptions, weighted: np.ndarray) -> Naming:
    """H-Anim names: the VRM humanoid map, an explicit preset or mapping file, else detection.

    Character rigs carry helper leaves (``HeadEnd_end``, twist bones) that no
    preset knows; when detection over all joints fails it is tried again
    over the joints that move vertices, and the preset found is applied to all.
    """
    from vrz_cli import hanim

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

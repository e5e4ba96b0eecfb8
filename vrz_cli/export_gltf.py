"""The ``export-gltf`` step: an asset as one binary glTF 2.0 file.

* The Skeleton becomes a node hierarchy (rest TRS per joint) and a skin whose
  inverse bind matrices are the inverses of UsdSkel's ``bindTransforms``.
* The integument's skinned meshes become glTF meshes with JOINTS_n/WEIGHTS_n;
  a skeleton-only asset gets the generated mannequin (``skin`` picks its mode).
* Each SkelAnimation becomes a glTF animation with LINEAR translation and
  rotation channels per joint (and scale where it is not 1); input times are
  seconds from the clip's first sample.
* glTF is metres and Y up: a stage in other units is scaled, a Z-up stage is
  put under a node rotating Z up to Y up.

The result passes the Khronos glTF-Validator; with ``validate`` the exporter
runs it and deletes the file if it reports errors, so no invalid GLB is left.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import quat
from .errors import BadDataError, UsageError, ValidationError
from .export_bvh import animation_in_skeleton_order, find_skeleton_prim
from .gltf import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, GltfBuilder
from .stage import Asset
from .usdskel import _column_matrices, read_animation, read_skeleton

logger = logging.getLogger(__name__)

SKIN_CHOICES = ("asset", "smooth", "rigid", "stitched", "none")


@dataclass(frozen=True)
class ExportGltfOptions:
    """``clip``: only this clip (default: all). ``skin``: "asset" uses the
    integument's meshes (the mannequin if there are none), a mode name
    regenerates the mannequin in that mode, "none" writes the skeleton only.
    ``validate``: run the Khronos glTF-Validator on the result."""

    clip: str | None = None
    skin: str = "asset"
    validate: bool = True


@dataclass(frozen=True)
class ExportGltfResult:
    path: Path
    joints: int
    vertices: int
    animations: int
    validator_errors: int | None = None
    validator_warnings: int | None = None


def _skin_meshes(asset: Asset, skel_prim, skeleton, skin: str) -> list:
    from pxr import UsdGeom, UsdSkel

    from .integument import read_skinned_mesh

    if skin not in SKIN_CHOICES:
        raise UsageError(f"--skin must be one of {SKIN_CHOICES}, got {skin!r}")
    if skin == "none":
        return []
    joint_tokens = skeleton.joint_paths()
    if skin == "asset":
        meshes = []
        for prim in asset.stage.Traverse():
            if not prim.IsA(UsdGeom.Mesh) or not prim.HasAPI(UsdSkel.BindingAPI):
                continue
            targets = UsdSkel.BindingAPI(prim).GetSkeletonRel().GetTargets()
            if targets and targets[0] == skel_prim.GetPath():
                meshes.append(read_skinned_mesh(prim, joint_tokens))
        if meshes:
            return meshes
        skin = "smooth"
    from .export_bvh import _end_sites
    from .integument import SkinnedMesh
    from .mannequin import build_mannequin

    mannequin = build_mannequin(skeleton, mode=skin, tips=_end_sites(asset, skel_prim, skeleton))
    return [SkinnedMesh("Mannequin", mannequin.points, mannequin.normals, mannequin.triangles,
                        mannequin.joint_indices, mannequin.joint_weights, mannequin.uvs, (0.72, 0.72, 0.76))]


def _add_mesh(builder: GltfBuilder, mesh, material: int) -> int:
    attributes = {
        "POSITION": builder.add_accessor(mesh.points.astype(np.float32), target=ARRAY_BUFFER),
    }
    if mesh.normals is not None:
        normals = mesh.normals / np.maximum(np.linalg.norm(mesh.normals, axis=1, keepdims=True), 1e-12)
        attributes["NORMAL"] = builder.add_accessor(normals.astype(np.float32), target=ARRAY_BUFFER)
    if mesh.uvs is not None:
        # USD's st has its origin bottom left, glTF's texture coordinates top left.
        uvs = np.column_stack((mesh.uvs[:, 0], 1.0 - mesh.uvs[:, 1]))
        attributes["TEXCOORD_0"] = builder.add_accessor(uvs.astype(np.float32), target=ARRAY_BUFFER)
    influences = mesh.joint_indices.shape[1]
    padded = -(-influences // 4) * 4
    indices = np.zeros((len(mesh.points), padded), dtype=np.int64)
    weights = np.zeros((len(mesh.points), padded), dtype=np.float64)
    indices[:, :influences] = mesh.joint_indices
    weights[:, :influences] = mesh.joint_weights
    totals = weights.sum(axis=1, keepdims=True)
    weights = np.where(totals > 0, weights / np.where(totals > 0, totals, 1.0), 0.0)
    weights = np.where(weights > 0, weights, 0.0)
    # Unused slots must index joint 0 with weight 0 for the validator.
    indices = np.where(weights > 0, indices, 0)
    joint_dtype = np.uint8 if indices.max(initial=0) < 256 else np.uint16
    for set_index in range(padded // 4):
        columns = slice(4 * set_index, 4 * set_index + 4)
        attributes[f"JOINTS_{set_index}"] = builder.add_accessor(indices[:, columns].astype(joint_dtype), target=ARRAY_BUFFER)
        attributes[f"WEIGHTS_{set_index}"] = builder.add_accessor(weights[:, columns].astype(np.float32), target=ARRAY_BUFFER)
    index_dtype = np.uint16 if len(mesh.points) < 65535 else np.uint32
    primitive = {
        "attributes": attributes,
        "indices": builder.add_accessor(mesh.triangles.reshape(-1).astype(index_dtype), target=ELEMENT_ARRAY_BUFFER),
        "material": material,
        "mode": 4,
    }
    return builder.add_mesh([primitive], name=mesh.name)


def _rgba(color) -> list[float]:
    """USD displayColor is linear RGB, as glTF's baseColorFactor."""
    return [float(c) for c in color] + [1.0]


def export_gltf(asset_path: str | os.PathLike, output: str | os.PathLike, options: ExportGltfOptions = ExportGltfOptions()) -> ExportGltfResult:
    from pxr import UsdGeom, UsdSkel

    output = Path(output)
    asset = Asset.open(asset_path)
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    bind_attribute = UsdSkel.Skeleton(skel_prim).GetBindTransformsAttr().Get()
    if bind_attribute is None or len(bind_attribute) != skeleton.joint_count:
        raise BadDataError("skeleton has no bindTransforms for every joint", where=str(skel_prim.GetPath()))
    bind_world = _column_matrices(bind_attribute)
    meters_per_unit = UsdGeom.GetStageMetersPerUnit(asset.stage)
    up_axis = str(UsdGeom.GetStageUpAxis(asset.stage))

    builder = GltfBuilder()
    joint_nodes: list[int] = []
    hanim_names = list(skel_prim.GetAttribute("hanim:joints").Get() or []) if skel_prim.GetAttribute("hanim:joints") else []
    for index, name in enumerate(skeleton.joint_names):
        extras = {"hanim": hanim_names[index]} if index < len(hanim_names) and hanim_names[index] else None
        joint_nodes.append(builder.add_node(
            name=name,
            translation=(skeleton.rest_translations[index] * meters_per_unit).tolist(),
            rotation=quat.normalize(skeleton.rest_rotations[index]).tolist(),
            extras=extras,
        ))
    for index, parent in enumerate(skeleton.parents):
        if parent >= 0:
            builder.add_children(joint_nodes[parent], [joint_nodes[index]])
    skeleton_roots = [joint_nodes[index] for index in np.flatnonzero(skeleton.parents < 0)]
    scene_nodes: list[int]
    if up_axis == "Z":
        armature = builder.add_node(name="ZUpToYUp", rotation=quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), -np.pi / 2).tolist())
        builder.add_children(armature, skeleton_roots)
        scene_nodes = [armature]
    else:
        scene_nodes = list(skeleton_roots)

    scaled_bind = bind_world.copy()
    scaled_bind[:, :3, 3] *= meters_per_unit
    inverse_bind = np.linalg.inv(scaled_bind)
    skin = builder.add_skin(joint_nodes, inverse_bind, skeleton=scene_nodes[0] if up_axis == "Z" else None,
                            name=skel_prim.GetName())

    meshes = _skin_meshes(asset, skel_prim, skeleton, options.skin)
    vertex_count = 0
    for mesh in meshes:
        material = builder.add_material(
            f"{mesh.name}Material",
            base_color_factor=_rgba(mesh.display_color or (0.8, 0.8, 0.8)),
            metallic_factor=0.0,
            roughness_factor=0.8,
        )
        mesh_index = _add_mesh(builder, replace(mesh, points=mesh.points * meters_per_unit), material)
        scene_nodes.append(builder.add_node(name=mesh.name, mesh=mesh_index, skin=skin))
        vertex_count += len(mesh.points)

    animation_count = _add_animations(builder, asset, skeleton, joint_nodes, meters_per_unit, options.clip)
    builder.add_scene(scene_nodes, name=asset.default_prim.GetName())
    output.parent.mkdir(parents=True, exist_ok=True)
    builder.write_glb(output)
    errors = warnings = None
    if options.validate:
        from .gltf_validator import validate_gltf

        report = validate_gltf(output)
        errors, warnings = report.errors, report.warnings
        if report.errors:
            first = next((m for m in report.messages if m.severity == "error"), None)
            output.unlink(missing_ok=True)
            raise ValidationError(f"glTF-Validator found {report.errors} errors; first: {first}", where=output)
    return ExportGltfResult(output, skeleton.joint_count, vertex_count, animation_count, errors, warnings)


def _add_animations(builder: GltfBuilder, asset: Asset, skeleton, joint_nodes, meters_per_unit: float, clip: str | None) -> int:
    from pxr import UsdSkel

    clips = [prim for prim in asset.stage.Traverse() if prim.IsA(UsdSkel.Animation)]
    if clip is not None:
        clips = [prim for prim in clips if prim.GetName() == clip]
        if not clips:
            raise UsageError(f"no clip named {clip!r}", where=asset.root_path)
    time_codes_per_second = asset.stage.GetTimeCodesPerSecond() or 24.0
    joint_paths = skeleton.joint_paths()
    count = 0
    for prim in clips:
        animation = read_animation(prim)
        if not animation["joints"]:
            continue
        translations, rotations = animation_in_skeleton_order(animation, joint_paths, skeleton)
        times = (animation["times"] - animation["times"][0]) / time_codes_per_second
        lookup = {path: index for index, path in enumerate(joint_paths)}
        scales = None
        if not np.allclose(animation["scales"], 1.0, atol=1e-4):
            scales = np.ones_like(translations)
            for column, token in enumerate(animation["joints"]):
                if token in lookup:
                    scales[:, lookup[token]] = animation["scales"][:, column]
        channels = []
        for index, node in enumerate(joint_nodes):
            channels.append(builder.add_sampler_channel(times, translations[:, index] * meters_per_unit, node, "translation"))
            channels.append(builder.add_sampler_channel(times, rotations[:, index], node, "rotation"))
            if scales is not None:
                channels.append(builder.add_sampler_channel(times, scales[:, index], node, "scale"))
        builder.add_animation(prim.GetName(), channels)
        count += 1
    return count

"""Meshes of the integument layer: UsdGeom Mesh, UsdSkel binding, blend shapes, LODs.

Spaces and units: points, normals and blend-shape offsets are in **skel
space at the bind pose** (``geomBindTransform`` = identity), stage units (the
importers write metres). Influences are ``primvars:skel:jointIndices`` /
``jointWeights`` with vertex interpolation and a fixed element size,
normalised and sorted by weight (UsdSkel's own utilities do the work).

* **Blend shapes** are ``UsdSkel.BlendShape`` children of their mesh
  (``offsets``, ``normalOffsets``, ``pointIndices`` for the points that move),
  named by ``skel:blendShapes`` / ``skel:blendShapeTargets`` on the mesh. The
  glTF target names are kept in ``vrz:sourceBlendShapeNames`` and the default
  weights in ``vrz:defaultBlendShapeWeights``.
* **Materials** (UsdPreviewSurface networks and their bindings) are
  :mod:`vrz_cli.usd.materials`, imported where a mesh has materials.
* **Levels of detail** are a variant set ``lod`` on the geometry scope: one
  variant per level (``lod0`` the full meshes), each holding the same meshes
  decimated.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, Vt

from vrz_cli.core.mesh import BlendShapes, SkinnedMesh, uv_name
from vrz_cli.core.precision import snap
from vrz_cli.errors import BadDataError
from vrz_cli.usd.skel import SKELETON_PRIM

if TYPE_CHECKING:
    from vrz_cli.core.skeleton import Skeleton
    from vrz_cli.usd.stage import Asset

LOD_VARIANT_SET = "lod"


def write_skinned_mesh(stage, mesh_path, skel_path, mesh: SkinnedMesh, *, material_paths: Sequence = (), custom_data=None):
    """Define ``mesh`` as a triangle Mesh bound to the Skeleton at ``skel_path``.

    Writes the UV sets, the blend shapes (BlendShape children) and the
    material bindings: ``material_paths`` are the Material prims of
    ``mesh.materials`` (same order). One slot binds on the mesh; several bind
    on ``materialBind`` GeomSubsets of the faces (``mesh.face_materials``).
    ``custom_data`` is added to ``mesh.custom_data`` on the prim. Returns the
    UsdGeom.Mesh.
    """
    data = dict(mesh.custom_data)
    data.update(custom_data or {})
    if mesh.thumbnail:
        data["vrz:thumbnail"] = mesh.thumbnail
    usd_mesh = UsdGeom.Mesh.Define(stage, mesh_path)
    points = snap(mesh.points)
    triangles = np.ascontiguousarray(mesh.triangles, dtype=np.int32)
    usd_mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    usd_mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(triangles), 3, dtype=np.int32)))
    usd_mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(triangles.reshape(-1)))
    usd_mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    usd_mesh.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    extent = np.stack((points.min(axis=0), points.max(axis=0))) if len(points) else np.zeros((2, 3), np.float32)
    usd_mesh.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(extent, dtype=np.float32)))
    if mesh.normals is not None:
        usd_mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(snap(mesh.normals)))
        usd_mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    primvars = UsdGeom.PrimvarsAPI(usd_mesh)
    if mesh.uvs is not None:
        st = primvars.CreatePrimvar(uv_name(0), Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.vertex)
        st.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(mesh.uvs, dtype=np.float32)))
    if mesh.display_color is not None:
        usd_mesh.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(*mesh.display_color)]))
    binding = UsdSkel.BindingAPI.Apply(usd_mesh.GetPrim())
    influences = mesh.joint_indices.shape[1]
    weights = np.ascontiguousarray(mesh.joint_weights, dtype=np.float32).reshape(-1)
    indices = np.ascontiguousarray(mesh.joint_indices, dtype=np.int32).reshape(-1)
    weights_array = Vt.FloatArray.FromNumpy(weights)
    indices_array = Vt.IntArray.FromNumpy(indices)
    UsdSkel.SortInfluences(indices_array, weights_array, influences)
    UsdSkel.NormalizeWeights(weights_array, influences)
    binding.CreateJointIndicesPrimvar(False, influences).Set(indices_array)
    binding.CreateJointWeightsPrimvar(False, influences).Set(weights_array)
    binding.CreateGeomBindTransformAttr(Gf.Matrix4d(1.0))
    binding.CreateSkeletonRel().SetTargets([Sdf.Path(skel_path)])
    prim = usd_mesh.GetPrim()
    for key, value in data.items():
        prim.SetCustomDataByKey(key, value)
    if mesh.double_sided:
        usd_mesh.CreateDoubleSidedAttr(True)
    for set_index, uvs in enumerate(mesh.extra_uvs, start=1):
        primvar = primvars.CreatePrimvar(uv_name(set_index), Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.vertex)
        primvar.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(uvs, dtype=np.float32)))
    if mesh.blend_shape_count:
        _write_blend_shapes(stage, prim, mesh.blend_shapes, len(mesh.points))
    if mesh.materials:
        if len(material_paths) != len(mesh.materials):
            raise BadDataError(f"{len(mesh.materials)} material slots but {len(material_paths)} material paths", where=str(mesh_path))
        from vrz_cli.usd.materials import bind_materials  # UsdShade loads only for meshes with materials

        bind_materials(stage, usd_mesh, material_paths, mesh.triangles, mesh.face_materials)
    return usd_mesh


def _triangulate(counts: np.ndarray, indices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fan-triangulate polygons: (T, 3) triangles in face order and the face of each triangle."""
    counts = np.asarray(counts, dtype=np.int64)
    fans = np.maximum(counts - 2, 0)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1])) if len(counts) else np.zeros(0, np.int64)
    triangle_faces = np.repeat(np.arange(len(counts)), fans)
    if not len(triangle_faces):
        return np.zeros((0, 3), np.int64), triangle_faces
    # k-th triangle of a face: corners 0, k, k+1 of the polygon.
    first_of_face = np.concatenate(([0], np.cumsum(fans)[:-1]))
    k = np.arange(len(triangle_faces)) - first_of_face[triangle_faces] + 1
    base = starts[triangle_faces]
    triangles = np.stack((indices[base], indices[base + k], indices[base + k + 1]), axis=-1)
    return triangles, triangle_faces


def read_skinned_mesh(mesh_prim, skeleton_joint_tokens: list[str]) -> SkinnedMesh:
    """A triangulated :class:`SkinnedMesh` from a UsdGeom Mesh with a UsdSkel binding.

    Polygons are fan-triangulated (triangles in face order). Joint indices are
    remapped to ``skeleton_joint_tokens`` when the mesh binding has its own
    ``skel:joints``. Blend shapes (dense offsets), UV sets, bound materials
    (per ``materialBind`` subset) and the ``vrz:`` metadata written by
    :func:`write_skinned_mesh` are read too.
    """
    mesh = UsdGeom.Mesh(mesh_prim)
    where = str(mesh_prim.GetPath())
    points = np.array(mesh.GetPointsAttr().Get() or [], dtype=np.float64).reshape(-1, 3)
    counts = np.array(mesh.GetFaceVertexCountsAttr().Get() or [], dtype=np.int64)
    indices = np.array(mesh.GetFaceVertexIndicesAttr().Get() or [], dtype=np.int64)
    if counts.sum() != len(indices) or np.any(counts < 0):
        raise BadDataError("faceVertexCounts do not add up to faceVertexIndices", where=where)
    if len(indices) and (indices.min() < 0 or indices.max() >= len(points)):
        raise BadDataError("faceVertexIndices out of range", where=where)
    triangles, triangle_faces = _triangulate(counts, indices)
    normals_value = mesh.GetNormalsAttr().Get()
    normals = None
    if normals_value is not None and len(normals_value) == len(points):
        normals = np.array(normals_value, dtype=np.float64).reshape(-1, 3)
    primvars = UsdGeom.PrimvarsAPI(mesh)
    uv_sets = []
    for set_index in range(8):
        primvar = primvars.GetPrimvar(uv_name(set_index))
        values = None
        if primvar and primvar.GetInterpolation() == UsdGeom.Tokens.vertex:
            flattened = primvar.ComputeFlattened()
            if flattened is not None and len(flattened) == len(points):
                values = np.array(flattened, dtype=np.float64).reshape(-1, 2)
        if values is None:
            break
        uv_sets.append(values)
    binding = UsdSkel.BindingAPI(mesh_prim)
    joint_indices_primvar = binding.GetJointIndicesPrimvar()
    joint_weights_primvar = binding.GetJointWeightsPrimvar()
    if not joint_indices_primvar or not joint_weights_primvar:
        raise BadDataError("mesh has no skin binding (jointIndices/jointWeights)", where=where)
    influences = joint_indices_primvar.GetElementSize()
    joint_indices = np.array(joint_indices_primvar.Get(), dtype=np.int64).reshape(-1, influences)
    joint_weights = np.array(joint_weights_primvar.Get(), dtype=np.float64).reshape(-1, influences)
    if joint_indices_primvar.GetInterpolation() == UsdGeom.Tokens.constant:
        joint_indices = np.broadcast_to(joint_indices, (len(points), influences)).copy()
        joint_weights = np.broadcast_to(joint_weights, (len(points), influences)).copy()
    mesh_joints = binding.GetJointsAttr().Get()
    if mesh_joints:
        lookup = {token: index for index, token in enumerate(skeleton_joint_tokens)}
        mapping = np.array([lookup.get(token, -1) for token in mesh_joints], dtype=np.int64)
        if np.any(mapping < 0):
            raise BadDataError("mesh skel:joints names joints the skeleton lacks", where=where)
        joint_indices = mapping[joint_indices]
    color_value = mesh.GetDisplayColorAttr().Get()
    color = tuple(float(c) for c in color_value[0]) if color_value else None
    names, offsets, normal_offsets = _read_blend_shapes(mesh_prim, binding, len(points))
    source_names = blend_shape_source_names(mesh_prim, names)
    defaults_attribute = mesh_prim.GetAttribute("vrz:defaultBlendShapeWeights")
    defaults = None
    if defaults_attribute and defaults_attribute.HasAuthoredValue():
        defaults = np.array(defaults_attribute.Get(), dtype=np.float64)
        if len(defaults) != len(names):
            defaults = None
    from vrz_cli.usd.materials import read_bound_materials

    materials, face_materials = read_bound_materials(mesh_prim, triangle_faces, len(counts))
    double_sided = bool(mesh.GetDoubleSidedAttr().Get())
    blend_shapes = BlendShapes(tuple(names), offsets, normal_offsets, tuple(source_names), defaults) if names else None
    return SkinnedMesh(
        mesh_prim.GetName(), points, normals, triangles, joint_indices, joint_weights,
        uv_sets[0] if uv_sets else None, color,
        blend_shapes=blend_shapes,
        materials=materials,
        face_materials=face_materials,
        extra_uvs=tuple(uv_sets[1:]),
        double_sided=double_sided,
        thumbnail=mesh_prim.GetCustomDataByKey("vrz:thumbnail"),
    )


def blend_shape_source_names(mesh_prim, names) -> list[str]:
    """The source name of each of the mesh's blend shapes ``names`` (USD tokens): ``vrz:sourceBlendShapeNames``
    when it has one per shape, else the USD names. ``export-gltf`` writes these as ``extras.targetNames`` and
    ``vrz serve`` sends them as the snapshot's ``blend_shape_targets``: this is the one mapping between them."""
    source_names = _string_list(mesh_prim, "vrz:sourceBlendShapeNames")
    return source_names if len(source_names) == len(names) else [str(name) for name in names]


def _string_list(prim, name: str) -> list[str]:
    attribute = prim.GetAttribute(name)
    if not attribute or not attribute.HasAuthoredValue():
        return []
    return [str(value) for value in attribute.Get()]


def _read_blend_shapes(mesh_prim, binding, vertex_count: int):
    """Blend-shape tokens and dense (S, V, 3) offsets / normal offsets of a bound mesh."""
    where = str(mesh_prim.GetPath())
    names = [str(token) for token in (binding.GetBlendShapesAttr().Get() or [])]
    if not names:
        return [], None, None
    targets = binding.GetBlendShapeTargetsRel().GetTargets()
    if len(targets) != len(names):
        raise BadDataError(f"{len(names)} skel:blendShapes but {len(targets)} skel:blendShapeTargets", where=where)
    offsets = np.zeros((len(names), vertex_count, 3))
    normal_offsets = np.zeros((len(names), vertex_count, 3))
    stage = mesh_prim.GetStage()
    for shape_index, target in enumerate(targets):
        shape = UsdSkel.BlendShape(stage.GetPrimAtPath(target))
        if not shape:
            raise BadDataError(f"blend shape target {str(target)!r} is not a BlendShape", where=where)
        shape_offsets = np.array(shape.GetOffsetsAttr().Get() or [], dtype=np.float64).reshape(-1, 3)
        shape_normals = np.array(shape.GetNormalOffsetsAttr().Get() or [], dtype=np.float64).reshape(-1, 3)
        point_indices = shape.GetPointIndicesAttr().Get()
        if point_indices is None or len(point_indices) == 0:
            point_indices = np.arange(len(shape_offsets))
        point_indices = np.array(point_indices, dtype=np.int64)
        if len(point_indices) != len(shape_offsets) or (len(point_indices) and (point_indices.min() < 0 or point_indices.max() >= vertex_count)):
            raise BadDataError("blend shape pointIndices do not match its offsets or the mesh", where=str(target))
        offsets[shape_index, point_indices] = shape_offsets
        if len(shape_normals) == len(point_indices):
            normal_offsets[shape_index, point_indices] = shape_normals
    return names, offsets, normal_offsets


# ---------------------------------------------------------------------------
# Character meshes: geometry, blend shapes, materials, LOD variants


def _write_blend_shapes(stage, mesh_prim, shapes: BlendShapes, vertex_count: int) -> None:
    """BlendShape children of ``mesh_prim`` and its ``skel:blendShapes`` binding.

    A shape stores ``pointIndices`` once it leaves some points where they
    are. ``vrz:sourceBlendShapeNames`` is written when the shapes have source
    names, ``vrz:defaultBlendShapeWeights`` when they have default weights.
    """
    offsets = snap(shapes.offsets, dtype=np.float64)
    if offsets.shape != (shapes.count, vertex_count, 3):
        raise BadDataError(f"blend-shape offsets have shape {offsets.shape!r}, expected ({shapes.count}, {vertex_count}, 3)",
                           where=str(mesh_prim.GetPath()))
    normal_offsets = None
    if shapes.normal_offsets is not None:
        normal_offsets = snap(shapes.normal_offsets, dtype=np.float64)
    paths = []
    for shape_index, token in enumerate(shapes.names):
        shape = UsdSkel.BlendShape.Define(stage, mesh_prim.GetPath().AppendChild(token))
        moving = np.any(offsets[shape_index] != 0.0, axis=1)
        if normal_offsets is not None:
            moving |= np.any(normal_offsets[shape_index] != 0.0, axis=1)
        # Sparse storage pays once a shape leaves most points where they are.
        point_indices = np.flatnonzero(moving) if np.count_nonzero(moving) < vertex_count else None
        rows = slice(None) if point_indices is None else point_indices
        shape.CreateOffsetsAttr(Vt.Vec3fArray.FromNumpy(snap(offsets[shape_index][rows])))
        if normal_offsets is not None:
            shape.CreateNormalOffsetsAttr(Vt.Vec3fArray.FromNumpy(snap(normal_offsets[shape_index][rows])))
        if point_indices is not None:
            shape.CreatePointIndicesAttr(Vt.IntArray.FromNumpy(point_indices.astype(np.int32)))
        paths.append(shape.GetPath())
    binding = UsdSkel.BindingAPI(mesh_prim)
    binding.CreateBlendShapesAttr(Vt.TokenArray(list(shapes.names)))
    binding.CreateBlendShapeTargetsRel().SetTargets(paths)
    if shapes.source_names:
        mesh_prim.CreateAttribute("vrz:sourceBlendShapeNames", Sdf.ValueTypeNames.StringArray, custom=True,
                                  variability=Sdf.VariabilityUniform).Set(Vt.StringArray(list(shapes.source_names)))
    if shapes.default_weights is not None:
        mesh_prim.CreateAttribute("vrz:defaultBlendShapeWeights", Sdf.ValueTypeNames.FloatArray, custom=True,
                                  variability=Sdf.VariabilityUniform).Set(
            Vt.FloatArray.FromNumpy(np.ascontiguousarray(shapes.default_weights, dtype=np.float32)))


@dataclass(frozen=True)
class GeometryLevel:
    """One level of detail: its variant name, its meshes and custom data (ratio, triangle count …)."""

    name: str
    meshes: tuple[SkinnedMesh, ...]
    custom_data: Mapping[str, object] = field(default_factory=dict)


def write_geometry(stage, scope_path, skel_path, levels: Sequence[GeometryLevel], material_paths: Mapping[str, object],
                   *, mesh_custom_data: Mapping[str, Mapping[str, object]] | None = None,
                   on_mesh: Callable[[object, SkinnedMesh], None] | None = None) -> list:
    """Define the meshes of every level under the Scope ``scope_path``.

    One level writes the meshes directly; several make a variant set
    :data:`LOD_VARIANT_SET` with one variant per level, the first selected.
    ``material_paths`` maps :attr:`MaterialData.name` to its Material prim.
    ``mesh_custom_data`` adds custom data per mesh name; ``on_mesh(prim,
    mesh)`` is called for every mesh written, inside its variant, so callers
    can add API schemas there. Returns the mesh paths of the first level.
    """
    if not levels:
        raise BadDataError("no geometry level to write", where=str(scope_path))
    scope = UsdGeom.Scope.Define(stage, scope_path)
    extra = mesh_custom_data or {}

    def write_level(level: GeometryLevel) -> list:
        written = []
        for mesh in level.meshes:
            paths = [material_paths[material.name] for material in mesh.materials]
            usd_mesh = write_skinned_mesh(stage, scope.GetPath().AppendChild(mesh.name), skel_path, mesh,
                                          material_paths=paths, custom_data=extra.get(mesh.name))
            if on_mesh is not None:
                on_mesh(usd_mesh.GetPrim(), mesh)
            written.append(usd_mesh.GetPath())
        return written

    if len(levels) == 1:
        return write_level(levels[0])
    variant_set = scope.GetPrim().GetVariantSets().AddVariantSet(LOD_VARIANT_SET)
    first_paths: list = []
    for level in levels:
        variant_set.AddVariant(level.name)
        variant_set.SetVariantSelection(level.name)
        with variant_set.GetVariantEditContext():
            paths = write_level(level)
        first_paths = first_paths or paths
        if level.custom_data:
            scope.GetPrim().SetCustomDataByKey(f"vrz:lod:{level.name}", dict(level.custom_data))
    variant_set.SetVariantSelection(levels[0].name)
    return first_paths


def write_mannequin_layer(asset: Asset, skeleton: Skeleton, tips, mode: str) -> None:
    """The integument layer of a skeleton-only asset: the generated mannequin at ``/<Root>/Mannequin``.

    ``mode`` is a :data:`vrz_cli.core.mannequin.SKIN_MODES` entry, ``tips``
    the ``(joint, offset)`` limb tips of :func:`vrz_cli.core.mannequin.build_mannequin`;
    the mesh binds to ``/<Root>/Skeleton`` and records ``vrz:mannequin = mode``.
    """
    from vrz_cli.core import mannequin  # only importers build one: speech-sync and export need not load it

    mesh = mannequin.build_mannequin(skeleton, mode=mode, tips=tips)
    root_path = asset.default_prim.GetPath()
    with asset.controller("integument") as controller:
        write_skinned_mesh(
            controller.stage,
            root_path.AppendChild("Mannequin"),
            root_path.AppendChild(SKELETON_PRIM),
            mesh,
            custom_data={"vrz:mannequin": mode},
        )


# ---------------------------------------------------------------------------
# Reading the meshes and LOD variants back


def bound_mesh_prims(stage, skel_prim) -> list:
    """The UsdGeom Mesh prims with a SkelBindingAPI whose (inherited) ``skel:skeleton`` is ``skel_prim``, stage order.

    The binding is resolved as UsdSkel does: the nearest ``skel:skeleton``
    on the mesh or an ancestor, so meshes under a bound SkelRoot count too.
    """
    skel_path = skel_prim.GetPath()
    meshes = []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.Mesh) or not prim.HasAPI(UsdSkel.BindingAPI):
            continue
        skeleton = UsdSkel.BindingAPI(prim).GetInheritedSkeleton()
        if skeleton and skeleton.GetPrim().GetPath() == skel_path:
            meshes.append(prim)
    return meshes


def bound_meshes(stage, skel_prim, joint_tokens: list[str]) -> list[SkinnedMesh]:
    """:func:`bound_mesh_prims` of ``skel_prim``, each read with :func:`read_skinned_mesh`."""
    return [read_skinned_mesh(prim, joint_tokens) for prim in bound_mesh_prims(stage, skel_prim)]


def lod_variant_prims(stage) -> list:
    """The prims that carry a :data:`LOD_VARIANT_SET`, stage order."""
    return [prim for prim in stage.Traverse() if prim.GetVariantSets().HasVariantSet(LOD_VARIANT_SET)]


def lod_variants(prim) -> tuple[str, list[str]]:
    """The selected LOD variant of ``prim`` and all its variant names."""
    variant_set = prim.GetVariantSet(LOD_VARIANT_SET)
    return variant_set.GetVariantSelection(), list(variant_set.GetVariantNames())


@contextmanager
def lod_variant_selected(stage, prim, variant: str) -> Iterator[None]:
    """Select LOD ``variant`` of ``prim`` for the duration of the block.

    The selection is authored on the session layer, so no asset file
    changes; the previous selection comes back afterwards.
    """
    variant_set = prim.GetVariantSet(LOD_VARIANT_SET)
    selected = variant_set.GetVariantSelection()
    with Usd.EditContext(stage, stage.GetSessionLayer()):
        variant_set.SetVariantSelection(variant)
    try:
        yield
    finally:
        with Usd.EditContext(stage, stage.GetSessionLayer()):
            variant_set.SetVariantSelection(selected)

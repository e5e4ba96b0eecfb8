"""Skinned meshes in the integument layer: UsdGeom Mesh + UsdSkel binding.

Points are in skel space at the bind pose (``geomBindTransform`` = identity),
stage units. Influences are ``primvars:skel:jointIndices`` /
``jointWeights`` with vertex interpolation and a fixed element size,
normalised and sorted by weight (UsdSkel's own utilities do the work).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import BadDataError


@dataclass(frozen=True)
class SkinnedMesh:
    """Mesh data read back from USD (or built for export).

    ``triangles`` (T, 3); ``joint_indices``/``joint_weights`` (V, K) index the
    mesh's joint order, mapped to the skeleton's joints when read back.
    ``uvs`` (V, 2) vertex UVs or None. ``points`` skel space, stage units.
    """

    name: str
    points: np.ndarray
    normals: np.ndarray | None
    triangles: np.ndarray
    joint_indices: np.ndarray
    joint_weights: np.ndarray
    uvs: np.ndarray | None
    display_color: tuple[float, float, float] | None = None


def write_skinned_mesh(stage, mesh_path, skel_path, mesh, *, custom_data=None, display_color=(0.72, 0.72, 0.76)):
    """Define a skinned triangle mesh bound to the Skeleton at ``skel_path``."""
    from pxr import Gf, Sdf, UsdGeom, UsdSkel, Vt

    usd_mesh = UsdGeom.Mesh.Define(stage, mesh_path)
    points = np.ascontiguousarray(mesh.points, dtype=np.float32)
    triangles = np.ascontiguousarray(mesh.triangles, dtype=np.int32)
    usd_mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    usd_mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(triangles), 3, dtype=np.int32)))
    usd_mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(triangles.reshape(-1)))
    usd_mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    usd_mesh.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    extent = np.stack((points.min(axis=0), points.max(axis=0))) if len(points) else np.zeros((2, 3), np.float32)
    usd_mesh.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(extent, dtype=np.float32)))
    if mesh.normals is not None:
        usd_mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(mesh.normals, dtype=np.float32)))
        usd_mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    primvars = UsdGeom.PrimvarsAPI(usd_mesh)
    if getattr(mesh, "uvs", None) is not None:
        st = primvars.CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.vertex)
        st.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(mesh.uvs, dtype=np.float32)))
    if display_color is not None:
        usd_mesh.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(*display_color)]))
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
    if custom_data:
        for key, value in custom_data.items():
            usd_mesh.GetPrim().SetCustomDataByKey(key, value)
    return usd_mesh


def read_skinned_mesh(mesh_prim, skeleton_joint_tokens: list[str]) -> SkinnedMesh:
    """A triangulated :class:`SkinnedMesh` from a UsdGeom Mesh with a UsdSkel binding.

    Polygons are fan-triangulated. Joint indices are remapped to
    ``skeleton_joint_tokens`` when the mesh binding has its own ``skel:joints``.
    """
    from pxr import UsdGeom, UsdSkel

    mesh = UsdGeom.Mesh(mesh_prim)
    where = str(mesh_prim.GetPath())
    points = np.array(mesh.GetPointsAttr().Get() or [], dtype=np.float64).reshape(-1, 3)
    counts = np.array(mesh.GetFaceVertexCountsAttr().Get() or [], dtype=np.int64)
    indices = np.array(mesh.GetFaceVertexIndicesAttr().Get() or [], dtype=np.int64)
    if counts.sum() != len(indices):
        raise BadDataError("faceVertexCounts do not add up to faceVertexIndices", where=where)
    if len(indices) and (indices.min() < 0 or indices.max() >= len(points)):
        raise BadDataError("faceVertexIndices out of range", where=where)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1])) if len(counts) else np.zeros(0, np.int64)
    fan = [np.stack((indices[starts[counts > k]], indices[starts[counts > k] + k], indices[starts[counts > k] + k + 1]), -1)
           for k in range(1, int(counts.max(initial=2)) - 1)]
    triangles = np.concatenate(fan) if fan else np.zeros((0, 3), np.int64)
    normals_value = mesh.GetNormalsAttr().Get()
    normals = None
    if normals_value is not None and len(normals_value) == len(points):
        normals = np.array(normals_value, dtype=np.float64).reshape(-1, 3)
    uvs = None
    st = UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st")
    if st and st.GetInterpolation() == UsdGeom.Tokens.vertex:
        value = st.ComputeFlattened()
        if value is not None and len(value) == len(points):
            uvs = np.array(value, dtype=np.float64).reshape(-1, 2)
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
    return SkinnedMesh(mesh_prim.GetName(), points, normals, triangles, joint_indices, joint_weights, uvs, color)

"""The baked muscle outputs in the musculature layer: action-line samples and deforming muscle meshes.

Written by ``vrz bake-muscles`` through the musculature layer's Controller
(:func:`write_bake`), read by export-gltf and info (:func:`read_baked_meshes`,
:func:`muscle_outputs`).

On each ``ActionLine`` (time samples at the clip's time codes):

* ``muscle:length`` (float, stage units), ``muscle:force`` (float, N),
  ``muscle:scale`` (float3, width/height/axial scale of the belly, product 1)
  and ``muscle:velocity`` (float, stage units per second, a custom attribute);
* ``muscle:restLength``, ``muscle:stiffness`` (N per stage unit),
  ``muscle:damping`` (N·s per stage unit), ``muscle:widthHeightRatio`` and
  ``muscle:twistWeight`` (ξ, custom) as the bake used them;
* ``muscle:geometry`` targets the muscle's mesh.

The meshes are ``Mesh`` prims under ``<defaultPrim>/Musculature/Meshes``, one per
action line and named after it: points in the muscle frame (see
:mod:`vrz_cli.core.muscle_deform`), closed and outward-wound, with
double-precision ``xformOp:translate``, ``xformOp:orient`` and
``xformOp:scale`` time-sampled per frame (double precision so the stored
transforms keep the volume to 1e-9). The scope's customData ``vrz:muscleBake``
records the clip, the mesh kind and the deformation mode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pxr import Gf, Sdf, UsdGeom, Vt

from vrz_cli.usd.schemas import ACTION_LINE

MESH_SCOPE = "Meshes"
BAKE_KEY = "vrz:muscleBake"
OUTPUTS = ("muscle:length", "muscle:force", "muscle:scale", "muscle:velocity")
_XFORM_OPS = ("xformOp:translate", "xformOp:orient", "xformOp:scale")


@dataclass(frozen=True, eq=False)
class BakeSamples:
    """What one bake writes, per frame × muscle: ``times`` (F,) time codes; ``lengths``, ``velocities``,
    ``forces`` (F, M) in stage units, stage units/s and N; ``scales`` (F, M, 3); and, with meshes,
    ``translations`` (F, M, 3) stage units and ``orientations`` (F, M, 4) x y z w."""

    times: np.ndarray
    lengths: np.ndarray
    velocities: np.ndarray
    forces: np.ndarray
    scales: np.ndarray
    translations: np.ndarray | None = None
    orientations: np.ndarray | None = None


@dataclass(frozen=True)
class MuscleParameters:
    """The static values the bake used for one muscle (stage units)."""

    rest_length: float
    stiffness: float
    damping: float
    width_height_ratio: float
    twist_weight: float
    shape: str = "fusiform"


@dataclass(frozen=True, eq=False)
class BakedMesh:
    """A muscle mesh read back: ``points`` (P, 3) muscle frame, ``triangles`` (T, 3), ``normals`` (P, 3) or None,
    ``color`` (3,), and its TRS at ``times`` (F,) time codes: ``translations`` (F, 3), ``orientations`` (F, 4)
    x y z w, ``scales`` (F, 3)."""

    name: str
    path: str
    points: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray | None
    color: tuple[float, float, float]
    times: np.ndarray
    translations: np.ndarray
    orientations: np.ndarray
    scales: np.ndarray
    clip: str | None = None


def _attribute_spec(prim_spec, name: str, type_name, *, custom: bool = False, uniform: bool = False):
    spec = prim_spec.attributes.get(name)
    if spec is None:
        variability = Sdf.VariabilityUniform if uniform else Sdf.VariabilityVarying
        spec = Sdf.AttributeSpec(prim_spec, name, type_name, variability, custom)
    return spec


def clear_bake(layer, scope_path: Sdf.Path) -> None:
    """Remove a previous bake from ``layer``: the mesh scope under ``scope_path`` (the Musculature scope) and the
    output samples of every ActionLine spec below it."""
    root_path = scope_path
    with Sdf.ChangeBlock():
        parent = layer.GetPrimAtPath(root_path)
        if parent is not None and MESH_SCOPE in parent.nameChildren:
            del parent.nameChildren[MESH_SCOPE]

        def visit(path):
            if not path.IsPropertyPath() or path.name not in OUTPUTS:
                return
            spec = layer.GetAttributeAtPath(path)
            if spec is not None:
                for time in layer.ListTimeSamplesForPath(path):
                    layer.EraseTimeSample(path, time)

        if layer.GetPrimAtPath(root_path) is not None:
            layer.Traverse(root_path, visit)


def write_bake(stage, layer, scope_path: Sdf.Path, line_paths, samples: BakeSamples, parameters, meshes=None,
               *, clip: str, mesh_kind: str, mode: str, colors=None) -> list[str]:
    """Author the bake into ``layer`` (the musculature layer, the stage's edit target); returns the mesh paths.

    ``scope_path`` is the Musculature scope; the meshes go into its ``Meshes`` child.
    ``line_paths`` (M,) are the ActionLine prims; ``parameters`` (M,)
    :class:`MuscleParameters`; ``meshes`` (M,) objects with ``points``,
    ``triangles``, ``normals`` (muscle frame, stage units) or None for
    action lines only; ``colors`` (M, 3) linear RGB.
    """
    root_path = Sdf.Path(str(scope_path))
    clear_bake(layer, root_path)
    times = [float(t) for t in samples.times]
    mesh_paths: list[str] = []
    if meshes is not None:
        scope = UsdGeom.Scope.Define(stage, root_path.AppendChild(MESH_SCOPE))
        scope.GetPrim().SetCustomDataByKey(BAKE_KEY, {"clip": clip, "mesh": mesh_kind, "mode": mode,
                                                       "startTimeCode": times[0], "endTimeCode": times[-1]})
        for index, (line_path, mesh) in enumerate(zip(line_paths, meshes)):
            path = scope.GetPath().AppendChild(Sdf.Path(line_path).name)
            usd_mesh = UsdGeom.Mesh.Define(stage, path)
            points = np.asarray(mesh.points, dtype=np.float32)
            usd_mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
            usd_mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(mesh.triangles), 3, dtype=np.int32)))
            usd_mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.asarray(mesh.triangles, dtype=np.int32).reshape(-1)))
            if mesh.normals is not None:
                usd_mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(mesh.normals, dtype=np.float32)))
                usd_mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
            usd_mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
            usd_mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*points.min(axis=0).tolist()), Gf.Vec3f(*points.max(axis=0).tolist())]))
            color = (0.62, 0.12, 0.12) if colors is None else tuple(float(c) for c in colors[index])
            usd_mesh.CreateDisplayColorAttr(Vt.Vec3fArray([Gf.Vec3f(*color)]))
            xform = UsdGeom.Xformable(usd_mesh)
            translate = xform.AddTranslateOp(UsdGeom.XformOp.PrecisionDouble)
            orient = xform.AddOrientOp(UsdGeom.XformOp.PrecisionDouble)
            scale = xform.AddScaleOp(UsdGeom.XformOp.PrecisionDouble)
            # One default each creates the specs; the samples go in below through Sdf.
            translate.Set(Gf.Vec3d(0.0, 0.0, 0.0))
            orient.Set(Gf.Quatd(1.0, 0.0, 0.0, 0.0))
            scale.Set(Gf.Vec3d(1.0, 1.0, 1.0))
            stage.GetPrimAtPath(line_path).GetRelationship("muscle:geometry").SetTargets([path])
            mesh_paths.append(str(path))
    with Sdf.ChangeBlock():
        for index, line_path in enumerate(line_paths):
            prim_spec = Sdf.CreatePrimInLayer(layer, Sdf.Path(line_path))
            parameter = parameters[index]
            for name, value, type_name, custom in (
                    ("muscle:restLength", parameter.rest_length, Sdf.ValueTypeNames.Float, False),
                    ("muscle:stiffness", parameter.stiffness, Sdf.ValueTypeNames.Float, False),
                    ("muscle:damping", parameter.damping, Sdf.ValueTypeNames.Float, False),
                    ("muscle:widthHeightRatio", parameter.width_height_ratio, Sdf.ValueTypeNames.Float, False),
                    ("muscle:twistWeight", parameter.twist_weight, Sdf.ValueTypeNames.Float, True)):
                spec = _attribute_spec(prim_spec, name, type_name, custom=custom, uniform=True)
                spec.default = float(value)
            specs = {
                "muscle:length": _attribute_spec(prim_spec, "muscle:length", Sdf.ValueTypeNames.Float),
                "muscle:force": _attribute_spec(prim_spec, "muscle:force", Sdf.ValueTypeNames.Float),
                "muscle:velocity": _attribute_spec(prim_spec, "muscle:velocity", Sdf.ValueTypeNames.Float, custom=True),
                "muscle:scale": _attribute_spec(prim_spec, "muscle:scale", Sdf.ValueTypeNames.Float3),
            }
            columns = {
                "muscle:length": samples.lengths[:, index].tolist(),
                "muscle:force": samples.forces[:, index].tolist(),
                "muscle:velocity": samples.velocities[:, index].tolist(),
            }
            for name, values in columns.items():
                path = specs[name].path
                for time, value in zip(times, values):
                    layer.SetTimeSample(path, time, value)
            path = specs["muscle:scale"].path
            for time, value in zip(times, samples.scales[:, index].tolist()):
                layer.SetTimeSample(path, time, Gf.Vec3f(*value))
        for index, mesh_path in enumerate(mesh_paths):
            base = Sdf.Path(mesh_path)
            translate, orient, scale = (base.AppendProperty(name) for name in _XFORM_OPS)
            translations = samples.translations[:, index].tolist()
            orientations = samples.orientations[:, index].tolist()
            scales = samples.scales[:, index].tolist()
            for frame, time in enumerate(times):
                layer.SetTimeSample(translate, time, Gf.Vec3d(*translations[frame]))
                x, y, z, w = orientations[frame]
                layer.SetTimeSample(orient, time, Gf.Quatd(w, x, y, z))
                layer.SetTimeSample(scale, time, Gf.Vec3d(*scales[frame]))
    return mesh_paths


def action_line_prims(stage) -> list:
    """Every ActionLine prim of the composed stage, in traversal order."""
    return [prim for prim in stage.Traverse() if prim.GetTypeName() == ACTION_LINE]


def _samples(attribute) -> tuple[np.ndarray, list]:
    times = np.array(attribute.GetTimeSamples(), dtype=np.float64) if attribute else np.zeros(0)
    return times, [attribute.Get(time) for time in times]


def muscle_outputs(prim) -> dict:
    """The bake's values on one ActionLine: rest length, force range (N) and sample count (None when not baked)."""
    rest = prim.GetAttribute("muscle:restLength")
    force = prim.GetAttribute("muscle:force")
    _, values = _samples(force)
    forces = np.array(values, dtype=np.float64)
    return {
        "restLength": float(rest.Get()) if rest and rest.HasAuthoredValue() else None,
        "forceMin": float(forces.min()) if forces.size else None,
        "forceMax": float(forces.max()) if forces.size else None,
        "samples": int(forces.size),
    }


def read_baked_meshes(stage, scope_path) -> list[BakedMesh]:
    """The muscle meshes under ``<scope_path>/Meshes`` (the Musculature scope) with their TRS samples (empty when
    nothing was baked)."""
    scope = stage.GetPrimAtPath(Sdf.Path(str(scope_path)).AppendChild(MESH_SCOPE))
    if not scope:
        return []
    info = scope.GetCustomDataByKey(BAKE_KEY) or {}
    result = []
    for prim in scope.GetChildren():
        if not prim.IsA(UsdGeom.Mesh):
            continue
        mesh = UsdGeom.Mesh(prim)
        counts = np.array(mesh.GetFaceVertexCountsAttr().Get() or [], dtype=np.int64)
        if counts.size == 0 or np.any(counts != 3):
            continue
        triangles = np.array(mesh.GetFaceVertexIndicesAttr().Get(), dtype=np.int64).reshape(-1, 3)
        points = np.array(mesh.GetPointsAttr().Get(), dtype=np.float64)
        normals = mesh.GetNormalsAttr().Get()
        color = mesh.GetDisplayColorAttr().Get()
        ops = {op.GetOpName(): op for op in UsdGeom.Xformable(prim).GetOrderedXformOps()}
        if any(name not in ops for name in _XFORM_OPS):
            continue
        times, translations = _samples(ops["xformOp:translate"].GetAttr())
        if times.size == 0:
            continue
        orientations = [ops["xformOp:orient"].Get(time) for time in times]
        scales = [ops["xformOp:scale"].Get(time) for time in times]
        result.append(BakedMesh(
            name=prim.GetName(), path=str(prim.GetPath()), points=points, triangles=triangles,
            normals=None if normals is None else np.array(normals, dtype=np.float64),
            color=tuple(float(c) for c in color[0]) if color else (0.62, 0.12, 0.12),
            times=times, translations=np.array(translations, dtype=np.float64),
            orientations=np.array([[*q.GetImaginary(), q.GetReal()] for q in orientations], dtype=np.float64),
            scales=np.array(scales, dtype=np.float64), clip=info.get("clip")))
    return result


__all__ = ["BAKE_KEY", "MESH_SCOPE", "OUTPUTS", "BakeSamples", "BakedMesh", "MuscleParameters", "action_line_prims",
           "clear_bake", "muscle_outputs", "read_baked_meshes", "write_bake"]

"""Materials of the integument layer: UsdPreviewSurface networks, their bindings, glTF texture transforms.

Materials live under ``/<Root>/Materials``: ``UsdUVTexture`` readers for the
base colour (``sRGB``), metallic-roughness (roughness from G, metallic from B,
as glTF packs them), normal (``raw``, scale 2 and bias -1), occlusion (R) and
emissive maps; glTF factors become the textures' ``scale``. Texture
coordinates are ``primvars:st`` (``st1`` …, :func:`vrz_cli.core.mesh.uv_name`)
with USD's origin at the **bottom left**: ``st = (u, 1 - v)`` of glTF's
top-left UVs; ``KHR_texture_transform`` becomes a ``UsdTransform2d`` in that
flipped space. Several materials on one mesh are ``GeomSubset`` s of the
``materialBind`` family, one per slot.

Its own module so that ``UsdShade`` (and the ``Sdr`` library it loads, ~8 ms)
is imported only by steps that write or read materials: a BVH import's
mannequin has none.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from pxr import Gf, Sdf, UsdGeom, UsdShade, Vt

from vrz_cli.core.mesh import MaterialData, TextureData, uv_name, uv_set_of
from vrz_cli.errors import BadDataError

MATERIAL_SUBSET_FAMILY = "materialBind"
ALPHA_MODES = ("OPAQUE", "MASK", "BLEND")
WRAP_MODES = ("repeat", "mirror", "clamp")


def bind_materials(stage, usd_mesh, material_paths: Sequence, triangles: np.ndarray, face_materials) -> None:
    """Bind the materials at ``material_paths`` to ``usd_mesh``: the one used, or a ``materialBind`` subset per slot.

    ``face_materials`` gives each triangle's slot (None: all slot 0).
    """
    slots = np.zeros(len(triangles), dtype=np.int64) if face_materials is None else np.asarray(face_materials, dtype=np.int64)
    used = sorted(set(slots.tolist()))
    binding_api = UsdShade.MaterialBindingAPI.Apply(usd_mesh.GetPrim())
    if len(used) <= 1:
        material = UsdShade.Material(stage.GetPrimAtPath(material_paths[used[0] if used else 0]))
        binding_api.Bind(material)
    else:
        for slot in used:
            faces = np.flatnonzero(slots == slot).astype(np.int32)
            subset = UsdGeom.Subset.CreateGeomSubset(
                usd_mesh, f"material{slot}", UsdGeom.Tokens.face, Vt.IntArray.FromNumpy(faces), MATERIAL_SUBSET_FAMILY,
                UsdGeom.Tokens.partition,
            )
            UsdShade.MaterialBindingAPI.Apply(subset.GetPrim()).Bind(UsdShade.Material(stage.GetPrimAtPath(material_paths[slot])))


def read_bound_materials(mesh_prim, triangle_faces: np.ndarray, face_count: int):
    """Materials bound to the mesh or its ``materialBind`` subsets, and the slot of every triangle."""
    binding_api = UsdShade.MaterialBindingAPI(mesh_prim)
    subsets = binding_api.GetMaterialBindSubsets()
    if subsets:
        face_slots = np.full(face_count, -1, dtype=np.int64)
        materials: list[MaterialData] = []
        slot_of_path: dict[str, int] = {}
        for subset in subsets:
            material, _ = UsdShade.MaterialBindingAPI(subset.GetPrim()).ComputeBoundMaterial()
            if not material:
                continue
            key = str(material.GetPath())
            if key not in slot_of_path:
                slot_of_path[key] = len(materials)
                materials.append(read_material(material))
            faces = np.array(subset.GetIndicesAttr().Get() or [], dtype=np.int64)
            faces = faces[(faces >= 0) & (faces < face_count)]
            face_slots[faces] = slot_of_path[key]
        if materials:
            # Faces no subset claims fall back to the first slot.
            face_slots = np.where(face_slots < 0, 0, face_slots)
            return tuple(materials), face_slots[triangle_faces]
    material, _ = binding_api.ComputeBoundMaterial()
    if material:
        return (read_material(material),), np.zeros(len(triangle_faces), dtype=np.int64)
    return (), None


# ---------------------------------------------------------------------------
# Texture transforms: glTF UVs (origin top left) ↔ USD st (origin bottom left)


def gltf_to_st_transform(offset, rotation: float, scale) -> tuple[tuple[float, float], float, tuple[float, float]]:
    """A ``KHR_texture_transform`` as ``UsdTransform2d`` inputs in st space.

    glTF maps ``uv' = T(offset) · R(rotation) · S(scale) · uv`` with
    ``R = [[cos, -sin], [sin, cos]]`` (radians) on top-left UVs; with
    ``st = (u, 1 - v)`` the same mapping is ``st' = S · R(-rotation) · st + τ``
    with ``τ = (ox - sy·sin r, 1 - oy - sy·cos r)``. Returns
    ``(scale, rotation in degrees, translation)`` for UsdTransform2d
    (``result = in · scale · rotate + translation``).
    """
    ox, oy = (float(v) for v in (offset if offset is not None else (0.0, 0.0)))
    sx, sy = (float(v) for v in (scale if scale is not None else (1.0, 1.0)))
    r = float(rotation)
    translation = (ox - sy * math.sin(r), 1.0 - oy - sy * math.cos(r))
    return (sx, sy), -math.degrees(r), translation


def st_to_gltf_transform(scale, rotation_degrees: float, translation) -> tuple[tuple[float, float], float, tuple[float, float]]:
    """Inverse of :func:`gltf_to_st_transform`: ``(offset, rotation radians, scale)``."""
    sx, sy = (float(v) for v in scale)
    r = -math.radians(float(rotation_degrees))
    tx, ty = (float(v) for v in translation)
    offset = (tx + sy * math.sin(r), 1.0 - ty - sy * math.cos(r))
    return offset, r, (sx, sy)


# ---------------------------------------------------------------------------
# Materials


def write_material(stage, material_path, material: MaterialData):
    """Define a UsdPreviewSurface material for a glTF metallic-roughness material.

    Returns the ``UsdShade.Material``. glTF-only properties (alpha mode and
    cutoff, double-sidedness, ``KHR_materials_unlit``) are kept in the
    material's ``vrz:`` custom data for the way back.
    """
    if material.alpha_mode not in ALPHA_MODES:
        raise BadDataError(f"alpha mode must be one of {ALPHA_MODES}, got {material.alpha_mode!r}", where=str(material_path))
    usd_material = UsdShade.Material.Define(stage, material_path)
    surface = UsdShade.Shader.Define(stage, usd_material.GetPath().AppendChild("PreviewSurface"))
    surface.CreateIdAttr("UsdPreviewSurface")
    surface.CreateInput("useSpecularWorkflow", Sdf.ValueTypeNames.Int).Set(0)
    usd_material.CreateSurfaceOutput().ConnectToSource(surface.ConnectableAPI(), "surface")
    readers: dict[int, object] = {}

    def reader_for(texcoord: int):
        if texcoord not in readers:
            reader = UsdShade.Shader.Define(stage, usd_material.GetPath().AppendChild(f"TexCoordReader{texcoord}"))
            reader.CreateIdAttr("UsdPrimvarReader_float2")
            reader.CreateInput("varname", Sdf.ValueTypeNames.String).Set(uv_name(texcoord))
            reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)
            readers[texcoord] = reader
        return readers[texcoord]

    def texture_node(node_name: str, texture: TextureData, color_space: str, scale, bias=(0.0, 0.0, 0.0, 0.0)):
        for wrap in (texture.wrap_s, texture.wrap_t):
            if wrap not in WRAP_MODES:
                raise BadDataError(f"texture wrap mode must be one of {WRAP_MODES}, got {wrap!r}", where=str(material_path))
        node = UsdShade.Shader.Define(stage, usd_material.GetPath().AppendChild(node_name))
        node.CreateIdAttr("UsdUVTexture")
        node.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath(texture.file))
        node.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set(color_space)
        node.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set(texture.wrap_s)
        node.CreateInput("wrapT", Sdf.ValueTypeNames.Token).Set(texture.wrap_t)
        node.CreateInput("scale", Sdf.ValueTypeNames.Float4).Set(Gf.Vec4f(*(float(v) for v in scale)))
        node.CreateInput("bias", Sdf.ValueTypeNames.Float4).Set(Gf.Vec4f(*(float(v) for v in bias)))
        st_source = reader_for(texture.texcoord).ConnectableAPI(), "result"
        if texture.has_transform:
            transform = UsdShade.Shader.Define(stage, usd_material.GetPath().AppendChild(f"{node_name}Transform"))
            transform.CreateIdAttr("UsdTransform2d")
            st_scale, degrees, translation = gltf_to_st_transform(texture.offset, texture.rotation, texture.scale)
            transform.CreateInput("in", Sdf.ValueTypeNames.Float2).ConnectToSource(*st_source)
            transform.CreateInput("scale", Sdf.ValueTypeNames.Float2).Set(Gf.Vec2f(*st_scale))
            transform.CreateInput("rotation", Sdf.ValueTypeNames.Float).Set(float(degrees))
            transform.CreateInput("translation", Sdf.ValueTypeNames.Float2).Set(Gf.Vec2f(*translation))
            transform.CreateOutput("result", Sdf.ValueTypeNames.Float2)
            st_source = transform.ConnectableAPI(), "result"
        node.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(*st_source)
        for output, type_name in (("rgb", Sdf.ValueTypeNames.Float3), ("r", Sdf.ValueTypeNames.Float),
                                  ("g", Sdf.ValueTypeNames.Float), ("b", Sdf.ValueTypeNames.Float), ("a", Sdf.ValueTypeNames.Float)):
            node.CreateOutput(output, type_name)
        return node.ConnectableAPI()

    factor = tuple(float(v) for v in material.base_color_factor)
    diffuse = surface.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f)
    opacity = surface.CreateInput("opacity", Sdf.ValueTypeNames.Float)
    if material.base_color_texture is not None:
        node = texture_node("BaseColorTexture", material.base_color_texture, "sRGB", factor)
        diffuse.ConnectToSource(node, "rgb")
        if material.alpha_mode != "OPAQUE":
            opacity.ConnectToSource(node, "a")
        else:
            opacity.Set(1.0)
    else:
        diffuse.Set(Gf.Vec3f(*factor[:3]))
        opacity.Set(factor[3] if material.alpha_mode != "OPAQUE" else 1.0)
    if material.alpha_mode == "MASK":
        surface.CreateInput("opacityThreshold", Sdf.ValueTypeNames.Float).Set(float(material.alpha_cutoff))
    metallic = surface.CreateInput("metallic", Sdf.ValueTypeNames.Float)
    roughness = surface.CreateInput("roughness", Sdf.ValueTypeNames.Float)
    if material.metallic_roughness_texture is not None:
        node = texture_node("MetallicRoughnessTexture", material.metallic_roughness_texture, "raw",
                            (1.0, material.roughness_factor, material.metallic_factor, 1.0))
        roughness.ConnectToSource(node, "g")
        metallic.ConnectToSource(node, "b")
    else:
        metallic.Set(float(material.metallic_factor))
        roughness.Set(float(material.roughness_factor))
    if material.normal_texture is not None:
        strength = float(material.normal_scale)
        node = texture_node("NormalTexture", material.normal_texture, "raw", (2.0 * strength, 2.0 * strength, 2.0, 1.0),
                            (-strength, -strength, -1.0, 0.0))
        surface.CreateInput("normal", Sdf.ValueTypeNames.Normal3f).ConnectToSource(node, "rgb")
    if material.occlusion_texture is not None:
        strength = float(material.occlusion_strength)
        node = texture_node("OcclusionTexture", material.occlusion_texture, "raw", (strength, strength, strength, 1.0),
                            (1.0 - strength, 1.0 - strength, 1.0 - strength, 0.0))
        surface.CreateInput("occlusion", Sdf.ValueTypeNames.Float).ConnectToSource(node, "r")
    emissive = surface.CreateInput("emissiveColor", Sdf.ValueTypeNames.Color3f)
    if material.emissive_texture is not None:
        node = texture_node("EmissiveTexture", material.emissive_texture, "sRGB", (*material.emissive_factor, 1.0))
        emissive.ConnectToSource(node, "rgb")
    else:
        emissive.Set(Gf.Vec3f(*(float(v) for v in material.emissive_factor)))
    prim = usd_material.GetPrim()
    prim.SetCustomDataByKey("vrz:alphaMode", material.alpha_mode)
    prim.SetCustomDataByKey("vrz:alphaCutoff", float(material.alpha_cutoff))
    prim.SetCustomDataByKey("vrz:doubleSided", bool(material.double_sided))
    prim.SetCustomDataByKey("vrz:unlit", bool(material.unlit))
    prim.SetCustomDataByKey("vrz:sourceName", material.name)
    return usd_material


def _connected(shader_input):
    """(source shader prim, output name) of a connected input, or None."""
    if not shader_input or not shader_input.HasConnectedSource():
        return None
    source, output_name, _ = shader_input.GetConnectedSource()
    return source.GetPrim(), str(output_name)


def _input_value(shader, name: str, default):
    shader_input = shader.GetInput(name)
    if not shader_input:
        return default
    value = shader_input.Get()
    return default if value is None else value


def _read_texture(texture_prim) -> tuple[TextureData, tuple[float, ...], tuple[float, ...]]:
    """A texture reference plus the UsdUVTexture scale and bias."""
    shader = UsdShade.Shader(texture_prim)
    asset = _input_value(shader, "file", None)
    file_text = asset.path if asset is not None else ""
    resolved = Path(asset.resolvedPath) if asset is not None and asset.resolvedPath else None
    scale = tuple(float(v) for v in _input_value(shader, "scale", (1.0, 1.0, 1.0, 1.0)))
    bias = tuple(float(v) for v in _input_value(shader, "bias", (0.0, 0.0, 0.0, 0.0)))
    wrap_s = str(_input_value(shader, "wrapS", "repeat"))
    wrap_t = str(_input_value(shader, "wrapT", "repeat"))
    texcoord, offset, rotation, uv_scale = 0, None, 0.0, None
    source = _connected(shader.GetInput("st"))
    if source is not None:
        source_shader = UsdShade.Shader(source[0])
        if source_shader.GetIdAttr().Get() == "UsdTransform2d":
            offset, rotation, uv_scale = st_to_gltf_transform(
                _input_value(source_shader, "scale", (1.0, 1.0)),
                _input_value(source_shader, "rotation", 0.0),
                _input_value(source_shader, "translation", (0.0, 0.0)),
            )
            source = _connected(source_shader.GetInput("in"))
            source_shader = UsdShade.Shader(source[0]) if source is not None else None
        if source_shader is not None:
            texcoord = uv_set_of(str(_input_value(source_shader, "varname", uv_name(0))))
    texture = TextureData(
        file=file_text, texcoord=texcoord, wrap_s=wrap_s if wrap_s in WRAP_MODES else "repeat",
        wrap_t=wrap_t if wrap_t in WRAP_MODES else "repeat", offset=offset, rotation=rotation, scale=uv_scale,
        resolved_path=resolved,
    )
    return texture, scale, bias


def read_material(usd_material) -> MaterialData:
    """The :class:`MaterialData` of a UsdPreviewSurface material (as written by :func:`write_material`)."""
    prim = usd_material.GetPrim()
    name = prim.GetCustomDataByKey("vrz:sourceName") or prim.GetName()
    surface = usd_material.ComputeSurfaceSource()[0] if usd_material.ComputeSurfaceSource() else None
    if surface is None or not surface.GetPrim().IsValid():
        return MaterialData(name=name)
    shader = UsdShade.Shader(surface.GetPrim())
    fields: dict[str, object] = {}
    diffuse_source = _connected(shader.GetInput("diffuseColor"))
    if diffuse_source is not None:
        texture, scale, _ = _read_texture(diffuse_source[0])
        fields["base_color_texture"] = texture
        fields["base_color_factor"] = scale
    else:
        color = tuple(float(v) for v in _input_value(shader, "diffuseColor", (0.18, 0.18, 0.18)))
        fields["base_color_factor"] = (*color, float(_input_value(shader, "opacity", 1.0)))
    roughness_source = _connected(shader.GetInput("roughness"))
    metallic_source = _connected(shader.GetInput("metallic"))
    if roughness_source is not None or metallic_source is not None:
        texture, scale, _ = _read_texture((roughness_source or metallic_source)[0])
        fields["metallic_roughness_texture"] = texture
        fields["roughness_factor"] = scale[1]
        fields["metallic_factor"] = scale[2]
    else:
        fields["metallic_factor"] = float(_input_value(shader, "metallic", 0.0))
        fields["roughness_factor"] = float(_input_value(shader, "roughness", 0.5))
    normal_source = _connected(shader.GetInput("normal"))
    if normal_source is not None:
        texture, scale, _ = _read_texture(normal_source[0])
        fields["normal_texture"] = texture
        fields["normal_scale"] = scale[0] / 2.0
    occlusion_source = _connected(shader.GetInput("occlusion"))
    if occlusion_source is not None:
        texture, scale, _ = _read_texture(occlusion_source[0])
        fields["occlusion_texture"] = texture
        fields["occlusion_strength"] = scale[0]
    emissive_source = _connected(shader.GetInput("emissiveColor"))
    if emissive_source is not None:
        texture, scale, _ = _read_texture(emissive_source[0])
        fields["emissive_texture"] = texture
        fields["emissive_factor"] = scale[:3]
    else:
        fields["emissive_factor"] = tuple(float(v) for v in _input_value(shader, "emissiveColor", (0.0, 0.0, 0.0)))
    alpha_mode = prim.GetCustomDataByKey("vrz:alphaMode")
    fields["alpha_mode"] = alpha_mode if alpha_mode in ALPHA_MODES else "OPAQUE"
    fields["alpha_cutoff"] = float(prim.GetCustomDataByKey("vrz:alphaCutoff") or _input_value(shader, "opacityThreshold", 0.5))
    fields["double_sided"] = bool(prim.GetCustomDataByKey("vrz:doubleSided"))
    fields["unlit"] = bool(prim.GetCustomDataByKey("vrz:unlit"))
    return MaterialData(name=name, **fields)

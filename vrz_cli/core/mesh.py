"""Skinned triangle meshes as plain numpy data: one type for every producer and writer.

The glTF/VRM character reader, the generated mannequin and the generated
speech face all produce a :class:`SkinnedMesh`; the USD integument writer and
the glTF exporter consume it.

Spaces and units: ``points``, ``normals`` and blend-shape offsets are in
**skel space at the bind pose**, stage units (the importers write metres).
``triangles`` (T, 3) wind counter-clockwise seen from outside
(right-handed). Influences ``joint_indices``/``joint_weights`` (V, K) index
the skeleton's joint order. UVs are USD ``st``: origin at the **bottom
left** (``st = (u, 1 - v)`` of glTF's top-left UVs).

Materials are glTF metallic-roughness materials as plain data
(:class:`MaterialData`, :class:`TextureData`), colours linear.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from vrz_cli.core.uv import atlas_uvs

logger = logging.getLogger(__name__)

__all__ = ["BlendShapes", "MaterialData", "SkinnedMesh", "TextureData", "decimated", "uv_name", "uv_set_of",
           "with_generated_uvs"]


@dataclass(frozen=True)
class TextureData:
    """One texture reference of a material.

    ``file`` is the asset path as authored in USD (``./textures/body.png``,
    relative to the integument layer); ``resolved_path`` is the file on disk
    when read back. ``texcoord`` is the UV set (0 → ``primvars:st``, 1 →
    ``st1`` …). ``wrap_s``/``wrap_t`` are UsdUVTexture wrap tokens
    (``repeat``, ``mirror``, ``clamp``). ``offset``, ``rotation`` (radians)
    and ``scale`` are a ``KHR_texture_transform`` in glTF's UV convention
    (origin top left), or None when the texture has no transform.
    """

    file: str
    texcoord: int = 0
    wrap_s: str = "repeat"
    wrap_t: str = "repeat"
    offset: tuple[float, float] | None = None
    rotation: float = 0.0
    scale: tuple[float, float] | None = None
    resolved_path: Path | None = None

    @property
    def has_transform(self) -> bool:
        return self.offset is not None or self.scale is not None or self.rotation != 0.0


@dataclass(frozen=True)
class MaterialData:
    """A glTF metallic-roughness material as plain data (colours linear, factors in [0, 1])."""

    name: str
    base_color_factor: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    base_color_texture: TextureData | None = None
    metallic_factor: float = 1.0
    roughness_factor: float = 1.0
    metallic_roughness_texture: TextureData | None = None
    normal_texture: TextureData | None = None
    normal_scale: float = 1.0
    occlusion_texture: TextureData | None = None
    occlusion_strength: float = 1.0
    emissive_factor: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emissive_texture: TextureData | None = None
    alpha_mode: str = "OPAQUE"
    alpha_cutoff: float = 0.5
    double_sided: bool = False
    unlit: bool = False

    def textures(self) -> dict[str, TextureData]:
        """The texture slots in use, by glTF name (``baseColorTexture`` …)."""
        slots = {
            "baseColorTexture": self.base_color_texture,
            "metallicRoughnessTexture": self.metallic_roughness_texture,
            "normalTexture": self.normal_texture,
            "occlusionTexture": self.occlusion_texture,
            "emissiveTexture": self.emissive_texture,
        }
        return {name: texture for name, texture in slots.items() if texture is not None}


@dataclass(frozen=True, eq=False)
class BlendShapes:
    """The blend shapes (morph targets) of one mesh, dense.

    ``names`` (S,) are USD tokens; ``offsets`` (S, V, 3) move every point at
    full weight (skel space, stage units; zero where a shape leaves a point
    alone); ``normal_offsets`` (S, V, 3) or None. ``source_names`` are the
    names in the source file (empty: the tokens are the names), and
    ``default_weights`` (S,) the weights at rest (None: all zero).
    """

    names: tuple[str, ...]
    offsets: np.ndarray
    normal_offsets: np.ndarray | None = None
    source_names: tuple[str, ...] = ()
    default_weights: np.ndarray | None = None

    @property
    def count(self) -> int:
        return len(self.names)

    def offsets_of(self, name: str) -> np.ndarray:
        """(V, 3) offsets of the shape called ``name``."""
        return self.offsets[self.names.index(name)]

    def take_vertices(self, mapping: np.ndarray) -> BlendShapes:
        """The shapes on a new vertex list whose vertex ``i`` is old vertex ``mapping[i]``."""
        return replace(self, offsets=self.offsets[:, mapping],
                       normal_offsets=None if self.normal_offsets is None else self.normal_offsets[:, mapping])

    def scaled(self, factor: float) -> BlendShapes:
        """Position offsets times ``factor`` (a unit change); normal offsets are directions and stay."""
        return replace(self, offsets=self.offsets * factor)


@dataclass(frozen=True, eq=False)
class SkinnedMesh:
    """A skinned triangle mesh (see the module docstring for spaces and units).

    ``uvs`` (V, 2) vertex UVs or None; ``extra_uvs`` more UV sets (``st1`` …).
    ``blend_shapes`` or None. ``materials`` one :class:`MaterialData` per
    slot with ``face_materials`` (T,) the slot of each triangle (None: slot
    0). ``display_color`` linear RGB for viewers without materials.
    ``thumbnail`` is the asset path of the base colour thumbnail;
    ``custom_data`` goes onto the written prim.
    """

    name: str
    points: np.ndarray
    normals: np.ndarray | None
    triangles: np.ndarray
    joint_indices: np.ndarray
    joint_weights: np.ndarray
    uvs: np.ndarray | None = None
    display_color: tuple[float, float, float] | None = None
    blend_shapes: BlendShapes | None = None
    materials: tuple[MaterialData, ...] = ()
    face_materials: np.ndarray | None = None
    extra_uvs: tuple[np.ndarray, ...] = ()
    double_sided: bool = False
    thumbnail: str | None = None
    custom_data: Mapping[str, object] = field(default_factory=dict)

    @property
    def vertex_count(self) -> int:
        return int(self.points.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.triangles.shape[0])

    @property
    def blend_shape_names(self) -> tuple[str, ...]:
        return () if self.blend_shapes is None else self.blend_shapes.names

    @property
    def blend_shape_count(self) -> int:
        return 0 if self.blend_shapes is None else self.blend_shapes.count

    def take_vertices(self, mapping: np.ndarray, triangles: np.ndarray) -> SkinnedMesh:
        """A copy on a new vertex list (vertex ``i`` is old vertex ``mapping[i]``) with new ``triangles``.

        Every per-vertex array follows the mapping; per-triangle materials are
        the caller's (they stay as they are).
        """
        return replace(
            self,
            points=self.points[mapping],
            normals=None if self.normals is None else self.normals[mapping],
            triangles=triangles,
            joint_indices=self.joint_indices[mapping],
            joint_weights=self.joint_weights[mapping],
            uvs=None if self.uvs is None else self.uvs[mapping],
            extra_uvs=tuple(values[mapping] for values in self.extra_uvs),
            blend_shapes=None if self.blend_shapes is None else self.blend_shapes.take_vertices(mapping),
        )


def uv_name(texcoord: int) -> str:
    """The name of UV set ``texcoord`` (0, 1, …): ``st``, ``st1``, … (USD's primvars, and our meshes' attributes)."""
    return "st" if texcoord == 0 else f"st{texcoord}"


def uv_set_of(name: str) -> int:
    """The UV set a name of :func:`uv_name` stands for (0 for anything else)."""
    digits = name[2:]
    return int(digits) if name.startswith("st") and digits.isdigit() else 0


# LOD decimation is skipped for meshes this small; they are kept whole.
_MIN_LOD_TRIANGLES = 16
# Surface samples for the Hausdorff distance of a level of detail.
_HAUSDORFF_SAMPLES = 10_000


def with_generated_uvs(mesh: SkinnedMesh) -> SkinnedMesh:
    """Give a mesh without UVs an xatlas atlas; seams split vertices, so every per-vertex array is remapped."""
    mapping, new_triangles, uvs = atlas_uvs(mesh.points, mesh.triangles)
    logger.info("mesh %s: generated UVs (%d → %d vertices)", mesh.name, len(mesh.points), len(mapping))
    return replace(mesh.take_vertices(mapping, new_triangles), uvs=uvs)


def decimated(mesh: SkinnedMesh, ratio: float, max_influences: int, *, measure: bool = True) -> tuple[SkinnedMesh, float]:
    """A decimated copy of ``mesh`` keeping about ``ratio`` of its triangles, with every attribute transferred.

    Returns the copy and its Hausdorff distance to ``mesh`` (stage units, bind
    pose; 0 unless ``measure``). Meshes under 16 triangles come back whole.
    A new triangle takes the material slot of the source triangle under its
    centroid.
    """
    from vrz_cli.core.lod import build_lod, closest_points, hausdorff_distance

    if len(mesh.triangles) < _MIN_LOD_TRIANGLES:
        return mesh, 0.0
    shapes = mesh.blend_shapes
    attributes: dict[str, np.ndarray] = {}
    if mesh.uvs is not None:
        attributes[uv_name(0)] = mesh.uvs
    for set_index, values in enumerate(mesh.extra_uvs, start=1):
        attributes[uv_name(set_index)] = values
    if shapes is not None and shapes.normal_offsets is not None:
        attributes["normal_offsets"] = np.swapaxes(shapes.normal_offsets, 0, 1)
    level = build_lod(
        mesh.points, mesh.triangles, ratio, normals=mesh.normals, joint_indices=mesh.joint_indices,
        joint_weights=mesh.joint_weights, blend_shape_offsets=None if shapes is None else shapes.offsets, attributes=attributes,
        max_influences=max_influences,
    )
    face_materials = None
    if mesh.face_materials is not None and len(np.unique(mesh.face_materials)) > 1:
        centroids = level.points[level.triangles].mean(axis=1)
        source_triangles, _, _ = closest_points(mesh.points, mesh.triangles, centroids)
        face_materials = np.asarray(mesh.face_materials)[source_triangles]
    elif mesh.face_materials is not None:
        face_materials = np.full(len(level.triangles), int(np.asarray(mesh.face_materials).flat[0]) if len(mesh.face_materials) else 0)
    samples = min(_HAUSDORFF_SAMPLES, 4 * len(mesh.triangles))
    distance = hausdorff_distance(mesh.points, mesh.triangles, level.points, level.triangles, samples=samples) if measure else 0.0
    normal_offsets = level.attributes.get("normal_offsets")
    reduced_shapes = None
    if shapes is not None:
        reduced_shapes = replace(shapes, offsets=level.blend_shape_offsets,
                                 normal_offsets=None if normal_offsets is None else np.swapaxes(normal_offsets, 0, 1))
    reduced = replace(
        mesh,
        points=level.points,
        normals=level.normals,
        triangles=level.triangles,
        joint_indices=level.joint_indices,
        joint_weights=level.joint_weights,
        uvs=level.attributes.get(uv_name(0)),
        extra_uvs=tuple(level.attributes[uv_name(i)] for i in range(1, len(mesh.extra_uvs) + 1)),
        blend_shapes=reduced_shapes,
        face_materials=face_materials,
    )
    return reduced, distance

"""A parametric speaking head with viseme and expression blend shapes, for characters without a face.

``vrz speech-sync --add-face`` puts this head on the skeleton's head joint so
that an asset without morph targets (a BVH import with the generated
mannequin, an H-Anim reference skeleton) can show speech.

**Geometry** (:mod:`vrz_cli.core.head`): skin with lips that meet at rest, a
mouth cavity behind them, upper and lower teeth, a tongue and two eyes, all
in one mesh with a material slot per tissue (:data:`FACE_MATERIALS`: skin,
lips, mouth, tongue, teeth, sclera, iris, pupil). Where the head sits and how
big it is comes from the head bone (:func:`head_frame`, re-exported here).

**Blend shapes** (:data:`FACE_BLEND_SHAPES`): articulation — ``jawOpen``
(the lower jaw turns down and glides forward, carrying the lower lip, chin,
lower teeth, tongue and the floor of the mouth, so the cavity and teeth
show), ``mouthClose`` (lips pressed, for bilabials), ``mouthFunnel`` and
``mouthPucker`` (rounding, the lips part in the middle), ``mouthStretch``
(spreading, the corners pull out and the lips part a little),
``mouthRollLower`` (lower lip up and in to the upper teeth, for labiodentals),
``tongueOut`` (the tongue forward between the teeth, for dental fricatives);
expressions — ``happy``, ``sad``, ``angry``, ``surprised``, ``relaxed``,
``blink`` (the lids close over the eyes), ``browInnerUp``, ``browDown``. The
inner surface of the mouth follows the lips' shapes, less the deeper it
lies. Each shape is a set of skel-space point offsets in stage units (UsdSkel
BlendShape ``offsets``), full effect at weight 1, exactly zero where a point
moves by less than a small fraction of the head. :data:`FACE_VISEME_MAPPING`
says how each 15-set viseme drives them; it goes into the mesh's
``VisemeSetAPI``. With every weight at 0 the mouth is closed.

**Spaces and units.** Points are in skel space at the bind pose, in stage
units (whatever the skeleton uses); ``geomBindTransform`` is the identity.
Skinning is rigid: one influence, weight 1, on the head joint. Nothing is
random: equal input gives byte-equal output.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from vrz_cli.core import head as head_geometry
from vrz_cli.core.head_placement import HeadFrame, find_head_joint, head_bone, head_frame
from vrz_cli.core.triangles import signed_volume, vertex_normals
from vrz_cli.core.mesh import BlendShapes, MaterialData, SkinnedMesh
from vrz_cli.errors import UsageError

# Where the head goes is decided in vrz_cli.core.head_placement; callers of the speaking face find it here too.
__all__ = [
    "FACE_BLEND_SHAPES", "FACE_MATERIALS", "FACE_PRIM", "FACE_VISEME_MAPPING", "FaceOptions", "HeadFrame", "build_face",
    "find_head_joint", "head_bone", "head_frame", "signed_volume", "vertex_normals",
]

FACE_PRIM = "SpeechFace"

FACE_BLEND_SHAPES = (
    "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthStretch", "mouthRollLower", "tongueOut",
    "happy", "sad", "angry", "surprised", "relaxed", "blink", "browInnerUp", "browDown",
)

# 15-set viseme -> ((blend shape, weight), ...). Closures (PP, FF) drive one
# shape at full weight so that the hard coarticulation rule shows as a full
# closure; vowels open the jaw in proportion to their openness.
FACE_VISEME_MAPPING = MappingProxyType({
    "sil": (),
    "PP": (("mouthClose", 1.0),),
    "FF": (("jawOpen", 0.05), ("mouthRollLower", 1.0)),
    "TH": (("jawOpen", 0.2), ("tongueOut", 1.0)),
    "DD": (("jawOpen", 0.25), ("mouthStretch", 0.2)),
    "kk": (("jawOpen", 0.35), ("mouthStretch", 0.15)),
    "CH": (("jawOpen", 0.15), ("mouthFunnel", 0.7)),
    "SS": (("jawOpen", 0.08), ("mouthStretch", 0.5)),
    "nn": (("jawOpen", 0.2), ("mouthStretch", 0.1)),
    "RR": (("jawOpen", 0.15), ("mouthFunnel", 0.4), ("mouthPucker", 0.35)),
    "aa": (("jawOpen", 0.8),),
    "E": (("jawOpen", 0.45), ("mouthStretch", 0.6)),
    "ih": (("jawOpen", 0.25), ("mouthStretch", 0.8)),
    "oh": (("jawOpen", 0.5), ("mouthFunnel", 0.8)),
    "ou": (("jawOpen", 0.15), ("mouthFunnel", 0.4), ("mouthPucker", 1.0)),
})

# One material per slot of :data:`vrz_cli.core.head.MATERIAL_NAMES`: linear base colour, roughness.
_TISSUES = {
    "skin": ((0.80, 0.66, 0.58), 0.7),
    "lips": ((0.60, 0.30, 0.30), 0.5),
    "mouth": ((0.28, 0.06, 0.07), 0.6),
    "tongue": ((0.62, 0.26, 0.27), 0.45),
    "teeth": ((0.90, 0.88, 0.80), 0.3),
    "sclera": ((0.88, 0.88, 0.86), 0.2),
    "iris": ((0.10, 0.22, 0.32), 0.2),
    "pupil": ((0.01, 0.01, 0.01), 0.1),
}
FACE_MATERIALS = tuple(
    MaterialData(f"SpeechFace_{name}", (*_TISSUES[name][0], 1.0), metallic_factor=0.0, roughness_factor=_TISSUES[name][1])
    for name in head_geometry.MATERIAL_NAMES)

# Offsets below this fraction of the head size are left out of a blend shape.
_SPARSE_TOLERANCE = 1e-4
# How much of the lips' motion each cavity loop takes (the slit, the inner lips, …, the throat).
_CAVITY_FOLLOW = np.array([1.0, 0.85, 0.5, 0.2, 0.05, 0.0])
_CHEEK = (0.55, -0.18)
_BROW_LATITUDE = 0.27


@dataclass(frozen=True)
class FaceOptions:
    """Resolution of the head: ``segments`` around (even, so the face is symmetric), ``rings`` from crown to chin."""

    segments: int = 64
    rings: int = 48
    display_color: tuple[float, float, float] = _TISSUES["skin"][0]

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, int) and self.segments >= 8 and self.segments % 2 == 0):
            raise UsageError(f"segments must be an even integer of at least 8, got {self.segments!r}")
        if not (isinstance(self.rings, int) and self.rings >= 6):
            raise UsageError(f"rings must be an integer of at least 6, got {self.rings!r}")


class _Surface:
    """Per-vertex landmark coordinates of the skin (zero on every other part)."""

    def __init__(self, parts: head_geometry.HeadParts) -> None:
        self.skin = parts.part == head_geometry.SKIN
        self.theta, self.phi, self.side = parts.theta, parts.phi, parts.side
        self.sphere, self.along_theta, self.along_phi = head_geometry.unit_sphere(self.theta, self.phi)
        self.front = head_geometry.front_weight(self.theta, self.phi) * self.skin
        # Lip coordinates: u across the mouth (±1 at the corners), v up (±1 about the lip edges).
        self.u = self.theta / head_geometry.MOUTH_HALF_WIDTH
        self.v = (self.phi - head_geometry.MOUTH_LATITUDE) / head_geometry.LIP_HALF_HEIGHT
        self.mouth = np.maximum(0.0, 1.0 - (self.u / 1.3) ** 2) ** 2 * self.front
        self.lips = self.mouth * np.exp(-(self.v / 1.3) ** 2)
        self.corners = np.exp(-((np.abs(self.u) - 1.0) / 0.45) ** 2) * self.front
        upper = (self.v > 0.0) | (self.side > 0.0)
        lower = (self.v < 0.0) | (self.side < 0.0)
        # +1 above the lip line, -1 below it: which way a lip moves when the mouth opens.
        self.lip_sign = np.where(upper, 1.0, np.where(lower, -1.0, 0.0)) * self.skin
        self.opening = np.clip(1.0 - self.u * self.u, 0.0, 1.0) ** 0.7 * self.mouth * np.exp(-(self.v / 2.5) ** 2)
        self.lateral = np.sign(self.theta)

    def radial(self, amount: np.ndarray) -> np.ndarray:
        return amount[:, None] * self.sphere

    def tangent(self, d_theta, d_phi) -> np.ndarray:
        return np.asarray(d_theta)[..., None] * self.along_theta + np.asarray(d_phi)[..., None] * self.along_phi

    def part_lips(self, amount: float) -> np.ndarray:
        """The lips parting in the middle by ``amount`` each (radians of latitude), not at the corners."""
        return self.tangent(0.0 * self.u, amount * self.lip_sign * self.opening)

    def bump(self, longitude: float, latitude: float, width: float, height: float) -> np.ndarray:
        return head_geometry.bump((np.abs(self.theta) - longitude) / width, (self.phi - latitude) / height) * self.front


def _blend_shape_displacements(parts: head_geometry.HeadParts) -> dict[str, np.ndarray]:
    """Full-weight displacement of every blend shape, head coordinates."""
    surface = _Surface(parts)
    u, v, mouth, lips, corners, lateral = surface.u, surface.v, surface.mouth, surface.lips, surface.corners, surface.lateral
    theta = surface.theta
    zero = np.zeros_like(theta)
    height = head_geometry.LIP_HALF_HEIGHT
    width = head_geometry.MOUTH_HALF_WIDTH
    jaw = head_geometry.jaw_displacement(parts.points, parts.jaw)
    lower_lip = mouth * (surface.lip_sign < 0) * np.exp(-((v + 0.6) / 1.2) ** 2)
    upper_lip = mouth * (surface.lip_sign > 0) * np.exp(-((v - 0.5) / 1.2) ** 2)
    # The tongue's front comes out furthest: 0 at its root, 1 at its tip.
    tongue = parts.part == head_geometry.TONGUE
    tongue_z = parts.points[:, 2]
    root, tip = float(tongue_z[tongue].min()), float(tongue_z[tongue].max())
    tongue_front = np.where(tongue, head_geometry.smoothstep((tongue_z - root) / max(tip - root, 1e-9)), 0.0)

    lip_shapes = {
        "mouthClose": surface.tangent(zero, -0.3 * height * v * np.exp(-(v / 1.5) ** 2) * mouth)
        + surface.radial(-0.015 * lips),
        "mouthFunnel": surface.tangent(-0.25 * theta * lips, zero) + surface.part_lips(0.5 * height)
        + surface.radial(0.07 * lips),
        "mouthPucker": surface.tangent(-0.45 * theta * mouth * np.exp(-(v / 1.8) ** 2), zero)
        + surface.part_lips(0.2 * height) + surface.radial(0.11 * lips),
        "mouthStretch": surface.tangent(
            0.22 * width * lateral * np.exp(-((np.abs(u) - 0.9) / 0.55) ** 2) * np.exp(-(v / 1.6) ** 2) * surface.front, zero)
        + surface.part_lips(0.35 * height) + surface.radial(-0.015 * lips),
        "mouthRollLower": surface.tangent(zero, 0.7 * height * lower_lip + 0.35 * height * upper_lip)
        + surface.radial(-0.07 * lower_lip),
        "tongueOut": surface.part_lips(0.35 * height),
    }
    mouth_corners = corners * np.exp(-(v / 1.5) ** 2)
    cheeks = surface.bump(_CHEEK[0], _CHEEK[1], 0.2, 0.14)
    eye = head_geometry.EYE_LATITUDE
    lower_lids = surface.bump(head_geometry.EYE_LONGITUDE, eye - 0.07, 0.14, 0.05)
    upper_lids = surface.bump(head_geometry.EYE_LONGITUDE, eye + 0.06, 0.14, 0.05)
    socket = head_geometry.eye_socket(theta, surface.phi) * surface.skin
    inner_brows = surface.bump(0.15, _BROW_LATITUDE, 0.12, 0.08)
    brows = surface.bump(0.32, _BROW_LATITUDE, 0.22, 0.08)
    smile = surface.tangent(0.12 * width * lateral * mouth_corners, 1.2 * height * mouth_corners)
    lip_shapes.update({
        "happy": smile + surface.tangent(zero, 0.05 * cheeks + 0.02 * lower_lids) + surface.radial(0.04 * cheeks),
        "sad": surface.tangent(zero, -1.0 * height * mouth_corners + 0.06 * inner_brows - 0.02 * brows),
        "angry": surface.tangent(-0.05 * lateral * brows, -0.06 * brows)
        + surface.radial(-0.02 * mouth * np.exp(-v * v) + 0.01 * surface.bump(0.0, 0.02, 0.12, 0.08)),
        "surprised": surface.tangent(zero, 0.08 * surface.bump(0.3, 0.27, 0.25, 0.08) + 0.03 * upper_lids),
        "relaxed": 0.45 * smile + surface.tangent(zero, -0.015 * upper_lids),
        # The lids close over the eyeballs: the socket fills and the upper lid comes down.
        "blink": surface.radial(1.15 * head_geometry.EYE_SOCKET_DEPTH * socket) + surface.tangent(zero, -0.03 * upper_lids),
        "browInnerUp": surface.tangent(zero, 0.07 * inner_brows),
        "browDown": surface.tangent(zero, -0.06 * brows),
    })
    # The inside of the mouth follows the lips, less the deeper it lies.
    cavity = parts.cavity_loop > 0
    follow = _CAVITY_FOLLOW[np.minimum(np.maximum(parts.cavity_loop, 0), len(_CAVITY_FOLLOW) - 1)]
    for name, shape in lip_shapes.items():
        shape = shape * surface.skin[:, None]
        shape[cavity] = shape[parts.slit_vertex[cavity]] * follow[cavity, None]
        lip_shapes[name] = shape
    lip_shapes["tongueOut"] = lip_shapes["tongueOut"] + tongue_front[:, None] * np.array([0.0, 0.03, 0.17])
    lip_shapes["jawOpen"] = jaw
    lip_shapes["surprised"] = lip_shapes["surprised"] + 0.35 * jaw
    return {name: lip_shapes[name] for name in FACE_BLEND_SHAPES}


def build_face(head: HeadFrame, head_joint: int, options: FaceOptions | None = None) -> SkinnedMesh:
    """The parametric head placed at ``head`` and bound rigidly to ``head_joint``.

    ``points``/``normals`` (V, 3) are skel space at the bind pose, stage
    units; ``triangles`` (T, 3) wind counter-clockwise seen from outside, and
    ``face_materials`` (T,) give each its slot of :data:`FACE_MATERIALS`;
    ``joint_indices``/``joint_weights`` (V, 1) are the head joint with
    weight 1. The blend shapes (:data:`FACE_BLEND_SHAPES`) leave exactly zero
    offsets where they move a point by less than a small fraction of the head.
    """
    options = options or FaceOptions()
    scale = np.asarray(head.semi_axes, dtype=np.float64)
    parts = head_geometry.head_parts(options.segments, options.rings, scale)
    basis = head.basis
    points = head.centre + (parts.points * scale) @ basis
    tolerance = _SPARSE_TOLERANCE * float(scale.max())
    names, offsets = [], []
    for name, displacement in _blend_shape_displacements(parts).items():
        skel_offsets = (displacement * scale) @ basis
        skel_offsets[np.linalg.norm(skel_offsets, axis=1) <= tolerance] = 0.0
        names.append(name)
        offsets.append(skel_offsets)
    count = len(points)
    return SkinnedMesh(
        name=FACE_PRIM,
        points=points,
        normals=vertex_normals(points, parts.triangles),
        triangles=parts.triangles,
        joint_indices=np.full((count, 1), int(head_joint), dtype=np.int64),
        joint_weights=np.ones((count, 1)),
        display_color=options.display_color,
        blend_shapes=BlendShapes(tuple(names), np.stack(offsets)),
        materials=FACE_MATERIALS,
        face_materials=parts.face_material,
    )

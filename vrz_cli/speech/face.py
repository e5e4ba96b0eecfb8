"""A parametric head with viseme and expression blend shapes, for characters without a face.

``vrz speech-sync --add-face`` puts this head on the skeleton's head joint so
that an asset without morph targets (a BVH import with the generated
mannequin, an H-Anim reference skeleton) can show speech.

**Shape.** A closed surface: a latitude–longitude grid with one vertex at each
pole, so every edge is shared by exactly two triangles. It is modelled on the
unit sphere in *head coordinates* ``(x, y, z)`` = (lateral towards the
character's left, up, forward), with longitude ``θ`` measured from the front
(``θ = 0``) towards ``+x`` and latitude ``φ`` from the equator (``+π/2`` is the
crown), all angles in radians. The neutral face adds a nose, eye sockets, a
brow ridge, lips with a lip line and a narrower chin to the sphere; the result
is scaled by the head's semi-axes and placed in skel space.

**Size and place** (:func:`head_frame`). The head bone runs from the head
joint to its tip (an end-effector site such as H-Anim ``skull_tip``, else a
child joint pointing up). Its length ``L`` gives anatomical semi-axes
``(0.52, 0.78, 0.66) · L`` (half width, half height, half depth: 7.6 × 11.4 ×
9.6 cm for H-Anim's 14.6 cm ``skullbase`` → ``skull_tip``), the crown at the
tip. Geometry already on the head joint (the mannequin's head) can be passed
as ``enclose_points``: along each axis the head then spans both its
anatomical extent and that geometry's, and grows uniformly until it contains
every point with a 4 % margin, so the face is never hidden inside another
mesh.

**Blend shapes** (:data:`FACE_BLEND_SHAPES`): articulation — ``jawOpen``,
``mouthClose`` (lips pressed, for bilabials), ``mouthFunnel`` and
``mouthPucker`` (rounding), ``mouthStretch`` (spreading), ``mouthRollLower``
(lower lip to the upper teeth, for labiodentals), ``tongueOut`` (dental
fricatives); expressions — ``happy``, ``sad``, ``angry``, ``surprised``,
``relaxed``, ``blink``, ``browInnerUp``, ``browDown``. Each is a sparse set of
skel-space point offsets in stage units (UsdSkel BlendShape ``offsets`` with
``pointIndices``), full effect at weight 1. :data:`FACE_VISEME_MAPPING` says
how each 15-set viseme drives them; it goes into the mesh's ``VisemeSetAPI``.

**Spaces and units.** Points are in skel space at the bind pose, in stage
units (whatever the skeleton uses); ``geomBindTransform`` is the identity.
Skinning is rigid: one influence, weight 1, on the head joint. Nothing is
random: equal input gives byte-equal output.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from vrz_cli.core.mesh import BlendShapes, SkinnedMesh
from vrz_cli.errors import BadDataError, UsageError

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

# The figure's front for each up axis (as the mannequin): +Z for Y up, -Y for Z up.
_FORWARD = {"Y": np.array([0.0, 0.0, 1.0]), "Z": np.array([0.0, -1.0, 0.0])}
_UP = {"Y": np.array([0.0, 1.0, 0.0]), "Z": np.array([0.0, 0.0, 1.0])}

# Half width, half height, half depth over the head bone's length, from an
# adult head (15 × 23 × 19 cm) on H-Anim's skullbase -> skull_tip (14.6 cm).
_ANATOMICAL_SEMI_AXES = np.array([0.52, 0.78, 0.66])
# The head's centre sits this fraction of the bone length in front of the bone.
_CENTRE_FORWARD = 0.1
# Head bone length over skeleton height, when the head joint has no tip.
_HEAD_OVER_HEIGHT = 0.084
_ENCLOSE_MARGIN = 1.04
# Offsets below this fraction of the head size are left out of a blend shape.
_SPARSE_TOLERANCE = 1e-4

# Landmarks on the unit sphere (radians): longitude from the front, latitude.
_MOUTH_LATITUDE = -0.40
_MOUTH_HALF_WIDTH = 0.42
_LIP_HALF_HEIGHT = 0.09
_EYE_LONGITUDE = 0.36
_EYE_LATITUDE = 0.12
_BROW_LATITUDE = 0.27
_NOSE_LATITUDE = -0.10
_CHEEK_LONGITUDE = 0.55
_CHEEK_LATITUDE = -0.18
# The jaw turns about a lateral axis through this point (head coordinates).
_JAW_HINGE = np.array([0.0, -0.05, -0.05])
_JAW_ANGLE = 0.30
# Grid warps (0: uniform; must stay below 1 so the grid stays monotonic).
_LONGITUDE_WARP = 0.5
_LATITUDE_WARP = 0.45


@dataclass(frozen=True)
class FaceOptions:
    """Resolution of the head: ``segments`` around (even, so the face is symmetric), ``rings`` from crown to chin."""

    segments: int = 48
    rings: int = 36
    display_color: tuple[float, float, float] = (0.80, 0.66, 0.58)

    def __post_init__(self) -> None:
        if not (isinstance(self.segments, int) and self.segments >= 8 and self.segments % 2 == 0):
            raise UsageError(f"segments must be an even integer of at least 8, got {self.segments!r}")
        if not (isinstance(self.rings, int) and self.rings >= 6):
            raise UsageError(f"rings must be an integer of at least 6, got {self.rings!r}")


@dataclass(frozen=True)
class HeadFrame:
    """Where the head is: ``centre`` (3,) and unit axes ``lateral`` (towards the
    character's left), ``up`` and ``forward`` in skel space, and ``semi_axes``
    (3,) along them in stage units. ``(lateral, up, forward)`` is right-handed."""

    centre: np.ndarray
    lateral: np.ndarray
    up: np.ndarray
    forward: np.ndarray
    semi_axes: np.ndarray

    @property
    def basis(self) -> np.ndarray:
        """(3, 3) rows lateral, up, forward: ``skel = centre + head_coordinates @ basis``."""
        return np.stack((self.lateral, self.up, self.forward))


# --------------------------------------------------------------------------- head joint and bone


def find_head_joint(parents: np.ndarray, joint_positions: np.ndarray, hanim_joint_names=(), up_axis: str = "Y") -> int:
    """The joint carrying the head: the one named ``skullbase`` in ``hanim_joint_names``,
    else the end joint (no children) highest along the up axis."""
    parents = np.asarray(parents, dtype=np.int64)
    if len(parents) == 0:
        raise BadDataError("the skeleton has no joints to put a head on")
    names = list(hanim_joint_names or ())
    if "skullbase" in names and names.index("skullbase") < len(parents):
        return names.index("skullbase")
    has_child = np.zeros(len(parents), dtype=bool)
    has_child[parents[parents >= 0]] = True
    leaves = np.flatnonzero(~has_child)
    heights = np.asarray(joint_positions, dtype=np.float64)[leaves] @ _axis(up_axis, _UP)
    return int(leaves[int(np.argmax(heights))])


def head_bone(
    head_joint: int,
    parents: np.ndarray,
    joint_positions: np.ndarray,
    tips=(),
    up_axis: str = "Y",
) -> tuple[np.ndarray, np.ndarray]:
    """``(base, tip)`` of the head bone in skel space.

    ``tips`` are ``(joint index, skel-space position, site name)`` of end
    effectors; the farthest one on the head joint is the tip (names ending in
    ``_tip`` first). Without one, the farthest child joint within 45° of the
    stage's up direction; without that, a bone along the neck direction (or
    up) of :data:`_HEAD_OVER_HEIGHT` times the skeleton's height.
    """
    positions = np.asarray(joint_positions, dtype=np.float64)
    parents = np.asarray(parents, dtype=np.int64)
    base = positions[head_joint]
    up = _axis(up_axis, _UP)
    candidates = [(name.endswith("_tip"), float(np.linalg.norm(np.asarray(position) - base)), np.asarray(position))
                  for joint, position, name in tips if joint == head_joint]
    candidates = [entry for entry in candidates if entry[1] > 0.0]
    if candidates:
        best = max(candidates, key=lambda entry: (entry[0], entry[1]))
        return base, np.asarray(best[2], dtype=np.float64)
    children = np.flatnonzero(parents == head_joint)
    if len(children):
        offsets = positions[children] - base
        lengths = np.linalg.norm(offsets, axis=1)
        upward = (offsets @ up) > np.cos(np.pi / 4) * lengths
        if np.any(upward & (lengths > 0)):
            chosen = children[upward & (lengths > 0)][np.argmax(lengths[upward & (lengths > 0)])]
            return base, positions[chosen]
    direction = up
    parent = parents[head_joint]
    if parent >= 0:
        neck = base - positions[parent]
        if np.linalg.norm(neck) > 0:
            direction = neck / np.linalg.norm(neck)
    height = float(np.ptp(positions @ up)) if len(positions) > 1 else 0.0
    length = _HEAD_OVER_HEIGHT * height if height > 0 else 0.2
    return base, base + direction * length


def head_frame(base, tip, *, up_axis: str = "Y", enclose_points=None, margin: float = _ENCLOSE_MARGIN) -> HeadFrame:
    """The head's centre, axes and semi-axes from its bone (see the module docstring).

    ``base``/``tip`` are skel-space points; ``enclose_points`` (P, 3) optional
    skel-space points the head must contain (with ``margin``, a scale > 1).
    """
    base = np.asarray(base, dtype=np.float64)
    bone = np.asarray(tip, dtype=np.float64) - base
    length = float(np.linalg.norm(bone))
    if not np.isfinite(length) or length <= 0.0:
        raise BadDataError(f"the head bone has no length ({length!r})")
    up = bone / length
    forward = None
    for hint in (_axis(up_axis, _FORWARD), -_axis(up_axis, _UP), np.array([1.0, 0.0, 0.0])):
        candidate = hint - (hint @ up) * up
        if np.linalg.norm(candidate) > 1e-6:
            forward = candidate / np.linalg.norm(candidate)
            break
    lateral = np.cross(up, forward)
    basis = np.stack((lateral, up, forward))
    semi_axes = _ANATOMICAL_SEMI_AXES * length
    centre = base + up * (length - semi_axes[1]) + forward * (_CENTRE_FORWARD * length)
    if enclose_points is not None and len(enclose_points):
        local = (np.asarray(enclose_points, dtype=np.float64).reshape(-1, 3) - centre) @ basis.T
        # Along each axis the head spans both its anatomical extent and the geometry's.
        low = np.minimum(local.min(axis=0), -semi_axes)
        high = np.maximum(local.max(axis=0), semi_axes)
        centre = centre + (0.5 * (low + high)) @ basis
        semi_axes = 0.5 * (high - low)
        local = (np.asarray(enclose_points, dtype=np.float64).reshape(-1, 3) - centre) @ basis.T
        reach = float(np.max(np.linalg.norm(local / semi_axes, axis=1)))
        semi_axes = semi_axes * max(1.0, reach * margin)
    return HeadFrame(centre, lateral, up, forward, semi_axes)


def _axis(up_axis: str, table) -> np.ndarray:
    if up_axis not in table:
        raise UsageError(f"up axis must be Y or Z, got {up_axis!r}")
    return table[up_axis]


# --------------------------------------------------------------------------- geometry


def sphere_grid(segments: int, rings: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Longitudes, latitudes (V,) and triangles (T, 3) of a closed latitude–longitude grid.

    Vertex 0 is the crown (latitude +π/2), the last one the bottom pole;
    between them ``rings - 1`` rings of ``segments`` vertices, the first of
    each ring at longitude 0 (the front), mirror-symmetric about it. Triangles
    wind counter-clockwise seen from outside.
    """
    ring_count = rings - 1
    # Uniform parameters warped so that vertices crowd where the face is: the
    # front (longitude 0) and the equator get about twice the average density.
    along = 1.0 - 2.0 * np.arange(1, rings) / rings
    latitudes = 0.5 * np.pi * (along - _LATITUDE_WARP / np.pi * np.sin(np.pi * along))
    around = 2.0 * np.arange(segments) / segments
    around = np.where(around > 1.0, around - 2.0, around)
    longitudes = np.pi * around - _LONGITUDE_WARP * np.sin(np.pi * around)
    theta = np.concatenate(([0.0], np.tile(longitudes, ring_count), [0.0]))
    phi = np.concatenate(([np.pi / 2], np.repeat(latitudes, segments), [-np.pi / 2]))
    bottom = 1 + ring_count * segments
    column = np.arange(segments)
    following = (column + 1) % segments
    ring_start = 1 + segments * np.arange(ring_count)
    top = np.stack((np.zeros(segments, np.int64), 1 + column, 1 + following), axis=1)
    upper = ring_start[:-1, None]
    lower = ring_start[1:, None]
    a, b = upper + column, upper + following
    c, d = lower + following, lower + column
    bands = np.concatenate((np.stack((a, c, b), axis=-1).reshape(-1, 3), np.stack((a, d, c), axis=-1).reshape(-1, 3)))
    last = ring_start[-1]
    cap = np.stack((last + following, last + column, np.full(segments, bottom, np.int64)), axis=1)
    triangles = np.concatenate((top, bands, cap)).astype(np.int64)
    return theta, phi, triangles


def _unit_sphere(theta: np.ndarray, phi: np.ndarray):
    """Points and their (unnormalised) tangents along longitude and latitude."""
    cos_phi, sin_phi = np.cos(phi), np.sin(phi)
    cos_theta, sin_theta = np.cos(theta), np.sin(theta)
    points = np.stack((cos_phi * sin_theta, sin_phi, cos_phi * cos_theta), axis=-1)
    along_theta = np.stack((cos_phi * cos_theta, np.zeros_like(phi), -cos_phi * sin_theta), axis=-1)
    along_phi = np.stack((-sin_phi * sin_theta, cos_phi, -sin_phi * cos_theta), axis=-1)
    return points, along_theta, along_phi


def _bump(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.exp(-a * a - b * b)


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


class _Surface:
    """Per-vertex landmark coordinates shared by the neutral shape and the blend shapes."""

    def __init__(self, theta: np.ndarray, phi: np.ndarray) -> None:
        self.theta = theta
        self.phi = phi
        self.sphere, self.along_theta, self.along_phi = _unit_sphere(theta, phi)
        self.front = _smoothstep((np.cos(theta) + 0.3) / 0.9) * (np.cos(phi) > 0)
        # Lip coordinates: u across the mouth (±1 at the corners), v up (±1 at the lip edges).
        self.u = theta / _MOUTH_HALF_WIDTH
        self.v = (phi - _MOUTH_LATITUDE) / _LIP_HALF_HEIGHT
        self.mouth = np.maximum(0.0, 1.0 - (self.u / 1.3) ** 2) ** 2 * self.front
        self.corners = np.exp(-((np.abs(self.u) - 1.0) / 0.45) ** 2) * self.front
        self.side = np.sign(theta)
        self.eyes = _bump((np.abs(theta) - _EYE_LONGITUDE) / 0.12, (phi - _EYE_LATITUDE) / 0.08) * self.front

    def radial(self, amount: np.ndarray) -> np.ndarray:
        return amount[:, None] * self.sphere

    def tangent(self, d_theta: np.ndarray, d_phi: np.ndarray) -> np.ndarray:
        return d_theta[:, None] * self.along_theta + d_phi[:, None] * self.along_phi

    def brows(self, longitude: float, width: float) -> np.ndarray:
        return _bump((np.abs(self.theta) - longitude) / width, (self.phi - _BROW_LATITUDE) / 0.08) * self.front


def _neutral(surface: _Surface) -> np.ndarray:
    """The neutral face on the unit sphere (head coordinates)."""
    theta, phi, v = surface.theta, surface.phi, surface.v
    radius = (
        0.10 * _bump(theta / 0.11, (phi - _NOSE_LATITUDE) / 0.15)
        - 0.05 * surface.eyes
        + 0.03 * surface.brows(0.33, 0.25)
        + 0.03 * surface.mouth * np.exp(-((np.abs(v) - 0.7) / 0.5) ** 2)
        - 0.02 * surface.mouth * np.exp(-(v / 0.35) ** 2)
    ) * surface.front
    points = surface.sphere * (1.0 + radius)[:, None]
    # A narrower jaw and chin below the mouth.
    taper = 0.15 * _smoothstep(-points[:, 1] / 0.9)
    points[:, 0] *= 1.0 - taper
    return points


def _jaw_rotation(points: np.ndarray, weight: np.ndarray) -> np.ndarray:
    relative = points - _JAW_HINGE
    cos_a, sin_a = np.cos(_JAW_ANGLE), np.sin(_JAW_ANGLE)
    turned = relative.copy()
    # About +x by +angle: the front of the chin goes down and back.
    turned[:, 1] = relative[:, 1] * cos_a - relative[:, 2] * sin_a
    turned[:, 2] = relative[:, 1] * sin_a + relative[:, 2] * cos_a
    return (turned - relative) * weight[:, None]


def _blend_shape_displacements(surface: _Surface, neutral: np.ndarray) -> dict[str, np.ndarray]:
    """Full-weight displacement of every blend shape, head coordinates on the unit sphere."""
    u, v, mouth, corners, side = surface.u, surface.v, surface.mouth, surface.corners, surface.side
    theta, phi = surface.theta, surface.phi
    zero = np.zeros_like(theta)
    height = _LIP_HALF_HEIGHT
    lips = mouth * np.exp(-(v / 1.3) ** 2)
    gap = mouth * np.exp(-(v * v) / 0.5)

    lower_face = _smoothstep((1.0 - v) / 2.0) * _smoothstep((np.cos(theta) + 0.3) / 0.9)
    jaw = _jaw_rotation(neutral, lower_face) + surface.radial(-0.22 * gap)

    shapes = {
        "jawOpen": jaw,
        "mouthClose": surface.tangent(zero, -0.35 * height * v * np.exp(-(v / 1.2) ** 2) * mouth)
        + surface.radial(0.02 * mouth * np.exp(-(v / 0.35) ** 2) - 0.015 * lips),
        "mouthFunnel": surface.tangent(-0.3 * theta * lips, 0.6 * height * v * np.exp(-v * v) * mouth)
        + surface.radial(0.07 * lips - 0.12 * np.exp(-(u / 0.45) ** 2) * np.exp(-(v / 0.6) ** 2) * surface.front),
        "mouthPucker": surface.tangent(-0.5 * theta * mouth * np.exp(-(v / 1.5) ** 2), zero)
        + surface.radial(0.11 * lips - 0.05 * np.exp(-(u / 0.3) ** 2) * np.exp(-(v / 0.5) ** 2) * surface.front),
        "mouthStretch": surface.tangent(
            0.25 * _MOUTH_HALF_WIDTH * side * np.exp(-((np.abs(u) - 0.9) / 0.55) ** 2) * np.exp(-(v / 1.6) ** 2) * surface.front,
            -0.2 * height * v * np.exp(-v * v) * mouth,
        ) + surface.radial(-0.02 * corners * np.exp(-(v / 1.2) ** 2) - 0.05 * mouth * np.exp(-(v * v) / 0.3)),
        "mouthRollLower": surface.tangent(
            zero, 0.9 * height * mouth * np.exp(-((v + 0.8) / 0.7) ** 2) + 0.2 * height * mouth * np.exp(-((v - 0.8) / 0.6) ** 2)
        ) + surface.radial(-0.06 * mouth * np.exp(-((v + 0.8) / 0.7) ** 2)),
        "tongueOut": surface.tangent(zero, 0.4 * height * v * np.exp(-v * v) * mouth)
        + surface.radial(0.09 * np.exp(-(u / 0.3) ** 2) * np.exp(-(v / 0.45) ** 2) * surface.front),
    }
    mouth_corners = corners * np.exp(-(v / 1.5) ** 2)
    cheeks = _bump((np.abs(theta) - _CHEEK_LONGITUDE) / 0.2, (phi - _CHEEK_LATITUDE) / 0.14) * surface.front
    lower_lids = _bump((np.abs(theta) - _EYE_LONGITUDE) / 0.12, (phi - (_EYE_LATITUDE - 0.07)) / 0.05) * surface.front
    upper_lids = _bump((np.abs(theta) - _EYE_LONGITUDE) / 0.12, (phi - (_EYE_LATITUDE + 0.06)) / 0.05) * surface.front
    inner_brows = surface.brows(0.15, 0.12)
    brows = surface.brows(0.32, 0.22)
    smile = surface.tangent(0.12 * _MOUTH_HALF_WIDTH * side * mouth_corners, 1.2 * height * mouth_corners)
    shapes.update({
        "happy": smile + surface.tangent(zero, 0.05 * cheeks + 0.02 * lower_lids) + surface.radial(0.04 * cheeks),
        "sad": surface.tangent(zero, -1.0 * height * mouth_corners + 0.06 * inner_brows - 0.02 * brows),
        "angry": surface.tangent(-0.05 * side * brows, -0.06 * brows)
        + surface.radial(-0.02 * mouth * np.exp(-v * v) + 0.01 * _bump(theta / 0.12, (phi - 0.02) / 0.08) * surface.front),
        "surprised": surface.tangent(zero, 0.08 * surface.brows(0.3, 0.25) + 0.03 * upper_lids) + 0.35 * jaw,
        "relaxed": 0.45 * smile + surface.tangent(zero, -0.015 * upper_lids),
        "blink": surface.tangent(zero, -0.06 * upper_lids) + surface.radial(0.05 * surface.eyes),
        "browInnerUp": surface.tangent(zero, 0.07 * inner_brows),
        "browDown": surface.tangent(zero, -0.06 * brows),
    })
    return {name: shapes[name] for name in FACE_BLEND_SHAPES}


def vertex_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals of a triangle mesh."""
    corners = points[triangles]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals = np.zeros_like(points)
    for column in range(3):
        np.add.at(normals, triangles[:, column], face_normals)
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(lengths > 0, lengths, 1.0)


def signed_volume(points: np.ndarray, triangles: np.ndarray) -> float:
    """Volume enclosed by a closed mesh; positive when triangles wind outwards."""
    corners = points[triangles]
    return float(np.einsum("ij,ij->i", corners[:, 0], np.cross(corners[:, 1], corners[:, 2])).sum() / 6.0)


def build_face(head: HeadFrame, head_joint: int, options: FaceOptions | None = None) -> SkinnedMesh:
    """The parametric head placed at ``head`` and bound rigidly to ``head_joint``.

    ``points``/``normals`` (V, 3) are skel space at the bind pose, stage
    units; ``triangles`` (T, 3) wind counter-clockwise seen from outside;
    ``joint_indices``/``joint_weights`` (V, 1) are the head joint with
    weight 1. The blend shapes (:data:`FACE_BLEND_SHAPES`) leave exactly zero
    offsets where they move a point by less than a small fraction of the head.
    """
    options = options or FaceOptions()
    theta, phi, triangles = sphere_grid(options.segments, options.rings)
    surface = _Surface(theta, phi)
    neutral = _neutral(surface)
    basis = head.basis
    scale = np.asarray(head.semi_axes, dtype=np.float64)
    points = head.centre + (neutral * scale) @ basis
    if signed_volume(points, triangles) < 0.0:  # pragma: no cover - sphere_grid winds outwards
        triangles = triangles[:, ::-1].copy()
    tolerance = _SPARSE_TOLERANCE * float(scale.max())
    names, offsets = [], []
    for name, displacement in _blend_shape_displacements(surface, neutral).items():
        skel_offsets = (displacement * scale) @ basis
        still = np.linalg.norm(skel_offsets, axis=1) <= tolerance
        skel_offsets[still] = 0.0
        names.append(name)
        offsets.append(skel_offsets)
    count = len(points)
    return SkinnedMesh(
        name=FACE_PRIM,
        points=points,
        normals=vertex_normals(points, triangles),
        triangles=triangles,
        joint_indices=np.full((count, 1), int(head_joint), dtype=np.int64),
        joint_weights=np.ones((count, 1)),
        display_color=options.display_color,
        blend_shapes=BlendShapes(tuple(names), np.stack(offsets)),
    )


"""A generated head's parts (skin with lips, mouth cavity, teeth, tongue, eyes), in head coordinates.

The speaking face of :mod:`vrz_cli.speech.face` builds its geometry here and
its blend shapes on it; where the head sits on a skeleton (its
:class:`~vrz_cli.core.head_placement.HeadFrame`) is :mod:`vrz_cli.core.head_placement`.

**Head coordinates.** ``(x, y, z)`` = (lateral towards the character's left,
up, forward) on the unit sphere; longitude ``θ`` is measured from the front
(``θ = 0``) towards ``+x`` and latitude ``φ`` from the equator (``+π/2`` is
the crown), all angles in radians.

**Parts** (:func:`head_parts`), each a closed, outward-wound surface:

* the **skin**, a latitude–longitude grid (one vertex at each pole) with a
  nose, eye sockets, brows, lips and a narrower chin. One ring lies exactly
  on the lip line, and between the mouth corners its vertices are doubled: the
  upper lip's copy and the lower lip's copy sit on the same point at rest, so
  the **lips meet** and a mouth opens only when a blend shape parts them;
* the **mouth cavity**, a pocket hanging from that slit into the head (the
  inner lips, then the mouth, closed at the throat), so skin and cavity make
  one closed surface;
* the upper and lower **teeth**, two curved slabs along the dental arch
  behind the lips, and the **tongue** on the floor of the mouth;
* two **eyes** (sclera, iris, pupil as material slots), sitting in the eye
  sockets so that the skin around them reads as lids, and two **ears**.

Every vertex has a *jaw weight* in [0, 1]: how far it follows the lower jaw
(1 for the lower lip, chin, lower teeth, tongue and the cavity's floor, 0 for
the upper lip and upper teeth, blending over the cheeks and at the mouth
corners). Nothing is random: equal input gives byte-equal output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core.triangles import signed_volume

# --------------------------------------------------------------------------- landmarks (head coordinates)

MOUTH_LATITUDE = -0.40
MOUTH_HALF_WIDTH = 0.36
LIP_HALF_HEIGHT = 0.09
EYE_LONGITUDE = 0.36
EYE_LATITUDE = 0.12
# The eye socket: an almond (longitude, latitude half-widths) this deep (radial, unit sphere).
EYE_SOCKET = (0.15, 0.065)
EYE_SOCKET_DEPTH = 0.085
# The eyeball's radius over the mean semi-axis (1.2 cm on an adult head), and how far
# its front stands out of the socket floor, as a fraction of the socket's depth.
EYE_RADIUS = 0.125
EYE_PROTRUSION = 0.6
# The jaw turns about a lateral axis through this point and glides forward as it opens.
JAW_HINGE = np.array([0.0, 0.0, -0.1])
JAW_ANGLE = 0.28
JAW_GLIDE = 0.06
# Grid warps (0: uniform; must stay below 1 so the grid stays monotonic).
_LONGITUDE_WARP = 0.5
_LATITUDE_WARP = 0.45
# The mouth cavity as loops behind the lips: depth behind the lip line, width
# (fraction of the lips'), half height; then the throat's depth.
_CAVITY_DEPTH = np.array([0.035, 0.11, 0.28, 0.45])
_CAVITY_WIDTH = np.array([0.97, 0.95, 0.8, 0.45])
_CAVITY_HEIGHT = np.array([0.03, 0.13, 0.2, 0.12])
_THROAT_DEPTH = 0.55
# Teeth: (front depth behind the lip line, arch half-width, arch depth, lowest and highest
# y relative to the lip line); thickness and the arch's angular half-span.
_UPPER_TEETH = (0.075, 0.26, 0.36, -0.05, 0.085)
_LOWER_TEETH = (0.125, 0.23, 0.32, -0.1, -0.02)
_TEETH_THICKNESS = 0.045
_TEETH_SPAN = 1.25
# Tongue: centre (depth behind the lip line, height below it) and semi-axes.
_TONGUE_CENTRE = (0.33, -0.075)
_TONGUE_SEMI_AXES = np.array([0.16, 0.05, 0.22])
# Ears: centre (lateral, up, forward) of the left one and semi-axes, head coordinates.
_EAR_CENTRE = np.array([0.96, 0.04, -0.06])
_EAR_SEMI_AXES = np.array([0.09, 0.26, 0.17])

# Parts, per vertex.
SKIN, CAVITY, UPPER_TEETH, LOWER_TEETH, TONGUE, EYE, EAR = range(7)
PART_NAMES = ("skin", "cavity", "upperTeeth", "lowerTeeth", "tongue", "eye", "ear")
# Material slots, per triangle.
MATERIAL_NAMES = ("skin", "lips", "mouth", "tongue", "teeth", "sclera", "iris", "pupil")


@dataclass(frozen=True, eq=False)
class HeadParts:
    """The neutral head in head coordinates (unit sphere scaled per axis by nothing yet).

    ``points`` (V, 3) and ``triangles`` (T, 3, counter-clockwise seen from
    outside); ``part`` (V,) one of :data:`PART_NAMES` by index;
    ``face_material`` (T,) a slot of :data:`MATERIAL_NAMES`; ``jaw`` (V,)
    the jaw weight. For skin vertices ``theta``/``phi`` are the grid angles
    (0 elsewhere); ``side`` is +1 on the upper lip's half of the mouth
    (including the cavity's roof), -1 on the lower one, 0 elsewhere;
    ``mouth_u`` is the position across the mouth (-1 right corner … +1 left
    corner) of slit and cavity vertices; ``cavity_loop`` (V,) is the loop of
    a cavity vertex (0 on the slit, -1 for other parts, the throat last) and
    ``slit_vertex`` (V,) the slit vertex a cavity vertex hangs from (-1 else).
    """

    points: np.ndarray
    triangles: np.ndarray
    part: np.ndarray
    face_material: np.ndarray
    jaw: np.ndarray
    theta: np.ndarray
    phi: np.ndarray
    side: np.ndarray
    mouth_u: np.ndarray
    cavity_loop: np.ndarray
    slit_vertex: np.ndarray


def smoothstep(x: np.ndarray) -> np.ndarray:
    """0 below 0, 1 above 1, C¹ smooth in between."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def bump(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A Gaussian bump of the scaled distances ``a``, ``b``."""
    return np.exp(-a * a - b * b)


def grid_angles(segments: int, rings: int) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Longitudes (segments,), latitudes (rings - 1,), the lip ring and the corner column.

    Vertices crowd where the face is: the front (longitude 0) and the equator
    get about twice the average density. The ring nearest the lip line is
    moved onto it and the column nearest the mouth corner onto the corner
    (at least one column from the front), so the slit runs along grid edges.
    """
    along = 1.0 - 2.0 * np.arange(1, rings) / rings
    latitudes = 0.5 * np.pi * (along - _LATITUDE_WARP / np.pi * np.sin(np.pi * along))
    lip_ring = int(np.argmin(np.abs(latitudes - MOUTH_LATITUDE)))
    lip_ring = min(lip_ring, len(latitudes) - 2)
    latitudes[lip_ring] = MOUTH_LATITUDE
    around = 2.0 * np.arange(segments) / segments
    around = np.where(around > 1.0, around - 2.0, around)
    longitudes = np.pi * around - _LONGITUDE_WARP * np.sin(np.pi * around)
    half = segments // 2
    corner = 1 + int(np.argmin(np.abs(longitudes[1:half] - MOUTH_HALF_WIDTH)))
    longitudes[corner] = MOUTH_HALF_WIDTH
    longitudes[segments - corner] = -MOUTH_HALF_WIDTH
    return longitudes, latitudes, lip_ring, corner


def sphere_grid(segments: int, rings: int, longitudes=None, latitudes=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Longitudes, latitudes (V,) and triangles (T, 3) of a closed latitude–longitude grid.

    Vertex 0 is the crown (latitude +π/2), the last one the bottom pole;
    between them ``rings - 1`` rings of ``segments`` vertices, the first of
    each ring at longitude 0 (the front). Without ``longitudes``/``latitudes``
    they are uniform. Triangles wind counter-clockwise seen from outside.
    """
    if longitudes is None:
        longitudes = 2.0 * np.pi * np.arange(segments) / segments
    if latitudes is None:
        latitudes = 0.5 * np.pi * (1.0 - 2.0 * np.arange(1, rings) / rings)
    ring_count = rings - 1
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
    return theta, phi, np.concatenate((top, bands, cap)).astype(np.int64)


def unit_sphere(theta: np.ndarray, phi: np.ndarray):
    """Points and their (unnormalised) tangents along longitude and latitude."""
    cos_phi, sin_phi = np.cos(phi), np.sin(phi)
    cos_theta, sin_theta = np.cos(theta), np.sin(theta)
    points = np.stack((cos_phi * sin_theta, sin_phi, cos_phi * cos_theta), axis=-1)
    along_theta = np.stack((cos_phi * cos_theta, np.zeros_like(phi), -cos_phi * sin_theta), axis=-1)
    along_phi = np.stack((-sin_phi * sin_theta, cos_phi, -sin_phi * cos_theta), axis=-1)
    return points, along_theta, along_phi


def front_weight(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """1 on the face, 0 on the back of the head and at the poles."""
    return smoothstep((np.cos(theta) + 0.3) / 0.9) * (np.cos(phi) > 0)


def eye_socket(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """The almond of each eye socket: 1 on its flat floor, falling to 0 at its rim."""
    a = (np.abs(theta) - EYE_LONGITUDE) / EYE_SOCKET[0]
    b = (phi - EYE_LATITUDE) / EYE_SOCKET[1]
    return np.exp(-((a * a + b * b) ** 2)) * front_weight(theta, phi)


def skin_radius(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Radial relief of the neutral face over the unit sphere (nose, sockets, brows, lips)."""
    front = front_weight(theta, phi)
    u = theta / MOUTH_HALF_WIDTH
    v = (phi - MOUTH_LATITUDE) / LIP_HALF_HEIGHT
    mouth = np.maximum(0.0, 1.0 - (u / 1.3) ** 2) ** 2 * front
    brows = bump((np.abs(theta) - 0.33) / 0.25, (phi - 0.27) / 0.08) * front
    nose = bump(theta / 0.1, (phi + 0.10) / 0.15) * front
    chin = bump(theta / 0.25, (phi + 0.8) / 0.14) * front
    cheekbones = bump((np.abs(theta) - 0.75) / 0.3, (phi + 0.02) / 0.15) * front
    # Lips: a bulge either side of the lip line, rolled in towards it.
    lips = mouth * (0.035 * np.exp(-((np.abs(v) - 0.75) / 0.55) ** 2) - 0.02 * np.exp(-(v / 0.3) ** 2))
    return (0.13 * nose - EYE_SOCKET_DEPTH * eye_socket(theta, phi) + 0.035 * brows + lips + 0.05 * chin
            + 0.03 * cheekbones)


def _neutral_skin(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    sphere, _, _ = unit_sphere(theta, phi)
    points = sphere * (1.0 + skin_radius(theta, phi))[:, None]
    # A narrower jaw and chin below the mouth.
    # A narrower jaw and chin below the mouth, a cranium wider above the ears than the face.
    points[:, 0] *= 1.0 - 0.22 * smoothstep(-points[:, 1] / 0.9) + 0.05 * smoothstep(points[:, 1] / 0.6)
    return points


def outward(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """``triangles`` of one closed surface, reversed if they wind inwards."""
    return triangles[:, ::-1].copy() if signed_volume(points, triangles) < 0.0 else triangles


def _skin_and_cavity(segments: int, rings: int):
    longitudes, latitudes, lip_ring, corner = grid_angles(segments, rings)
    theta, phi, triangles = sphere_grid(segments, rings, longitudes, latitudes)
    points = _neutral_skin(theta, phi)
    grid_count = len(points)
    ring_of = np.where((np.arange(grid_count) >= 1) & (np.arange(grid_count) < grid_count - 1),
                       (np.arange(grid_count) - 1) // segments, np.where(np.arange(grid_count) == 0, -1, rings - 1))
    # Columns across the mouth from the right corner (-θ) to the left corner (+θ).
    columns = np.concatenate((np.arange(segments - corner, segments), np.arange(0, corner + 1)))
    slit = 1 + lip_ring * segments + columns
    interior = slit[1:-1]
    # The lower lip gets its own copies of the slit's interior vertices.
    lower_copy = grid_count + np.arange(len(interior))
    remap = np.arange(grid_count + len(interior))
    remap[interior] = lower_copy
    below = np.all(ring_of[triangles] >= lip_ring, axis=1) & np.any(ring_of[triangles] > lip_ring, axis=1)
    triangles = np.where(below[:, None], remap[triangles], triangles)
    points = np.concatenate((points, points[interior]))
    theta = np.concatenate((theta, theta[interior]))
    phi = np.concatenate((phi, phi[interior]))
    side = np.zeros(len(points))
    side[interior], side[lower_copy] = 1.0, -1.0
    u_slit = theta[slit] / MOUTH_HALF_WIDTH
    # Loop 0: right corner, upper lip to the left corner, lower lip back.
    loop0 = np.concatenate((slit, lower_copy[::-1]))
    loop_u = np.concatenate((u_slit, u_slit[1:-1][::-1]))
    loop_side = np.concatenate(([0.0], np.ones(len(interior)), [0.0], -np.ones(len(interior))))
    base = points[loop0]
    opening = np.sqrt(np.clip(1.0 - loop_u * loop_u, 0.0, 1.0))
    rings_behind = []
    for depth, width, height in zip(_CAVITY_DEPTH, _CAVITY_WIDTH, _CAVITY_HEIGHT):
        ring = base.copy()
        ring[:, 0] *= width
        ring[:, 1] += loop_side * height * opening
        ring[:, 2] -= depth
        rings_behind.append(ring)
    throat = np.mean(rings_behind[-1], axis=0) - np.array([0.0, 0.0, _THROAT_DEPTH - _CAVITY_DEPTH[-1]])
    loop_count = len(rings_behind)
    width = len(loop0)
    first = len(points)
    cavity_points = np.concatenate((*rings_behind, throat[None]))
    loops = np.concatenate((loop0[None], first + np.arange(loop_count * width).reshape(loop_count, width)))
    throat_index = first + loop_count * width
    following = np.roll(loops, -1, axis=1)
    # Wound against the skin along the slit, so skin and cavity are one oriented surface.
    bands = np.concatenate((
        np.stack((following[:-1], loops[:-1], loops[1:]), axis=-1).reshape(-1, 3),
        np.stack((following[:-1], loops[1:], following[1:]), axis=-1).reshape(-1, 3),
    ))
    fan = np.stack((following[-1], loops[-1], np.full(width, throat_index)), axis=-1)
    cavity_triangles = np.concatenate((bands, fan))
    cavity = {
        "points": cavity_points,
        "triangles": cavity_triangles,
        "side": np.concatenate((np.tile(loop_side, loop_count), [0.0])),
        "u": np.concatenate((np.tile(loop_u, loop_count), [0.0])),
        "loop": np.concatenate((np.repeat(np.arange(1, loop_count + 1), width), [loop_count + 1])),
        "slit": np.concatenate((np.tile(loop0, loop_count), [-1])),
    }
    slit_u = np.zeros(len(points))
    slit_u[loop0] = loop_u
    skin = {"points": points, "triangles": triangles, "theta": theta, "phi": phi, "side": side, "u": slit_u,
            "loop0": loop0}
    return skin, cavity


def _teeth(spec, lip_centre: np.ndarray, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """A curved slab along the dental arch: (points, triangles) in head coordinates."""
    depth, half_width, arch_depth, low, high = spec
    angles = np.linspace(-_TEETH_SPAN, _TEETH_SPAN, samples)
    centre_x = half_width * np.sin(angles)
    centre_z = lip_centre[2] - depth - arch_depth * (1.0 - np.cos(angles))
    normal = np.stack((arch_depth * np.sin(angles), half_width * np.cos(angles)), axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    half = 0.5 * _TEETH_THICKNESS
    y_low, y_high = lip_centre[1] + low, lip_centre[1] + high
    # Cross-section corners: outer top, outer bottom, inner bottom, inner top.
    corners = np.empty((samples, 4, 3))
    for index, (sign, y) in enumerate(((1.0, y_high), (1.0, y_low), (-1.0, y_low), (-1.0, y_high))):
        corners[:, index, 0] = centre_x + sign * half * normal[:, 0]
        corners[:, index, 1] = y
        corners[:, index, 2] = centre_z + sign * half * normal[:, 1]
    index = np.arange(samples * 4).reshape(samples, 4)
    nxt = np.roll(index, -1, axis=1)
    a, b, c, d = index[:-1], nxt[:-1], nxt[1:], index[1:]
    sides = np.concatenate((np.stack((a, b, c), axis=-1).reshape(-1, 3), np.stack((a, c, d), axis=-1).reshape(-1, 3)))
    caps = np.array([[0, 1, 2], [0, 2, 3]])
    triangles = np.concatenate((sides, caps[:, ::-1], caps + 4 * (samples - 1)))
    points = corners.reshape(-1, 3)
    return points, outward(points, triangles)


def _ellipsoid(centre: np.ndarray, semi_axes: np.ndarray, segments: int, rings: int, forward_pole: bool):
    """A closed ellipsoid (points, triangles, unit directions); the crown pole faces +z with ``forward_pole``."""
    theta, phi, triangles = sphere_grid(segments, rings)
    directions, _, _ = unit_sphere(theta, phi)
    if forward_pole:  # +90° about x: the crown (+y) turns to the front (+z)
        directions = np.stack((directions[:, 0], -directions[:, 2], directions[:, 1]), axis=1)
    points = centre + directions * semi_axes
    return points, outward(points, triangles), directions


def head_parts(segments: int, rings: int, semi_axes) -> HeadParts:
    """All parts of the neutral head (see the module docstring) in head coordinates.

    ``semi_axes`` (3,) are the head's, in stage units: the eyes are round in
    stage space, so their shape in head coordinates depends on them.
    """
    semi_axes = np.asarray(semi_axes, dtype=np.float64)
    skin, cavity = _skin_and_cavity(segments, rings)
    loop0 = skin["loop0"]
    lip_centre = skin["points"][loop0[len(loop0) // 4]]  # the middle of the upper lip's edge
    lip_centre = np.array([0.0, lip_centre[1], lip_centre[2]])
    arch_samples = max(6, segments // 3)
    upper_teeth = _teeth(_UPPER_TEETH, lip_centre, arch_samples)
    lower_teeth = _teeth(_LOWER_TEETH, lip_centre, arch_samples)
    tongue_centre = lip_centre + np.array([0.0, _TONGUE_CENTRE[1], -_TONGUE_CENTRE[0]])
    tongue_points, tongue_triangles, _ = _ellipsoid(tongue_centre, _TONGUE_SEMI_AXES, max(8, segments // 3),
                                                    max(6, rings // 4), False)
    ears = [_ellipsoid(_EAR_CENTRE * np.array([sign, 1.0, 1.0]), _EAR_SEMI_AXES, max(8, segments // 4), max(6, rings // 6),
                       False) for sign in (1.0, -1.0)]
    eye_radius = EYE_RADIUS * float(semi_axes.mean()) / semi_axes
    eye_pieces = []
    for sign in (1.0, -1.0):
        direction, _, _ = unit_sphere(np.array([sign * EYE_LONGITUDE]), np.array([EYE_LATITUDE]))
        floor = direction[0] * (1.0 - EYE_SOCKET_DEPTH)
        apex = floor + direction[0] * EYE_SOCKET_DEPTH * EYE_PROTRUSION
        centre = apex - np.array([0.0, 0.0, 1.0]) * eye_radius
        eye_pieces.append(_ellipsoid(centre, eye_radius, max(12, segments // 2), max(8, rings // 3), True))

    pieces = [
        (SKIN, skin["points"], skin["triangles"]),
        (CAVITY, cavity["points"], cavity["triangles"]),
        (UPPER_TEETH, *upper_teeth),
        (LOWER_TEETH, *lower_teeth),
        (TONGUE, tongue_points, tongue_triangles),
        *((EYE, points, triangles) for points, triangles, _ in eye_pieces),
        *((EAR, points, triangles) for points, triangles, _ in ears),
    ]
    offsets = np.cumsum([0] + [len(points) for _, points, _ in pieces])
    skin_count = len(skin["points"])
    points = np.concatenate([points for _, points, _ in pieces])
    # Cavity triangles index the slit (skin vertices) below skin_count and their own vertices above.
    cavity_triangles = np.where(cavity["triangles"] >= skin_count, cavity["triangles"] - skin_count + offsets[1],
                                cavity["triangles"])
    triangle_lists = [skin["triangles"], cavity_triangles] + [
        triangles + offsets[number] for number, (_, _, triangles) in enumerate(pieces) if number >= 2]
    triangles = np.concatenate(triangle_lists).astype(np.int64)
    part = np.concatenate([np.full(len(points_), kind) for kind, points_, _ in pieces]).astype(np.int64)
    total = len(points)

    theta = np.zeros(total)
    phi = np.zeros(total)
    theta[:skin_count], phi[:skin_count] = skin["theta"], skin["phi"]
    side = np.zeros(total)
    side[:skin_count] = skin["side"]
    side[offsets[1]:offsets[2]] = cavity["side"]
    mouth_u = np.zeros(total)
    mouth_u[:skin_count] = skin["u"]
    mouth_u[offsets[1]:offsets[2]] = cavity["u"]
    cavity_loop = np.full(total, -1, dtype=np.int64)
    cavity_loop[loop0] = 0
    cavity_loop[offsets[1]:offsets[2]] = cavity["loop"]
    slit_vertex = np.full(total, -1, dtype=np.int64)
    slit_vertex[offsets[1]:offsets[2]] = cavity["slit"]

    jaw = np.zeros(total)
    jaw[:skin_count] = _skin_jaw(points[:skin_count], skin["theta"], skin["phi"], skin["side"])
    cavity_slice = slice(offsets[1], offsets[2])
    jaw[cavity_slice] = 0.5 * (1.0 - cavity["side"])
    jaw[part == LOWER_TEETH] = 1.0
    jaw[part == TONGUE] = 1.0

    face_material = _materials(points, triangles, part, theta, phi, side, eye_pieces, offsets)
    return HeadParts(points, triangles, part, face_material, jaw, theta, phi, side, mouth_u, cavity_loop, slit_vertex)


def _skin_jaw(points: np.ndarray, theta: np.ndarray, phi: np.ndarray, side: np.ndarray) -> np.ndarray:
    """How far each skin vertex follows the jaw: the lower lip and chin fully, the upper lip not at all.

    Beside the mouth corners the weight blends from 0 above to 1 below the lip
    line over a few lip heights, so the cheeks stretch; towards the back of the
    head it fades out.
    """
    u = theta / MOUTH_HALF_WIDTH
    v = (phi - MOUTH_LATITUDE) / LIP_HALF_HEIGHT
    blend = smoothstep((2.5 - v) / 5.0)
    corner = smoothstep((np.abs(u) - 0.6) / 0.5)
    upper = (v > 0.0) | (side > 0.0)
    weight = np.where(upper, blend * corner, 1.0 - (1.0 - blend) * corner)
    weight = np.where(side < 0.0, 1.0, np.where(side > 0.0, 0.0, weight))
    return weight * smoothstep((points[:, 2] + 0.3) / 0.8) * smoothstep((0.25 - points[:, 1]) / 0.4)


def _materials(points, triangles, part, theta, phi, side, eye_pieces, offsets) -> np.ndarray:
    """The material slot (:data:`MATERIAL_NAMES`) of every triangle."""
    triangle_part = part[triangles[:, 0]]
    slots = np.zeros(len(triangles), dtype=np.int64)
    # The middle of each grid quad (both its triangles span the same angles), so the lips'
    # outline follows grid lines instead of zigzagging across the quads' diagonals.
    corner_theta, corner_phi = theta[triangles], phi[triangles]
    u = 0.5 * (corner_theta.min(axis=1) + corner_theta.max(axis=1)) / MOUTH_HALF_WIDTH
    v = (0.5 * (corner_phi.min(axis=1) + corner_phi.max(axis=1)) - MOUTH_LATITUDE) / LIP_HALF_HEIGHT
    shape = np.clip(1.0 - 0.35 * u * u, 0.0, 1.0)
    lips = (triangle_part == SKIN) & (np.abs(u) < 1.05) & (v < 1.0 * shape) & (v > -1.3 * shape)
    slots[lips] = 1
    slots[triangle_part == CAVITY] = 2
    slots[triangle_part == TONGUE] = 3
    slots[(triangle_part == UPPER_TEETH) | (triangle_part == LOWER_TEETH)] = 4
    eye_triangles = triangle_part == EYE
    slots[eye_triangles] = 5
    # Iris and pupil: caps of each eyeball around its front pole.
    for number, (eye_points, _, directions) in enumerate(eye_pieces):
        first = offsets[5 + number]
        mine = eye_triangles & (triangles[:, 0] >= first) & (triangles[:, 0] < first + len(eye_points))
        facing = np.mean(directions[np.clip(triangles - first, 0, len(eye_points) - 1)], axis=1)[:, 2]
        slots[mine & (facing > np.cos(0.62))] = 6
        slots[mine & (facing > np.cos(0.28))] = 7
    return slots


def jaw_displacement(points: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Offsets (V, 3) that open the jaw by ``weight`` (V,) of its full turn, head coordinates.

    The lower jaw turns about a lateral axis through :data:`JAW_HINGE` (the chin
    goes down and back) and glides forward, as a jaw does when it opens wide.
    """
    relative = points - JAW_HINGE
    cos_a, sin_a = np.cos(JAW_ANGLE), np.sin(JAW_ANGLE)
    turned = relative.copy()
    turned[:, 1] = relative[:, 1] * cos_a - relative[:, 2] * sin_a
    turned[:, 2] = relative[:, 1] * sin_a + relative[:, 2] * cos_a
    turned[:, 2] += JAW_GLIDE
    return (turned - relative) * weight[:, None]

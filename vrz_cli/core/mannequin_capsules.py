"""The mannequin's surface: a capsule per bone from one template, the strips across joints, and their UV charts.

Used by :func:`vrz_cli.core.mannequin.build_mannequin` on the bones of
:mod:`vrz_cli.core.mannequin_bones`. Points are skel space at the rest pose,
in the skeleton's units; a capsule's rings run counter-clockwise about its
bone's direction, so triangles face outwards. Chart coordinates are in
skeleton units before :func:`vrz_cli.core.uv.pack_charts` scales them.
Also here: dropping degenerate triangles and unused vertices, and vertex normals.
"""

from __future__ import annotations

import logging

import numpy as np

from vrz_cli.core.mannequin_bones import Bones
from vrz_cli.core.triangles import triangle_areas

_LOG = logging.getLogger(__name__)

# Body rings as fractions of the free length between the joint gaps. Rings are
# denser near the ends because that is where smooth skinning bends the tube.
_BODY_STATIONS = np.array([0.0, 0.08, 0.22, 0.5, 0.78, 0.92, 1.0])
# Latitudes of the cap rings, from the pole side towards the body.
_CAP_LATITUDES = np.radians([60.0, 30.0])
# Fraction of a bone's length left free on each side of a joint, so the rings
# of a parent and a child never coincide (a strip between them would be flat).
_JOINT_GAP = 0.04
# A cap bulges at most this fraction of its bone's length past the body.
_CAP_LENGTH_LIMIT = 0.5
# Triangles smaller than this fraction of size² are dropped as degenerate;
# a proper capsule triangle is at least ~1e-7 size² (thinnest, shortest bone).
_MIN_AREA = 1e-9


def capsule_geometry(
    bones: Bones,
    lengths: np.ndarray,
    directions: np.ndarray,
    first_axes: np.ndarray,
    second_axes: np.ndarray,
    proximal_radii: np.ndarray,
    distal_radii: np.ndarray,
    segments: int,
    mode: str,
) -> tuple[np.ndarray, ...]:
    """Capsules (and strips) for all bones from one template.

    Returns ``(points (V, 3), vertex_bone (V,), vertex_axial (V,), normals
    (V, 3), triangles (T, 3), corner_chart (T,), corner_uv (T, 3, 2),
    corner_seam (T, 3))``; ``vertex_axial`` is each vertex's distance along
    its bone from the bone's proximal joint, in skeleton units. The corner
    arrays place every triangle in a UV chart (see :func:`vrz_cli.core.mannequin.build_mannequin`):
    its chart, its corners' chart coordinates in skeleton units, and whether
    a corner lies on the far side of the chart's cut.
    """
    bone_count = bones.count
    cap_rings = len(_CAP_LATITUDES)
    body_rings = len(_BODY_STATIONS)
    ring_count = 2 * cap_rings + body_rings
    per_bone = ring_count * segments + 2
    gaps = _JOINT_GAP * lengths
    proximal_caps = np.minimum(proximal_radii, _CAP_LENGTH_LIMIT * lengths)
    distal_caps = np.minimum(distal_radii, _CAP_LENGTH_LIMIT * lengths)

    body_axial = gaps[:, None] + _BODY_STATIONS[None, :] * (lengths - 2.0 * gaps)[:, None]
    body_radius = proximal_radii[:, None] + _BODY_STATIONS[None, :] * (distal_radii - proximal_radii)[:, None]
    start_latitudes = _CAP_LATITUDES
    end_latitudes = _CAP_LATITUDES[::-1]
    start_axial = gaps[:, None] - proximal_caps[:, None] * np.sin(start_latitudes)[None, :]
    end_axial = (lengths - gaps)[:, None] + distal_caps[:, None] * np.sin(end_latitudes)[None, :]
    ring_axial = np.concatenate((start_axial, body_axial, end_axial), axis=1)
    ring_radius = np.concatenate(
        (
            proximal_radii[:, None] * np.cos(start_latitudes)[None, :],
            body_radius,
            distal_radii[:, None] * np.cos(end_latitudes)[None, :],
        ),
        axis=1,
    )
    # Latitude of each ring's surface normal: the caps are ellipsoids whose
    # half-axes are the radius across and the cap length along the bone.
    ring_tilt = np.concatenate(
        (
            -np.arctan2(np.sin(start_latitudes)[None, :] * proximal_radii[:, None], np.cos(start_latitudes)[None, :] * proximal_caps[:, None]),
            np.zeros((bone_count, body_rings)),
            np.arctan2(np.sin(end_latitudes)[None, :] * distal_radii[:, None], np.cos(end_latitudes)[None, :] * distal_caps[:, None]),
        ),
        axis=1,
    )

    angles = 2.0 * np.pi * np.arange(segments) / segments
    # (B, segments, 3): unit directions across each bone, counter-clockwise
    # about the bone direction (second = direction × first).
    across = np.cos(angles)[None, :, None] * first_axes[:, None, :] + np.sin(angles)[None, :, None] * second_axes[:, None, :]
    ring_points = (
        bones.starts[:, None, None, :]
        + ring_axial[:, :, None, None] * directions[:, None, None, :]
        + ring_radius[:, :, None, None] * across[:, None, :, :]
    )
    ring_normals = (
        np.cos(ring_tilt)[:, :, None, None] * across[:, None, :, :]
        + np.sin(ring_tilt)[:, :, None, None] * directions[:, None, None, :]
    )
    start_poles = bones.starts + (gaps - proximal_caps)[:, None] * directions
    end_poles = bones.starts + (lengths - gaps + distal_caps)[:, None] * directions

    points = np.concatenate(
        (ring_points.reshape(bone_count, ring_count * segments, 3), start_poles[:, None], end_poles[:, None]), axis=1
    ).reshape(-1, 3)
    fallback_normals = np.concatenate(
        (ring_normals.reshape(bone_count, ring_count * segments, 3), -directions[:, None], directions[:, None]), axis=1
    ).reshape(-1, 3)
    vertex_axial = np.concatenate(
        (
            np.repeat(ring_axial, segments, axis=1),
            (gaps - proximal_caps)[:, None],
            (lengths - gaps + distal_caps)[:, None],
        ),
        axis=1,
    ).reshape(-1)
    vertex_bone = np.repeat(np.arange(bone_count), per_bone)

    template, template_part, template_profile, template_column = _capsule_template(ring_count, segments, cap_rings)
    offsets = (np.arange(bone_count) * per_bone)[:, None, None]
    capsule_triangles = template[None] + offsets
    keep = np.ones((bone_count, len(template)), dtype=bool)

    # Charts: the profile from start pole to end pole, unrolled. ``v`` is arc
    # length along it; a ring spans ``u`` as wide as its polygon's perimeter,
    # centred, so every band keeps its area (a sinusoidal projection).
    profile_axial = np.concatenate(((gaps - proximal_caps)[:, None], ring_axial, (lengths - gaps + distal_caps)[:, None]), axis=1)
    profile_radius = np.concatenate((np.zeros((bone_count, 1)), ring_radius, np.zeros((bone_count, 1))), axis=1)
    profile_arc = np.concatenate(
        (np.zeros((bone_count, 1)), np.cumsum(np.hypot(np.diff(profile_axial, axis=1), np.diff(profile_radius, axis=1)), axis=1)),
        axis=1,
    )
    chord = 2.0 * np.sin(np.pi / segments)
    profile_edge = chord * profile_radius
    bone_rows = np.arange(bone_count)[:, None, None]
    capsule_uv = np.stack(
        (
            (template_column[None] - 0.5 * segments) * profile_edge[bone_rows, template_profile[None]],
            profile_arc[bone_rows, template_profile[None]],
        ),
        axis=-1,
    )
    capsule_chart = np.broadcast_to(np.arange(bone_count)[:, None], keep.shape)
    capsule_seam = np.broadcast_to(template_column[None] == segments, capsule_triangles.shape)

    ring_offsets = np.arange(segments)
    first_body_ring = cap_rings * segments
    last_body_ring = (cap_rings + body_rings - 1) * segments
    children = np.flatnonzero(bones.parent_bone >= 0)
    parents = bones.parent_bone[children]
    siblings = np.flatnonzero(bones.sibling_anchor >= 0)
    anchors = bones.sibling_anchor[siblings]
    # A strip runs from a parent's last body ring to its child's first one,
    # or from an anchor's first body ring, walked backwards so it winds
    # about the reversed direction, to its sibling's first one.
    lower = np.concatenate(
        (
            (parents * per_bone + last_body_ring)[:, None] + ring_offsets[None, :],
            (anchors * per_bone + first_body_ring)[:, None] + (-ring_offsets % segments)[None, :],
        )
    )
    strip_tops = np.concatenate((children, siblings))
    upper = (strip_tops * per_bone + first_body_ring)[:, None] + ring_offsets[None, :]
    if mode == "smooth":
        # One surface: caps facing a strip would sit inside the tube.
        keep[np.ix_(strip_tops, template_part == 0)] = False
        keep[np.ix_(parents, template_part == 2)] = False
        keep[np.ix_(anchors, template_part == 0)] = False
    triangles = [capsule_triangles[keep]]
    corner_chart = [capsule_chart[keep]]
    corner_uv = [capsule_uv[keep]]
    corner_seam = [capsule_seam[keep]]
    if mode != "rigid" and len(strip_tops):
        # A strip's chart is a band as long as its rings are apart on
        # average. In smooth mode it hangs below its upper bone's first ring
        # in that bone's chart (the start cap it replaces left room there);
        # stitched strips have vertices of their own and charts of their own.
        strip_count = len(strip_tops)
        band_rows, band_columns = _band_grid(segments)
        spacing = np.maximum(np.mean(np.linalg.norm(points[upper] - points[lower], axis=2), axis=1), 1e-12)
        ring_edges = chord * np.stack(
            (
                np.concatenate((ring_radius[parents, cap_rings + body_rings - 1], ring_radius[anchors, cap_rings])),
                ring_radius[strip_tops, cap_rings],
            ),
            axis=1,
        )
        if mode == "smooth":
            top_v = profile_arc[strip_tops, cap_rings + 1]
            strip_chart = strip_tops
        else:
            top_v = spacing
            strip_chart = bone_count + np.arange(strip_count)
        row_v = np.stack((top_v - spacing, top_v), axis=1)
        strip_uv = np.stack(((band_columns[None] - 0.5 * segments) * ring_edges[:, band_rows], row_v[:, band_rows]), axis=-1)
        corner_chart.append(np.repeat(strip_chart, len(band_rows)))
        corner_uv.append(strip_uv.reshape(-1, 3, 2))
        corner_seam.append(np.broadcast_to(band_columns[None] == segments, (strip_count, *band_rows.shape)).reshape(-1, 3))
        if mode == "stitched":
            # The strip gets its own copies of both rings: they keep the rigid
            # binding of their piece, but need normals of their own.
            copied = np.concatenate((lower, upper), axis=1).reshape(-1)
            first_copy = len(points)
            points = np.concatenate((points, points[copied]))
            fallback_normals = np.concatenate((fallback_normals, fallback_normals[copied]))
            vertex_axial = np.concatenate((vertex_axial, vertex_axial[copied]))
            vertex_bone = np.concatenate((vertex_bone, vertex_bone[copied]))
            strip_starts = first_copy + 2 * segments * np.arange(len(strip_tops))
            lower = strip_starts[:, None] + ring_offsets[None, :]
            upper = lower + segments
        triangles.append(_band(lower, upper).reshape(-1, 3))
    return (
        points,
        vertex_bone,
        vertex_axial,
        fallback_normals,
        np.concatenate(triangles).astype(np.int64),
        np.concatenate(corner_chart).astype(np.int64),
        np.concatenate(corner_uv),
        np.concatenate(corner_seam),
    )


def _band(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """(…, 2·n, 3) triangles joining ring ``lower`` to ring ``upper`` (…, n).

    Both rings run counter-clockwise about the direction from ``lower`` to
    ``upper``, so the triangles face outwards.
    """
    lower_next = np.roll(lower, -1, axis=-1)
    upper_next = np.roll(upper, -1, axis=-1)
    first = np.stack((lower, lower_next, upper), axis=-1)
    second = np.stack((lower_next, upper_next, upper), axis=-1)
    return np.concatenate((first, second), axis=-2)


def _band_grid(segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Where the corners of :func:`_band`'s triangles sit on the unrolled band.

    Returns ``(rows, columns)``, both (2·segments, 3): the row of each corner
    (0 lower ring, 1 upper ring) and its column 0..segments, where the last
    quad closes the ring at column ``segments`` rather than back at 0.
    """
    columns = np.arange(segments)
    rows = _band(np.zeros(segments, dtype=np.int64), np.ones(segments, dtype=np.int64))
    return rows, _unwrapped(_band(columns, columns), segments)


def _unwrapped(columns: np.ndarray, segments: int) -> np.ndarray:
    """Ring columns of triangle corners (…, 3) with column 0 of the closing quad moved to ``segments``."""
    closing = np.any(columns == segments - 1, axis=-1, keepdims=True)
    return np.where(closing & (columns == 0), segments, columns)


def _capsule_template(ring_count: int, segments: int, cap_rings: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Triangles of one capsule in local vertex indices, the part of each, and the corners' place on the profile.

    Vertices: ring k vertex j is ``k * segments + j``; then the start pole and
    the end pole. Parts: 0 start cap, 1 body, 2 end cap. The last two arrays
    (triangles, 3) give each corner's profile index (0 start pole, k + 1 ring
    k, ring_count + 1 end pole) and its column, unwrapped as
    :func:`_unwrapped` (a pole's column is ``segments / 2``, mid-chart).
    """
    ring_index = np.arange(ring_count * segments).reshape(ring_count, segments)
    start_pole = ring_count * segments
    end_pole = start_pole + 1
    bands = _band(ring_index[:-1], ring_index[1:])
    band_part = np.ones(ring_count - 1, dtype=np.int64)
    band_part[:cap_rings] = 0
    band_part[ring_count - 1 - cap_rings :] = 2
    following = np.roll(ring_index, -1, axis=1)
    start_fan = np.stack((np.full(segments, start_pole), following[0], ring_index[0]), axis=-1)
    end_fan = np.stack((ring_index[-1], following[-1], np.full(segments, end_pole)), axis=-1)
    template = np.concatenate((start_fan, bands.reshape(-1, 3), end_fan))
    part = np.concatenate((np.zeros(segments, dtype=np.int64), np.repeat(band_part, 2 * segments), np.full(segments, 2)))
    is_pole = template >= start_pole
    profile = np.where(template == start_pole, 0, np.where(template == end_pole, ring_count + 1, template // segments + 1))
    ring_columns = np.where(is_pole, segments - 1, template % segments)
    # Poles must not count as column segments - 1 when finding the closing
    # quad, so give them a neutral column first.
    ring_columns = np.where(is_pole, -1, ring_columns)
    columns = np.where(is_pole, 0.5 * segments, _unwrapped(ring_columns, segments)).astype(np.float64)
    return template, part, profile, columns


def non_degenerate(points: np.ndarray, triangles: np.ndarray, size: float) -> np.ndarray:
    """(T,) mask of the triangles to keep: all but those of (near) zero area, e.g. a strip folded flat by a 180° turn."""
    keep = triangle_areas(points, triangles) > _MIN_AREA * size * size
    if not np.all(keep):
        _LOG.debug("dropped %d degenerate mannequin triangles", int((~keep).sum()))
    return keep


def compact(
    points: np.ndarray,
    vertex_bone: np.ndarray,
    vertex_axial: np.ndarray,
    normals: np.ndarray,
    triangles: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Remove vertices no triangle uses, keeping the order of the rest."""
    used = np.zeros(len(points), dtype=bool)
    used[triangles.reshape(-1)] = True
    new_index = np.cumsum(used) - 1
    return points[used], vertex_bone[used], vertex_axial[used], normals[used], new_index[triangles]

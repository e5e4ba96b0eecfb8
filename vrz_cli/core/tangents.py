"""MikkTSpace vertex tangents, vectorised with numpy, for meshes with normal maps.

Normal maps are baked in a tangent space, and the one bakers (Blender,
Substance, xNormal …) and the glTF 2.0 specification use is Morten
Mikkelsen's MikkTSpace. A viewer given no ``TANGENT`` attribute derives its
own, which matches the bake only approximately (the Khronos validator warns
``MESH_PRIMITIVE_GENERATED_TANGENT_SPACE``); this module computes the
MikkTSpace tangents themselves, following the reference ``mikktspace.c``
(``genTangSpaceDefault``: angular threshold 180°):

1. vertices with equal position, normal and UV are welded;
2. per triangle, the UV gradient direction ``vOs`` (eq. 18 of the thesis),
   signed by the triangle's UV orientation; triangles with two welded
   corners are degenerate, those with zero UV area or zero gradient take
   the orientation of their neighbours;
3. per welded vertex and orientation (the reference's group), the sum of
   ``vOs`` projected into the vertex's tangent plane, weighted by the corner
   angle there, normalised;
4. ``w`` = +1 for a UV orientation preserving triangle, −1 otherwise.

The reference also splits a vertex's fan into groups where same-orientation
triangles meet only through triangles of the other orientation; those
vertices are rare and the tests bound how often the result differs.

Conventions. ``uvs`` are USD ``st`` (origin bottom left, v up): with them,
``w`` is the sign glTF wants (bitangent = ``w · normal × tangent``), which is
the reference's sign for v-down glTF texture coordinates flipped. A vertex
whose corners lie in two groups (a UV mirror line) is split in two, so the
result comes with a vertex mapping (see :func:`mikktspace_tangents`).
"""

from __future__ import annotations

import numpy as np

from vrz_cli.errors import BadDataError

__all__ = ["corner_tangents", "mesh_with_tangents", "mikktspace_tangents", "normal_map_uv_set"]

# mikktspace.c tests "not zero" against FLT_MIN.
_NOT_ZERO = float(np.finfo(np.float32).tiny)


def _normalized(vectors: np.ndarray) -> np.ndarray:
    """Rows scaled to unit length where their length is not zero (zero rows stay zero), as the reference does."""
    lengths = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return np.where(lengths > _NOT_ZERO, vectors / np.where(lengths > _NOT_ZERO, lengths, 1.0), vectors)


def _check(points: np.ndarray, normals: np.ndarray, uvs: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, ...]:
    points = np.asarray(points, dtype=np.float64)
    normals = np.asarray(normals, dtype=np.float64)
    uvs = np.asarray(uvs, dtype=np.float64)
    triangles = np.asarray(triangles)
    count = len(points)
    if points.ndim != 2 or points.shape[1] != 3 or normals.shape != points.shape or uvs.shape != (count, 2):
        raise BadDataError(f"tangents need (V, 3) points and normals and (V, 2) uvs, got {points.shape!r}, "
                           f"{normals.shape!r} and {uvs.shape!r}")
    if triangles.ndim != 2 or triangles.shape[1] != 3 or triangles.dtype.kind not in "iu":
        raise BadDataError(f"tangents need (T, 3) integer triangles, got shape {triangles.shape!r} of {triangles.dtype}")
    if len(triangles) and (triangles.min() < 0 or triangles.max() >= count):
        raise BadDataError(f"triangle indices must lie in [0, {count}), got {int(triangles.min())}…{int(triangles.max())}")
    for name, values in (("points", points), ("normals", normals), ("uvs", uvs)):
        if not np.all(np.isfinite(values)):
            raise BadDataError(f"tangents need finite {name}")
    return points, normals, uvs, triangles.astype(np.int64)


def _welded(points: np.ndarray, normals: np.ndarray, uvs: np.ndarray) -> np.ndarray:
    """(V,) index of each vertex's class of vertices with equal float32 position, normal and UV."""
    rows = np.ascontiguousarray(np.hstack((points, normals, uvs)).astype(np.float32))
    # +0.0 and -0.0 are equal vertices; their bytes are not.
    rows += np.float32(0.0)
    keys = rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).reshape(-1)
    _, inverse = np.unique(keys, return_inverse=True)
    return inverse.reshape(-1)


def corner_tangents(points: np.ndarray, normals: np.ndarray, uvs: np.ndarray,
                    triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """MikkTSpace tangents per triangle corner.

    ``points`` (V, 3), ``normals`` (V, 3, unit), ``uvs`` (V, 2) USD ``st``,
    ``triangles`` (T, 3) vertex indices. Returns ``tangents`` (T, 3, 3) unit
    vectors, ``signs`` (T, 3) ±1 (glTF's ``w``), and ``groups`` (T, 3) the
    tangent-space group of each corner (corners of a vertex in the same group
    get the same tangent and sign). Corners where the reference has no
    direction (no UV gradient at all) get a unit vector in the tangent plane.
    """
    points, normals, uvs, triangles = _check(points, normals, uvs, triangles)
    triangle_count = len(triangles)
    if not triangle_count:
        return np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    welded = _welded(points, normals, uvs)[triangles]
    degenerate = (welded[:, 0] == welded[:, 1]) | (welded[:, 1] == welded[:, 2]) | (welded[:, 0] == welded[:, 2])

    corners = points[triangles]
    texcoords = uvs[triangles]
    d1 = corners[:, 1] - corners[:, 0]
    d2 = corners[:, 2] - corners[:, 0]
    t21 = texcoords[:, 1] - texcoords[:, 0]
    t31 = texcoords[:, 2] - texcoords[:, 0]
    signed_area = t21[:, 0] * t31[:, 1] - t21[:, 1] * t31[:, 0]
    gradient = t31[:, 1, None] * d1 - t21[:, 1, None] * d2
    orientation = signed_area > 0
    has_area = np.abs(signed_area) > _NOT_ZERO
    lengths = np.linalg.norm(gradient, axis=1)
    flip = np.where(orientation, 1.0, -1.0)
    direction = np.where((has_area & (lengths > _NOT_ZERO))[:, None],
                         gradient * (flip / np.where(lengths > _NOT_ZERO, lengths, 1.0))[:, None], 0.0)
    bitangent = -t31[:, 0, None] * d1 + t21[:, 0, None] * d2
    magnitude_s = np.where(has_area, lengths / np.where(has_area, np.abs(signed_area), 1.0), 0.0)
    magnitude_t = np.where(has_area, np.linalg.norm(bitangent, axis=1) / np.where(has_area, np.abs(signed_area), 1.0), 0.0)
    good = has_area & (magnitude_s > _NOT_ZERO) & (magnitude_t > _NOT_ZERO) & ~degenerate

    # Triangles without a usable gradient join the orientation most of their
    # corners' good neighbours have (the reference assigns them to the first
    # group they meet).
    vertex_count = int(welded.max()) + 1
    votes = np.zeros(vertex_count)
    good_corners = np.repeat(good, 3)
    np.add.at(votes, welded.reshape(-1)[good_corners], np.repeat(np.where(orientation, 1.0, -1.0), 3)[good_corners])
    undecided = ~good & ~degenerate
    if np.any(undecided):
        vote = votes[welded[undecided]].sum(axis=1)
        orientation = orientation.copy()
        orientation[undecided] = np.where(vote != 0, vote > 0, orientation[undecided])

    corner_orientation = np.repeat(orientation[:, None], 3, axis=1)
    groups = welded * 2 + corner_orientation.astype(np.int64)
    corner_normals = normals[triangles]
    projected = direction[:, None, :] - np.sum(corner_normals * direction[:, None, :], axis=2, keepdims=True) * corner_normals
    projected = _normalized(projected)
    previous = np.roll(corners, 1, axis=1) - corners
    following = np.roll(corners, -1, axis=1) - corners
    previous = _normalized(previous - np.sum(corner_normals * previous, axis=2, keepdims=True) * corner_normals)
    following = _normalized(following - np.sum(corner_normals * following, axis=2, keepdims=True) * corner_normals)
    angles = np.arccos(np.clip(np.sum(previous * following, axis=2), -1.0, 1.0))

    contributing = ~np.repeat(degenerate[:, None], 3, axis=1)
    flat_groups = groups.reshape(-1)
    sums = np.zeros((2 * vertex_count, 3))
    weighted = (angles[:, :, None] * projected).reshape(-1, 3)
    for axis in range(3):
        sums[:, axis] = np.bincount(flat_groups[contributing.reshape(-1)], weights=weighted[contributing.reshape(-1), axis],
                                    minlength=2 * vertex_count)
    tangents = _normalized(sums[groups])
    signs = np.where(corner_orientation, 1.0, -1.0)

    # Degenerate triangles copy the tangent space of another corner of the
    # same welded vertex (the reference's DegenEpilogue).
    if np.any(degenerate):
        flat_welded = welded.reshape(-1)
        first_good = np.full(vertex_count, -1, dtype=np.int64)
        good_positions = np.flatnonzero(contributing.reshape(-1))
        # Reversed assignment leaves the first good corner of each vertex.
        first_good[flat_welded[good_positions[::-1]]] = good_positions[::-1]
        flat_tangents = tangents.reshape(-1, 3)
        flat_signs = signs.reshape(-1)
        flat_group_ids = groups.reshape(-1).copy()
        bad = np.flatnonzero(~contributing.reshape(-1))
        source = first_good[flat_welded[bad]]
        found = source >= 0
        flat_tangents[bad[found]] = flat_tangents[source[found]]
        flat_signs[bad[found]] = flat_signs[source[found]]
        flat_group_ids[bad[found]] = flat_group_ids[source[found]]
        tangents = flat_tangents.reshape(-1, 3, 3)
        signs = flat_signs.reshape(-1, 3)
        groups = flat_group_ids.reshape(-1, 3)

    # No gradient anywhere in a group: any direction in the tangent plane
    # keeps the attribute valid (unit length, ±1) without pretending to know.
    missing = np.linalg.norm(tangents, axis=2) < 0.5
    if np.any(missing):
        normal = corner_normals[missing]
        helper = np.where(np.abs(normal[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
        tangents[missing] = _normalized(helper - np.sum(helper * normal, axis=1, keepdims=True) * normal)
        still = np.linalg.norm(tangents, axis=2) < 0.5
        tangents[still] = np.array([1.0, 0.0, 0.0])
    return tangents, signs, groups


def mikktspace_tangents(points: np.ndarray, normals: np.ndarray, uvs: np.ndarray,
                        triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """glTF ``TANGENT`` values per vertex, splitting the vertices whose corners disagree.

    Arguments as in :func:`corner_tangents`. Returns ``tangents`` (V', 4)
    float64 (unit xyz, w = ±1), ``mapping`` (V',) the input vertex each
    output vertex copies, and ``new_triangles`` (T, 3) into the output
    vertices. When no vertex needs splitting ``mapping`` is ``arange(V)``
    and ``new_triangles`` equals ``triangles``; otherwise the first V output
    vertices are still the input vertices in order and the splits follow.
    """
    triangles = np.asarray(triangles)
    vertex_count = len(points)
    tangents, signs, groups = corner_tangents(points, normals, uvs, triangles)
    if not len(triangles):
        values = np.zeros((vertex_count, 4))
        values[:, 0] = 1.0
        values[:, 3] = 1.0
        return values, np.arange(vertex_count), np.asarray(triangles, dtype=np.int64).reshape(0, 3)
    flat_vertices = np.asarray(triangles, dtype=np.int64).reshape(-1)
    flat_groups = groups.reshape(-1)
    # One output vertex per (input vertex, group); the group a vertex's first corner has keeps its place.
    keys = flat_vertices * (int(flat_groups.max()) + 1) + flat_groups
    unique_keys, first_corner, inverse = np.unique(keys, return_index=True, return_inverse=True)
    key_vertices = flat_vertices[first_corner]
    order = np.argsort(first_corner, kind="stable")
    # The key whose first corner comes first claims the vertex's own place.
    claimed = np.zeros(len(unique_keys), dtype=bool)
    seen = np.zeros(vertex_count, dtype=bool)
    for_keys = key_vertices[order]
    first_of_vertex = np.unique(for_keys, return_index=True)[1]
    claimed[order[first_of_vertex]] = True
    seen[key_vertices[claimed]] = True
    extra = np.flatnonzero(~claimed)
    slot = np.empty(len(unique_keys), dtype=np.int64)
    slot[claimed] = key_vertices[claimed]
    slot[extra] = vertex_count + np.arange(len(extra))
    mapping = np.concatenate((np.arange(vertex_count), key_vertices[extra]))
    values = np.zeros((len(mapping), 4))
    values[:, 0] = 1.0
    values[:, 3] = 1.0
    flat_tangents = tangents.reshape(-1, 3)
    flat_signs = signs.reshape(-1)
    values[slot, :3] = flat_tangents[first_corner]
    values[slot, 3] = flat_signs[first_corner]
    unused = ~seen
    if np.any(unused):
        # Vertices no triangle uses: any unit tangent in their plane.
        normal = np.asarray(normals, dtype=np.float64)[unused]
        helper = np.where(np.abs(normal[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
        direction = _normalized(helper - np.sum(helper * normal, axis=1, keepdims=True) * normal)
        direction[np.linalg.norm(direction, axis=1) < 0.5] = np.array([1.0, 0.0, 0.0])
        values[np.flatnonzero(unused), :3] = direction
    new_triangles = slot[inverse].reshape(-1, 3)
    return values, mapping, new_triangles


def normal_map_uv_set(mesh) -> int | None:
    """The UV set (0 → ``uvs``, 1 → ``extra_uvs[0]`` …) a normal map of ``mesh`` reads, or None when no tangents are needed.

    Tangents are needed when a material of the mesh has a normal texture and
    the mesh has normals (without normals glTF viewers must ignore tangents)
    and that UV set. With several normal-mapped materials the first one's set
    is used.
    """
    if mesh.normals is None or mesh.uvs is None:
        return None
    for material in mesh.materials:
        if material.normal_texture is not None:
            uv_set = int(material.normal_texture.texcoord or 0)
            return uv_set if uv_set <= len(mesh.extra_uvs) else None
    return None


def mesh_with_tangents(mesh):
    """``(mesh, tangents)``: a :class:`~vrz_cli.core.mesh.SkinnedMesh` and its (V, 4) glTF tangents, or ``(mesh, None)``.

    Vertices on UV mirror lines are split (every per-vertex array, blend
    shapes included, follows), so the returned mesh may have more vertices;
    triangles and their materials keep their order.
    """
    uv_set = normal_map_uv_set(mesh)
    if uv_set is None:
        return mesh, None
    uvs = mesh.uvs if uv_set == 0 else mesh.extra_uvs[uv_set - 1]
    normals = np.asarray(mesh.normals, dtype=np.float64)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    tangents, mapping, triangles = mikktspace_tangents(mesh.points, normals, uvs, mesh.triangles)
    if len(mapping) != len(mesh.points):
        mesh = mesh.take_vertices(mapping, triangles)
    return mesh, tangents

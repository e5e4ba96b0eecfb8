"""Levels of detail: mesh decimation plus transfer of per-vertex attributes.

:func:`simplify` decimates a triangle mesh with ``fast_simplification``
(quadric edge collapse) and then locates every new vertex on the *source*
surface: the closest point, as a source triangle and barycentric weights.
With that location any per-vertex attribute of the source is carried over:

* plain attributes (UVs, colours, normals …): barycentric interpolation;
* skin influences: the three corners' influences blended by the
  barycentric weights, then the strongest K kept and renormalised;
* blend-shape offsets: barycentric interpolation per shape.

A vertex that coincides with a source vertex gets exactly that vertex's
values. The lookup is topological, not just spatial: a new vertex is
located on its *patch*, the source triangles around the source vertices the
decimator merged into it. So it never takes UVs from the other side of a UV
seam, nor weights from a nearby but separate surface (the next finger, the
other lip). Meshes split at UV seams or hard edges have those seams as open
borders; ``preserve_border=True`` (the default) keeps border vertices where
they are, so the two sides of a seam stay welded and no cracks open — at the
price of a lower reduction on seam-heavy meshes.

Positions are in the mesh's own units and space (bind pose for skinned
meshes); nothing here depends on axes. :func:`closest_points` (used by
:func:`hausdorff_distance`) is exact, with a bounding-box tree built and
searched level by level in numpy. ``fast_simplification`` is imported lazily.
"""

from __future__ import annotations

import logging
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skinning import normalize_influences
from vrz_cli.core.triangles import triangle_areas

logger = logging.getLogger(__name__)

__all__ = [
    "Lod",
    "build_lod",
    "closest_points",
    "closest_points_on_triangles",
    "hausdorff_distance",
    "interpolate",
    "simplify",
    "transfer_blend_shapes",
    "transfer_skin_weights",
]

# Triangles per leaf of the bounding-box tree used for closest points.
LEAF_TRIANGLES = 8


def _check_mesh(points: np.ndarray, triangles: np.ndarray, what: str = "mesh") -> tuple[np.ndarray, np.ndarray]:
    points = np.asarray(points, dtype=np.float64)
    triangles = np.asarray(triangles)
    if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
        raise BadDataError(f"{what} points must be (V, 3) with V >= 1, got shape {points.shape!r}")
    if triangles.ndim != 2 or triangles.shape[1] != 3 or len(triangles) == 0:
        raise BadDataError(f"{what} triangles must be (T, 3) with T >= 1, got shape {triangles.shape!r}")
    if triangles.dtype.kind not in "iu":
        raise BadDataError(f"{what} triangles must hold integer indices, got {triangles.dtype!r}")
    if triangles.min() < 0 or triangles.max() >= len(points):
        bad = int(triangles.min()) if triangles.min() < 0 else int(triangles.max())
        raise BadDataError(f"{what} triangle index {bad!r} is out of range for {len(points)} points")
    if not np.all(np.isfinite(points)):
        raise BadDataError(f"{what} points contain NaN or infinite values")
    return points, triangles.astype(np.int64)


def closest_points_on_triangles(query: np.ndarray, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest point of each query on its triangle, as barycentric weights, and the distance.

    ``query`` (…, 3) and ``corners`` (…, 3, 3) broadcast (one triangle per
    query, or several candidates per query). Returns ``(barycentric (…, 3),
    distance (…,))``. The answer is the nearest of the perpendicular foot
    (when it falls inside the triangle) and the nearest points of the three
    edges, which stays right for degenerate triangles (zero area, repeated
    corners), where the usual region tests misjudge.
    """
    query = np.asarray(query, dtype=np.float64)
    corners = np.asarray(corners, dtype=np.float64)
    # Component arrays: plain elementwise arithmetic is much faster here than
    # reductions over a length-3 axis.
    qx, qy, qz = query[..., 0], query[..., 1], query[..., 2]
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = (tuple(corners[..., k, axis] for axis in range(3)) for k in range(3))
    shape = np.broadcast_shapes(qx.shape, ax.shape)
    best_squared = np.full(shape, np.inf)
    best_weights = np.zeros((*shape, 3))
    for (sx, sy, sz), (ex, ey, ez), first, second in (
        ((ax, ay, az), (bx, by, bz), 0, 1),
        ((bx, by, bz), (cx, cy, cz), 1, 2),
        ((cx, cy, cz), (ax, ay, az), 2, 0),
    ):
        dx, dy, dz = ex - sx, ey - sy, ez - sz
        length_squared = dx * dx + dy * dy + dz * dz
        px, py, pz = qx - sx, qy - sy, qz - sz
        along = px * dx + py * dy + pz * dz
        t = np.clip(along / np.where(length_squared > 0.0, length_squared, 1.0), 0.0, 1.0)
        t = np.where(length_squared > 0.0, t, 0.0)
        ox, oy, oz = px - t * dx, py - t * dy, pz - t * dz
        squared = ox * ox + oy * oy + oz * oz
        better = squared < best_squared
        best_squared = np.where(better, squared, best_squared)
        best_weights[..., first] = np.where(better, 1.0 - t, best_weights[..., first])
        best_weights[..., second] = np.where(better, t, best_weights[..., second])
        third = 3 - first - second
        best_weights[..., third] = np.where(better, 0.0, best_weights[..., third])
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    px, py, pz = qx - ax, qy - ay, qz - az
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    area_squared = nx * nx + ny * ny + nz * nz
    flat = area_squared > 0.0
    safe = np.where(flat, area_squared, 1.0)
    # Barycentric weights of the perpendicular foot (Cramer's rule on the plane).
    v = ((py * vz - pz * vy) * nx + (pz * vx - px * vz) * ny + (px * vy - py * vx) * nz) / safe
    w = ((uy * pz - uz * py) * nx + (uz * px - ux * pz) * ny + (ux * py - uy * px) * nz) / safe
    along_normal = px * nx + py * ny + pz * nz
    height_squared = along_normal * along_normal / safe
    use_face = flat & (v >= 0.0) & (w >= 0.0) & (v + w <= 1.0) & (height_squared < best_squared)
    best_squared = np.where(use_face, height_squared, best_squared)
    best_weights[..., 0] = np.where(use_face, 1.0 - v - w, best_weights[..., 0])
    best_weights[..., 1] = np.where(use_face, v, best_weights[..., 1])
    best_weights[..., 2] = np.where(use_face, w, best_weights[..., 2])
    return best_weights, np.sqrt(best_squared)


def _build_box_tree(corners: np.ndarray) -> tuple[np.ndarray, int, list[tuple[np.ndarray, np.ndarray]]]:
    """A balanced bounding-box tree over triangles, built level by level with numpy.

    Node ``i`` of level ``L`` holds the triangles ``order[i·T//2^L : (i+1)·T//2^L]``;
    each level sorts every node's triangles along its longest centroid axis,
    so the halves are a median split. Leaves hold at most :data:`LEAF_TRIANGLES`.
    Returns ``(order, depth, boxes)`` with ``boxes[L] = (lower (2^L, 3), upper (2^L, 3))``.
    """
    count = len(corners)
    depth = int(np.ceil(np.log2(count / LEAF_TRIANGLES))) if count > LEAF_TRIANGLES else 0
    centroids = corners.mean(axis=1)
    order = np.arange(count)
    positions = np.arange(count)
    for level in range(depth):
        starts = (np.arange(2**level) * count) // 2**level
        node = np.repeat(np.arange(2**level), np.diff(np.append(starts, count)))
        placed = centroids[order]
        extent = np.maximum.reduceat(placed, starts) - np.minimum.reduceat(placed, starts)
        key = placed[positions, np.argmax(extent, axis=1)[node]]
        order = order[np.lexsort((key, node))]
    lower = corners.min(axis=1)[order]
    upper = corners.max(axis=1)[order]
    boxes = []
    for level in range(depth + 1):
        starts = (np.arange(2**level) * count) // 2**level
        boxes.append((np.minimum.reduceat(lower, starts), np.maximum.reduceat(upper, starts)))
    return order, depth, boxes


def _box_distance(query: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Distance from each query to its box: a lower bound for anything inside."""
    outside = np.maximum(lower - query, 0.0) + np.maximum(query - upper, 0.0)
    return np.sqrt(np.sum(outside * outside, axis=-1))


def _box_guarantee(query: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """An upper bound for the nearest content of a *tight* box (the classic MINMAXDIST).

    Every face of a tight bounding box touches the contents, so some content
    point lies on the nearer face along each axis, no farther than that
    face's farthest corner; the best axis gives the bound.
    """
    middle = 0.5 * (lower + upper)
    near_face = np.where(query <= middle, lower, upper)
    far_side = np.where(query >= middle, lower, upper)
    far_squared = (query - far_side) ** 2
    total = far_squared.sum(axis=-1, keepdims=True)
    per_axis = total - far_squared + (query - near_face) ** 2
    return np.sqrt(per_axis.min(axis=-1))


def _closest_in_group(points: np.ndarray, triangles: np.ndarray, query: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact closest triangles for ``query`` among ``triangles``: (local triangle, barycentric, distance).

    A greedy descent to one leaf gives every query a real distance; then all
    queries walk the box tree together, one level at a time, keeping the
    nodes whose box is no farther than the best bound so far (that distance,
    or a box guarantee from :func:`_box_guarantee`), and finally check every
    triangle of the leaves that remain. Vectorised over queries; the only
    loop is over tree levels.
    """
    corners = points[triangles]
    count = len(triangles)
    order, depth, boxes = _build_box_tree(corners)
    leaf_starts = (np.arange(2**depth + 1) * count) // 2**depth
    def leaf_pairs(owners: np.ndarray, leaves: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        sizes = leaf_starts[leaves + 1] - leaf_starts[leaves]
        offsets = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        return np.repeat(owners, sizes), order[np.repeat(leaf_starts[leaves], sizes) + offsets]

    # A real first answer from one leaf: descend to the child whose box is
    # nearer (the smaller guarantee when both contain the query).
    everyone = np.arange(len(query))
    node = np.zeros(len(query), dtype=np.int64)
    for level in range(1, depth + 1):
        lower, upper = boxes[level]
        left, right = 2 * node, 2 * node + 1
        distance_left = _box_distance(query, lower[left], upper[left])
        distance_right = _box_distance(query, lower[right], upper[right])
        prefer_right = (distance_right < distance_left) | (
            (distance_right == distance_left)
            & (_box_guarantee(query, lower[right], upper[right]) < _box_guarantee(query, lower[left], upper[left]))
        )
        node = np.where(prefer_right, right, left)
    first_owner, first_candidate = leaf_pairs(everyone, node)
    _, first_distance = closest_points_on_triangles(query[first_owner], corners[first_candidate])
    guarantee = np.full(len(query), np.inf)
    np.minimum.at(guarantee, first_owner, first_distance)

    # Box and triangle distances round differently; a little slack keeps the
    # node of a nearest point that sits exactly on a box face.
    slack = 1e-9 * float(np.linalg.norm(boxes[0][1] - boxes[0][0]) + 1.0)
    owners = everyone
    nodes = np.zeros(len(query), dtype=np.int64)
    for level in range(depth + 1):
        lower, upper = boxes[level]
        node_lower, node_upper, probe = lower[nodes], upper[nodes], query[owners]
        np.minimum.at(guarantee, owners, _box_guarantee(probe, node_lower, node_upper))
        keep = _box_distance(probe, node_lower, node_upper) <= guarantee[owners] * (1.0 + 1e-9) + slack
        owners, nodes = owners[keep], nodes[keep]
        if level < depth:
            owners = np.repeat(owners, 2)
            nodes = 2 * np.repeat(nodes, 2) + np.tile([0, 1], len(nodes))

    pair_owner, candidates = leaf_pairs(owners, nodes)
    weights, distance = closest_points_on_triangles(query[pair_owner], corners[candidates])
    # Per query: lowest distance, ties to the lowest triangle index (deterministic).
    ranked = np.lexsort((candidates, distance, pair_owner))
    first = np.ones(len(ranked), dtype=bool)
    first[1:] = pair_owner[ranked][1:] != pair_owner[ranked][:-1]
    winners = ranked[first]
    who = pair_owner[winners]
    best_triangle = np.zeros(len(query), dtype=np.int64)
    best_weights = np.zeros((len(query), 3))
    best_distance = np.full(len(query), np.inf)
    best_triangle[who] = candidates[winners]
    best_weights[who] = weights[winners]
    best_distance[who] = distance[winners]
    return best_triangle, best_weights, best_distance


def closest_points(
    points: np.ndarray,
    triangles: np.ndarray,
    query: np.ndarray,
    *,
    triangle_groups: np.ndarray | None = None,
    query_groups: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact closest points on a triangle mesh.

    For each of the ``query`` points (Q, 3) returns ``(triangle (Q,) int64,
    barycentric (Q, 3), distance (Q,))``: the source triangle holding the
    closest surface point, that point's barycentric weights on the
    triangle's corners and its distance. With ``triangle_groups`` (T,) and
    ``query_groups`` (Q,) labels, a query only looks at triangles of its own
    group (for example its connected component).
    """
    points, triangles = _check_mesh(points, triangles, "source")
    query = np.asarray(query, dtype=np.float64)
    if query.ndim != 2 or query.shape[1] != 3:
        raise BadDataError(f"query points must be (Q, 3), got shape {query.shape!r}")
    triangle_result = np.zeros(len(query), dtype=np.int64)
    weight_result = np.zeros((len(query), 3))
    distance_result = np.zeros(len(query))
    if len(query) == 0:
        return triangle_result, weight_result, distance_result
    if (triangle_groups is None) != (query_groups is None):
        raise UsageError("triangle_groups and query_groups must be given together")
    if triangle_groups is None:
        triangle_groups = np.zeros(len(triangles), dtype=np.int64)
        query_groups = np.zeros(len(query), dtype=np.int64)
    triangle_groups = np.asarray(triangle_groups)
    query_groups = np.asarray(query_groups)
    if triangle_groups.shape != (len(triangles),) or query_groups.shape != (len(query),):
        raise BadDataError(f"group labels must be ({len(triangles)},) and ({len(query)},), got {triangle_groups.shape!r} and {query_groups.shape!r}")
    triangle_order = np.argsort(triangle_groups, kind="stable")
    group_labels, group_starts = np.unique(triangle_groups[triangle_order], return_index=True)
    group_ends = np.append(group_starts[1:], len(triangles))
    query_order = np.argsort(query_groups, kind="stable")
    query_labels, query_starts = np.unique(query_groups[query_order], return_index=True)
    query_ends = np.append(query_starts[1:], len(query))
    slots = np.searchsorted(group_labels, query_labels)
    for label, slot, start, end in zip(query_labels, slots, query_starts, query_ends):
        if slot >= len(group_labels) or group_labels[slot] != label:
            raise BadDataError(f"{end - start} query points are in group {label!r}, which has no triangles")
        members = triangle_order[group_starts[slot] : group_ends[slot]]
        chosen = query_order[start:end]
        local, weights, distance = _closest_in_group(points, triangles[members], query[chosen])
        triangle_result[chosen] = members[local]
        weight_result[chosen] = weights
        distance_result[chosen] = distance
    return triangle_result, weight_result, distance_result


def _collapse_mapping(vertex_count: int, collapses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every source vertex, the source vertex it was finally merged into; and the survivors (sorted)."""
    parent = np.arange(vertex_count, dtype=np.int64)
    collapses = np.asarray(collapses, dtype=np.int64).reshape(-1, 2)
    parent[collapses[:, 1]] = collapses[:, 0]
    # Pointer jumping: chains of collapses resolve in O(log length) passes.
    while True:
        jumped = parent[parent]
        if np.array_equal(jumped, parent):
            break
        parent = jumped
    survivors = np.setdiff1d(np.arange(vertex_count), collapses[:, 1])
    return parent, survivors


def _locate_on_patches(
    points: np.ndarray, triangles: np.ndarray, new_points: np.ndarray, vertex_map: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closest point of every new vertex on its *patch*: the source triangles touching a source vertex merged into it.

    ``vertex_map`` (V,) gives each source vertex's new vertex (-1 for none).
    The patch is the part of the source the new vertex stands for, so the
    lookup never crosses to the other side of a UV seam (both sides of a seam
    can be one connected piece) or to a nearby but unconnected surface such as
    the neighbouring finger. Exhaustive over each patch, so exact. New
    vertices without a patch get triangle -1.
    """
    triangle_count = len(triangles)
    owners = vertex_map[triangles.reshape(-1)]
    candidates = np.repeat(np.arange(triangle_count, dtype=np.int64), 3)
    keep = owners >= 0
    # One (new vertex, triangle) pair per triangle corner; a triangle with two
    # corners merged into one vertex appears twice, which is harmless.
    owners, candidates = owners[keep], candidates[keep]
    weights, distance = closest_points_on_triangles(new_points[owners], points[triangles[candidates]])
    # Per new vertex: the nearest pair, ties to the lowest triangle index.
    found_distance = np.full(len(new_points), np.inf)
    np.minimum.at(found_distance, owners, distance)
    nearest = distance == found_distance[owners]
    source_triangle = np.full(len(new_points), triangle_count, dtype=np.int64)
    np.minimum.at(source_triangle, owners[nearest], candidates[nearest])
    winners = nearest & (candidates == source_triangle[owners])
    barycentric = np.zeros((len(new_points), 3))
    barycentric[owners[winners]] = weights[winners]
    source_triangle[source_triangle == triangle_count] = -1
    return source_triangle, barycentric, found_distance


def _vertex_map(points: np.ndarray, triangles: np.ndarray, new_point_count: int, collapses: np.ndarray) -> np.ndarray:
    """For every source vertex, the index of the decimated vertex it became (-1 if it vanished)."""
    root, survivors = _collapse_mapping(len(points), collapses)
    if len(survivors) == new_point_count:
        # Nothing was compacted away, so the decimator's vertices are the
        # survivors in source order.
        return np.searchsorted(survivors, root)
    import fast_simplification

    # Some survivors were dropped; the library's replay knows the numbering.
    _, _, mapping = fast_simplification.replay_simplification(points, triangles.astype(np.int64), np.asarray(collapses, dtype=np.int64))
    mapping = np.asarray(mapping, dtype=np.int64)
    return np.where((mapping >= 0) & (mapping < new_point_count), mapping, -1)


def simplify(
    points: np.ndarray,
    triangles: np.ndarray,
    ratio: float,
    *,
    preserve_border: bool = True,
    aggressiveness: float = 7.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Decimate a mesh to about ``ratio`` of its triangles and locate the new vertices on the source.

    ``points`` (V, 3) and ``triangles`` (T, 3) in any units; ``ratio`` in
    (0, 1] is the fraction of triangles to keep (1 keeps the mesh as is).
    ``preserve_border`` keeps open borders, and so UV seams of split meshes,
    unchanged; ``aggressiveness`` is fast_simplification's ``agg`` (higher is
    faster, lower is more careful).

    Returns ``(new_points (V', 3), new_triangles (T', 3) int64,
    source_triangle (V',) int64, barycentric (V', 3))``: for each new vertex
    the closest point on the source triangles around the source vertices
    that were merged into it (falling back to the closest point in its
    connected component), so :func:`interpolate` and the ``transfer_*``
    functions can carry attributes over. Deterministic for the same input.
    """
    points, triangles = _check_mesh(points, triangles)
    if isinstance(ratio, bool) or not isinstance(ratio, numbers.Real) or not 0.0 < float(ratio) <= 1.0:
        raise UsageError(f"LOD ratio must be in (0, 1], got {ratio!r}")
    if float(ratio) >= 1.0:
        new_points, new_triangles = points.copy(), triangles.copy()
        vertex_map = np.arange(len(points), dtype=np.int64)
    else:
        import fast_simplification

        target = max(1, int(round(float(ratio) * len(triangles))))
        new_points, new_triangles, collapses = fast_simplification.simplify(
            points,
            triangles.astype(np.int32),
            target_count=target,
            agg=float(aggressiveness),
            return_collapses=True,
            preserve_border=bool(preserve_border),
        )
        new_points = np.asarray(new_points, dtype=np.float64)
        new_triangles = np.asarray(new_triangles, dtype=np.int64).reshape(-1, 3)
        vertex_map = _vertex_map(points, triangles, len(new_points), collapses)
        logger.debug("simplify: %d → %d triangles (target %d)", len(triangles), len(new_triangles), target)
    if len(new_triangles) == 0:
        raise BadDataError(f"decimating {len(triangles)} triangles to ratio {ratio!r} left no triangle")
    source_triangle, barycentric, _ = _locate_on_patches(points, triangles, new_points, vertex_map)
    orphans = np.flatnonzero(source_triangle < 0)
    if len(orphans):
        # No source vertex was merged into these (rare): plain closest point.
        orphan_triangle, orphan_weights, _ = closest_points(points, triangles, new_points[orphans])
        source_triangle[orphans] = orphan_triangle
        barycentric[orphans] = orphan_weights
        logger.debug("simplify: %d new vertices located by a global search", len(orphans))
    return new_points, new_triangles, source_triangle, barycentric


def interpolate(values: np.ndarray, triangles: np.ndarray, source_triangle: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """Per-vertex ``values`` (V, …) of the source interpolated at the located points: (V', …).

    ``triangles`` are the source triangles that ``source_triangle`` indexes.
    Integer values are interpolated in float64.
    """
    values = np.asarray(values)
    triangles = np.asarray(triangles, dtype=np.int64)
    source_triangle = np.asarray(source_triangle, dtype=np.int64)
    barycentric = np.asarray(barycentric, dtype=np.float64)
    if barycentric.shape != (len(source_triangle), 3):
        raise BadDataError(f"barycentric weights must be ({len(source_triangle)}, 3), got {barycentric.shape!r}")
    if triangles.size and triangles.max() >= len(values):
        raise BadDataError(f"{len(values)} values for triangles indexing up to {int(triangles.max())}")
    corner_values = values[triangles[source_triangle]].astype(np.float64)
    weights = barycentric.reshape(*barycentric.shape, *([1] * (values.ndim - 1)))
    return np.sum(corner_values * weights, axis=1)


def transfer_skin_weights(
    joint_indices: np.ndarray,
    joint_weights: np.ndarray,
    triangles: np.ndarray,
    source_triangle: np.ndarray,
    barycentric: np.ndarray,
    *,
    max_influences: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Skin influences at the located points: corner influences × barycentric weights, top K, renormalised.

    ``joint_indices`` / ``joint_weights`` (V, K) are the source influences;
    ``max_influences`` defaults to K. Returns ``(indices int32 (V', K'),
    weights float32 (V', K'))`` as :func:`vrz_cli.core.skinning.normalize_influences`.
    """
    joint_indices = np.asarray(joint_indices)
    joint_weights = np.asarray(joint_weights, dtype=np.float64)
    if joint_indices.ndim == 1:
        joint_indices, joint_weights = joint_indices[:, None], joint_weights[:, None]
    if joint_indices.shape != joint_weights.shape:
        raise BadDataError(f"joint indices {joint_indices.shape!r} and weights {joint_weights.shape!r} differ in shape")
    corners = np.asarray(triangles, dtype=np.int64)[np.asarray(source_triangle, dtype=np.int64)]
    influences = joint_indices.shape[1]
    corner_indices = joint_indices[corners].reshape(len(corners), 3 * influences)
    corner_weights = (joint_weights[corners] * np.asarray(barycentric, dtype=np.float64)[:, :, None]).reshape(len(corners), 3 * influences)
    # Barycentric weights can be a hair below zero from rounding.
    corner_weights = np.maximum(corner_weights, 0.0)
    return normalize_influences(corner_indices, corner_weights, max_influences=max_influences or influences)


def transfer_blend_shapes(offsets: np.ndarray, triangles: np.ndarray, source_triangle: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """Dense blend-shape offsets (S, V, 3) interpolated at the located points: (S, V', 3)."""
    offsets = np.asarray(offsets, dtype=np.float64)
    if offsets.ndim != 3 or offsets.shape[2] != 3:
        raise BadDataError(f"blend-shape offsets must be (S, V, 3), got shape {offsets.shape!r}")
    corners = np.asarray(triangles, dtype=np.int64)[np.asarray(source_triangle, dtype=np.int64)]
    weights = np.asarray(barycentric, dtype=np.float64)
    return np.einsum("svkc,vk->svc", offsets[:, corners], weights)


@dataclass(frozen=True, eq=False)
class Lod:
    """One level of detail with its transferred attributes (None where the source had none).

    ``attributes`` holds the interpolated per-vertex arrays passed to
    :func:`build_lod` by name (UVs, colours …). ``normals`` are renormalised.
    """

    points: np.ndarray
    triangles: np.ndarray
    source_triangle: np.ndarray
    barycentric: np.ndarray
    normals: np.ndarray | None = None
    joint_indices: np.ndarray | None = None
    joint_weights: np.ndarray | None = None
    blend_shape_offsets: np.ndarray | None = None
    attributes: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def triangle_count(self) -> int:
        return len(self.triangles)


def build_lod(
    points: np.ndarray,
    triangles: np.ndarray,
    ratio: float,
    *,
    normals: np.ndarray | None = None,
    joint_indices: np.ndarray | None = None,
    joint_weights: np.ndarray | None = None,
    blend_shape_offsets: np.ndarray | None = None,
    attributes: Mapping[str, np.ndarray] | None = None,
    max_influences: int | None = None,
    preserve_border: bool = True,
) -> Lod:
    """:func:`simplify` plus the transfer of every given per-vertex attribute, in one call.

    ``normals`` (V, 3), skin influences (V, K), dense ``blend_shape_offsets``
    (S, V, 3) and any named ``attributes`` (V, …) such as ``{"st": uvs}``.
    """
    new_points, new_triangles, source_triangle, barycentric = simplify(points, triangles, ratio, preserve_border=preserve_border)
    source_triangles = np.asarray(triangles, dtype=np.int64)
    vertex_count = len(np.asarray(points))
    for name, values in (("normals", normals), ("joint_indices", joint_indices), ("joint_weights", joint_weights)):
        if values is not None and len(values) != vertex_count:
            raise BadDataError(f"{name} has {len(values)} rows for {vertex_count} points")
    transferred_normals = None
    if normals is not None:
        transferred_normals = interpolate(normals, source_triangles, source_triangle, barycentric)
        length = np.linalg.norm(transferred_normals, axis=1, keepdims=True)
        transferred_normals = np.where(length > 0.0, transferred_normals / np.where(length > 0.0, length, 1.0), 0.0)
    new_indices = new_weights = None
    if (joint_indices is None) != (joint_weights is None):
        raise UsageError("joint_indices and joint_weights must be given together")
    if joint_indices is not None:
        new_indices, new_weights = transfer_skin_weights(
            joint_indices, joint_weights, source_triangles, source_triangle, barycentric, max_influences=max_influences
        )
    new_offsets = None
    if blend_shape_offsets is not None:
        new_offsets = transfer_blend_shapes(blend_shape_offsets, source_triangles, source_triangle, barycentric)
    new_attributes = {
        name: interpolate(values, source_triangles, source_triangle, barycentric) for name, values in sorted((attributes or {}).items())
    }
    return Lod(
        points=new_points,
        triangles=new_triangles,
        source_triangle=source_triangle,
        barycentric=barycentric,
        normals=transferred_normals,
        joint_indices=new_indices,
        joint_weights=new_weights,
        blend_shape_offsets=new_offsets,
        attributes=new_attributes,
    )


def _sample_surface(points: np.ndarray, triangles: np.ndarray, count: int, generator: np.random.Generator) -> np.ndarray:
    areas = triangle_areas(points, triangles)
    total = areas.sum()
    if total <= 0.0:
        return points[np.unique(triangles)]
    chosen = generator.choice(len(triangles), size=count, p=areas / total)
    # Uniform barycentric sampling by folding the unit square onto the triangle.
    u, v = generator.random(count), generator.random(count)
    fold = u + v > 1.0
    u, v = np.where(fold, 1.0 - u, u), np.where(fold, 1.0 - v, v)
    picked = points[triangles[chosen]]
    return picked[:, 0] + u[:, None] * (picked[:, 1] - picked[:, 0]) + v[:, None] * (picked[:, 2] - picked[:, 0])


def hausdorff_distance(
    points_a: np.ndarray,
    triangles_a: np.ndarray,
    points_b: np.ndarray,
    triangles_b: np.ndarray,
    *,
    samples: int = 20000,
    seed: int = 0,
) -> float:
    """Symmetric Hausdorff distance between two triangle surfaces, estimated by sampling.

    Each surface is sampled at all its vertices plus ``samples`` area-weighted
    random points (seeded, so the result is reproducible); each sample's
    exact distance to the other surface is computed, and the largest of both
    directions is returned, in the meshes' units. It can only underestimate
    the true value, by at most the sampling gap.
    """
    points_a, triangles_a = _check_mesh(points_a, triangles_a, "first")
    points_b, triangles_b = _check_mesh(points_b, triangles_b, "second")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
        raise UsageError(f"samples must be a non-negative integer, got {samples!r}")
    generator = np.random.default_rng(seed)
    worst = 0.0
    for source_points, source_triangles, target_points, target_triangles in (
        (points_a, triangles_a, points_b, triangles_b),
        (points_b, triangles_b, points_a, triangles_a),
    ):
        used = source_points[np.unique(source_triangles)]
        probe = np.concatenate((used, _sample_surface(source_points, source_triangles, samples, generator)))
        _, _, distance = closest_points(target_points, target_triangles, probe)
        worst = max(worst, float(distance.max()))
    return worst

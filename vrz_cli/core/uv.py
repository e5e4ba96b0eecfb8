"""UV layout: packing charts laid out by construction, and xatlas unwrapping for meshes without any.

Two ways to give a mesh UVs (USD ``st``: origin at the bottom left, both
coordinates in [0, 1]):

* :func:`pack_charts` for geometry that knows its own parameterisation (the
  generated mannequin: every capsule unrolls onto a plane). Each triangle
  corner comes with a chart and a position in that chart, in surface units
  (lengths on the surface, so equal areas stay equal); the charts are packed
  into the unit square by a deterministic shelf packer at one common scale,
  so texel density is the same in every chart. :func:`split_corners` turns
  per-corner UVs into per-vertex ones by copying the vertices on seams.
* :func:`atlas_uvs` for arbitrary meshes (imported characters without UVs):
  xatlas segments, unwraps and packs. It is imported only when called, as it
  costs a tenth of a second or more even on small meshes.

Nothing here is random: equal input gives byte-equal output.
"""

from __future__ import annotations

import numpy as np

from vrz_cli.errors import BadDataError

# Gap between packed charts as a fraction of the atlas side: two texels of a
# 1024² texture, so bilinear filtering and mip levels down to 512² never
# bleed one chart into the next.
CHART_PADDING = 2.0 / 1024.0
# Shelf widths tried, as multiples of the square root of the charts' total
# box area; the one giving the smallest square is kept.
_SHELF_WIDTHS = np.linspace(0.7, 1.6, 19)


def split_corners(corner_vertex: np.ndarray, corner_chart: np.ndarray, corner_seam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One vertex per distinct (vertex, chart, seam side) of the triangle corners.

    ``corner_vertex``, ``corner_chart`` (non-negative ints) and
    ``corner_seam`` (bools: the corner sits on the far side of a chart's
    cut) are (T, 3). Returns ``(vertex_mapping (V',) int64, new_triangles (T,
    3) int64, first_corner (V',) int64)``: new vertex ``i`` is a copy of
    vertex ``vertex_mapping[i]``, and ``first_corner[i]`` is the flat index
    (into the (T·3,) corners) of one corner it comes from. New vertices keep
    the order of the old ones (copies sit next to their original).
    """
    vertex = np.asarray(corner_vertex, dtype=np.int64).reshape(-1)
    chart = np.asarray(corner_chart, dtype=np.int64).reshape(-1)
    seam = np.asarray(corner_seam, dtype=bool).reshape(-1)
    chart_count = int(chart.max(initial=-1)) + 1
    key = (vertex * max(chart_count, 1) + chart) * 2 + seam
    _, first_corner, inverse = np.unique(key, return_index=True, return_inverse=True)
    return vertex[first_corner], inverse.reshape(-1, 3).astype(np.int64), first_corner.astype(np.int64)


def pack_charts(chart: np.ndarray, local_uvs: np.ndarray, *, padding: float = CHART_PADDING) -> np.ndarray:
    """Place charts side by side in the unit square at one common scale.

    ``chart`` (N,) ints name the chart of each item (e.g. triangle corner),
    ``local_uvs`` (N, 2) its position in that chart in surface units. Each
    chart keeps its shape and orientation and is only moved; all are scaled
    alike so the largest fitting square holds them, with about ``padding``
    (fraction of the side) between charts and at the border. Returns (N, 2)
    float64 UVs in [0, 1].

    Charts are packed by their bounding boxes onto shelves, tallest first (a
    shelf is as tall as its first chart); several shelf widths are tried and
    the one giving the smallest square is kept.
    """
    chart = np.asarray(chart, dtype=np.int64)
    local_uvs = np.asarray(local_uvs, dtype=np.float64)
    if chart.size == 0:
        return np.zeros((0, 2))
    if not np.all(np.isfinite(local_uvs)):
        raise BadDataError("chart coordinates are not finite; cannot pack UVs")
    chart_ids, chart = np.unique(chart, return_inverse=True)
    count = len(chart_ids)
    lower, upper = _chart_boxes(chart, local_uvs, count)
    # Shelves waste least when every box lies on its long side: turn the
    # upright charts a quarter turn, (u, v) -> (-v, u) (a rotation, so
    # nothing is mirrored); the box turns with them.
    upright = (upper - lower)[:, 1] > (upper - lower)[:, 0]
    if np.any(upright):
        turned = upright[chart]
        local_uvs = np.where(turned[:, None], np.stack((-local_uvs[:, 1], local_uvs[:, 0]), axis=1), local_uvs)
        lower, upper = (
            np.where(upright[:, None], np.stack((-upper[:, 1], lower[:, 0]), axis=1), lower),
            np.where(upright[:, None], np.stack((-lower[:, 1], upper[:, 0]), axis=1), upper),
        )
    sizes = upper - lower
    # The gap in surface units, from the scale the charts would get at ~75 %
    # packing efficiency; the final scale differs a little, and so the gap.
    total = float(np.sum(sizes[:, 0] * sizes[:, 1]))
    reach = float(np.max(sizes))
    side_estimate = max(np.sqrt(total / 0.75), reach) if total > 0.0 else max(reach, 1.0)
    gap = padding * side_estimate / max(1.0 - 2.0 * padding, 0.5)
    boxes = sizes + gap
    order = np.lexsort((np.arange(count), -boxes[:, 0], -boxes[:, 1]))
    base = np.sqrt(float(np.sum(boxes[:, 0] * boxes[:, 1])))
    best = None
    for factor in _SHELF_WIDTHS:
        width = max(factor * base, float(boxes[:, 0].max()))
        placed, extent = _shelf_pack(boxes[order], width)
        side = max(extent)
        if best is None or side < best[0]:
            best = (side, placed)
    side, placed = best
    corners = np.empty((count, 2))
    corners[order] = placed + 0.5 * gap
    scale = 1.0 / (side + gap) if side + gap > 0.0 else 1.0
    uvs = (local_uvs - lower[chart] + corners[chart]) * scale
    return np.clip(uvs, 0.0, 1.0)


def _chart_boxes(chart: np.ndarray, local_uvs: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper corners (count, 2) of each chart's bounding box."""
    # Sorting and reducing runs of one chart is many times faster than
    # np.minimum.at on a million items.
    order = np.argsort(chart, kind="stable")
    starts = np.flatnonzero(np.diff(chart[order], prepend=-1))
    ordered = local_uvs[order]
    return np.minimum.reduceat(ordered, starts, axis=0), np.maximum.reduceat(ordered, starts, axis=0)


def _shelf_pack(boxes: np.ndarray, width: float) -> tuple[np.ndarray, tuple[float, float]]:
    """Bottom-left corners (N, 2) of ``boxes`` (N, 2; tallest first) on shelves ``width`` wide, and the used extent."""
    count = len(boxes)
    ends = np.concatenate(([0.0], np.cumsum(boxes[:, 0])))
    placed = np.empty((count, 2))
    start, height, used = 0, 0.0, 0.0
    # One pass per shelf, not per chart: a shelf takes every following box
    # whose running width still fits (at least one, however wide).
    while start < count:
        stop = int(np.searchsorted(ends, ends[start] + width * (1.0 + 1e-12), side="right")) - 1
        stop = min(max(stop, start + 1), count)
        placed[start:stop, 0] = ends[start:stop] - ends[start]
        placed[start:stop, 1] = height
        used = max(used, float(ends[stop] - ends[start]))
        height += float(boxes[start, 1])
        start = stop
    return placed, (used, height)


def atlas_uvs(points: np.ndarray, triangles: np.ndarray, *, resolution: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """UV-unwrap a triangle mesh with xatlas.

    ``points`` (V, 3) in any units, ``triangles`` (T, 3) vertex indices.
    Returns ``(vertex_mapping (V',) int64, new_triangles (T, 3) int64,
    uvs (V', 2) float64)``: new vertex ``i`` is a copy of old vertex
    ``vertex_mapping[i]`` (seams split vertices), ``new_triangles[t]`` is
    triangle ``t`` in the same order, and ``uvs`` are xatlas' atlas
    coordinates divided by the atlas size, so they lie in [0, 1].
    ``resolution`` caps the packed atlas size in texels (xatlas' default
    packs finer and takes about twice as long).
    """
    import xatlas

    points = np.asarray(points, dtype=np.float64)
    triangles = np.asarray(triangles)
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(points)):
        raise BadDataError(f"triangle indices outside 0..{len(points) - 1}: {triangles.min()!r}..{triangles.max()!r}")
    if not np.all(np.isfinite(points)):
        raise BadDataError("mesh points are not finite; cannot unwrap UVs")
    # UVs do not depend on scale, and xatlas works in float32: unwrap a copy
    # centred in a unit box so huge or tiny models neither overflow nor
    # underflow (xatlas loops forever on such input).
    centre = 0.5 * (points.max(axis=0) + points.min(axis=0)) if len(points) else np.zeros(3)
    extent = float(np.ptp(points, axis=0).max()) if len(points) else 0.0
    unit_points = (points - centre) / (extent if extent > 0 else 1.0)
    atlas = xatlas.Atlas()
    atlas.add_mesh(np.ascontiguousarray(unit_points, dtype=np.float32), np.ascontiguousarray(triangles, dtype=np.uint32))
    pack_options = xatlas.PackOptions()
    if resolution is not None:
        pack_options.resolution = int(resolution)
    atlas.generate(xatlas.ChartOptions(), pack_options)
    mapping, new_triangles, uvs = atlas[0]
    uvs = np.clip(np.asarray(uvs, dtype=np.float64), 0.0, 1.0)
    return np.asarray(mapping, dtype=np.int64), np.asarray(new_triangles, dtype=np.int64), uvs

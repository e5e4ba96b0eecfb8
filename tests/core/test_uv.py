"""Tests of UV layout (vrz_cli.core.uv): chart packing, seam splitting and the xatlas fallback."""

from __future__ import annotations

import numpy as np
import pytest

from vrz_cli.core.uv import CHART_PADDING, atlas_uvs, pack_charts, split_corners
from vrz_cli.errors import BadDataError


def test_atlas_uvs_on_a_cube():
    corners = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    faces = np.array(
        [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    )
    mapping, triangles, uvs = atlas_uvs(corners, faces)
    assert mapping.dtype == np.int64 and triangles.shape == faces.shape
    np.testing.assert_array_equal(corners[mapping][triangles], corners[faces])
    assert len(mapping) > len(corners)  # a cube cannot unfold without seams
    assert uvs.shape == (len(mapping), 2) and uvs.min() >= 0.0 and uvs.max() <= 1.0
    with pytest.raises(BadDataError, match="outside"):
        atlas_uvs(corners, faces + 5)


def test_split_corners_copies_vertices_shared_by_charts_or_seams():
    triangles = np.array([[0, 1, 2], [1, 3, 2], [2, 3, 4]])
    charts = np.array([[0, 0, 0], [0, 0, 0], [1, 1, 1]])
    seams = np.zeros((3, 3), dtype=bool)
    seams[1, 1] = True  # vertex 3 on the far side of chart 0's cut
    mapping, new_triangles, first_corner = split_corners(triangles, charts, seams)
    # 0 1 2 3' once each in chart 0; 2 3 4 again in chart 1.
    np.testing.assert_array_equal(mapping, [0, 1, 2, 2, 3, 3, 4])
    np.testing.assert_array_equal(mapping[new_triangles], triangles)
    assert len(set(new_triangles[0]) & set(new_triangles[2])) == 0
    np.testing.assert_array_equal(triangles.reshape(-1)[first_corner], mapping)


def test_pack_charts_keeps_shapes_at_one_scale_apart_and_in_the_square():
    rng = np.random.default_rng(3)
    sizes = rng.uniform(0.1, 5.0, size=(40, 2))
    charts = np.repeat(np.arange(40), 4)
    # Each chart: its box corners, shifted somewhere arbitrary.
    unit = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    local = (unit[None] * sizes[:, None] + rng.uniform(-9, 9, size=(40, 1, 2))).reshape(-1, 2)
    uvs = pack_charts(charts, local)
    assert uvs.min() >= 0.0 and uvs.max() <= 1.0
    packed = uvs.reshape(40, 4, 2)
    # Moved (and perhaps turned a quarter) but not stretched: one scale.
    extent = np.sort(np.ptp(packed, axis=1), axis=1) / np.sort(sizes, axis=1)
    np.testing.assert_allclose(extent, extent[0, 0])
    lower, upper = packed.min(axis=1), packed.max(axis=1)
    apart = (lower[:, None] >= upper[None] + 0.5 * CHART_PADDING) | (upper[:, None] + 0.5 * CHART_PADDING <= lower[None])
    touching = ~np.any(apart, axis=2)
    np.fill_diagonal(touching, False)
    assert not touching.any()
    # The square is used fairly: at least half of it holds charts.
    assert np.sum(np.prod(upper - lower, axis=1)) > 0.5
    # A quarter turn keeps orientation: the boxes' corners still run counter-clockwise.
    edges = np.roll(packed, -1, axis=1) - packed
    assert np.all(edges[:, 0, 0] * edges[:, 1, 1] - edges[:, 0, 1] * edges[:, 1, 0] > 0)
    np.testing.assert_array_equal(pack_charts(charts, local), uvs)


def test_pack_charts_edge_cases():
    assert pack_charts(np.zeros(0, dtype=np.int64), np.zeros((0, 2))).shape == (0, 2)
    with pytest.raises(BadDataError, match="not finite"):
        pack_charts(np.zeros(3, dtype=np.int64), np.array([[0.0, 0.0], [np.nan, 1.0], [1.0, 1.0]]))
    one = pack_charts(np.zeros(3, dtype=np.int64), np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0]]))
    assert one.min() >= 0.0 and one.max() <= 1.0 and np.ptp(one[:, 0]) > 0.9

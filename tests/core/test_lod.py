"""LOD generation: decimation ratio, exact closest points, attribute transfer, seams and Hausdorff distance."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vrz_cli.core import lod
from vrz_cli.errors import BadDataError, UsageError

DATA_ROOT = Path(os.environ.get("VRZ_TEST_DATA", "/work/shared/data")) / "gltf"


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    return np.asarray(sphere.vertices, dtype=np.float64), np.asarray(sphere.faces, dtype=np.int64)


def closed_cylinder(sections: int = 64, rings: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """A capped cylinder of radius 0.5 and height 2 (y from 0 to 2), welded, closed."""
    angles = np.arange(sections) * 2.0 * np.pi / sections
    heights = np.linspace(0.0, 2.0, rings + 1)
    ring = np.stack((0.5 * np.cos(angles), np.zeros(sections), 0.5 * np.sin(angles)), axis=1)
    side = (ring[None] + heights[:, None, None] * np.array([0.0, 1.0, 0.0])).reshape(-1, 3)
    points = np.vstack((side, [[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]]))
    bottom, top = len(side), len(side) + 1
    grid = np.arange(len(side)).reshape(rings + 1, sections)
    a, b = grid[:-1], np.roll(grid[:-1], -1, axis=1)
    c, d = grid[1:], np.roll(grid[1:], -1, axis=1)
    triangles = np.concatenate((np.stack((a, c, b), -1).reshape(-1, 3), np.stack((b, c, d), -1).reshape(-1, 3)))
    caps = np.concatenate(
        (np.stack((np.full(sections, bottom), grid[0], np.roll(grid[0], -1)), -1), np.stack((np.full(sections, top), np.roll(grid[-1], -1), grid[-1]), -1))
    )
    return points, np.concatenate((triangles, caps))


def seamed_tube(sections: int = 48, rings: int = 32) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An open tube unwrapped with one UV seam: the seam column is duplicated (u = 0 and u = 1)."""
    u = np.linspace(0.0, 1.0, sections + 1)
    v = np.linspace(0.0, 1.0, rings + 1)
    uu, vv = np.meshgrid(u, v)
    angle = uu * 2.0 * np.pi
    points = np.stack((np.cos(angle), 3.0 * vv, np.sin(angle)), axis=-1).reshape(-1, 3)
    points[np.isclose(uu.ravel(), 1.0)] = points[np.isclose(uu.ravel(), 0.0)]  # the seam: equal positions
    uvs = np.stack((uu, vv), axis=-1).reshape(-1, 2)
    grid = np.arange(len(points)).reshape(rings + 1, sections + 1)
    a, b, c, d = grid[:-1, :-1], grid[:-1, 1:], grid[1:, :-1], grid[1:, 1:]
    triangles = np.concatenate((np.stack((a, c, b), -1).reshape(-1, 3), np.stack((b, c, d), -1).reshape(-1, 3)))
    return points, triangles, uvs


def diagonal(points: np.ndarray) -> float:
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def height_weights(points: np.ndarray, top: float) -> tuple[np.ndarray, np.ndarray]:
    """Two-joint influences varying linearly with height: a smooth field to transfer."""
    upper = np.clip(points[:, 1] / top, 0.0, 1.0)
    return np.stack((np.zeros(len(points), int), np.ones(len(points), int)), axis=1), np.stack((1.0 - upper, upper), axis=1)


# ---------------------------------------------------------------------------
# Closest points


def test_closest_point_regions():
    triangle = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    queries = np.array([[0.2, 0.2, 1.0], [-1.0, -1.0, 0.0], [2.0, -0.5, 0.0], [0.5, -1.0, 0.3], [1.0, 1.0, 0.0], [-0.5, 3.0, 0.0]])
    weights, distance = lod.closest_points_on_triangles(queries, triangle[None])
    expected = np.array([[0.6, 0.2, 0.2], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])
    assert np.allclose(weights, expected)
    assert np.allclose(distance, [1.0, np.sqrt(2.0), np.hypot(1.0, 0.5), np.hypot(1.0, 0.3), np.sqrt(0.5), np.hypot(0.5, 2.0)])
    degenerate = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    weights, distance = lod.closest_points_on_triangles(np.array([1.5, 1.0, 0.0]), degenerate)
    assert distance == pytest.approx(1.0) and np.allclose(weights @ degenerate, [1.5, 0.0, 0.0])


def sampled_distances(query: np.ndarray, corners: np.ndarray, steps: int = 40) -> tuple[np.ndarray, float]:
    """Distance to a dense barycentric grid on every triangle, and how far the grid can be from the truth.

    An independent check: the grid distance is never below the true distance
    and at most the grid spacing above it.
    """
    u, v = np.meshgrid(np.linspace(0.0, 1.0, steps + 1), np.linspace(0.0, 1.0, steps + 1))
    keep = u + v <= 1.0 + 1e-12
    u, v = u[keep], v[keep]
    samples = corners[:, None, 0] + u[None, :, None] * (corners[:, None, 1] - corners[:, None, 0]) + v[None, :, None] * (corners[:, None, 2] - corners[:, None, 0])
    samples = samples.reshape(-1, 3)
    nearest = np.min(np.linalg.norm(query[:, None] - samples[None], axis=2), axis=1)
    longest = float(np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2).max())
    return nearest, longest / steps


@settings(deadline=None, max_examples=30, suppress_health_check=[HealthCheck.too_slow])
@given(triangle_count=st.integers(1, 40), query_count=st.integers(1, 30), spread=st.floats(0.1, 10.0), seed=st.integers(0, 2**32 - 1))
def test_closest_points_agree_with_dense_sampling(triangle_count, query_count, spread, seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(triangle_count * 2 + 3, 3))
    triangles = rng.integers(0, len(points), (triangle_count, 3))
    if triangle_count > 3:
        points[triangles[0, 1]] = points[triangles[0, 0]]  # two corners in one place
        points[triangles[1, 2]] = 0.5 * (points[triangles[1, 0]] + points[triangles[1, 1]])  # collinear corners
        points[triangles[-1]] *= 20.0  # and one huge triangle
    query = rng.normal(size=(query_count, 3)) * spread
    triangle, weights, distance = lod.closest_points(points, triangles, query)
    sampled, spacing = sampled_distances(query, points[triangles])
    assert np.all(distance <= sampled + 1e-12)
    assert np.all(distance >= sampled - spacing)
    located = np.einsum("qk,qki->qi", weights, points[triangles[triangle]])
    assert np.allclose(np.linalg.norm(located - query, axis=1), distance, atol=1e-9)
    assert np.all(weights >= -1e-12) and np.allclose(weights.sum(axis=1), 1.0)
    # The tree search finds the same distance as checking every triangle.
    _, every = lod.closest_points_on_triangles(query[:, None], points[triangles][None])
    assert np.allclose(distance, every.min(axis=1), atol=1e-12)


def test_closest_point_on_degenerate_triangle_with_repeated_corner():
    # Corners a == b: the classic region tests pick corner a; the answer is the far corner c.
    corners = np.array([[1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]])
    weights, distance = lod.closest_points_on_triangles(np.array([3.0, 3.0, 3.5]), corners)
    assert distance == pytest.approx(np.sqrt(1.0 + 1.0 + 2.25))
    assert np.allclose(weights @ corners, [2.0, 2.0, 2.0])


def test_closest_points_respect_groups():
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 5.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]])
    triangles = np.array([[0, 1, 2], [3, 4, 5]])
    query = np.array([[0.1, 0.1, 0.5], [0.1, 0.1, 0.5]])
    triangle, _, distance = lod.closest_points(points, triangles, query, triangle_groups=np.array([7, 9]), query_groups=np.array([7, 9]))
    assert triangle.tolist() == [0, 1] and np.allclose(distance, [0.5, 4.5])
    with pytest.raises(BadDataError, match="no triangles"):
        lod.closest_points(points, triangles, query, triangle_groups=np.array([7, 9]), query_groups=np.array([7, 8]))


# ---------------------------------------------------------------------------
# Decimation and transfer


@pytest.mark.parametrize("ratio", [0.5, 0.2])
@pytest.mark.parametrize("shape", ["sphere", "cylinder"])
def test_decimation_ratio_transfer_and_hausdorff(shape, ratio):
    points, triangles = icosphere(4) if shape == "sphere" else closed_cylinder()
    top = float(points[:, 1].max())
    indices, weights = height_weights(points - [0.0, points[:, 1].min(), 0.0], top - points[:, 1].min())
    uvs = np.stack((0.5 + 0.5 * np.arctan2(points[:, 2], points[:, 0]) / np.pi, (points[:, 1] - points[:, 1].min()) / np.ptp(points[:, 1])), axis=1)
    offsets = np.stack((points * 0.1, np.roll(points, 1, axis=1) * 0.05))
    normals = points - points.mean(axis=0)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    result = lod.build_lod(
        points, triangles, ratio, normals=normals, joint_indices=indices, joint_weights=weights, blend_shape_offsets=offsets, attributes={"st": uvs}
    )
    assert abs(result.triangle_count / (ratio * len(triangles)) - 1.0) < 0.02
    assert result.points.shape == (len(result.barycentric), 3) and result.triangles.max() < len(result.points)
    assert np.allclose(result.joint_weights.sum(axis=1), 1.0, atol=1e-6)
    st_values = result.attributes["st"]
    assert st_values.min() >= 0.0 and st_values.max() <= 1.0
    assert np.allclose(np.linalg.norm(result.normals, axis=1), 1.0)
    assert result.blend_shape_offsets.shape == (2, len(result.points), 3)
    # A smooth weight field is reproduced at the new vertices (up to how far
    # they moved off the source surface).
    lower = points[:, 1].min()
    expected_upper = np.clip((result.points[:, 1] - lower) / (top - lower), 0.0, 1.0)
    upper = np.where(result.joint_indices == 1, result.joint_weights, 0.0).sum(axis=1)
    assert np.abs(upper - expected_upper).max() < 0.05
    size = diagonal(points)
    distance = lod.hausdorff_distance(points, triangles, result.points, result.triangles, samples=3000)
    assert 0.0 < distance < (0.01 if ratio == 0.5 else 0.03) * size


def test_vertices_on_source_vertices_take_their_values_exactly():
    points, triangles, uvs = seamed_tube()
    rng = np.random.default_rng(3)
    joint_indices = np.stack([rng.permutation(6)[:3] for _ in points])
    joint_weights = rng.random((len(points), 3))
    joint_weights /= joint_weights.sum(axis=1, keepdims=True)
    offsets = rng.normal(size=(3, len(points), 3))
    result = lod.build_lod(points, triangles, 0.3, joint_indices=joint_indices, joint_weights=joint_weights, blend_shape_offsets=offsets, attributes={"st": uvs})
    from scipy.spatial import cKDTree

    distance, nearest = cKDTree(points).query(result.points)
    on_vertex = np.flatnonzero(distance == 0.0)
    assert len(on_vertex) > 20  # the preserved border vertices at least
    # Seam vertices exist twice in the source (u = 0 and u = 1): compare against
    # the copy that shares the new vertex's connected component.
    corner = result.barycentric[on_vertex].argmax(axis=1)
    source_vertex = triangles[result.source_triangle[on_vertex], corner]
    assert np.allclose(result.barycentric[on_vertex].max(axis=1), 1.0)
    assert np.array_equal(points[source_vertex], result.points[on_vertex])
    assert np.array_equal(result.attributes["st"][on_vertex], uvs[source_vertex])
    assert np.array_equal(result.blend_shape_offsets[:, on_vertex], offsets[:, source_vertex])
    order = np.argsort(-joint_weights[source_vertex], axis=1)
    assert np.array_equal(result.joint_indices[on_vertex], np.take_along_axis(joint_indices[source_vertex], order, axis=1))
    assert np.allclose(result.joint_weights[on_vertex], np.take_along_axis(joint_weights[source_vertex], order, axis=1), atol=1e-6)


def test_uv_seams_stay_clean_and_closed():
    points, triangles, uvs = seamed_tube()
    result = lod.build_lod(points, triangles, 0.25, attributes={"st": uvs})
    new_uvs = result.attributes["st"]
    # No triangle takes u from both sides of the seam (which would smear the whole texture across it).
    u_span = np.ptp(new_uvs[result.triangles][:, :, 0], axis=1)
    assert u_span.max() < 0.3
    # The seam and the open ends are borders, kept as they were: no cracks.
    def border_positions(vertices: np.ndarray, faces: np.ndarray) -> set[tuple[float, ...]]:
        edges = np.sort(np.concatenate((faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]])), axis=1)
        unique, counts = np.unique(edges, axis=0, return_counts=True)
        return {tuple(np.round(vertices[index], 9)) for index in np.unique(unique[counts == 1])}

    assert border_positions(result.points, result.triangles) == border_positions(points, triangles)
    assert result.triangle_count < 0.3 * len(triangles)


def test_decimation_that_drops_vertices_still_locates_every_new_vertex():
    # Without border preservation the decimator drops some surviving
    # vertices of this tube, so the vertex numbering comes from its replay.
    points, triangles, uvs = seamed_tube()
    new_points, new_triangles, source_triangle, barycentric = lod.simplify(points, triangles, 0.25, preserve_border=False)
    assert source_triangle.min() >= 0 and np.all(barycentric >= -1e-12)
    located = lod.interpolate(points, triangles, source_triangle, barycentric)
    # Each new vertex sits close to where it was located: a wrong numbering
    # would put them across the tube.
    assert np.linalg.norm(located - new_points, axis=1).max() < 0.05 * diagonal(points)


def test_simplify_is_deterministic_and_ratio_one_keeps_the_mesh():
    points, triangles = icosphere(3)
    first = lod.simplify(points, triangles, 0.4)
    second = lod.simplify(points, triangles, 0.4)
    for one, two in zip(first, second):
        assert np.array_equal(one, two)
    same_points, same_triangles, source_triangle, barycentric = lod.simplify(points, triangles, 1.0)
    assert np.array_equal(same_points, points) and np.array_equal(same_triangles, triangles)
    assert np.allclose(lod.interpolate(points, triangles, source_triangle, barycentric), points, atol=1e-12)


def test_transfer_helpers_agree():
    points, triangles = icosphere(2)
    new_points, _, source_triangle, barycentric = lod.simplify(points, triangles, 0.5)
    offsets = np.random.default_rng(0).normal(size=(3, len(points), 3))
    moved = lod.transfer_blend_shapes(offsets, triangles, source_triangle, barycentric)
    for shape in range(3):
        assert np.allclose(moved[shape], lod.interpolate(offsets[shape], triangles, source_triangle, barycentric))
    located = lod.interpolate(points, triangles, source_triangle, barycentric)
    _, _, off_surface = lod.closest_points(points, triangles, located)
    assert off_surface.max() < 1e-12  # the located points lie on the source surface
    assert 0.0 < np.abs(located - new_points).max() < 0.1


def test_lod_input_errors():
    points, triangles = icosphere(1)
    for ratio in (0.0, 1.5, True):
        with pytest.raises(UsageError, match="ratio"):
            lod.simplify(points, triangles, ratio)
    with pytest.raises(BadDataError, match="out of range"):
        lod.simplify(points, triangles + len(points), 0.5)
    with pytest.raises(BadDataError, match="rows"):
        lod.build_lod(points, triangles, 0.5, normals=points[:-1])
    with pytest.raises(UsageError, match="together"):
        lod.build_lod(points, triangles, 0.5, joint_indices=np.zeros((len(points), 1), int))


def test_hausdorff_distance_of_known_offsets():
    points, triangles = icosphere(3)
    assert lod.hausdorff_distance(points, triangles, points, triangles, samples=500) == pytest.approx(0.0, abs=1e-12)
    shifted = points + [0.0, 0.25, 0.0]
    distance = lod.hausdorff_distance(points, triangles, shifted, triangles, samples=2000)
    assert 0.2 < distance <= 0.25 + 1e-12
    assert lod.hausdorff_distance(points, triangles, 1.1 * points, triangles, samples=2000) == pytest.approx(0.1, abs=0.002)


def test_avatar_body_lod_keeps_shape_weights_and_blend_shapes():
    from vrz_cli.io.gltf import meshopt
    from vrz_cli.core import skinning
    from vrz_cli.io.gltf.read import accessor_array, read_gltf

    path = DATA_ROOT / "valid" / "Asian_F_1_Casual.glb"
    doc = meshopt.decode_meshopt_document(read_gltf(path))
    primitive = doc.json["meshes"][0]["primitives"][0]
    attributes = primitive["attributes"]
    points = accessor_array(doc, attributes["POSITION"]).astype(np.float64)
    triangles = accessor_array(doc, primitive["indices"]).astype(np.int64).reshape(-1, 3)
    indices, weights = skinning.normalize_influences(accessor_array(doc, attributes["JOINTS_0"]), accessor_array(doc, attributes["WEIGHTS_0"]))
    offsets = np.stack([accessor_array(doc, target["POSITION"]) for target in primitive["targets"]]).astype(np.float64)
    result = lod.build_lod(
        points, triangles, 0.5, joint_indices=indices, joint_weights=weights, blend_shape_offsets=offsets,
        attributes={"st": accessor_array(doc, attributes["TEXCOORD_0"])},
    )
    assert abs(result.triangle_count / (0.5 * len(triangles)) - 1.0) < 0.05
    assert result.blend_shape_offsets.shape == (65, len(result.points), 3)
    assert np.allclose(result.joint_weights.sum(axis=1), 1.0, atol=1e-6)
    assert result.attributes["st"].min() >= 0.0 and result.attributes["st"].max() <= 1.0
    assert lod.hausdorff_distance(points, triangles, result.points, result.triangles, samples=2000) < 0.005 * diagonal(points)

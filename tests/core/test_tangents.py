"""MikkTSpace tangents (vrz_cli.core.tangents) against the reference and against geometry.

The reference is ``mikktspace.c`` itself, compiled to WebAssembly in the npm
package ``mikktspace`` (run by ``tests/support/mikktspace_reference.cjs``).
It takes unindexed glTF data (v-down texture coordinates) and gives the sign
that glTF wants flipped, so ``w`` is compared negated.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from support.tools import require_data, requires_tool
from vrz_cli.core.mesh import MaterialData, SkinnedMesh, TextureData
from vrz_cli.core.tangents import corner_tangents, mesh_with_tangents, mikktspace_tangents, normal_map_uv_set
from vrz_cli.errors import BadDataError

DATA_ROOT = Path(os.environ.get("VRZ_TEST_DATA", "/work/shared/data")) / "gltf"
REFERENCE_SCRIPT = Path(__file__).resolve().parents[1] / "support" / "mikktspace_reference.cjs"
REPO_ROOT = Path(__file__).resolve().parents[2]


def reference_tangents(points, normals, st, triangles, tmp_path: Path) -> np.ndarray:
    """(3T, 4) reference tangents per corner, ``w`` in glTF's sign."""
    corners = np.asarray(triangles).reshape(-1)
    gltf_uv = np.column_stack((st[:, 0], 1.0 - st[:, 1]))
    payload = np.concatenate([np.asarray(points, np.float32)[corners].ravel(), np.asarray(normals, np.float32)[corners].ravel(),
                              gltf_uv.astype(np.float32)[corners].ravel()])
    source, result = tmp_path / "corners.bin", tmp_path / "tangents.bin"
    source.write_bytes(np.uint32(len(corners)).tobytes() + payload.tobytes())
    environment = {**os.environ, "NODE_PATH": str(REPO_ROOT / "node_modules")}
    subprocess.run([shutil.which("node") or "node", str(REFERENCE_SCRIPT), str(source), str(result)], check=True,
                   env=environment, timeout=120)
    tangents = np.frombuffer(result.read_bytes(), np.float32).reshape(-1, 4).astype(np.float64)
    tangents[:, 3] *= -1.0
    return tangents


def quad_grid(columns: int, rows: int, *, mirror_at: int | None = None) -> tuple[np.ndarray, ...]:
    """A flat grid in the z = 0 plane (normals +z), st = (x, y) / size; u mirrored right of column ``mirror_at``."""
    x, y = np.meshgrid(np.arange(columns + 1, dtype=float), np.arange(rows + 1, dtype=float))
    points = np.column_stack((x.ravel(), y.ravel(), np.zeros(x.size)))
    normals = np.tile([0.0, 0.0, 1.0], (len(points), 1))
    u = x.ravel()
    if mirror_at is not None:
        u = np.where(u > mirror_at, 2 * mirror_at - u, u)
    st = np.column_stack((u / columns, y.ravel() / rows))
    index = np.arange((rows + 1) * (columns + 1)).reshape(rows + 1, columns + 1)
    a, b, c, d = index[:-1, :-1].ravel(), index[:-1, 1:].ravel(), index[1:, :-1].ravel(), index[1:, 1:].ravel()
    triangles = np.concatenate((np.stack((a, b, d), 1), np.stack((a, d, c), 1)))
    return points, normals, st, triangles


def test_flat_grid_tangent_follows_u_and_sign_is_positive():
    points, normals, st, triangles = quad_grid(4, 3)
    tangents, mapping, new_triangles = mikktspace_tangents(points, normals, st, triangles)
    assert np.array_equal(mapping, np.arange(len(points))) and np.array_equal(new_triangles, triangles)
    assert np.allclose(tangents[:, :3], [1.0, 0.0, 0.0]) and np.all(tangents[:, 3] == 1.0)
    # bitangent = w · n × t points along +v (st's t, up): what glTF viewers reconstruct.
    bitangent = tangents[:, 3:] * np.cross(normals, tangents[:, :3])
    assert np.allclose(bitangent, [0.0, 1.0, 0.0])


def test_uv_mirror_line_splits_the_shared_vertices():
    points, normals, st, triangles = quad_grid(4, 2, mirror_at=2)
    tangents, mapping, new_triangles = mikktspace_tangents(points, normals, st, triangles)
    # The 3 vertices on the mirror line (x = 2) each get a second copy.
    assert len(mapping) == len(points) + 3
    assert np.array_equal(mapping[: len(points)], np.arange(len(points)))
    assert np.allclose(points[mapping[len(points):], 0], 2.0)
    assert np.array_equal(mapping[new_triangles], triangles), "every corner still refers to its own vertex"
    corner_x = points[triangles].mean(axis=1)[:, 0]
    signs = tangents[new_triangles, 3]
    left, right = corner_x < 2, corner_x > 2
    assert np.all(signs[left] == 1.0) and np.all(signs[right] == -1.0)
    assert np.allclose(tangents[new_triangles[left], :3], [1.0, 0.0, 0.0])
    assert np.allclose(tangents[new_triangles[right], :3], [-1.0, 0.0, 0.0])


def test_degenerate_and_uv_less_triangles_still_get_unit_tangents():
    points, normals, st, triangles = quad_grid(2, 1)
    # A triangle with a repeated vertex, and one whose UVs are all equal.
    triangles = np.vstack((triangles, [[0, 0, 1]], [[1, 2, 4]]))
    st = st.copy()
    st[[1, 2, 4]] = st[1]
    tangents, signs, groups = corner_tangents(points, normals, st, triangles)
    assert np.allclose(np.linalg.norm(tangents, axis=2), 1.0) and set(np.unique(signs)) <= {-1.0, 1.0}
    assert np.allclose(np.einsum("tci,tci->tc", tangents, normals[triangles]), 0.0, atol=1e-9)
    values, _, _ = mikktspace_tangents(points, normals, st, triangles)
    assert np.allclose(np.linalg.norm(values[:, :3], axis=1), 1.0)


def test_unused_vertices_and_empty_meshes():
    points, normals, st, triangles = quad_grid(1, 1)
    points = np.vstack((points, [[5.0, 5.0, 5.0]]))
    normals = np.vstack((normals, [[0.0, 1.0, 0.0]]))
    st = np.vstack((st, [[0.5, 0.5]]))
    values, mapping, _ = mikktspace_tangents(points, normals, st, triangles)
    assert len(values) == 5 and abs(values[4, :3] @ normals[4]) < 1e-12 and values[4, 3] == 1.0
    empty, mapping, new = mikktspace_tangents(points, normals, st, np.zeros((0, 3), dtype=np.int64))
    assert empty.shape == (5, 4) and np.array_equal(mapping, np.arange(5)) and new.shape == (0, 3)


@pytest.mark.parametrize(("change", "message"), [
    (lambda p, n, s, t: (p[:, :2], n, s, t), "points and normals"),
    (lambda p, n, s, t: (p, n, s[:-1], t), "uvs"),
    (lambda p, n, s, t: (p, n, s, t.astype(float)), "integer triangles"),
    (lambda p, n, s, t: (p, n, s, t + 100), "must lie in"),
    (lambda p, n, s, t: (p, n * np.nan, s, t), "finite normals"),
])
def test_bad_input_is_refused(change, message):
    with pytest.raises(BadDataError, match=message):
        mikktspace_tangents(*change(*quad_grid(2, 2)))


def textured_mesh(texcoord: int = 0, normals: bool = True) -> SkinnedMesh:
    points, normal_values, st, triangles = quad_grid(4, 2, mirror_at=2)
    material = MaterialData(name="skin", normal_texture=TextureData(file="./textures/n.png", texcoord=texcoord))
    return SkinnedMesh(name="grid", points=points, normals=normal_values if normals else None, triangles=triangles,
                       joint_indices=np.zeros((len(points), 1), dtype=np.int64), joint_weights=np.ones((len(points), 1)),
                       uvs=st, materials=(material,))


def test_mesh_tangents_only_where_a_normal_map_needs_them():
    assert normal_map_uv_set(textured_mesh()) == 0
    assert normal_map_uv_set(textured_mesh(normals=False)) is None
    assert normal_map_uv_set(textured_mesh(texcoord=1)) is None  # no second UV set
    plain = SkinnedMesh(name="plain", points=np.zeros((3, 3)), normals=np.zeros((3, 3)), triangles=np.array([[0, 1, 2]]),
                        joint_indices=np.zeros((3, 1), dtype=np.int64), joint_weights=np.ones((3, 1)), uvs=np.zeros((3, 2)))
    assert mesh_with_tangents(plain) == (plain, None)
    mesh = textured_mesh()
    split, tangents = mesh_with_tangents(mesh)
    assert split.vertex_count == mesh.vertex_count + 3 == len(tangents)
    assert np.array_equal(split.points[split.triangles], mesh.points[mesh.triangles])
    assert split.joint_weights.shape == (split.vertex_count, 1)


@requires_tool("mikktspace")
def test_random_surface_matches_the_reference(tmp_path):
    rng = np.random.default_rng(11)
    points, normals, st, triangles = quad_grid(12, 9)
    # A bumpy, stretched sheet with smooth normals and a distorted UV layout.
    points[:, 2] = 0.3 * np.sin(points[:, 0]) * np.cos(0.7 * points[:, 1])
    points += rng.normal(scale=0.05, size=points.shape)
    normals = np.column_stack((-0.3 * np.cos(points[:, 0]) * np.cos(0.7 * points[:, 1]),
                               0.21 * np.sin(points[:, 0]) * np.sin(0.7 * points[:, 1]), np.ones(len(points))))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    st = st + rng.normal(scale=0.004, size=st.shape)
    tangents, signs, _ = corner_tangents(points.astype(np.float32), normals.astype(np.float32), st.astype(np.float32), triangles)
    reference = reference_tangents(points, normals, st, triangles, tmp_path)
    angle = np.degrees(np.arccos(np.clip(np.sum(tangents.reshape(-1, 3) * reference[:, :3], axis=1), -1.0, 1.0)))
    assert angle.max() < 0.1
    assert np.array_equal(signs.reshape(-1), reference[:, 3])


@requires_tool("mikktspace")
def test_valid_character_meshes_match_the_reference(tmp_path):
    from vrz_cli.io.gltf.character import read_character

    character = read_character(require_data(DATA_ROOT / "valid" / "Asian_F_1_Casual.glb"))
    corners = 0
    for mesh in character.meshes:
        normals = mesh.normals / np.linalg.norm(mesh.normals, axis=1, keepdims=True)
        points, normals, st = (np.asarray(a, np.float32).astype(np.float64) for a in (mesh.points, normals, mesh.uvs))
        tangents, signs, _ = corner_tangents(points, normals, st, mesh.triangles)
        reference = reference_tangents(points, normals, st, mesh.triangles, tmp_path)
        angle = np.degrees(np.arccos(np.clip(np.sum(tangents.reshape(-1, 3) * reference[:, :3], axis=1), -1.0, 1.0)))
        # Measured: median 0.00°, 99th percentile 0.03°, and 0.03 % of corners
        # (where the reference splits a vertex fan this module keeps whole) more than 1° off.
        assert np.percentile(angle, 99) < 0.1, mesh.name
        assert np.mean(angle > 1.0) < 0.001, mesh.name
        assert np.mean(signs.reshape(-1) == reference[:, 3]) > 0.999, mesh.name
        corners += len(angle)
    assert corners == 3 * 58724

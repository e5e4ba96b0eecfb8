"""Linear blend skinning and blend shapes against USD's own UsdSkel.BakeSkinning and the glTF definition."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vrz_cli.core import quat
from vrz_cli.core import skeleton
from vrz_cli.core import skinning
from vrz_cli.errors import BadDataError
from vrz_cli.io.gltf.read import accessor_array, read_gltf

DATA_ROOT = Path(os.environ.get("VRZ_TEST_DATA", "/work/shared/data")) / "gltf"
SLOW_MACHINE = settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])


# ---------------------------------------------------------------------------
# UsdSkel as the oracle


def as_float32(values: np.ndarray) -> np.ndarray:
    return np.asarray(values, dtype=np.float32).astype(np.float64)


def bake_with_usdskel(
    joint_paths: list[str],
    bind_world: np.ndarray,
    rest_local: np.ndarray,
    translations: np.ndarray,
    rotations: np.ndarray,
    scales: np.ndarray,
    points: np.ndarray,
    normals: np.ndarray,
    joint_indices: np.ndarray,
    joint_weights: np.ndarray,
    *,
    geom_bind: np.ndarray | None = None,
    blend_shapes: list[tuple[np.ndarray | None, np.ndarray]] | None = None,
    blend_weights: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Skinned points and normals (F, V, 3) computed by ``UsdSkel.BakeSkinning`` on an in-memory stage.

    Matrices are vrz column-vector arrays; they are transposed into USD's
    row-vector ``Gf.Matrix4d``. Quaternions are x, y, z, w, the memory layout
    ``Vt.QuatfArray.FromNumpy`` reads.
    """
    from pxr import Gf, Usd, UsdGeom, UsdSkel, Vt

    frames = len(translations)
    stage = Usd.Stage.CreateInMemory()
    root = UsdSkel.Root.Define(stage, "/Root")
    skel = UsdSkel.Skeleton.Define(stage, "/Root/Skel")
    skel.CreateJointsAttr(joint_paths)
    skel.CreateBindTransformsAttr(Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(bind_world.transpose(0, 2, 1))))
    skel.CreateRestTransformsAttr(Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(rest_local.transpose(0, 2, 1))))
    animation = UsdSkel.Animation.Define(stage, "/Root/Skel/Anim")
    animation.CreateJointsAttr(joint_paths)
    translation_attr = animation.CreateTranslationsAttr()
    rotation_attr = animation.CreateRotationsAttr()
    scale_attr = animation.CreateScalesAttr()
    shape_names = [f"shape{index}" for index in range(len(blend_shapes or []))]
    if blend_shapes:
        animation.CreateBlendShapesAttr(shape_names)
        weight_attr = animation.CreateBlendShapeWeightsAttr()
    for frame in range(frames):
        translation_attr.Set(Vt.Vec3fArray.FromNumpy(translations[frame].astype(np.float32)), frame)
        rotation_attr.Set(Vt.QuatfArray.FromNumpy(rotations[frame].astype(np.float32)), frame)
        scale_attr.Set(Vt.Vec3hArray.FromNumpy(scales[frame].astype(np.float16)), frame)
        if blend_shapes:
            weight_attr.Set(Vt.FloatArray.FromNumpy(blend_weights[frame].astype(np.float32)), frame)
    UsdSkel.BindingAPI.Apply(skel.GetPrim()).CreateAnimationSourceRel().SetTargets([animation.GetPath()])
    mesh = UsdGeom.Mesh.Define(stage, "/Root/Mesh")
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
    mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(normals.astype(np.float32)))
    mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    mesh.CreateFaceVertexCountsAttr([3] * (len(points) // 3))
    mesh.CreateFaceVertexIndicesAttr(list(range(3 * (len(points) // 3))))
    binding = UsdSkel.BindingAPI.Apply(mesh.GetPrim())
    binding.CreateSkeletonRel().SetTargets([skel.GetPath()])
    influences = joint_indices.shape[1]
    binding.CreateJointIndicesPrimvar(False, influences).Set(Vt.IntArray.FromNumpy(joint_indices.ravel().astype(np.int32)))
    binding.CreateJointWeightsPrimvar(False, influences).Set(Vt.FloatArray.FromNumpy(joint_weights.ravel().astype(np.float32)))
    if geom_bind is not None:
        binding.CreateGeomBindTransformAttr(Gf.Matrix4d(*geom_bind.T.ravel().tolist()))
    if blend_shapes:
        binding.CreateBlendShapesAttr(shape_names)
        targets = []
        for name, (point_indices, offsets) in zip(shape_names, blend_shapes):
            shape = UsdSkel.BlendShape.Define(stage, f"/Root/Mesh/{name}")
            shape.CreateOffsetsAttr(Vt.Vec3fArray.FromNumpy(offsets.astype(np.float32)))
            if point_indices is not None:
                shape.CreatePointIndicesAttr(Vt.IntArray.FromNumpy(point_indices.astype(np.int32)))
            targets.append(shape.GetPath())
        binding.CreateBlendShapeTargetsRel().SetTargets(targets)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(frames - 1)
    assert UsdSkel.BakeSkinning(root, Gf.Interval(0, frames - 1))
    baked_points = np.array([np.array(mesh.GetPointsAttr().Get(frame), dtype=np.float64) for frame in range(frames)])
    baked_normals = np.array([np.array(mesh.GetNormalsAttr().Get(frame), dtype=np.float64) for frame in range(frames)])
    return baked_points, baked_normals


def random_rig(seed: int, frames: int = 4, vertices: int = 60, influences: int = 3):
    """A 5-joint tree, a random pose sequence with non-uniform scale, and random skin data."""
    rng = np.random.default_rng(seed)
    parents = np.array([-1, 0, 1, 1, 3])
    paths = ["hips", "hips/spine", "hips/spine/l_arm", "hips/spine/r_arm", "hips/spine/r_arm/hand"]
    rest_translations = np.array([[0.0, 1.0, 0.0], [0.0, 0.4, 0.0], [0.3, 0.3, 0.0], [-0.3, 0.3, 0.0], [-0.3, 0.0, 0.1]])
    rest_rotations = quat.normalize(rng.normal(size=(5, 4)) * 0.1 + quat.IDENTITY)
    rest_local = skeleton.trs_matrices(rest_translations, rest_rotations)
    bind_world = skeleton.local_to_world_matrices(parents, rest_local)
    translations = as_float32(rest_translations + rng.normal(size=(frames, 5, 3)) * 0.05)
    rotations = as_float32(quat.normalize(rng.normal(size=(frames, 5, 4)) * 0.4 + quat.IDENTITY))
    scales = np.ones((frames, 5, 3))
    scales[:, 3] = 1.0 + rng.random((frames, 3)) * 0.5  # non-uniform, inherited by the hand
    scales = np.asarray(scales, dtype=np.float16).astype(np.float64)
    points = as_float32(rng.normal(size=(vertices, 3)) * 0.4 + [0.0, 1.4, 0.0])
    normals = as_float32(rng.normal(size=(vertices, 3)))
    normals = as_float32(normals / np.linalg.norm(normals, axis=1, keepdims=True))
    joint_indices = rng.integers(0, 5, (vertices, influences))
    joint_weights = rng.random((vertices, influences))
    joint_weights = as_float32(joint_weights / joint_weights.sum(axis=1, keepdims=True))
    return parents, paths, rest_local, bind_world, translations, rotations, scales, points, normals, joint_indices, joint_weights


def posed_skinning_matrices(parents, bind_world, translations, rotations, scales) -> np.ndarray:
    joint_world = skeleton.local_to_world_matrices(parents, skeleton.trs_matrices(translations, rotations, scales))
    return skinning.skinning_matrices(joint_world, np.linalg.inv(bind_world))


def model_size(points: np.ndarray) -> float:
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


# ---------------------------------------------------------------------------
# Against UsdSkel.BakeSkinning


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_points_and_normals_match_usdskel_bake(seed):
    parents, paths, rest_local, bind_world, translations, rotations, scales, points, normals, indices, weights = random_rig(seed)
    geom_bind = skeleton.trs_matrices(np.array([0.05, -0.1, 0.02]), quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), 0.4), np.full(3, 1.2))
    # Frame 0 is the bind pose itself.
    translations[0] = as_float32(rest_local[:, :3, 3])
    rotations[0] = as_float32(quat.from_matrix(rest_local[:, :3, :3]))
    scales[0] = 1.0
    expected_points, expected_normals = bake_with_usdskel(
        paths, bind_world, rest_local, translations, rotations, scales, points, normals, indices, weights, geom_bind=geom_bind
    )
    matrices = posed_skinning_matrices(parents, bind_world, translations, rotations, scales)
    ours = skinning.skin_points(points, indices, weights, matrices, geom_bind)
    tolerance = 1e-5 * model_size(expected_points[0])
    assert ours.shape == expected_points.shape
    assert np.abs(ours - expected_points).max() < tolerance
    at_bind = points @ geom_bind[:3, :3].T + geom_bind[:3, 3]
    assert np.abs(ours[0] - at_bind).max() < tolerance
    ours_normals = skinning.skin_normals(normals, indices, weights, matrices, geom_bind)
    assert np.abs(ours_normals - expected_normals).max() < 1e-5


def test_blend_shapes_then_skinning_match_usdskel_bake():
    parents, paths, rest_local, bind_world, translations, rotations, scales, points, normals, indices, weights = random_rig(5, frames=3)
    rng = np.random.default_rng(11)
    vertex_count = len(points)
    sparse_points = np.sort(rng.choice(vertex_count, 20, replace=False))
    shapes = [
        (None, as_float32(rng.normal(size=(vertex_count, 3)) * 0.05)),
        (sparse_points, as_float32(rng.normal(size=(20, 3)) * 0.1)),
    ]
    blend_weights = as_float32(np.array([[0.0, 0.0], [1.0, 0.5], [-0.3, 1.4]]))
    expected_points, _ = bake_with_usdskel(
        paths, bind_world, rest_local, translations, rotations, scales, points, normals, indices, weights,
        blend_shapes=shapes, blend_weights=blend_weights,
    )
    shaped = skinning.apply_blend_shapes(points, shapes, blend_weights)
    matrices = posed_skinning_matrices(parents, bind_world, translations, rotations, scales)
    ours = np.stack([skinning.skin_points(shaped[frame], indices, weights, matrices[frame]) for frame in range(3)])
    assert np.abs(ours - expected_points).max() < 1e-5 * model_size(expected_points[0])


def cesium_rig():
    """CesiumMan's real skin: 19 joints, 3273 vertices, its inverse bind matrices and weights.

    Joints are reordered parents first; the root joint's local transform
    includes its ancestors (the Z-up to Y-up node), so skel space is glTF
    world space.
    """
    doc = read_gltf(DATA_ROOT / "khronos" / "CesiumMan.glb")
    nodes = doc.json["nodes"]
    node_parent = {child: index for index, node in enumerate(nodes) for child in node.get("children", [])}
    skin = doc.json["skins"][0]
    joints = skin["joints"]

    def depth(node: int) -> int:
        return 0 if node not in node_parent else 1 + depth(node_parent[node])

    order = sorted(range(len(joints)), key=lambda slot: (depth(joints[slot]), slot))
    ordered = [joints[slot] for slot in order]
    position = {node: index for index, node in enumerate(ordered)}
    parents = np.array([position.get(node_parent.get(node), -1) for node in ordered])

    def trs(node: dict) -> np.ndarray:
        if "matrix" in node:
            return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T
        return skeleton.trs_matrices(
            np.array(node.get("translation", [0.0, 0.0, 0.0])), np.array(node.get("rotation", [0.0, 0.0, 0.0, 1.0])), np.array(node.get("scale", [1.0, 1.0, 1.0]))
        )

    local = np.stack([trs(nodes[node]) for node in ordered])
    for index, node in enumerate(ordered):
        if parents[index] < 0:
            ancestor = node_parent.get(node)
            while ancestor is not None:
                local[index] = trs(nodes[ancestor]) @ local[index]
                ancestor = node_parent.get(ancestor)
    names = [f"joint{node}" for node in ordered]
    paths: list[str] = []
    for index, name in enumerate(names):
        paths.append(name if parents[index] < 0 else f"{paths[parents[index]]}/{name}")
    inverse_bind = accessor_array(doc, skin["inverseBindMatrices"])[order].astype(np.float64)
    primitive = doc.json["meshes"][0]["primitives"][0]
    remap = np.argsort(order)
    joint_indices = remap[accessor_array(doc, primitive["attributes"]["JOINTS_0"]).astype(np.int64)]
    weights = accessor_array(doc, primitive["attributes"]["WEIGHTS_0"]).astype(np.float64)
    points = accessor_array(doc, primitive["attributes"]["POSITION"]).astype(np.float64)
    normals = accessor_array(doc, primitive["attributes"]["NORMAL"]).astype(np.float64)
    return parents, paths, local, inverse_bind, joint_indices, weights, points, normals


def test_real_character_matches_usdskel_and_the_gltf_definition():
    parents, paths, local, inverse_bind, raw_indices, raw_weights, points, normals = cesium_rig()
    indices, weights = skinning.normalize_influences(raw_indices, raw_weights, max_influences=4)
    rng = np.random.default_rng(4)
    frames = 3
    translations = as_float32(np.broadcast_to(local[:, :3, 3], (frames, *local[:, :3, 3].shape)))
    scale = np.linalg.norm(local[:, :3, :3], axis=1)
    rest_rotations = quat.from_matrix(local[:, :3, :3] / scale[:, None, :])
    wobble = quat.normalize(rng.normal(size=(frames, len(paths), 4)) * 0.15 + quat.IDENTITY)
    wobble[0] = quat.IDENTITY
    rotations = as_float32(quat.normalize(quat.multiply(rest_rotations, wobble)))
    scales = np.broadcast_to(np.asarray(scale, dtype=np.float16).astype(np.float64), (frames, len(paths), 3)).copy()
    rest_local = skeleton.trs_matrices(translations[0], rotations[0], scales[0])
    bind_world = np.linalg.inv(inverse_bind)
    expected_points, _ = bake_with_usdskel(paths, bind_world, rest_local, translations, rotations, scales, points, normals, indices, weights)
    joint_world = skeleton.local_to_world_matrices(parents, skeleton.trs_matrices(translations, rotations, scales))
    matrices = skinning.skinning_matrices(joint_world, inverse_bind)
    ours = skinning.skin_points(points, indices, weights, matrices)
    size = model_size(expected_points[0])
    assert 1.0 < size < 3.0  # a person, in metres
    assert np.abs(ours - expected_points).max() < 1e-5 * size
    assert np.abs(ours[1] - ours[0]).max() > 0.01 * size  # the pose really moved the mesh
    # The glTF definition, written out per vertex for a sample of vertices.
    for vertex in rng.choice(len(points), 40, replace=False):
        homogeneous = np.append(points[vertex], 1.0)
        direct = sum(
            weights[vertex, slot] * (joint_world[2, indices[vertex, slot]] @ inverse_bind[indices[vertex, slot]] @ homogeneous)
            for slot in range(indices.shape[1])
        )
        assert np.allclose(ours[2, vertex], direct[:3], atol=1e-12)


# ---------------------------------------------------------------------------
# The glTF definition on random data


@SLOW_MACHINE
@given(vertices=st.integers(1, 30), joints=st.integers(1, 6), influences=st.integers(1, 5), frames=st.integers(1, 4), seed=st.integers(0, 2**32 - 1))
def test_skin_points_is_the_weighted_sum_of_transformed_points(vertices, joints, influences, frames, seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(vertices, 3))
    indices = rng.integers(0, joints, (vertices, influences))
    weights = rng.random((vertices, influences))
    joint_world = skeleton.trs_matrices(rng.normal(size=(frames, joints, 3)), quat.normalize(rng.normal(size=(frames, joints, 4))), rng.uniform(0.5, 2.0, (frames, joints, 3)))
    inverse_bind = np.linalg.inv(skeleton.trs_matrices(rng.normal(size=(joints, 3)), quat.normalize(rng.normal(size=(joints, 4)))))
    matrices = skinning.skinning_matrices(joint_world, inverse_bind)
    ours = skinning.skin_points(points, indices, weights, matrices)
    assert ours.shape == (frames, vertices, 3)
    for frame in range(frames):
        for vertex in range(vertices):
            expected = np.zeros(4)
            for slot in range(influences):
                joint = indices[vertex, slot]
                expected += weights[vertex, slot] * (joint_world[frame, joint] @ inverse_bind[joint] @ np.append(points[vertex], 1.0))
            assert np.allclose(ours[frame, vertex], expected[:3], atol=1e-9)
    single = skinning.skin_points(points, indices, weights, matrices[0])
    assert single.shape == (vertices, 3) and np.allclose(single, ours[0])


def test_bind_pose_gives_identity_skinning_matrices():
    rng = np.random.default_rng(2)
    bind_world = skeleton.trs_matrices(rng.normal(size=(7, 3)), quat.normalize(rng.normal(size=(7, 4))))
    matrices = skinning.skinning_matrices(bind_world[None], np.linalg.inv(bind_world))
    assert np.allclose(matrices, np.eye(4), atol=1e-12)


def test_skinning_input_errors():
    points = np.zeros((3, 3))
    matrices = np.broadcast_to(np.eye(4), (2, 4, 4))
    with pytest.raises(BadDataError, match="out of range"):
        skinning.skin_points(points, np.array([[0], [1], [2]]), np.ones((3, 1)), matrices)
    with pytest.raises(BadDataError, match="must both be"):
        skinning.skin_points(points, np.zeros((2, 1), int), np.ones((2, 1)), matrices)
    with pytest.raises(BadDataError, match="inverse bind"):
        skinning.skinning_matrices(np.zeros((3, 4, 4)), np.zeros((2, 4, 4)))
    # Zero-weight slots may hold any index, as UsdSkel and glTF allow.
    moved = skinning.skin_points(points + 1.0, np.array([[0, 99]] * 3), np.array([[1.0, 0.0]] * 3), matrices)
    assert np.allclose(moved, 1.0)


# ---------------------------------------------------------------------------
# Blend shapes


def test_blend_shapes_against_a_direct_loop():
    rng = np.random.default_rng(8)
    points = rng.normal(size=(12, 3))
    offsets = rng.normal(size=(4, 12, 3))
    weights = rng.normal(size=(5, 4))
    ours = skinning.apply_blend_shapes(points, offsets, weights)
    for frame in range(5):
        expected = points.copy()
        for shape in range(4):
            expected = expected + weights[frame, shape] * offsets[shape]
        assert np.allclose(ours[frame], expected, atol=1e-12)
    sparse = [(np.flatnonzero(np.abs(offset[:, 0]) > 0.5), offset[np.abs(offset[:, 0]) > 0.5]) for offset in offsets]
    dense_again = skinning.dense_blend_shape_offsets(sparse, 12)
    assert np.allclose(skinning.apply_blend_shapes(points, sparse, weights), skinning.apply_blend_shapes(points, dense_again, weights))
    assert np.allclose(skinning.apply_blend_shapes(points, offsets, weights[2]), ours[2])
    with pytest.raises(BadDataError, match="weights must be"):
        skinning.apply_blend_shapes(points, offsets, np.zeros((2, 3)))
    with pytest.raises(BadDataError, match="outside"):
        skinning.apply_blend_shapes(points, [(np.array([12]), np.zeros((1, 3)))], np.zeros((1, 1)))


# ---------------------------------------------------------------------------
# Influences


def test_normalize_influences_merges_sorts_cuts_and_renormalises(caplog):
    joints_0 = np.array([[3, 1, 2, 0], [5, 5, 0, 0], [0, 0, 0, 0]])
    weights_0 = np.array([[0.1, 0.4, 0.0, 0.2], [0.25, 0.25, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    joints_1 = np.array([[7, 8, 0, 0], [6, 0, 0, 0], [0, 0, 0, 0]])
    weights_1 = np.array([[0.2, 0.05, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    with caplog.at_level(logging.WARNING, logger="vrz_cli.core.skinning"):
        indices, weights = skinning.normalize_influences([joints_0, joints_1], [weights_0, weights_1], max_influences=3)
    assert indices.dtype == np.int32 and weights.dtype == np.float32 and indices.shape == (3, 3)
    # Row 0: 1 (0.4), then 0 and 7 tie at 0.2 (lower joint first), 3 and 8 dropped.
    assert indices[0].tolist() == [1, 0, 7]
    assert np.allclose(weights[0], np.array([0.4, 0.2, 0.2]) / 0.8)
    # Row 1: the repeated joint 5 is summed.
    assert indices[1].tolist() == [5, 6, 0] and np.allclose(weights[1], [0.5, 0.5, 0.0])
    assert weights[2].tolist() == [0.0, 0.0, 0.0]
    messages = " ".join(record.getMessage() for record in caplog.records)
    assert "do not sum to 1" in messages and "no joint weight" in messages
    with pytest.raises(BadDataError, match="negative"):
        skinning.normalize_influences(np.array([[0, 1]]), np.array([[1.5, -0.5]]))


@SLOW_MACHINE
@given(vertices=st.integers(1, 40), slots=st.integers(1, 10), joints=st.integers(1, 12), limit=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_normalized_influences_properties(vertices, slots, joints, limit, seed):
    rng = np.random.default_rng(seed)
    indices = rng.integers(0, joints, (vertices, slots))
    weights = np.where(rng.random((vertices, slots)) < 0.3, 0.0, rng.random((vertices, slots)))
    new_indices, new_weights = skinning.normalize_influences(indices, weights, max_influences=limit)
    assert new_indices.shape[1] <= limit and new_indices.shape == new_weights.shape
    has_weight = weights.sum(axis=1) > 0.0
    assert np.allclose(new_weights.sum(axis=1)[has_weight], 1.0, atol=1e-6)
    assert np.all(np.diff(new_weights, axis=1) <= 1e-7)  # strongest first
    for row in range(vertices):
        used = new_indices[row][new_weights[row] > 0.0]
        assert len(set(used.tolist())) == len(used)  # no joint twice
        totals = np.bincount(indices[row], weights=weights[row], minlength=joints)
        strongest = np.sort(totals)[::-1][: len(used)]
        if has_weight[row]:
            assert np.allclose(np.sort(totals[used])[::-1], strongest)  # the strongest joints were kept
    again_indices, again_weights = skinning.normalize_influences(new_indices, new_weights, max_influences=limit)
    assert np.array_equal(again_indices, new_indices) and np.allclose(again_weights, new_weights, atol=1e-6)


def test_normalize_influences_agrees_with_usdskel_sort_and_normalize():
    from pxr import UsdSkel, Vt

    rng = np.random.default_rng(9)
    vertices, slots = 50, 6
    indices = np.stack([rng.choice(20, slots, replace=False) for _ in range(vertices)])
    weights = rng.random((vertices, slots)).astype(np.float32)
    usd_indices = Vt.IntArray.FromNumpy(indices.ravel().astype(np.int32))
    usd_weights = Vt.FloatArray.FromNumpy(weights.ravel())
    assert UsdSkel.SortInfluences(usd_indices, usd_weights, slots)
    assert UsdSkel.NormalizeWeights(usd_weights, slots)
    ours_indices, ours_weights = skinning.normalize_influences(indices, weights.astype(np.float64), max_influences=slots)
    assert np.array_equal(ours_indices.ravel(), np.array(usd_indices))
    assert np.allclose(ours_weights.ravel(), np.array(usd_weights), atol=1e-6)


def test_cesium_man_weights_are_renormalised(caplog):
    doc = read_gltf(DATA_ROOT / "khronos" / "CesiumMan.glb")
    attributes = doc.json["meshes"][0]["primitives"][0]["attributes"]
    raw_weights = accessor_array(doc, attributes["WEIGHTS_0"]).astype(np.float64)
    with caplog.at_level(logging.WARNING, logger="vrz_cli.core.skinning"):
        indices, weights = skinning.normalize_influences(accessor_array(doc, attributes["JOINTS_0"]), raw_weights)
    off = int(np.count_nonzero(np.abs(raw_weights.sum(axis=1) - 1.0) > skinning.WEIGHT_SUM_TOLERANCE))
    assert off > 0 and f"{off} of {len(raw_weights)} vertices" in caplog.text
    assert np.allclose(weights.sum(axis=1), 1.0, atol=1e-6)
    assert indices.max() < len(doc.json["skins"][0]["joints"])

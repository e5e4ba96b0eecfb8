"""The parametric head of vrz_cli.speech.face: geometry only (no USD)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.speech import face


def test_generated_head_is_a_closed_symmetric_surface():
    import trimesh

    head = face.head_frame(np.zeros(3), np.array([0.0, 0.146, 0.015]))
    mesh = face.build_face(head, 4)
    shape = trimesh.Trimesh(mesh.points, mesh.triangles, process=False)
    assert shape.is_watertight and shape.is_winding_consistent
    assert face.signed_volume(mesh.points, mesh.triangles) > 0
    assert mesh.blend_shape_names == face.FACE_BLEND_SHAPES
    assert np.all(mesh.joint_indices == 4) and np.all(mesh.joint_weights == 1.0)
    # Mirror symmetry about the mid-sagittal plane (x = 0 here), for the neutral face and every shape.
    mirrored = mesh.points * np.array([-1.0, 1.0, 1.0])
    order = np.lexsort(np.round(mesh.points, 9).T)
    mirror_order = np.lexsort(np.round(mirrored, 9).T)
    np.testing.assert_allclose(mesh.points[order], mirrored[mirror_order], atol=1e-9)
    for name in mesh.blend_shape_names:
        moved = mesh.points + mesh.blend_shapes.offsets_of(name)
        assert np.abs(mesh.blend_shapes.offsets_of(name)).max() > 1e-3 * head.semi_axes.max(), name
        flipped = moved * np.array([-1.0, 1.0, 1.0])
        np.testing.assert_allclose(np.sort(moved[:, 0]), np.sort(-flipped[:, 0]), atol=1e-9)
    # Proportions of an adult head on H-Anim's skull bone; the crown at the tip.
    extent = mesh.points.max(axis=0) - mesh.points.min(axis=0)
    assert 0.13 < extent[0] < 0.17 and 0.2 < extent[1] < 0.25 and 0.17 < extent[2] < 0.23
    assert mesh.points[:, 1].max() == pytest.approx(0.146, abs=0.005)
    # Opening the jaw lowers the chin by a centimetre or more; closing the lips leaves it.
    local = (mesh.points - head.centre) @ head.basis.T / head.semi_axes
    below_lips = np.arcsin(np.clip(local[:, 1] / np.linalg.norm(local, axis=1), -1, 1)) < -0.65
    chin = (np.abs(local[:, 0]) < 1e-9) & (local[:, 2] > 0.5) & below_lips
    assert chin.sum() >= 2
    assert mesh.blend_shapes.offsets_of("jawOpen")[chin, 1].max() < -0.01
    assert np.abs(mesh.blend_shapes.offsets_of("mouthClose")[chin]).max() < 0.001


@settings(max_examples=40, deadline=None)
@given(
    length=st.floats(0.05, 2.0),
    tilt=st.floats(-0.5, 0.5),
    cloud=st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.0, 2.5), st.floats(-1.5, 1.5)), min_size=1, max_size=30),
    up_axis=st.sampled_from(["Y", "Z"]),
)
def test_head_frame_encloses_the_given_points(length, tilt, cloud, up_axis):
    up = np.array([0.0, 1.0, 0.0]) if up_axis == "Y" else np.array([0.0, 0.0, 1.0])
    side = np.array([1.0, 0.0, 0.0])
    base = np.array([0.3, -0.2, 0.7])
    tip = base + length * (np.cos(tilt) * up + np.sin(tilt) * side)
    points = base + length * np.array(cloud)
    head = face.head_frame(base, tip, up_axis=up_axis, enclose_points=points)
    basis = head.basis
    np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-9)
    assert np.linalg.det(basis) == pytest.approx(1.0)
    local = (points - head.centre) @ basis.T / head.semi_axes
    assert np.all(np.linalg.norm(local, axis=1) <= 1.0 / 1.04 + 1e-9)
    plain = face.head_frame(base, tip, up_axis=up_axis)
    assert np.all(head.semi_axes >= plain.semi_axes - 1e-12)


def test_head_joint_is_skullbase_else_the_highest_end_joint():
    parents = np.array([-1, 0, 1, 2, 1, 1])
    positions = np.array([[0, 0, 0], [0, 1, 0], [0, 1.5, 0], [0, 1.7, 0], [0.5, 1.2, 0], [-0.5, 1.9, 0.0]])
    assert face.find_head_joint(parents, positions, ["", "", "skullbase", "", "", ""]) == 2
    assert face.find_head_joint(parents, positions) == 5
    assert face.find_head_joint(parents, positions[:, [0, 2, 1]], up_axis="Z") == 5
    base, tip = face.head_bone(2, parents, positions, tips=[(2, np.array([0, 1.8, 0.02]), "skull_tip")])
    np.testing.assert_allclose(tip, [0, 1.8, 0.02])
    _, tip = face.head_bone(2, parents, positions)
    np.testing.assert_allclose(tip, positions[3], err_msg="the child pointing up")
    _, tip = face.head_bone(5, parents, positions)
    assert tip[1] > positions[5][1] and np.linalg.norm(tip - positions[5]) == pytest.approx(0.084 * 1.9)

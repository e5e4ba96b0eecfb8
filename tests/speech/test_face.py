"""The parametric head of vrz_cli.speech.face: geometry only (no USD)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.core import head as head_geometry
from vrz_cli.speech import face


def _adult_head(options=None):
    head = face.head_frame(np.zeros(3), np.array([0.0, 0.146, 0.015]))
    return head, face.build_face(head, 4, options)


def _first_hit_material(mesh, points, origins, directions):
    """The material slot of the first triangle each ray (skel space) hits, -1 for a miss (Möller–Trumbore)."""
    a, b, c = (points[mesh.triangles[:, k]] for k in range(3))
    edge1, edge2 = b - a, c - a
    found = []
    for origin, direction in zip(np.asarray(origins, float), np.asarray(directions, float)):
        p = np.cross(direction, edge2)
        det = np.einsum("ij,ij->i", edge1, p)
        ok = np.abs(det) > 1e-15
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        t_vec = origin - a
        u = np.einsum("ij,ij->i", t_vec, p) * inv
        q = np.cross(t_vec, edge1)
        v = (q @ direction) * inv
        t = np.einsum("ij,ij->i", edge2, q) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        found.append(int(mesh.face_materials[np.flatnonzero(hit)[np.argmin(t[hit])]]) if hit.any() else -1)
    return np.array(found)


def _slot(name):
    return head_geometry.MATERIAL_NAMES.index(name)


def test_generated_head_is_closed_symmetric_parts():
    import trimesh

    head, mesh = _adult_head()
    shape = trimesh.Trimesh(mesh.points, mesh.triangles, process=False)
    assert shape.is_watertight and shape.is_winding_consistent
    # Skin with its mouth cavity, two rows of teeth, the tongue, two eyes and two ears: each closed and wound outwards.
    parts = shape.split(only_watertight=False)
    assert len(parts) == 8 and all(part.is_watertight and part.volume > 0 for part in parts)
    assert face.signed_volume(mesh.points, mesh.triangles) > 0
    assert mesh.blend_shape_names == face.FACE_BLEND_SHAPES
    assert np.all(mesh.joint_indices == 4) and np.all(mesh.joint_weights == 1.0)
    assert [material.name for material in mesh.materials] == [f"SpeechFace_{name}" for name in head_geometry.MATERIAL_NAMES]
    assert set(np.unique(mesh.face_materials)) == set(range(len(head_geometry.MATERIAL_NAMES)))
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


def test_lips_meet_at_rest_and_open_onto_the_mouth():
    head, mesh = _adult_head()
    rounded = np.round(mesh.points, 12)
    _, inverse, counts = np.unique(rounded, axis=0, return_inverse=True, return_counts=True)
    # The slit: pairs of vertices (upper and lower lip) on one point, across the mouth.
    doubled = mesh.points[counts[inverse.reshape(-1)] == 2]
    assert len(doubled) >= 2 * 5
    assert np.ptp(doubled[:, 0]) > 0.035 and np.ptp(doubled[:, 1]) < 0.004
    mouth = np.array([0.0, doubled[:, 1].mean(), doubled[:, 2].max()])
    # Rays from a camera in front, through the middle of the mouth and a few millimetres around it.
    spots = mouth + np.array([[0.0, dy, 0.0] for dy in (-0.004, -0.002, 0.0, 0.002, 0.004)])
    origins = spots + np.array([0.0, 0.0, 0.5])
    directions = np.tile([0.0, 0.0, -1.0], (len(spots), 1))
    at_rest = _first_hit_material(mesh, mesh.points, origins, directions)
    assert set(at_rest.tolist()) <= {_slot("lips"), _slot("skin")}, "a closed mouth shows only lips"
    inside = {_slot("mouth"), _slot("teeth"), _slot("tongue")}
    for name, weight in (("jawOpen", 0.8), ("mouthFunnel", 1.0), ("mouthStretch", 1.0), ("surprised", 1.0)):
        opened = mesh.points + weight * mesh.blend_shapes.offsets_of(name)
        seen = _first_hit_material(mesh, opened, origins, directions)
        assert inside & set(seen.tolist()), (name, seen)
    # Wide open, the upper teeth show below the upper lip.
    opened = mesh.points + mesh.blend_shapes.offsets_of("jawOpen")
    teeth_row = mouth + np.array([0.0, -0.002, 0.0])
    assert _first_hit_material(mesh, opened, (teeth_row + [0, 0, 0.5])[None], np.array([[0.0, 0.0, -1.0]]))[0] == _slot("teeth")
    # The jaw drops the lower lip by two centimetres or more; pressing the lips leaves the chin.
    lower_lip = np.flatnonzero(counts[inverse.reshape(-1)] == 2)
    drop = mesh.blend_shapes.offsets_of("jawOpen")[lower_lip, 1]
    assert drop.min() < -0.02 and np.sort(drop)[len(drop) // 2] == pytest.approx(0.0, abs=1e-12)
    local = (mesh.points - head.centre) @ head.basis.T / head.semi_axes
    below = np.flatnonzero((np.abs(local[:, 0]) < 1e-9) & (local[:, 1] < -0.65))
    chin = below[np.argsort(-local[below, 2])[:2]]  # the most forward points of the chin
    assert mesh.blend_shapes.offsets_of("jawOpen")[chin, 1].max() < -0.01
    assert np.abs(mesh.blend_shapes.offsets_of("mouthClose")[chin]).max() < 0.001


def test_eyes_show_and_blink_covers_them():
    head, mesh = _adult_head()
    eye_slots = {_slot("sclera"), _slot("iris"), _slot("pupil")}
    eyes = np.isin(mesh.face_materials, list(eye_slots))
    eye_points = mesh.points[np.unique(mesh.triangles[eyes])]
    centres = np.array([eye_points[eye_points[:, 0] > 0].mean(axis=0), eye_points[eye_points[:, 0] < 0].mean(axis=0)])
    radius = 0.5 * np.ptp(eye_points[eye_points[:, 0] > 0][:, 1])
    assert 0.009 < radius < 0.016, "an adult eyeball is about 12 mm in radius"
    origins = centres + np.array([0.0, 0.0, 0.5])
    directions = np.tile([0.0, 0.0, -1.0], (2, 1))
    assert _first_hit_material(mesh, mesh.points, origins, directions).tolist() == [_slot("pupil")] * 2
    closed = mesh.points + mesh.blend_shapes.offsets_of("blink")
    assert _first_hit_material(mesh, closed, origins, directions).tolist() == [_slot("skin")] * 2


def test_generated_head_is_deterministic_and_small_grids_work():
    _, first = _adult_head()
    _, second = _adult_head()
    assert first.points.tobytes() == second.points.tobytes()
    assert first.blend_shapes.offsets.tobytes() == second.blend_shapes.offsets.tobytes()
    import trimesh

    for segments, rings in ((8, 6), (12, 8), (48, 36)):
        _, small = _adult_head(face.FaceOptions(segments=segments, rings=rings))
        shape = trimesh.Trimesh(small.points, small.triangles, process=False)
        assert shape.is_watertight and shape.is_winding_consistent, (segments, rings)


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

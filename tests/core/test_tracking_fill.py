"""Leg fill of a tracked pose by the analytical two-bone IK: feet on the floor under the hips, knees forward."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import REPO
from vrz_cli.core import quat
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.core.tracking_fill import fill_legs
from vrz_cli.hanim.naming import resolve_naming
from vrz_cli.import_bvh import ImportBvhOptions, convert_bvh
from vrz_cli.io import bvh as bvh_codec
from vrz_cli.track import leg_chains


@pytest.fixture(scope="module")
def cmu():
    motion = convert_bvh(bvh_codec.read_bvh(REPO / "samples" / "bvh" / "walk_35_01.bvh"), ImportBvhOptions())
    naming = resolve_naming(motion.skeleton.source_names)
    return motion.skeleton, naming.hanim_joints


@pytest.mark.parametrize("yaw, tilt", [(0.0, 0.0), (90.0, 0.0), (-135.0, 10.0)])
def test_filled_legs_stand_on_the_floor_under_the_hips(cmu, yaw, tilt):
    skeleton, hanim = cmu
    legs = leg_chains(hanim, skeleton.parents, [])
    assert len(legs) == 2
    root = 0
    local = np.broadcast_to(skeleton.rest_rotations, (1, *skeleton.rest_rotations.shape)).copy()
    turn = quat.multiply(quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(yaw)),
                         quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), np.radians(tilt)))
    local[0, root] = quat.multiply(turn, local[0, root])
    rotations, translations = fill_legs(skeleton.parents, skeleton.rest_translations, skeleton.rest_rotations,
                                        local, legs, root, pelvis_height=0.95)
    world, positions = forward_kinematics(skeleton.parents, rotations, translations)
    _, dress = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    floor = dress[0, :, 1].min()
    ankle_height = np.mean([dress[0, leg.ankle, 1] for leg in legs]) - floor
    heading = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(yaw))
    forward = quat.rotate(heading, np.array([0.0, 0.0, 1.0]))       # CMU faces +Z
    for leg in legs:
        ankle, knee, hip = positions[0, leg.ankle], positions[0, leg.knee], positions[0, leg.hip]
        assert ankle[1] == pytest.approx(ankle_height, abs=1e-6)
        # Under the hip's dresspose offset from the root, turned with the heading.
        offset = (dress[0, leg.hip] - dress[0, root]) * np.array([1, 0, 1])
        expected = positions[0, root] * np.array([1, 0, 1]) + quat.rotate(heading, offset)
        assert np.allclose(ankle[[0, 2]], expected[[0, 2]], atol=1e-6)
        # The knee bends forward: it is ahead of the hip–ankle line.
        along = ankle - hip
        bend = knee - hip - along * np.dot(knee - hip, along) / np.dot(along, along)
        assert np.dot(bend, forward) > 0.01
        assert abs(np.dot(bend, quat.rotate(heading, np.array([1.0, 0.0, 0.0])))) < 0.02
    # The upper body is untouched.
    untouched = [j for j in range(skeleton.joint_count) if j not in {l.hip for l in legs} | {l.knee for l in legs}
                 | {l.ankle for l in legs}]
    assert np.allclose(rotations[0, untouched], local[0, untouched])

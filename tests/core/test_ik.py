"""Tests for the inverse-kinematics library: analytical limbs, Jacobian solvers and CCD."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.io import bvh
from vrz_cli import hanim
from vrz_cli.core import ik
from vrz_cli.core.ik.jacobian import _jacobian_step
from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skeleton import Skeleton, forward_kinematics

BVH_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "bvh"

UPPER, LOWER, HAND = 0.3, 0.25, 0.08
BONE = np.array([0.0, -1.0, 0.0])
FORWARD = np.array([0.0, 0.0, 1.0])
ARM = ik.limb_chain(UPPER, LOWER, HAND)
WRIST_ARM = ik.limb_chain(UPPER, LOWER, 0.0)
# Joint-angle box for sampling reachable goals away from the limits and from
# the straight-elbow singularity: (shoulder XYZ, elbow X, wrist XYZ).
SAMPLE_LOWER = np.array([-1.0, -1.0, -1.0, 0.3, -1.0, -1.0, -1.0])
SAMPLE_UPPER = np.array([1.0, 1.0, 1.0, 2.4, 1.0, 1.0, 1.0])
ITERATIVE = ("dls", "pinv", "transpose", "ccd")


def solve(method, chain, goal_position, goal_rotation=None, **options):
    if method == "ccd":
        return ik.solve_ccd(chain, goal_position, goal_rotation, **options)
    return ik.solve_jacobian(chain, goal_position, goal_rotation, method=method, **options)


def sampled_goals(chain, count, seed):
    """Angles in the sampling box and the end-effector poses they give."""
    generator = np.random.default_rng(seed)
    angles = generator.uniform(SAMPLE_LOWER, SAMPLE_UPPER, (count, chain.dof_count))
    return angles, ik.forward(chain, angles)


def limb_fk(solution, root, upper, lower):
    """Elbow and wrist positions from a LimbSolution's world rotations."""
    elbow = root + np.asarray(upper)[..., None] * quat.rotate(solution.upper_rotation, BONE)
    wrist = elbow + np.asarray(lower)[..., None] * quat.rotate(solution.lower_rotation, BONE)
    return elbow, wrist


def same_rotation(a, b, atol):
    return np.all(np.abs(np.abs(np.sum(a * b, axis=-1)) - 1.0) <= atol)


def unit_length(q):
    return np.allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)


# ---------------------------------------------------------------------------
# Analytical limb: closed forms and singular cases


def planar_angles(goal_y, goal_z, upper, lower):
    """Law-of-cosines angles of a 2-link arm in the YZ plane: both bones along
    −Y at rest, rotating about +X, so a bone at angle φ points along (0, −cos φ, −sin φ)."""
    distance_squared = goal_y * goal_y + goal_z * goal_z
    elbow = math.acos((distance_squared - upper * upper - lower * lower) / (2.0 * upper * lower))
    direction = math.atan2(-goal_z, -goal_y)
    shoulder = direction - math.atan2(lower * math.sin(elbow), upper + lower * math.cos(elbow))
    return shoulder, elbow


PLANAR_GOALS = [(-0.35, -0.2), (-0.1, -0.3), (0.2, -0.25), (-0.45, 0.05)]


@pytest.mark.parametrize("goal_y, goal_z", PLANAR_GOALS)
def test_limb_matches_law_of_cosines_on_planar_arm(goal_y, goal_z):
    shoulder, elbow = planar_angles(goal_y, goal_z, 0.4, 0.3)
    # A positive bend about +X puts the elbow on the side n × X of the
    # root→goal axis n; a pole there selects the closed form's branch.
    axis = np.array([0.0, goal_y, goal_z]) / math.hypot(goal_y, goal_z)
    pole = np.cross(axis, [1.0, 0.0, 0.0])
    solution = ik.solve_limb(np.zeros(3), 0.4, 0.3, [0.0, goal_y, goal_z], pole_direction=pole)
    assert solution.hinge_angle == pytest.approx(elbow, abs=1e-12)
    assert same_rotation(solution.upper_rotation, quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), shoulder), 1e-12)
    np.testing.assert_allclose(solution.end_position, [0.0, goal_y, goal_z], atol=1e-12)
    assert not solution.clamped and solution.reach_error < 1e-12


@pytest.mark.parametrize("method", ["dls", "pinv", "ccd"])
@pytest.mark.parametrize("goal_y, goal_z", PLANAR_GOALS)
def test_iterative_solvers_match_law_of_cosines_on_planar_arm(method, goal_y, goal_z):
    shoulder, elbow = planar_angles(goal_y, goal_z, 0.4, 0.3)
    # The elbow limit [0, π] selects the same branch as the closed form.
    planar = ik.Chain(
        offsets=[[0.0, 0.0, 0.0], [0.0, -0.4, 0.0]], joint_axes=("X", "X"), end_offset=[0.0, -0.3, 0.0],
        lower_limits=[-math.pi, 0.0], upper_limits=[math.pi, math.pi],
    )
    # CCD can lock a one-sided hinge at its limit; restarts get it out.
    result = solve(method, planar, [0.0, goal_y, goal_z], initial_angles=[0.0, 0.5], tolerance=1e-9,
                   max_iterations=500, restarts=5)
    assert result.converged
    np.testing.assert_allclose(result.angles, [shoulder, elbow], atol=1e-7)


def test_transpose_converges_on_planar_arm():
    shoulder, elbow = planar_angles(-0.35, -0.2, 0.4, 0.3)
    planar = ik.Chain(
        offsets=[[0.0, 0.0, 0.0], [0.0, -0.4, 0.0]], joint_axes=("X", "X"), end_offset=[0.0, -0.3, 0.0],
        lower_limits=[-math.pi, 0.0], upper_limits=[math.pi, math.pi],
    )
    result = ik.solve_jacobian(planar, [0.0, -0.35, -0.2], method="transpose", initial_angles=[0.0, 0.5],
                               tolerance=1e-6, max_iterations=2000)
    assert result.converged
    np.testing.assert_allclose(result.angles, [shoulder, elbow], atol=1e-4)


def test_straight_limb_reaches_exactly_its_length():
    direction = np.array([0.48, -0.6, 0.64])
    goal = np.array([0.1, 1.0, -0.2]) + (UPPER + LOWER) * direction
    solution = ik.solve_limb([0.1, 1.0, -0.2], UPPER, LOWER, goal, pole_direction=FORWARD)
    assert solution.hinge_angle == pytest.approx(0.0, abs=1e-7)
    assert not solution.clamped
    _, wrist = limb_fk(solution, np.array([0.1, 1.0, -0.2]), UPPER, LOWER)
    np.testing.assert_allclose(wrist, goal, atol=1e-12)
    np.testing.assert_allclose(quat.rotate(solution.upper_rotation, BONE), direction, atol=1e-7)


def test_unreachable_goals_are_clamped_onto_the_shell():
    root = np.array([0.0, 1.0, 0.0])
    directions = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.0, 0.0, -1.0]])
    far = root + np.array([[2.0], [0.7], [0.56]]) * directions
    solution = ik.solve_limb(root, UPPER, LOWER, far, pole_direction=FORWARD)
    distance = np.linalg.norm(far - root, axis=-1)
    assert np.all(solution.clamped)
    np.testing.assert_allclose(solution.reach_error, distance - (UPPER + LOWER), atol=1e-12)
    np.testing.assert_allclose(solution.end_position, root + (UPPER + LOWER) * directions, atol=1e-12)
    assert np.all(np.isfinite(solution.upper_rotation)) and np.all(np.isfinite(solution.lower_rotation))
    # Too close: pushed out to |upper − lower|.
    near = ik.solve_limb(root, UPPER, LOWER, root + 0.01 * directions, pole_direction=FORWARD)
    assert np.all(near.clamped)
    np.testing.assert_allclose(np.linalg.norm(near.end_position - root, axis=-1), UPPER - LOWER, atol=1e-12)
    np.testing.assert_allclose(near.reach_error, UPPER - LOWER - 0.01, atol=1e-12)


@pytest.mark.parametrize("lower_length", [LOWER, UPPER])
def test_goal_at_the_root_gives_no_nan(lower_length):
    root = np.array([0.2, 0.9, 0.1])
    solution = ik.solve_limb(root, UPPER, lower_length, root, pole_direction=FORWARD)
    for name in ("hinge_angle", "upper_rotation", "lower_rotation", "end_position", "middle_position"):
        assert np.all(np.isfinite(getattr(solution, name))), name
    _, wrist = limb_fk(solution, root, UPPER, lower_length)
    assert np.linalg.norm(wrist - root) == pytest.approx(abs(UPPER - lower_length), abs=1e-12)
    assert solution.reach_error == pytest.approx(abs(UPPER - lower_length), abs=1e-12)


def test_pole_along_the_goal_axis_is_handled():
    solution = ik.solve_limb(np.zeros(3), UPPER, LOWER, [0.0, 0.0, 0.4], pole_direction=FORWARD)
    _, wrist = limb_fk(solution, np.zeros(3), UPPER, LOWER)
    np.testing.assert_allclose(wrist, [0.0, 0.0, 0.4], atol=1e-12)


# ---------------------------------------------------------------------------
# Analytical limb: properties

lengths = st.floats(0.05, 1.0)
coordinates = st.floats(-2.0, 2.0)


@settings(max_examples=60, deadline=None)
@given(
    upper=lengths, lower=lengths, swivel=st.floats(-math.pi, math.pi),
    root=st.tuples(coordinates, coordinates, coordinates),
    direction=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1),
    fraction=st.floats(0.0, 1.0),
    pole=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1),
)
def test_limb_reaches_every_reachable_goal(upper, lower, swivel, root, direction, fraction, pole):
    root = np.array(root)
    shortest, longest = abs(upper - lower), upper + lower
    distance = shortest + fraction * (longest - shortest)
    goal = root + distance * np.array(direction) / np.linalg.norm(direction)
    solution = ik.solve_limb(root, upper, lower, goal, swivel_angle=swivel, pole_direction=pole)
    elbow, wrist = limb_fk(solution, root, upper, lower)
    assert np.linalg.norm(wrist - goal) <= 1e-9 * longest
    np.testing.assert_allclose(elbow, solution.middle_position, atol=1e-9 * longest)
    for q in (solution.upper_rotation, solution.lower_rotation, solution.end_rotation, solution.end_local_rotation):
        assert unit_length(q)
    # The lower segment differs from the upper by the hinge only.
    hinge = quat.multiply(quat.conjugate(solution.upper_rotation), solution.lower_rotation)
    assert same_rotation(hinge, quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), solution.hinge_angle), 1e-12)
    assert 0.0 <= solution.hinge_angle <= math.pi


angle_box = st.tuples(*(st.floats(float(low), float(high)) for low, high in zip(SAMPLE_LOWER, SAMPLE_UPPER)))


@settings(max_examples=60, deadline=None)
@given(angles=angle_box, upper=lengths, lower=lengths, root=st.tuples(coordinates, coordinates, coordinates))
def test_limb_inverts_forward_kinematics(angles, upper, lower, root):
    """FK(IK(x)) = x: a pose from the 7-DOF chain is recovered exactly, swivel included."""
    chain = ik.Chain(
        offsets=[[0.0, 0.0, 0.0], [0.0, -upper, 0.0], [0.0, -lower, 0.0]], joint_axes=("XYZ", "X", "XYZ"),
        base_position=root,
    )
    angles = np.array(angles)
    pose = ik.forward(chain, angles)
    swivel = ik.measure_swivel(pose.positions[0], pose.positions[1], pose.positions[2], pole_direction=FORWARD)
    solution = ik.solve_limb(root, upper, lower, pose.end_position, pose.end_rotation, swivel_angle=swivel,
                             pole_direction=FORWARD)
    assert solution.hinge_angle == pytest.approx(angles[3], abs=1e-9)
    assert same_rotation(solution.upper_rotation, pose.rotations[0], 1e-9)
    assert same_rotation(solution.end_local_rotation, quat.from_euler(angles[4:], "XYZ"), 1e-9)
    np.testing.assert_allclose(solution.middle_position, pose.positions[1], atol=1e-9)
    # The three rotations, used as joint-local rotations of a skeleton, put the wrist on the goal.
    local = np.stack((solution.upper_rotation, solution.lower_local_rotation, solution.end_local_rotation))
    translations = np.array([root, [0.0, -upper, 0.0], [0.0, -lower, 0.0]])
    world_rotations, world_positions = forward_kinematics(np.array([-1, 0, 1]), local[None], translations[None])
    np.testing.assert_allclose(world_positions[0, 2], pose.end_position, atol=1e-9)
    assert same_rotation(world_rotations[0, 2], pose.end_rotation, 1e-9)


def test_limb_is_vectorised_over_frames():
    generator = np.random.default_rng(3)
    frames = 500
    roots = generator.normal(size=(frames, 3))
    goals = roots + generator.normal(size=(frames, 3)) * 0.2
    swivels = generator.uniform(-3, 3, frames)
    batch = ik.solve_limb(roots, UPPER, LOWER, goals, swivel_angle=swivels, pole_direction=FORWARD)
    assert batch.upper_rotation.shape == (frames, 4) and batch.hinge_angle.shape == (frames,)
    for frame in (0, 17, 499):
        single = ik.solve_limb(roots[frame], UPPER, LOWER, goals[frame], swivel_angle=swivels[frame],
                               pole_direction=FORWARD)
        np.testing.assert_allclose(single.upper_rotation, batch.upper_rotation[frame], atol=1e-14)
        np.testing.assert_allclose(single.end_position, batch.end_position[frame], atol=1e-14)


# ---------------------------------------------------------------------------
# Swivel


@settings(max_examples=60, deadline=None)
@given(swivel=st.floats(-math.pi + 1e-6, math.pi), fraction=st.floats(0.05, 0.95),
       direction=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1))
def test_swivel_round_trips(swivel, fraction, direction):
    root = np.array([0.0, 1.2, 0.0])
    distance = (UPPER - LOWER) + fraction * 2 * LOWER
    goal = root + distance * np.array(direction) / np.linalg.norm(direction)
    pole = np.array([0.3, -0.2, 1.0])
    if np.linalg.norm(np.cross(pole / np.linalg.norm(pole), goal - root)) < 1e-3 * distance:
        return  # pole along the axis: swivel measured from a fallback reference, tested elsewhere
    solution = ik.solve_limb(root, UPPER, LOWER, goal, swivel_angle=swivel, pole_direction=pole)
    from_positions = ik.measure_swivel(root, solution.middle_position, solution.end_position, pole_direction=pole)
    from_hinge = ik.measure_swivel(root, solution.middle_position, solution.end_position, pole_direction=pole,
                                   upper_rotation=solution.upper_rotation)
    assert abs(quat.wrap_angle(from_positions - swivel)) < 1e-9
    assert abs(quat.wrap_angle(from_hinge - swivel)) < 1e-9


def test_changing_the_swivel_keeps_the_end_effector_fixed():
    swivels = np.linspace(-math.pi, math.pi, 37)
    root = np.array([0.1, 1.4, 0.0])
    goal = np.array([0.3, 1.0, 0.25])
    solution = ik.solve_limb(root, UPPER, LOWER, goal, swivel_angle=swivels, pole_direction=FORWARD)
    _, wrist = limb_fk(solution, root, UPPER, LOWER)
    np.testing.assert_allclose(wrist, np.broadcast_to(goal, wrist.shape), atol=1e-12)
    # The elbow really moves: it sweeps a circle about the root→goal axis.
    assert np.ptp(solution.middle_position, axis=0).max() > 0.1
    np.testing.assert_allclose(solution.hinge_angle, solution.hinge_angle[0], atol=1e-12)


def test_straight_limb_swivel_is_measured_from_the_hinge():
    solution = ik.solve_limb(np.zeros(3), UPPER, LOWER, [0.0, -(UPPER + LOWER), 0.0], swivel_angle=0.7,
                             pole_direction=FORWARD)
    assert solution.hinge_angle == pytest.approx(0.0, abs=1e-7)
    measured = ik.measure_swivel(np.zeros(3), solution.middle_position, solution.end_position,
                                 pole_direction=FORWARD, upper_rotation=solution.upper_rotation)
    assert measured == pytest.approx(0.7, abs=1e-9)
    assert ik.measure_swivel(np.zeros(3), [0.0, -UPPER, 0.0], [0.0, -(UPPER + LOWER), 0.0],
                             pole_direction=FORWARD) == 0.0


# ---------------------------------------------------------------------------
# Two-bone IK on skeleton chains


def leg_skeleton(rest_rotations):
    return Skeleton(
        joint_names=("pelvis", "hip", "knee", "ankle"),
        parents=np.array([-1, 0, 1, 2]),
        rest_translations=np.array([[0.0, 1.0, 0.0], [0.1, -0.05, 0.0], [0.0, -0.42, 0.0], [0.0, -0.4, 0.0]]),
        rest_rotations=rest_rotations,
    )


def test_two_bone_puts_the_ankle_on_the_goal_through_local_rotations():
    generator = np.random.default_rng(11)
    frames = 64
    skeleton = leg_skeleton(quat.identity((4,)))
    local = np.broadcast_to(skeleton.rest_rotations, (frames, 4, 4)).copy()
    local[:, 0] = quat.normalize(generator.normal(size=(frames, 4)) * [0.2, 0.2, 0.2, 1.0])
    local[:, 1] = quat.from_euler(generator.uniform(-0.6, 0.6, (frames, 3)), "XYZ")
    local[:, 2] = quat.from_euler(np.stack([generator.uniform(0.2, 1.5, frames)], -1), "X")
    translations = np.broadcast_to(skeleton.rest_translations, (frames, 4, 3))
    world_rotations, world_positions = forward_kinematics(skeleton.parents, local, translations)
    goal = world_positions[:, 3] + generator.normal(size=(frames, 3)) * 0.08
    wanted_foot = quat.normalize(generator.normal(size=(frames, 4)))
    solution = ik.solve_two_bone(
        world_positions[:, 1], world_positions[:, 2], world_positions[:, 3],
        world_rotations[:, 1], world_rotations[:, 2], goal,
        pole_direction=FORWARD, goal_rotation=wanted_foot, parent_world_rotation=world_rotations[:, 0],
        hinge_axis=[1.0, 0.0, 0.0],
    )
    new_local = local.copy()
    new_local[:, 1], new_local[:, 2], new_local[:, 3] = (
        solution.hip_local_rotation, solution.knee_local_rotation, solution.ankle_local_rotation)
    new_rotations, new_positions = forward_kinematics(skeleton.parents, new_local, translations)
    reachable = ~solution.clamped
    assert reachable.sum() > frames // 2
    np.testing.assert_allclose(new_positions[reachable, 3], goal[reachable], atol=1e-12)
    np.testing.assert_allclose(new_positions[:, 3], solution.ankle_position, atol=1e-12)
    np.testing.assert_allclose(new_positions[:, 2], solution.knee_position, atol=1e-12)
    assert same_rotation(new_rotations[:, 3], wanted_foot, 1e-12)
    # The knee stays a hinge: its local rotation changes about local +X only.
    change = quat.multiply(quat.conjugate(local[:, 2]), solution.knee_local_rotation)
    np.testing.assert_allclose(change[:, 1:3], 0.0, atol=1e-12)
    # Keeping the swivel: measured before and after about the respective
    # axes, it is unchanged (clamped frames end straight, without a swivel).
    before = ik.measure_swivel(world_positions[:, 1], world_positions[:, 2], world_positions[:, 3], pole_direction=FORWARD)
    after = ik.measure_swivel(world_positions[:, 1], solution.knee_position, solution.ankle_position, pole_direction=FORWARD)
    np.testing.assert_allclose(quat.wrap_angle(after - before)[reachable], 0.0, atol=1e-9)
    np.testing.assert_allclose(solution.swivel_angle, before, atol=1e-9)
    for q in (solution.hip_local_rotation, solution.knee_local_rotation, solution.ankle_local_rotation):
        assert unit_length(q)


def test_two_bone_with_straight_input_bends_towards_the_pole():
    hip, knee, ankle = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.58, 0.0]), np.array([0.0, 0.18, 0.0])
    goal = np.array([0.0, 0.4, 0.05])  # along the straight leg, closer than its length
    solution = ik.solve_two_bone(hip, knee, ankle, quat.IDENTITY, quat.IDENTITY, goal, swivel_angle=0.0,
                                 pole_direction=FORWARD)
    assert np.all(np.isfinite(solution.hip_local_rotation)) and np.all(np.isfinite(solution.knee_local_rotation))
    np.testing.assert_allclose(solution.ankle_position, goal, atol=1e-12)
    knee_offset = solution.knee_position - hip
    axis = (goal - hip) / np.linalg.norm(goal - hip)
    assert np.dot(knee_offset - np.dot(knee_offset, axis) * axis, FORWARD) > 0.1


def test_two_bone_on_real_motion_capture():
    """CMU 01_01, left leg: raise the ankle 3 cm in every frame through local rotations."""
    motion = bvh.read_bvh(BVH_DIR / "01_01.bvh")
    translations, local = bvh.local_transforms(motion, scale=0.056444)
    names = motion.joint_names
    hip, knee, ankle = names.index("LeftUpLeg"), names.index("LeftLeg"), names.index("LeftFoot")
    world_rotations, world_positions = forward_kinematics(motion.parents, local, translations)
    goal = world_positions[:, ankle] + [0.0, 0.03, 0.0]
    solution = ik.solve_two_bone(
        world_positions[:, hip], world_positions[:, knee], world_positions[:, ankle],
        world_rotations[:, hip], world_rotations[:, knee], goal,
        pole_direction=FORWARD, parent_world_rotation=world_rotations[:, motion.parents[hip]],
    )
    new_local = local.copy()
    new_local[:, hip], new_local[:, knee] = solution.hip_local_rotation, solution.knee_local_rotation
    _, new_positions = forward_kinematics(motion.parents, new_local, translations)
    assert not np.any(solution.clamped)
    np.testing.assert_allclose(new_positions[:, ankle], goal, atol=1e-9)
    np.testing.assert_allclose(new_positions[:, hip], world_positions[:, hip], atol=1e-12)
    untouched = [index for index in range(len(names)) if index not in (hip, knee, ankle, ankle + 1)]
    np.testing.assert_allclose(new_positions[:, untouched], world_positions[:, untouched], atol=1e-12)


# ---------------------------------------------------------------------------
# Chains and forward kinematics


def test_chain_from_skeleton_matches_skeleton_kinematics():
    skeleton = hanim.reference_skeleton(1).to_skeleton()
    names = ("l_shoulder", "l_elbow", "l_radiocarpal")
    chain = ik.Chain.from_skeleton(skeleton, names, ("XYZ", "X", "XYZ"))
    indices = [skeleton.joint_names.index(name) for name in names]
    rest = ik.forward(chain, np.zeros(chain.dof_count))
    np.testing.assert_allclose(rest.positions, skeleton.rest_world_positions()[indices], atol=1e-12)
    angles = np.array([0.3, -0.2, 0.4, 1.1, 0.2, -0.3, 0.5])
    pose = ik.forward(chain, angles)
    local = np.array(skeleton.rest_rotations)[None].copy()
    local[0, indices] = ik.chain_local_rotations(chain, angles)
    world_rotations, world_positions = forward_kinematics(skeleton.parents, local, skeleton.rest_translations[None])
    np.testing.assert_allclose(world_positions[0, indices], pose.positions, atol=1e-12)
    assert same_rotation(world_rotations[0, indices], pose.rotations, 1e-12)


def test_forward_broadcasts_over_leading_axes():
    generator = np.random.default_rng(2)
    angles = generator.uniform(-1, 1, (4, 5, ARM.dof_count))
    pose = ik.forward(ARM, angles)
    assert pose.positions.shape == (4, 5, 3, 3) and pose.end_rotation.shape == (4, 5, 4)
    single = ik.forward(ARM, angles[2, 3])
    np.testing.assert_allclose(single.end_position, pose.end_position[2, 3], atol=1e-15)


# ---------------------------------------------------------------------------
# Iterative solvers: reach, singular cases, orientation, limits


@pytest.mark.parametrize("method", ["dls", "pinv", "ccd"])
def test_iterative_solvers_reach_position_goals_to_1e_6(method):
    angles, pose = sampled_goals(ARM, 200, seed=21)
    result = solve(method, ARM, pose.end_position, tolerance=1e-6, max_iterations=500, restarts=8)
    assert np.all(result.converged)
    reached = ik.forward(ARM, result.angles).end_position
    assert np.max(np.linalg.norm(reached - pose.end_position, axis=-1)) <= 1e-6 * ARM.reach


@pytest.mark.parametrize("method", ["dls", "pinv"])
def test_full_extension_in_a_new_direction(method):
    goal = np.array([ARM.reach, 0.0, 0.0])
    result = solve(method, ARM, goal, tolerance=1e-6, max_iterations=200)
    assert result.converged
    assert result.position_error <= 1e-6 * ARM.reach


@pytest.mark.parametrize("method", ITERATIVE)
def test_goal_along_the_straight_chain(method):
    """From the straight rest pose J e = 0 for a goal along the chain; the solver must still bend."""
    goal = np.array([0.0, -0.6 * ARM.reach, 0.0])
    assert np.linalg.norm(np.cross(ik.forward(ARM, ARM.rest_angles()).end_position, goal)) == 0.0
    result = solve(method, ARM, goal, tolerance=1e-6, max_iterations=300)
    assert result.converged and result.iterations > 0
    assert np.all(np.isfinite(result.angles))


def test_goal_at_the_rest_end_converges_immediately():
    result = ik.solve_jacobian(ARM, [0.0, -ARM.reach, 0.0])
    assert result.converged and result.iterations == 0
    np.testing.assert_array_equal(result.angles, ARM.rest_angles())


@pytest.mark.parametrize("method", ["dls", "transpose", "ccd"])
def test_unreachable_goals_stretch_towards_the_goal(method):
    free_arm = ik.limb_chain(UPPER, LOWER, HAND, ball_limits=(-10.0, 10.0))
    generator = np.random.default_rng(8)
    directions = generator.normal(size=(40, 3))
    directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
    goals = directions * free_arm.reach * generator.uniform(1.2, 3.0, (40, 1))
    result = solve(method, free_arm, goals, tolerance=1e-6, max_iterations=300)
    beyond = np.linalg.norm(goals, axis=-1) - free_arm.reach
    assert not np.any(result.converged)
    assert np.all(np.isfinite(result.angles))
    np.testing.assert_allclose(result.position_error, beyond, atol=1e-4 * free_arm.reach)


@pytest.mark.parametrize("method", ITERATIVE)
def test_goal_at_the_root_gives_no_nan_in_iterative_solvers(method):
    result = solve(method, ARM, np.zeros(3), quat.IDENTITY, max_iterations=60)
    for name in ("angles", "local_rotations", "end_position", "position_error", "orientation_error"):
        assert np.all(np.isfinite(getattr(result, name))), name
    assert not result.converged


@pytest.mark.parametrize("chain", [ARM, WRIST_ARM], ids=["hand", "wrist"])
@pytest.mark.parametrize("method", ["dls", "pinv", "ccd"])
def test_position_and_orientation_goals_on_a_7_dof_arm(method, chain):
    _, pose = sampled_goals(chain, 100, seed=5)
    # CCD converges linearly and can creep along a joint limit: a looser tolerance.
    tolerance = 1e-5 if method == "ccd" else 1e-6
    result = solve(method, chain, pose.end_position, pose.end_rotation, tolerance=tolerance, max_iterations=3000,
                   restarts=10)
    assert np.all(result.converged)
    final = ik.forward(chain, result.angles)
    assert np.max(np.linalg.norm(final.end_position - pose.end_position, axis=-1)) <= tolerance * chain.reach
    assert np.max(quat.angle_between(final.end_rotation, pose.end_rotation)) <= tolerance
    assert unit_length(result.local_rotations) and unit_length(result.end_rotation)


def test_orientation_goal_without_ccd_wrist_step_is_weaker():
    """Swing and twist alone leave an orientation error they cannot remove (see solve_ccd)."""
    _, pose = sampled_goals(ARM, 60, seed=9)
    plain = ik.solve_ccd(ARM, pose.end_position, pose.end_rotation, wrist_orients=False, tolerance=1e-4,
                         max_iterations=200)
    wrist = ik.solve_ccd(ARM, pose.end_position, pose.end_rotation, tolerance=1e-4, max_iterations=200)
    assert wrist.converged.mean() > plain.converged.mean() + 0.3


def test_ccd_hinge_reach_step_unlocks_one_sided_elbows():
    generator = np.random.default_rng(17)
    angles = generator.uniform(ARM.lower_limits, ARM.upper_limits, (200, ARM.dof_count))
    goals = ik.forward(ARM, angles).end_position
    reach_step = ik.solve_ccd(ARM, goals, max_iterations=200)
    aligned = ik.solve_ccd(ARM, goals, hinge_sets_reach=False, max_iterations=200)
    assert reach_step.converged.mean() > aligned.converged.mean() + 0.1
    assert np.median(reach_step.iterations) < np.median(aligned.iterations)


@settings(max_examples=40, deadline=None)
@given(
    method=st.sampled_from(ITERATIVE),
    goal=st.tuples(*(st.floats(-1.0, 1.0),) * 3),
    rotation=st.none() | st.tuples(*(st.floats(-1.0, 1.0),) * 4).filter(lambda q: np.linalg.norm(q) > 0.1),
    start=st.tuples(*(st.floats(-3.0, 3.0),) * 7),
    restarts=st.integers(0, 2),
)
def test_joint_limits_hold_after_every_solve(method, goal, rotation, start, restarts):
    result = solve(method, ARM, goal, rotation, initial_angles=start, max_iterations=40, restarts=restarts)
    assert np.all(result.angles >= ARM.lower_limits) and np.all(result.angles <= ARM.upper_limits)
    final = ik.forward(ARM, result.angles)
    assert result.position_error == pytest.approx(np.linalg.norm(final.end_position - goal), abs=1e-12)
    assert unit_length(result.local_rotations)


@settings(max_examples=40, deadline=None)
@given(angles=angle_box)
def test_dls_inverts_forward_kinematics(angles):
    """FK(IK(x)) = x for reachable goals x = FK(θ), starting from the rest pose."""
    goal = ik.forward(ARM, np.array(angles)).end_position
    result = ik.solve_jacobian(ARM, goal, tolerance=1e-6, max_iterations=300)
    assert result.converged
    reached = ik.forward(ARM, result.angles).end_position
    assert np.linalg.norm(reached - goal) <= 1e-6 * ARM.reach
    assert unit_length(result.local_rotations) and unit_length(result.end_rotation)


# ---------------------------------------------------------------------------
# Jacobian step formulas and the null space


def test_step_formulas_match_numpy_svd_and_pinv():
    generator = np.random.default_rng(4)
    jacobian = generator.normal(size=(6, 6, 7))
    jacobian[0, :, 3] = jacobian[0, :, 2]  # a rank-deficient one
    error = generator.normal(size=(6, 6))
    z = generator.normal(size=(6, 7))
    damping = np.full(6, 0.3)
    left, singular, right_t = np.linalg.svd(jacobian, full_matrices=False)
    expected_dls = np.einsum("nkd,nk->nd", right_t, singular / (singular ** 2 + 0.09) * np.einsum("nmk,nm->nk", left, error))
    np.testing.assert_allclose(_jacobian_step("dls", jacobian, error, damping, None, None), expected_dls, atol=1e-9)
    pseudo_inverse = np.linalg.pinv(jacobian, rcond=1e-7)
    expected_pinv = np.einsum("ndm,nm->nd", pseudo_inverse, error)
    np.testing.assert_allclose(_jacobian_step("pinv", jacobian, error, None, None, None), expected_pinv, atol=1e-7)
    projector = np.eye(7) - pseudo_inverse @ jacobian
    with_null = _jacobian_step("pinv", jacobian, error, None, None, z)
    np.testing.assert_allclose(with_null, expected_pinv + np.einsum("nde,ne->nd", projector, z), atol=1e-7)
    # Buss's transpose step length minimises |e − α J Jᵀ e| exactly for a linear model.
    step = _jacobian_step("transpose", jacobian, error, None, None, None)
    gradient = np.einsum("nmd,nm->nd", jacobian, error)
    alpha = step[:, 0] / gradient[:, 0]
    for offset in (0.9, 1.1):
        assert np.all(np.linalg.norm(error - np.einsum("nmd,nd->nm", jacobian, step), axis=-1)
                      <= np.linalg.norm(error - offset * np.einsum("nmd,nd->nm", jacobian, alpha[:, None] * gradient), axis=-1) + 1e-12)


def test_null_space_task_stays_closer_to_the_target_pose():
    _, pose = sampled_goals(ARM, 100, seed=13)
    # A comfortable bent-elbow pose; the straight rest pose would pull the
    # elbow onto its limit, where the arm loses a DOF.
    comfortable = np.array([0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0])
    for method in ("dls", "pinv"):
        plain = ik.solve_jacobian(ARM, pose.end_position, method=method, tolerance=1e-6, max_iterations=300)
        near = ik.solve_jacobian(ARM, pose.end_position, method=method, tolerance=1e-6, max_iterations=300,
                                 null_space_target=comfortable, null_space_gain=0.2)
        assert np.all(plain.converged) and np.all(near.converged), method
        distance_plain = np.linalg.norm(plain.angles - comfortable, axis=-1)
        distance_near = np.linalg.norm(near.angles - comfortable, axis=-1)
        assert distance_near.mean() < 0.8 * distance_plain.mean(), method


def test_fixed_damping_also_converges():
    _, pose = sampled_goals(ARM, 50, seed=14)
    result = ik.solve_jacobian(ARM, pose.end_position, adaptive_damping=False, damping=0.05, tolerance=1e-6,
                               max_iterations=500)
    assert np.all(result.converged)


def test_solvers_are_deterministic_and_batch_independent():
    _, pose = sampled_goals(ARM, 20, seed=15)
    for method in ITERATIVE:
        first = solve(method, ARM, pose.end_position, pose.end_rotation, max_iterations=80, restarts=2)
        second = solve(method, ARM, pose.end_position, pose.end_rotation, max_iterations=80, restarts=2)
        assert first.angles.tobytes() == second.angles.tobytes(), method
        alone = solve(method, ARM, pose.end_position[7], pose.end_rotation[7], max_iterations=80, restarts=2)
        np.testing.assert_allclose(alone.angles, first.angles[7], atol=1e-9, err_msg=method)
        assert alone.iterations == first.iterations[7]


# ---------------------------------------------------------------------------
# Errors


def test_bad_inputs_raise_vrz_errors():
    with pytest.raises(UsageError, match="'newton'"):
        ik.solve_jacobian(ARM, [0.0, -0.3, 0.0], method="newton")
    with pytest.raises(BadDataError, match="positive"):
        ik.solve_limb(np.zeros(3), 0.0, LOWER, [0.0, -0.3, 0.0], pole_direction=FORWARD)
    with pytest.raises(UsageError, match="pole_direction"):
        ik.solve_limb(np.zeros(3), UPPER, LOWER, [0.0, -0.3, 0.0], pole_direction=[0.0, 0.0, 0.0])
    with pytest.raises(UsageError, match="perpendicular"):
        ik.solve_limb(np.zeros(3), UPPER, LOWER, [0.0, -0.3, 0.0], pole_direction=FORWARD, hinge_axis=[0.0, 1.0, 0.0])
    with pytest.raises(BadDataError, match="non-finite"):
        ik.solve_ccd(ARM, [np.nan, 0.0, 0.0])
    with pytest.raises(UsageError, match="last axis of size 3"):
        ik.solve_jacobian(ARM, [0.0, 1.0])
    with pytest.raises(UsageError, match="'XYX'"):
        ik.Chain(offsets=np.zeros((1, 3)), joint_axes=("XYX",), end_offset=[0.0, -1.0, 0.0])
    with pytest.raises(UsageError, match="lower_limits must not exceed"):
        ik.Chain(offsets=np.zeros((1, 3)), joint_axes=("X",), end_offset=[0.0, -1.0, 0.0], lower_limits=[1.0],
                 upper_limits=[0.0])
    with pytest.raises(BadDataError, match="zero reach"):
        ik.Chain(offsets=np.zeros((1, 3)), joint_axes=("X",))
    with pytest.raises(UsageError, match="null_space_target"):
        ik.solve_jacobian(ARM, [0.0, -0.3, 0.0], method="transpose", null_space_target=np.zeros(7))
    with pytest.raises(UsageError, match="tolerance"):
        ik.solve_jacobian(ARM, [0.0, -0.3, 0.0], tolerance=0.0)
    skeleton = hanim.reference_skeleton(1).to_skeleton()
    with pytest.raises(UsageError, match="not a child"):
        ik.Chain.from_skeleton(skeleton, ("l_shoulder", "l_radiocarpal"), ("XYZ", "XYZ"))
    with pytest.raises(BadDataError, match="zero-length"):
        ik.solve_two_bone(np.zeros(3), np.zeros(3), [0.0, -1.0, 0.0], quat.IDENTITY, quat.IDENTITY,
                          [0.0, -0.5, 0.0], pole_direction=FORWARD)

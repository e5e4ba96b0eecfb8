"""Muscle forces and volume-preserving muscle deformation, vectorised over frames × muscles.

Every function takes arrays with frames on axis 0 and muscles on axis 1
(``(F, M)``, ``(F, M, 3)``, ``(F, M, 4)``) and loops over neither (the
orientations go through blocks of frames, each vectorised, to keep their
temporaries in cache).

Units and spaces
----------------
* Lengths in metres (stage units of a metre stage), times in seconds, forces
  in Newtons, stiffness in N/m, damping in N·s/m, angles in radians.
* Positions, axes and rotations are in skel space ("world"); quaternions are
  x, y, z, w (:mod:`vrz_cli.core.quat`).
* A muscle mesh lives in its **muscle frame**: origin at the midpoint of the
  origin and insertion attachments at rest, local +Z along the rest axis
  (origin → insertion), local X the belly's width and local Y its height.
  The deformation is the TRS ``p_world = t + R · (s ∘ p_local)``.

Force
-----
A spring with damping: ``F = k_s · (l − l_rest) + k_d · dl/dt``. ``dl/dt`` is
the finite difference of the lengths over the sample times (central inside,
one-sided at the ends). At rest length and at rest, F = 0. A negative force
means the line is shorter than its rest length.

Deformation
-----------
* Rotation: the swing ``S`` takes the rest axis ``a0`` onto the current
  origin→insertion axis ``a``; a twist ``T`` about ``a0`` comes first. Each
  attachment segment's twist is the twist about ``a0`` of
  ``S⁻¹ · ΔR_k`` (``ΔR_k = R_k · R_k,rest⁻¹``, the segment's rotation since
  rest), and the muscle twists by ``θ_o + ξ · wrap(θ_i − θ_o)``: ξ = 0 follows
  the origin segment, ξ = 1 the insertion segment. Orientation
  ``q = S · T(θ) · q_rest`` with ``q_rest`` taking local +Z onto ``a0``. A
  rigid motion of the whole body (both segments rotate by the same R) gives
  exactly ``q = R · q_rest``.
* Scale, our deformation: ``λ = l / l_rest`` (path lengths); axial ``λ``,
  across ``1/√λ`` in each direction, so ``s_x · s_y · s_z = 1`` and the
  mesh volume is preserved exactly (a linear map scales every closed mesh's
  volume by its determinant, here ``det R · s_x s_y s_z = 1``).
* Bounding-box form, for cross-sections that are not round: with rest
  extents W0 × H0 × L0 and a width/height ratio r kept by the deformed belly,
  ``L = λ L0``, ``W · H = W0 H0 / λ``, ``W / H = r``; so
  ``s_x = √(r / r0) / √λ``, ``s_y = √(r0 / r) / √λ`` with ``r0 = W0 / H0``.
  With r = r0 it is the symmetric rule; any r still has ``s_x s_y s_z = 1``.
* Scheepers-style ellipsoid (``mode="ellipsoid"``): the belly is an ellipsoid
  spanning the chord between the attachments, so its axial scale is the chord
  ratio ``d / d0`` (not the path ratio), with the same volume rule across.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.triangles import signed_volume as mesh_volume  # noqa: F401  (the bake's name for it)
from vrz_cli.core.vectors import dot, perpendicular, unit

DEFORMATION_MODES = ("action-line", "ellipsoid")
"""How the axial stretch is measured: the path length ratio (our deformation) or the chord ratio (Scheepers)."""

LOCAL_AXIS = np.array([0.0, 0.0, 1.0])
"""The muscle frame's axis (origin → insertion) in mesh coordinates."""


class DegenerateMuscleError(ValueError):
    """A muscle whose line is NaN or of zero length at some frame; ``muscle`` and ``frame`` are indices."""

    def __init__(self, message: str, muscle: int, frame: int) -> None:
        super().__init__(message)
        self.muscle = int(muscle)
        self.frame = int(frame)


def check_lines(lengths: np.ndarray, chords: np.ndarray | None = None, *, minimum: float = 1e-9) -> None:
    """Raise :class:`DegenerateMuscleError` for the first (frame, muscle) whose length (or chord) is NaN or ≤ ``minimum`` m.

    ``lengths`` and ``chords`` are (F, M) metres. The first bad entry in
    muscle order, then frame order, is reported.
    """
    for name, values in (("length", lengths), ("origin-insertion distance", chords)):
        if values is None:
            continue
        values = np.asarray(values, dtype=np.float64)
        bad = ~np.isfinite(values) | (values <= minimum)
        if np.any(bad):
            muscle = int(np.flatnonzero(bad.any(axis=0))[0])
            frame = int(np.flatnonzero(bad[:, muscle])[0])
            value = float(values[frame, muscle])
            what = "is not a number" if not np.isfinite(value) else f"is {value!r} m (degenerate)"
            raise DegenerateMuscleError(f"action line {name} {what}", muscle, frame)


# -- forces ------------------------------------------------------------------------
def length_velocities(lengths: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(F, M) dl/dt in m/s from (F, M) lengths sampled at (F,) increasing times in seconds.

    Central differences inside, one-sided at the ends (second order where
    ``np.gradient`` allows); a single frame has zero velocity.
    """
    lengths = np.asarray(lengths, dtype=np.float64)
    times = np.asarray(times, dtype=np.float64)
    if lengths.shape[0] < 2:
        return np.zeros_like(lengths)
    steps = np.diff(times)
    if np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
        # Evenly sampled (every clip): one spacing, so a constant length has exactly zero velocity.
        return np.gradient(lengths, float(steps[0]), axis=0, edge_order=1)
    return np.gradient(lengths, times, axis=0, edge_order=1)


def spring_forces(lengths: np.ndarray, rest_lengths: np.ndarray, stiffness: np.ndarray, damping: np.ndarray,
                  times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and forces ``(v, F)``, each (F, M): ``F = k_s (l − l_rest) + k_d v``.

    ``lengths`` (F, M) m; ``rest_lengths``, ``stiffness`` (N/m) and
    ``damping`` (N·s/m) are (M,); ``times`` (F,) seconds.
    """
    lengths = np.asarray(lengths, dtype=np.float64)
    velocities = length_velocities(lengths, times)
    forces = (np.asarray(stiffness, dtype=np.float64) * (lengths - np.asarray(rest_lengths, dtype=np.float64))
              + np.asarray(damping, dtype=np.float64) * velocities)
    return velocities, forces


def default_stiffness(max_isometric_force: np.ndarray, optimal_fiber_length: np.ndarray, fallback: float = 1000.0) -> np.ndarray:
    """(M,) N/m: F_max / l_opt (a stretch of one optimal fibre length gives F_max); ``fallback`` where either is 0."""
    force = np.asarray(max_isometric_force, dtype=np.float64)
    fibre = np.asarray(optimal_fiber_length, dtype=np.float64)
    usable = (force > 0) & (fibre > 0)
    return np.where(usable, force / np.where(usable, fibre, 1.0), fallback)


# -- rotations ---------------------------------------------------------------------
def rest_orientations(rest_axes: np.ndarray) -> np.ndarray:
    """(M, 4) rotations taking the muscle frame's +Z onto each (M, 3) rest axis (shortest arc)."""
    axes, _ = unit(np.asarray(rest_axes, dtype=np.float64))
    return quat.between_vectors(np.broadcast_to(LOCAL_AXIS, axes.shape), axes)


def twist_angles(rotations: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """The twist angle (radians, [−π, π)) about unit ``axes`` of a swing-twist split of ``rotations`` (…, 4)."""
    rotations = np.asarray(rotations, dtype=np.float64)
    projection = dot(rotations[..., :3], axes)
    angles = 2.0 * np.arctan2(projection, rotations[..., 3])
    return quat.wrap_angle(angles)


BLOCK_ELEMENTS = 50_000
"""Muscle-frames per block of :func:`muscle_orientations`: its temporaries stay in cache (a third less time at 10⁶)."""


def muscle_orientations(origins: np.ndarray, insertions: np.ndarray, rest_origins: np.ndarray, rest_insertions: np.ndarray,
                        origin_rotations: np.ndarray, insertion_rotations: np.ndarray,
                        rest_origin_rotations: np.ndarray, rest_insertion_rotations: np.ndarray,
                        twist_weights: np.ndarray, *, origin_joints: np.ndarray | None = None,
                        insertion_joints: np.ndarray | None = None) -> np.ndarray:
    """(F, M, 4) muscle-frame orientations (see the module docstring).

    ``origins``/``insertions`` (F, M, 3) attachment positions; ``rest_*`` (M, 3)
    at rest; ``*_rotations`` (F, M, 4) world rotations of the origin's and the
    insertion's segment, ``rest_*_rotations`` (M, 4) at rest; ``twist_weights``
    (M,) ξ in [0, 1]. With ``origin_joints``/``insertion_joints`` (M,) the
    rotations are per joint instead, (F, J, 4) and (J, 4), indexed by them
    (the segments' rotations since rest are then computed once per joint).
    Twist angles are unwrapped over frames, so a muscle turning past ±π keeps
    turning instead of flipping back. Frames are done in blocks of
    :data:`BLOCK_ELEMENTS` muscle-frames, each vectorised; the twists carry
    over from block to block.
    """
    origins = np.asarray(origins, dtype=np.float64)
    frames, muscles = origins.shape[:2]
    rest_axes, _ = unit(np.asarray(rest_insertions, dtype=np.float64) - np.asarray(rest_origins, dtype=np.float64))
    deltas = []
    for rotations, rest, joints in ((origin_rotations, rest_origin_rotations, origin_joints),
                                    (insertion_rotations, rest_insertion_rotations, insertion_joints)):
        # Δ = R ⊗ R_rest*: the segment's rotation since rest, once per joint a muscle uses when joints are given.
        rotations, rest = np.asarray(rotations, dtype=np.float64), np.asarray(rest, dtype=np.float64)
        if joints is not None:
            used, joints = np.unique(np.asarray(joints, dtype=np.int64), return_inverse=True)
            rotations, rest = rotations[:, used], rest[used]
        delta = quat.multiply(rotations, quat.conjugate(quat.normalize(rest))[None])
        # Split into contiguous components once; blocks then gather (F, M) arrays straight from them.
        deltas.append((_components(delta), joints))
    weights = np.asarray(twist_weights, dtype=np.float64)
    insertions = np.asarray(insertions, dtype=np.float64)
    result = np.empty((frames, muscles, 4))
    step = max(1, BLOCK_ELEMENTS // max(muscles, 1))
    carry = None
    for start in range(0, frames, step):
        block = slice(start, start + step)
        blocked = [tuple(c[block] if joints is None else c[block][:, joints] for c in parts) for parts, joints in deltas]
        result[block], carry = _orientation_block(origins[block], insertions[block], rest_axes, blocked, weights, carry)
    return result


def _orientation_block(origins, insertions, rest_axes, deltas, twist_weights, carry):
    """Orientations of one block of frames; ``carry`` is the previous block's last twists and branch (None first)."""
    # Written out per component on contiguous (F, M) arrays: the (…, 3) and
    # (…, 4) layouts cost several times as much.
    bx, by, bz = (rest_axes[:, k] for k in range(3))
    dx, dy, dz = (insertions[..., k] - origins[..., k] for k in range(3))
    norm = np.sqrt(dx * dx + dy * dy + dz * dz)
    # The swing S = between(a0, d) left unnormalised, |d| times (a0 × â, 1 + a0·â): (a0 × d, |d| + a0·d).
    # Nothing below depends on its norm (the result is normalised last), so d needs no division.
    sx, sy, sz = by * dz - bz * dy, bz * dx - bx * dz, bx * dy - by * dx
    sw = bx * dx
    sw += by * dy
    sw += bz * dz
    sw += norm
    zero = norm == 0.0
    opposite = sw < 1e-12 * norm
    if np.any(zero) or np.any(opposite):
        # d = 0: no swing; d against a0: half a turn about an axis perpendicular to a0.
        helper = np.broadcast_to(perpendicular(rest_axes), (*sw.shape, 3))
        sx, sy, sz = (np.where(opposite & ~zero, helper[..., k], value) for k, value in enumerate((sx, sy, sz)))
        sw = np.where(zero, 1.0, np.where(opposite, 0.0, sw))
        norm = np.where(zero, 1.0, norm)
        dx, dy, dz = (np.where(zero, 0.0, value) for value in (dx, dy, dz))
    # Twist of segment k: the twist about a0 of D = S* ⊗ Δ, Δ = R_k ⊗ R_k,rest*.
    # S's vector part is perpendicular to a0, which leaves
    # 2 atan2(Δv · h, sw Δw + Δv · s) with h = |d| a0 + d, both scaled alike.
    hx, hy, hz = bx * norm + dx, by * norm + dy, bz * norm + dz
    twists = []
    for index, (ex, ey, ez, ew) in enumerate(deltas):
        y = ex * hx
        y += ey * hy
        y += ez * hz
        x = sw * ew
        x += ex * sx
        x += ey * sy
        x += ez * sz
        twists.append(_unwrapped(_twice_atan2(y, x), None if carry is None else carry[index]))
    origin_twist, insertion_twist = twists
    # Both twists are continuous over frames; their difference is taken on the
    # branch nearest zero at the first frame and stays continuous from there.
    difference = insertion_twist - origin_twist
    branch = np.round(difference[0] / (2.0 * np.pi)) if carry is None else carry[2]
    if np.any(branch):
        difference -= 2.0 * np.pi * branch
    difference *= 0.5 * np.asarray(twist_weights, dtype=np.float64)
    half = 0.5 * origin_twist
    half += difference
    cos, sin = np.cos(half), np.sin(half)
    # S ⊗ T(θ), T the turn by θ about a0: S's vector part s = a0 × d is perpendicular to a0 and
    # s × a0 + sw a0 = h, so S ⊗ T = (sin(θ/2) h + cos(θ/2) s, cos(θ/2) sw).
    ux, uy, uz = sin * hx, sin * hy, sin * hz
    ux += cos * sx
    uy += cos * sy
    uz += cos * sz
    uw = cos * sw
    # q = (S ⊗ T) ⊗ q_rest, normalised.
    rx, ry, rz, rw = (rest_orientations(rest_axes)[:, k] for k in range(4))
    qx = uw * rx + ux * rw + uy * rz - uz * ry
    qy = uw * ry - ux * rz + uy * rw + uz * rx
    qz = uw * rz + ux * ry - uy * rx + uz * rw
    qw = uw * rw - ux * rx - uy * ry - uz * rz
    scale = qx * qx + qy * qy + qz * qz + qw * qw
    np.sqrt(scale, out=scale)
    np.divide(1.0, scale, out=scale)
    result = np.empty((*sw.shape, 4))
    for k, component in enumerate((qx, qy, qz, qw)):
        np.multiply(component, scale, out=result[..., k])
    return result, (origin_twist[-1], insertion_twist[-1], branch)


def _twice_atan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``2 atan2(y, x)`` through one ``arctan`` (a third of atan2's cost in numpy), to the last bit or two.

    Half-angle form: atan2(y, x) = 2 atan(y / (r + x)), r = |(x, y)|; for x < 0 it
    is written as ±π − 2 atan(y / (r − x)) to keep the division well conditioned.
    """
    r = np.sqrt(x * x + y * y)
    r += np.abs(x)
    r += 1e-300  # x = y = 0 gives 0, as atan2 does
    quarter = np.arctan(np.divide(y, r, out=r))
    # x < 0: atan2/2 = sign(y) π/2 − quarter
    negative = np.signbit(x)
    if negative.any():
        quarter = np.where(negative, np.copysign(0.5 * np.pi, y) - quarter, quarter)
    quarter *= 4.0
    return quarter


def _components(array: np.ndarray) -> tuple[np.ndarray, ...]:
    """The last axis of ``array`` as separate contiguous arrays."""
    return tuple(np.ascontiguousarray(array[..., k]) for k in range(array.shape[-1]))


def _unwrapped(angles: np.ndarray, previous: np.ndarray | None = None) -> np.ndarray:
    """Angles (F, …) made continuous over axis 0 (steps of more than π taken the short way), like ``np.unwrap``;
    ``previous`` is the unwrapped angle just before the first (the block before), which they continue."""
    if previous is not None:
        angles = np.concatenate((np.asarray(previous)[None], angles))
    if angles.shape[0] < 2:
        return angles
    steps = np.diff(angles, axis=0)
    turns = np.round(steps / (2.0 * np.pi))
    if turns.any():
        angles = angles.copy()
        angles[1:] -= 2.0 * np.pi * np.cumsum(turns, axis=0)
    return angles[1:] if previous is not None else angles


# -- scales ------------------------------------------------------------------------
def volume_preserving_scales(length_ratios: np.ndarray, rest_extents: np.ndarray | None = None,
                             width_height_ratios: np.ndarray | None = None) -> np.ndarray:
    """(F, M, 3) scales (width, height, axial) for (F, M) stretch ratios λ.

    Without ``rest_extents``: ``(1/√λ, 1/√λ, λ)``. With (M, 3) rest extents
    (W0, H0, L0, the mesh's bounding box in its muscle frame) and (M,)
    ``width_height_ratios`` r (default: each W0/H0), the bounding-box form of
    the module docstring. In every case the product of the three is 1.
    """
    ratios = np.asarray(length_ratios, dtype=np.float64)
    across = 1.0 / np.sqrt(ratios)
    scales = np.empty((*ratios.shape, 3))
    scales[..., 2] = ratios
    if rest_extents is None:
        scales[..., 0] = across
        scales[..., 1] = across
        return scales
    extents = np.asarray(rest_extents, dtype=np.float64)
    rest_ratio = extents[:, 0] / extents[:, 1]
    target = rest_ratio if width_height_ratios is None else np.asarray(width_height_ratios, dtype=np.float64)
    correction = np.sqrt(target / rest_ratio)
    scales[..., 0] = across * correction
    scales[..., 1] = across / correction
    return scales


@dataclass(frozen=True, eq=False)
class MuscleTransforms:
    """Per frame and muscle: ``translations`` (F, M, 3) m, ``orientations`` (F, M, 4) x y z w, ``scales`` (F, M, 3)
    (width, height, axial) and the axial ``stretch`` (F, M) they were made from."""

    translations: np.ndarray
    orientations: np.ndarray
    scales: np.ndarray
    stretch: np.ndarray

    def matrices(self) -> np.ndarray:
        """(F, M, 4, 4) column-vector matrices ``T · R · S``."""
        matrices = np.zeros((*self.translations.shape[:-1], 4, 4))
        matrices[..., :3, :3] = quat.to_matrix(self.orientations) * self.scales[..., None, :]
        matrices[..., :3, 3] = self.translations
        matrices[..., 3, 3] = 1.0
        return matrices


def deformation_transforms(origins: np.ndarray, insertions: np.ndarray, lengths: np.ndarray, rest_lengths: np.ndarray,
                           rest_origins: np.ndarray, rest_insertions: np.ndarray,
                           origin_rotations: np.ndarray, insertion_rotations: np.ndarray,
                           rest_origin_rotations: np.ndarray, rest_insertion_rotations: np.ndarray,
                           twist_weights: np.ndarray, *, mode: str = "action-line",
                           rest_extents: np.ndarray | None = None,
                           width_height_ratios: np.ndarray | None = None,
                           origin_joints: np.ndarray | None = None,
                           insertion_joints: np.ndarray | None = None) -> MuscleTransforms:
    """The muscle-frame TRS of every muscle at every frame (arguments as in :func:`muscle_orientations`).

    ``lengths`` (F, M) and ``rest_lengths`` (M,) are path lengths in metres;
    ``mode`` is one of :data:`DEFORMATION_MODES`; ``rest_extents`` and
    ``width_height_ratios`` select the bounding-box form
    (:func:`volume_preserving_scales`); ``origin_joints``/``insertion_joints``
    as for :func:`muscle_orientations`. Translations are the midpoints of the
    attachments, matching the muscle frame's origin at rest.
    """
    if mode not in DEFORMATION_MODES:
        raise ValueError(f"mode must be one of {DEFORMATION_MODES}, got {mode!r}")
    origins = np.asarray(origins, dtype=np.float64)
    insertions = np.asarray(insertions, dtype=np.float64)
    if mode == "ellipsoid":
        chords = np.linalg.norm(insertions - origins, axis=-1)
        rest_chords = np.linalg.norm(np.asarray(rest_insertions) - np.asarray(rest_origins), axis=-1)
        stretch = chords / rest_chords
    else:
        stretch = np.asarray(lengths, dtype=np.float64) / np.asarray(rest_lengths, dtype=np.float64)
    orientations = muscle_orientations(origins, insertions, rest_origins, rest_insertions, origin_rotations,
                                       insertion_rotations, rest_origin_rotations, rest_insertion_rotations, twist_weights,
                                       origin_joints=origin_joints, insertion_joints=insertion_joints)
    scales = volume_preserving_scales(stretch, rest_extents, width_height_ratios)
    return MuscleTransforms(0.5 * (origins + insertions), orientations, scales, stretch)


# -- volume ------------------------------------------------------------------------
def deformed_points(points: np.ndarray, translations: np.ndarray, orientations: np.ndarray, scales: np.ndarray) -> np.ndarray:
    """(…, P, 3) mesh points (P, 3) in the muscle frame moved by (…, 3)/(…, 4)/(…, 3) TRS: ``t + R (s ∘ p)``."""
    points = np.asarray(points, dtype=np.float64)
    scaled = np.asarray(scales, dtype=np.float64)[..., None, :] * points
    rotated = quat.rotate(np.asarray(orientations, dtype=np.float64)[..., None, :], scaled)
    return rotated + np.asarray(translations, dtype=np.float64)[..., None, :]


def volume_moments(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(4, 4, 4) sums over the triangles of p̃0_a p̃1_b p̃2_c, p̃ = (x, y, z, 1): what :func:`deformed_volumes` needs.

    The divergence-theorem volume of the mesh moved by any affine map
    ``p ↦ A p + t`` is a cubic form in ``[A | t]`` with these coefficients:
    ``V = Σ_t det[p0', p1', p2'] / 6 = ε_ijk B_ia B_jb B_kc M_abc / 6``,
    ``B = [A | t]`` (3 × 4). It is the same sum as :func:`mesh_volume` of the
    moved points, reordered, so one mesh's volume at F frames costs O(F)
    instead of O(F · triangles).
    """
    points = np.asarray(points, dtype=np.float64)
    homogeneous = np.concatenate((points, np.ones((len(points), 1))), axis=1)
    triangles = np.asarray(triangles, dtype=np.int64)
    return np.einsum("ta,tb,tc->abc", homogeneous[triangles[:, 0]], homogeneous[triangles[:, 1]], homogeneous[triangles[:, 2]])


_LEVI_CIVITA = np.zeros((3, 3, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _LEVI_CIVITA[_i, _j, _k], _LEVI_CIVITA[_i, _k, _j] = 1.0, -1.0


def affine_volumes(moments: np.ndarray, affine: np.ndarray) -> np.ndarray:
    """(…,) divergence-theorem volumes of a mesh (its :func:`volume_moments`) moved by (…, 3, 4) maps ``[A | t]``."""
    affine = np.asarray(affine, dtype=np.float64)
    first = np.einsum("...kc,abc->...kab", affine, moments)
    second = np.einsum("...jb,...kab->...jka", affine, first)
    third = np.einsum("...ia,...jka->...ijk", affine, second)
    return np.einsum("ijk,...ijk->...", _LEVI_CIVITA, third) / 6.0


def deformed_volumes(points: np.ndarray, triangles: np.ndarray, transforms: MuscleTransforms, muscle: int,
                     moments: np.ndarray | None = None) -> np.ndarray:
    """(F,) divergence-theorem volumes (m³) of one muscle's closed mesh moved by its transform at every frame.

    Computed from the mesh's :func:`volume_moments` (pass them to reuse them);
    :func:`mesh_volume` of :func:`deformed_points` is the same sum term by term.
    A closed mesh's volume does not depend on where it is, so it is taken
    about the muscle frame's origin (the translation left out), where the
    sum loses least to rounding.
    """
    if moments is None:
        moments = volume_moments(points, triangles)
    affine = np.zeros((transforms.translations.shape[0], 3, 4))
    affine[:, :, :3] = quat.to_matrix(transforms.orientations[:, muscle]) * transforms.scales[:, muscle, None, :]
    return affine_volumes(moments, affine)

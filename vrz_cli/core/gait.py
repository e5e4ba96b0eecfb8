"""What a clip without a name does: a walk, a run, or neither, told from its two feet.

Used to name a clip that ``import-character`` merged from unnamed glTF
animations (Khronos Cesium Man's walk is 19 unnamed one-joint animations).
No joint names are needed: the feet are the lowest joint of the clip's first
pose and the lowest joint on another branch of the skeleton.

* **Locomotion**: the feet swing past each other. Their horizontal
  separation, projected on the direction it varies most, spans more than
  :data:`STRIDE_LEGS` leg lengths and changes sign at least twice (one full
  cycle). Standing, idling and waving keep the feet where they are.
* **Run or walk**: a walk vaults over the stance leg like an inverted
  pendulum, so the root is highest when the feet pass each other; a run
  compresses the stance leg like a spring, so the root is lowest then. The
  sign of the correlation between the root's height and the feet's
  separation tells them apart. (Foot heights do not: a walk's heel-off lifts
  both ankles several centimetres at once, which looks like flight.)

Leg length is the first pose's height of the root joint above the lower foot.
Positions come from joint-local arrays, **Y up** (glTF), metres; quaternions
x, y, z, w. Pure numpy.
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core.skeleton import forward_kinematics

__all__ = ["STRIDE_LEGS", "gait_name"]

STRIDE_LEGS = 0.3
"""Feet must swing past each other by more than this many leg lengths (a walk's stride spans ~1)."""


def _branch(parents: np.ndarray, joint: int) -> set[int]:
    """``joint``, its ancestors and its descendants."""
    related = set()
    walker = joint
    while walker >= 0:
        related.add(walker)
        walker = int(parents[walker])
    for other in range(len(parents)):
        walker = other
        while walker >= 0:
            if walker == joint:
                related.add(other)
                break
            walker = int(parents[walker])
    return related


def gait_name(parents: np.ndarray, local_translations: np.ndarray, local_rotations: np.ndarray) -> str | None:
    """``"walk"``, ``"run"`` or None (not locomotion) for joint-local (F, J, 3) / (F, J, 4) arrays, Y up."""
    parents = np.asarray(parents, dtype=np.int64)
    if local_rotations.shape[0] < 3 or len(parents) < 3:
        return None
    _, positions = forward_kinematics(parents, local_rotations, local_translations)
    if not np.all(np.isfinite(positions)):
        return None
    first = positions[0]
    foot_a = int(np.argmin(first[:, 1]))
    others = [joint for joint in range(len(parents)) if joint not in _branch(parents, foot_a)]
    if not others:
        return None
    foot_b = min(others, key=lambda joint: first[joint, 1])
    root = int(np.flatnonzero(parents < 0)[0])
    leg = float(first[root, 1] - min(first[foot_a, 1], first[foot_b, 1]))
    if not leg > 0.0:
        return None
    separation = (positions[:, foot_a] - positions[:, foot_b])[:, [0, 2]]
    centred = separation - separation.mean(axis=0)
    _, _, axes = np.linalg.svd(centred, full_matrices=False)
    along = separation @ axes[0]
    sign_changes = int(np.count_nonzero(np.diff(np.sign(along[np.abs(along) > 1e-9])) != 0))
    if float(np.ptp(along)) <= STRIDE_LEGS * leg or sign_changes < 2:
        return None
    root_height = positions[:, root, 1]
    if float(np.ptp(root_height)) <= 1e-6 * leg:
        return "walk"
    correlation = float(np.corrcoef(root_height, np.abs(along))[0, 1])
    return "walk" if correlation < 0.0 else "run"

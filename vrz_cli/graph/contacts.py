"""Foot contacts of motion-graph clips: which contact point (ankle, toe) of which foot is planted.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds). The detection itself is :func:`vrz_cli.core.motion.foot_contacts`;
this module finds the contact points' world positions for all clips in one
forward-kinematics pass and scales the thresholds by each clip's leg length.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vrz_cli.core import motion
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.graph.clip import Clip, JointFrames

__all__ = [
    "CONTACT_HEIGHT_FACTOR",
    "CONTACT_SPEED_FACTOR",
    "CONTACT_SHORTEST_SECONDS",
    "leg_length",
    "foot_contacts",
    "contact_tables",
    "runs_ahead",
]

CONTACT_HEIGHT_FACTOR = 0.06
"""A contact point is planted within this many leg lengths of its ground level.

Tighter than the retargeting's 0.12 (:mod:`vrz_cli.core.retargeting`): a
transition needs one foot planted *alone*, and a loose height band would
call both feet planted around every touch-down.
"""

CONTACT_SPEED_FACTOR = 0.5
"""A planted contact point moves no faster than this many leg lengths per second."""

CONTACT_SHORTEST_SECONDS = 0.05
"""Mocap noise makes the thresholds flicker at touch-down and lift-off; runs and gaps shorter than this are noise."""


def leg_length(clip: Clip) -> float:
    """Mean hip-to-ankle length in metres (thigh plus shank bone, at frame 0), the scale of contact thresholds."""
    legs = []
    for ankle in clip.foot_joints:
        knee = int(clip.parents[ankle])
        thigh = clip.local_translations[0, knee] if knee >= 0 else np.zeros(3)
        legs.append((thigh, clip.local_translations[0, ankle]))
    return max(motion.leg_length(legs), 1e-6)


def foot_contacts(clip: Clip, *, height_factor: float = CONTACT_HEIGHT_FACTOR,
                  speed_factor: float = CONTACT_SPEED_FACTOR) -> np.ndarray:
    """(F, 2, C) booleans: contact point c of the (left, right) foot is planted at each frame.

    A point is planted when it is within ``height_factor × leg length`` of its
    ground level (the 5th percentile of its height over the clip) and slower
    than ``speed_factor × leg length`` per second
    (:func:`vrz_cli.core.motion.foot_contacts`). Contact points are the
    ankle and, if the clip names them, the toe (C = 1 or 2).
    """
    return contact_tables([clip], height_factor, speed_factor)[0][0]


def contact_tables(clips: Sequence[Clip], height_factor: float, speed_factor: float,
                   chain: JointFrames | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per clip: planted flags (F, 2, C) and speeds in m/s (F, 2, C) of the contact points.

    All clips go through one forward-kinematics call over the concatenated
    frames of the feet's joint chains; speeds and runs stop at clip ends.
    """
    left, right = clips[0].contact_joints()
    chain = JointFrames.feet_chains(clips) if chain is None else chain
    _, world = forward_kinematics(chain.parents, chain.rotations, chain.translations)
    positions = world[:, chain.column(list(left) + list(right))]
    tables = []
    for clip, start in zip(clips, chain.offsets[:-1]):
        piece = positions[start:start + clip.frame_count]
        speeds = motion.point_speeds(piece, clip.frames_per_second)
        leg = leg_length(clip)
        planted = motion.foot_contacts(piece, clip.frames_per_second, leg, height_factor=height_factor,
                                       speed_factor=speed_factor, shortest_seconds=CONTACT_SHORTEST_SECONDS, speeds=speeds)
        shape = (clip.frame_count, 2, len(left))
        tables.append((planted.reshape(shape), speeds.reshape(shape)))
    return tables


def runs_ahead(flags: np.ndarray) -> np.ndarray:
    """For booleans (F, …): how many consecutive True values start at each frame (0 where False)."""
    frame_count = flags.shape[0]
    positions = np.arange(frame_count).reshape((-1,) + (1,) * (flags.ndim - 1))
    # The first False at or after each frame, found by a reversed running minimum.
    false_at = np.where(flags, frame_count, positions)
    next_false = np.flip(np.minimum.accumulate(np.flip(false_at, axis=0), axis=0), axis=0)
    return (next_false - positions).astype(np.int64)

"""Transitions as motion: the blend of two clips with the target aligned and one foot pinned.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds, quaternions x, y, z, w). Reading of the formula (W&B eq. 3.4 and
the blend weight ``α(s) = −2(s/Δt)³ + 3(s/Δt)²``): root position
interpolated linearly, every rotation by slerp, the target clip first moved
by a rigid 2D transform about Y: the heading aligns the roots where the
blend starts, the translation puts the target's planted foot (where its pin
ends) on the source's at t1. The root is then shifted horizontally by
``Δφ(s)`` so the planted contact point (ankle or toe) stays exactly where it
was while it is planted in both clips; after lift-off the shift fades out
with the same smoothstep. Positions are continuous at both ends; the
velocity changes at a pinned end by the contact point's own residual speed
in the data (the pin removes it), which the frame choice keeps small.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import UsageError
from vrz_cli.graph.clip import Clip, apply_rigid_to_root, joint_world_positions, sample_clip, smoothstep
from vrz_cli.graph.cost import DEFAULT_BLEND_WINDOW
from vrz_cli.graph.graph import MotionGraph

__all__ = ["TransitionMotion", "blend_transition", "blend_at", "transition_motion"]


@dataclass(frozen=True, eq=False)
class TransitionMotion:
    """The frames of one blended transition, in the source clip's space.

    ``local_translations`` (F, J, 3) metres and ``local_rotations`` (F, J, 4,
    x y z w) at ``frames_per_second``, frame ``k`` at ``k / rate`` seconds
    into the blend (the first frame equals the source clip at t1; with
    ``include_end`` the last equals the aligned target at t2).
    ``alignment`` (heading rad, x m, z m) moves the target clip into the
    source's space; ``root_correction`` (F, 2) is the horizontal root shift
    Δφ (x, z metres) that keeps the pinned contact point in place.
    """

    local_translations: np.ndarray
    local_rotations: np.ndarray
    frames_per_second: float
    alignment: np.ndarray
    root_correction: np.ndarray


def blend_transition(
    clip_a: Clip,
    frame_a: int,
    clip_b: Clip,
    frame_b: int,
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    alignment: Sequence[float] = (0.0, 0.0, 0.0),
    pin_joint: int = -1,
    pin_duration: float = 0.0,
    frames_per_second: float | None = None,
    include_end: bool = False,
) -> TransitionMotion:
    """Blend ``clip_a`` from frame ``frame_a`` into ``clip_b`` arriving at ``frame_b``, over ``blend_window`` s.

    Source times ``t1 + s`` and target times ``t2 − Δt + s`` for ``s`` in
    [0, Δt); both clips hold their end poses where the window runs past them.
    The target's root is first moved by ``alignment``; the root position is
    interpolated linearly and every joint rotation by slerp with ``α(s) =
    smoothstep(s/Δt)``. With ``pin_joint`` ≥ 0 the root is shifted
    horizontally so that joint stays at its position at ``s = 0`` for the
    first ``pin_duration`` seconds; the shift then fades out (smoothstep) by
    the end of the window. The output rate defaults to ``clip_a``'s.
    """
    rate = clip_a.frames_per_second if frames_per_second is None else float(frames_per_second)
    if not (rate > 0.0 and math.isfinite(rate)):
        raise UsageError(f"frames_per_second must be positive, got {frames_per_second!r}")
    window = float(blend_window)
    if not (window > 0.0 and math.isfinite(window)):
        raise UsageError(f"blend_window must be a positive number of seconds, got {blend_window!r}")
    count = max(1, int(round(window * rate)))
    offsets = np.minimum(np.arange(count + (1 if include_end else 0)) / rate, window)
    alignment = np.asarray(alignment, dtype=np.float64).reshape(3)
    translations, rotations, correction = blend_at(clip_a, frame_a, clip_b, frame_b, offsets, window, alignment,
                                                    int(pin_joint), float(pin_duration))
    return TransitionMotion(
        local_translations=translations,
        local_rotations=rotations,
        frames_per_second=rate,
        alignment=alignment,
        root_correction=correction,
    )


def blend_at(clip_a: Clip, frame_a: int, clip_b: Clip, frame_b: int, offsets: np.ndarray, window: float,
              alignment: np.ndarray, pin_joint: int, pin_duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Blended local (translations, rotations) and the root shift (x, z) at ``offsets`` seconds into the blend."""
    offsets = np.asarray(offsets, dtype=np.float64)
    pin_end = float(np.clip(pin_duration, 0.0, window))
    # Two extra samples: the anchor (s = 0) and the pin's end, where the fade starts from the exact shift.
    sample_offsets = np.concatenate((offsets, [0.0, pin_end]))
    translations_a, rotations_a = sample_clip(clip_a, frame_a / clip_a.frames_per_second + sample_offsets)
    translations_b, rotations_b = sample_clip(clip_b, frame_b / clip_b.frames_per_second - window + sample_offsets)
    root = clip_a.root_joint
    translations_b[:, root], rotations_b[:, root] = apply_rigid_to_root(alignment, translations_b[:, root], rotations_b[:, root])
    weight = smoothstep(sample_offsets / window)
    translations = translations_a * (1.0 - weight)[:, None, None] + translations_b * weight[:, None, None]
    rotations = quat.slerp(rotations_a, rotations_b, weight[:, None])
    correction = np.zeros((sample_offsets.size, 2))
    if pin_joint >= 0:
        pinned = joint_world_positions(clip_a.parents, [pin_joint], translations, rotations)[:, 0]
        held = pinned[-2, [0, 2]] - pinned[:, [0, 2]]
        fade = 1.0 - smoothstep((sample_offsets - pin_end) / max(window - pin_end, 1e-9))
        correction = np.where((sample_offsets <= pin_end)[:, None], held, held[-1][None, :] * fade[:, None])
        translations[:, root, 0] += correction[:, 0]
        translations[:, root, 2] += correction[:, 1]
    return translations[:-2], rotations[:-2], correction[:-2]


def transition_motion(graph: MotionGraph, edge_index: int, *, frames_per_second: float | None = None,
                      include_end: bool = False) -> TransitionMotion:
    """The blended frames of transition edge ``edge_index`` of ``graph`` (see :func:`blend_transition`)."""
    if not 0 <= edge_index < graph.edge_count:
        raise UsageError(f"edge {edge_index!r} is not an edge of the graph (0…{graph.edge_count - 1})")
    edge = graph.edges[edge_index]
    if edge.kind != "transition":
        raise UsageError(f"edge {edge_index!r} is a {edge.kind!r} edge, not a transition")
    source_clip = int(graph.node_clips[edge.source])
    target_clip = int(graph.node_clips[edge.target])
    return blend_transition(
        graph.clips[source_clip], int(graph.node_frames[edge.source]),
        graph.clips[target_clip], int(graph.node_frames[edge.target]),
        blend_window=edge.blend_window, alignment=edge.alignment, pin_joint=edge.pin_joint,
        pin_duration=edge.pin_duration,
        frames_per_second=graph.frames_per_second if frames_per_second is None else frames_per_second,
        include_end=include_end,
    )

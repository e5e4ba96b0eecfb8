"""How smooth transitions are: per-frame velocity changes against the source clips, and the pinned foot's slide.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds). Everything is measured on **world joint positions** at the output
rate ``r`` (the graph's :attr:`~vrz_cli.graph.graph.MotionGraph.frames_per_second`):

* the **root** is the body root, the joint where the legs branch
  (:func:`vrz_cli.core.motion.body_root`: the pelvis), not the skeleton's top
  joint: a capture with a static reference root above the pelvis (the Bandai
  Namco set's ``joint_Root``) moves that joint only by the bookkeeping of the
  alignment. Only the body root and the joints below it are measured;
* the velocity of joint ``j`` over frame ``f`` is ``v_f = (p_{f+1} − p_f) · r``
  (m/s), and the **per-frame speed change** at frame ``f`` is
  ``|v_f − v_{f−1}|`` (m/s per frame: the norm of the velocity change, so a
  change of direction counts as well as one of magnitude);
* the **source bound** of joint ``j`` is the largest per-frame speed change
  of ``j`` over every frame of every source clip (clips resampled at ``r`` if
  their rate differs); the root's is the root joint's, the overall one the
  largest over joints;
* a transition's figure is the largest per-frame speed change over its
  blended frames **and both seams**: two source frames before t1, the blend
  frames ``s = 0 … Δt`` (the last is the aligned target at t2) and two
  aligned target frames after t2, so a jump where the transition meets the
  clips counts too;
* the **pinned slide** is the largest horizontal distance of the pinned
  contact point from where it was at ``s = 0``, over the blend frames inside
  the pin (``s ≤ pin_duration``), its **sink** how far it comes there below
  the lowest that joint ever is in the source and the target clip; **pin
  coverage** is ``pin_duration / Δt``.

:func:`plain_blend_speed_changes` is the same figure for candidate
transitions before a graph exists, vectorised over all of them: the blend
without the pin (the pin turns only the pinned leg's hip, knee and ankle,
which moves its knee, ankle and toe: every other joint's figure is exact),
which :func:`vrz_cli.graph.build.build_motion_graph` uses to reject
transitions rougher than the clips (:func:`smooth_candidates`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import motion, quat
from vrz_cli.core.motion import body_root
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.graph.blend import transition_motion
from vrz_cli.graph.clip import Clip, JointFrames, apply_rigid_to_root, blend_offsets, rotate_xz, sample_clip, smoothstep
from vrz_cli.graph.graph import MotionGraph
from vrz_cli.core.parallel import local_workers, shared_map

__all__ = ["TransitionSmoothness", "measured_joints", "plain_blend_speed_changes", "smooth_candidates", "source_speed_bounds",
           "speed_changes", "transition_smoothness", "within_source_bounds"]

SEAM_FRAMES = 2
"""Clip frames measured on each side of a transition: enough for the velocity change at the seam frame."""


@dataclass(frozen=True, eq=False)
class TransitionSmoothness:
    """Per-frame speed changes (m/s per frame) inside the transitions of a graph against its source clips.

    ``edges`` (T,) are the transition edge indices; ``joint_changes`` (T, J)
    the largest per-frame speed change of each joint inside each transition
    (seams included); ``source_bounds`` (J,) the largest of each joint over
    all source clip frames. ``slides`` (T,) metres: the pinned contact
    point's largest horizontal distance from its position at the blend's
    start while pinned, ``sinks`` (T,) metres how far it comes below the
    lowest it is in either clip; ``coverage`` (T,) the pinned fraction of the blend window.
    ``root`` is the body root's index (the pelvis), ``measured`` (J,)
    booleans the joints that count: the body root and the joints below it.
    """

    edges: np.ndarray
    joint_changes: np.ndarray
    source_bounds: np.ndarray
    slides: np.ndarray
    sinks: np.ndarray
    coverage: np.ndarray
    root: int
    measured: np.ndarray

    @property
    def max_root_change(self) -> float:
        return float(self.joint_changes[:, self.root].max(initial=0.0))

    @property
    def max_joint_change(self) -> float:
        return float(self.joint_changes[:, self.measured].max(initial=0.0))

    @property
    def source_root_bound(self) -> float:
        return float(self.source_bounds[self.root])

    @property
    def source_joint_bound(self) -> float:
        return float(self.source_bounds[self.measured].max(initial=0.0))

    @property
    def over_bound(self) -> np.ndarray:
        """(T,) booleans: some joint of the transition changes speed faster than that joint ever does in the clips."""
        over = self.joint_changes > self.source_bounds[None, :] + 1e-9
        return np.any(over[:, self.measured], axis=1)

    def summary(self) -> dict[str, float]:
        """The headline figures as plain numbers (m/s per frame, metres, fractions)."""
        coverage = self.coverage if self.coverage.size else np.zeros(1)
        return {
            "transitions": int(self.edges.size),
            "max_root_change": self.max_root_change,
            "source_root_bound": self.source_root_bound,
            "max_joint_change": self.max_joint_change,
            "source_joint_bound": self.source_joint_bound,
            "transitions_over_bound": int(np.count_nonzero(self.over_bound)),
            "max_pinned_slide": float(self.slides.max(initial=0.0)),
            "max_pinned_sink": float(self.sinks.max(initial=0.0)),
            "whole_window_pins": float(np.mean(coverage >= 1.0 - 1e-6)),
            "median_pin_coverage": float(np.median(coverage)),
            "pin_coverage_at_most_third": float(np.mean(coverage <= 1.0 / 3.0 + 1e-9)),
        }


def _world_positions(parents: np.ndarray, translations: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    _, positions = forward_kinematics(parents, rotations, translations)
    return positions


def _subtree(parents: np.ndarray, top: int) -> np.ndarray:
    """(J,) booleans: ``top`` and every joint below it (parents come first)."""
    inside = np.zeros(parents.size, dtype=bool)
    inside[top] = True
    for joint in range(top + 1, parents.size):
        inside[joint] = parents[joint] >= 0 and inside[parents[joint]]
    return inside


def measured_joints(clip: Clip) -> tuple[int, np.ndarray]:
    """The body root's index (the pelvis) and (J,) booleans of the joints that count: the body root and those below it."""
    root = body_root(clip.parents, clip.foot_joints)
    return root, _subtree(clip.parents, root)


def speed_changes(positions: np.ndarray, rate: float) -> np.ndarray:
    """(F − 2, J) per-frame speed changes ``|v_f − v_{f−1}|`` (m/s) of world positions (F, J, 3) at ``rate`` Hz."""
    velocities = np.diff(positions, axis=0) * rate
    return np.linalg.norm(np.diff(velocities, axis=0), axis=-1)


def source_speed_bounds(clips: Sequence[Clip], rate: float) -> np.ndarray:
    """(J,) the largest per-frame speed change of each joint over all frames of ``clips``, at ``rate`` Hz."""
    return _clip_statistics(clips, rate)[0]


def _clip_statistics(clips: Sequence[Clip], rate: float, world: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The source bounds (J,) m/s and each clip's lowest height of each joint (C, J) metres, from one pass over the clips.

    ``world`` (F, J, 3): the world positions of all clips' native frames,
    concatenated (``JointFrames.of(clips, …)``'s rows), if already computed;
    forward kinematics is per frame, so they are the numbers computed here.
    """
    bounds = np.zeros(clips[0].joint_count)
    lowest = np.zeros((len(clips), clips[0].joint_count))
    first = 0
    for index, clip in enumerate(clips):
        native = abs(clip.frames_per_second - rate) < 1e-9
        if native:
            translations, rotations = clip.local_translations, clip.local_rotations
        else:
            translations, rotations = sample_clip(clip, np.arange(int(clip.duration * rate) + 1) / rate)
        if native and world is not None:
            positions = world[first:first + clip.frame_count]
        else:
            positions = _world_positions(clip.parents, translations, rotations)
        first += clip.frame_count
        lowest[index] = positions[..., 1].min(axis=0)
        if translations.shape[0] >= 3:
            bounds = np.maximum(bounds, speed_changes(positions, rate).max(axis=0))
    return bounds, lowest


def transition_smoothness(graph: MotionGraph, edges: Sequence[int] | None = None) -> TransitionSmoothness:
    """Measure the transitions ``edges`` (default all) of ``graph`` as the module docstring defines.

    Each transition is played by :func:`vrz_cli.graph.blend.transition_motion`
    (the motion :func:`~vrz_cli.graph.search.assemble_motion` plays) in its
    source clip's space, between source and aligned target frames.
    """
    rate = graph.frames_per_second
    if edges is None:
        edges = np.flatnonzero(graph.edge_kinds == "transition")
    edges = np.asarray(edges, dtype=np.int64)
    parents = graph.clips[0].parents
    top = graph.clips[0].root_joint
    root, measured = measured_joints(graph.clips[0])
    changes = np.zeros((edges.size, graph.clips[0].joint_count))
    slides = np.zeros(edges.size)
    sinks = np.zeros(edges.size)
    coverage = np.zeros(edges.size)
    seam = np.arange(1, SEAM_FRAMES + 1) / rate
    bounds, lowest = _clip_statistics(graph.clips, rate)
    for row, edge_index in enumerate(edges):
        edge = graph.edges[int(edge_index)]
        source = graph.clips[int(graph.node_clips[edge.source])]
        target = graph.clips[int(graph.node_clips[edge.target])]
        t1 = graph.node_frames[edge.source] / source.frames_per_second
        t2 = graph.node_frames[edge.target] / target.frames_per_second
        motion = transition_motion(graph, int(edge_index), include_end=True)
        before_t, before_r = sample_clip(source, t1 - seam[::-1])
        after_t, after_r = sample_clip(target, t2 + seam)
        after_t[:, top], after_r[:, top] = apply_rigid_to_root(np.asarray(edge.alignment), after_t[:, top], after_r[:, top])
        translations = np.concatenate((before_t, motion.local_translations, after_t))
        rotations = np.concatenate((before_r, motion.local_rotations, after_r))
        positions = _world_positions(parents, translations, rotations)
        changes[row] = speed_changes(positions, rate).max(axis=0)
        window = edge.blend_window
        coverage[row] = min(edge.pin_duration / window, 1.0) if window > 0 else 0.0
        if edge.pin_joint >= 0:
            blend = positions[SEAM_FRAMES:SEAM_FRAMES + motion.local_translations.shape[0], edge.pin_joint]
            inside = np.arange(blend.shape[0]) / rate <= edge.pin_duration + 1e-6
            slides[row] = float(np.linalg.norm(blend[inside][:, [0, 2]] - blend[0, [0, 2]], axis=-1).max())
            ground = min(lowest[int(graph.node_clips[edge.source]), edge.pin_joint],
                         lowest[int(graph.node_clips[edge.target]), edge.pin_joint])
            sinks[row] = float(max(0.0, ground - blend[inside][:, 1].min()))
    return TransitionSmoothness(edges=edges, joint_changes=changes, source_bounds=bounds, slides=slides, sinks=sinks,
                                coverage=coverage, root=root, measured=measured)


def _blend_offsets(blend_window: float, rate: float) -> np.ndarray:
    """Seconds from t1 of the frames :func:`transition_smoothness` measures: seams, the blend ``s = 0 … Δt``, seams."""
    seam = np.arange(1, SEAM_FRAMES + 1) / rate
    return np.concatenate((-seam[::-1], blend_offsets(blend_window, rate), blend_window + seam))


def _brackets(table: JointFrames, clip_index: np.ndarray, times: np.ndarray, tolerance: float):
    """Table rows around samples at ``times`` s of clips ``clip_index``: (row, upper row, fraction, native).

    A sample within ``tolerance`` frames of a native frame is that frame
    (``native``; ``row`` is it); the others lie ``fraction`` of the way from
    ``row`` to ``upper``, as :meth:`JointFrames.sample` interpolates them.
    """
    lower, upper, fraction = motion.frame_brackets(times, table.rates[clip_index], table.counts[clip_index])
    offsets = table.offsets[clip_index]
    on_upper = fraction >= 1.0 - tolerance
    native = (fraction <= tolerance) | on_upper
    return np.where(on_upper, offsets + upper, offsets + lower), offsets + upper, fraction, native


def _pose(table: JointFrames, brackets, chosen: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Local (translations, rotations) of every joint at the samples ``chosen`` of :func:`_brackets`' answer."""
    row, upper, fraction, native = (value[chosen] for value in brackets)
    translations, rotations = table.translations[row], table.rotations[row]
    between = np.flatnonzero(~native)
    if between.size:
        translations[between], rotations[between] = motion.interpolate_frames(
            table.translations, table.rotations, row[between], upper[between], fraction[between])
    return translations, rotations


SNAP_FRAMES = 1e-6
"""How close to a native frame (in frames) a sample is taken as it by the float32 screen of :func:`smooth_candidates`.

Candidate transitions start and end on native frames, but the stored
window (float32, 0.3 s is 0.30000001 s) puts the target's samples 4e-7
frames off them; taking them as native changes a figure by about 1e-6 m/s
per frame, which the screen's tolerance (:func:`_screen`) covers.
"""

CHUNK_SAMPLES = 1 << 17
"""Joint samples (transitions × frames × joints) measured at once by :func:`plain_blend_speed_changes` (about 30 MB).

Far smaller chunks than 2^20 keep fewer and smaller temporaries in flight (fewer page faults and
cache misses per sample): the float64 measurement of the bandai1 S0 graph's 25,452 transitions took 2.4 s
against 3.2 s with 2^20, the same figures."""

SCREEN_SAMPLES = 1 << 15
"""Transition frames (transitions × frames) screened at once by :func:`_screen`: 128 KB per float32 row of
temporaries (on the bandai1 S0 graph 0.46–0.48 s CPU, as at 2^14; 0.48–0.57 s at 2^16)."""

ROUNDING = 2.0 ** -24
"""The unit roundoff of float32: every float32 operation of :func:`_screen` errs by at most this, relative."""


def plain_blend_speed_changes(clips: Sequence[Clip], source_clip: np.ndarray, source_frame: np.ndarray,
                              target_clip: np.ndarray, target_frame: np.ndarray, alignment: np.ndarray,
                              blend_window: float, rate: float, *, exact: bool = True, chunk: int | None = None) -> np.ndarray:
    """(N, J) the largest per-frame speed change (m/s per frame) of each joint in N candidate transitions, seams included.

    Transition ``n`` blends clip ``source_clip[n]`` from native frame
    ``source_frame[n]`` into ``target_clip[n]`` arriving at native frame
    ``target_frame[n]`` over ``blend_window`` seconds, the target moved by
    ``alignment[n]`` (heading rad, x m, z m), output at ``rate`` Hz, as
    :func:`vrz_cli.graph.blend.blend_at` blends it without the pin: root
    and every joint translation interpolated linearly, rotations by slerp,
    both with the smoothstep weight. The frames are those
    :func:`transition_smoothness` measures (two source frames before t1,
    ``s = 0 … Δt``, two target frames after t2), so for every joint but the
    pinned leg's knee, ankle and toe (which the pin's hip and knee turns
    move) the figure is the one it measures. Without ``exact``, the float32
    screen of :func:`smooth_candidates` (:func:`_screen`): the same figures
    within its tolerance. Vectorised over transitions, ``chunk`` at a time
    (default: :data:`CHUNK_SAMPLES` joint samples, about 250 bytes each;
    :data:`SCREEN_SAMPLES` transition frames for the screen).
    """
    source_clip = np.asarray(source_clip, dtype=np.int64)
    target_clip = np.asarray(target_clip, dtype=np.int64)
    count = source_clip.size
    joints = clips[0].joint_count
    result = np.zeros((count, joints))
    if count == 0:
        return result
    table = JointFrames.of(clips, range(joints))
    rates = table.rates
    t1 = np.asarray(source_frame, dtype=np.float64) / rates[source_clip]
    t2 = np.asarray(target_frame, dtype=np.float64) / rates[target_clip]
    alignment = np.asarray(alignment, dtype=np.float64).reshape(count, 3)
    window = float(blend_window)
    root = clips[0].root_joint
    if not exact:
        world = _world_positions(table.parents, table.translations, table.rotations)
        return _screen(table, world, root, source_clip, t1, target_clip, t2, alignment, window, float(rate), chunk)[0]
    offsets = _blend_offsets(window, float(rate))
    weight = smoothstep(offsets / window)
    chunk = max(1, CHUNK_SAMPLES // (offsets.size * joints)) if chunk is None else int(chunk)
    for start in range(0, count, chunk):
        rows = slice(start, min(start + chunk, count))
        size = rows.stop - rows.start
        times_a = (t1[rows, None] + offsets[None, :]).reshape(-1)
        times_b = (t2[rows, None] - window + offsets[None, :]).reshape(-1)
        brackets_a = _brackets(table, np.repeat(source_clip[rows], offsets.size), times_a, 0.0)
        brackets_b = _brackets(table, np.repeat(target_clip[rows], offsets.size), times_b, 0.0)
        moves = np.repeat(alignment[rows], offsets.size, axis=0)
        blend = np.tile(weight, size)
        posed = np.arange(blend.size)
        translations_a, rotations_a = _pose(table, brackets_a, posed)
        translations_b, rotations_b = _pose(table, brackets_b, posed)
        translations_b[:, root], rotations_b[:, root] = apply_rigid_to_root(moves, translations_b[:, root],
                                                                            rotations_b[:, root])
        translations = translations_a * (1.0 - blend)[:, None, None] + translations_b * blend[:, None, None]
        # Slerp only inside the window: outside it the weight is 0 or 1 and the pose is one clip's.
        rotations = np.where((blend >= 1.0)[:, None, None], rotations_b, rotations_a)
        mixed = np.flatnonzero((blend > 0.0) & (blend < 1.0))
        rotations[mixed] = quat.slerp(rotations_a[mixed], rotations_b[mixed], blend[mixed, None])
        positions = _world_positions(table.parents, translations, rotations)
        velocities = np.diff(positions.reshape(size, offsets.size, joints, 3), axis=1) * rate
        result[rows] = np.linalg.norm(np.diff(velocities, axis=1), axis=-1).max(axis=1)
    return result


# The float32 screen. Components lead (structure of arrays: (4, J, samples) quaternions x y z w, (3, J, samples)
# vectors), so every operation runs over contiguous samples. Products by quat.multiply_components; rotation and
# slerp of its own in float32 (the core's cast to float64), which nothing but the screen uses; a transition it
# cannot settle is measured exactly.

def _multiply32(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` of (4, …) float32 quaternions (x, y, z, w leading)."""
    return np.stack(quat.multiply_components(a, b))


def _rotate32(q: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """(3, …) ``vector`` rotated by (4, …) unit quaternions ``q``, as :func:`vrz_cli.core.quat.rotate`."""
    x, y, z, w = q
    vx, vy, vz = vector
    tx, ty, tz = 2.0 * (y * vz - z * vy), 2.0 * (z * vx - x * vz), 2.0 * (x * vy - y * vx)
    return np.stack((vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)))


def _slerp32(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Shortest-arc slerp of (4, …) float32 quaternions, ``t`` (…) in (0, 1), as :func:`vrz_cli.core.quat.slerp`.

    ``normalize(sin((1 − t)θ) a ± sin(tθ) b)``: slerp's weights without
    their common 1/sin θ, which the normalisation removes; θ is kept at
    least arccos(1 − 2⁻²⁴) (3e-4 rad), where the weights are (1 − t, t) to
    1e-8 and a ≈ ±b, so no special case for equal rotations.
    """
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    theta = np.arccos(np.minimum(np.abs(dot), np.float32(1.0 - ROUNDING)))
    mixed = np.sin((1.0 - t) * theta) * a + (np.sin(t * theta) * np.copysign(np.float32(1.0), dot)) * b
    return mixed / np.sqrt(mixed[0] * mixed[0] + mixed[1] * mixed[1] + mixed[2] * mixed[2] + mixed[3] * mixed[3])


def _local32(table, tables32, brackets, samples: np.ndarray, top: int):
    """Float32 local rotations (4, J, m) and translations (3, V, m) at ``samples`` of :func:`_brackets`' answer, and the
    top joint's translation (m, 3) in float64 (it carries the large root coordinates).

    ``tables32``: the table's rotations (4, J, F) and the translations of its
    V joints whose translation varies (3, V, F), float32.
    """
    rotations32, translations32 = tables32
    row, upper, fraction, native = (value[samples] for value in brackets)
    rotations = np.take(rotations32, row, axis=2)
    translations = np.take(translations32, row, axis=2)
    root = table.translations[row, top]
    between = np.flatnonzero(~native)
    if between.size:
        # As motion.interpolate_frames: translations linearly, rotations by slerp, from row to upper.
        weight = fraction[between]
        upper_rows = upper[between]
        rotations[:, :, between] = _slerp32(rotations[:, :, between], np.take(rotations32, upper_rows, axis=2),
                                            weight.astype(np.float32))
        translations[:, :, between] = (translations[:, :, between] * (1.0 - weight).astype(np.float32)
                                       + np.take(translations32, upper_rows, axis=2) * weight.astype(np.float32))
        root[between] = root[between] * (1.0 - weight)[:, None] + table.translations[upper_rows, top] * weight[:, None]
    return rotations, translations, root


def _screen(table: JointFrames, world: np.ndarray, top: int, source_clip: np.ndarray, t1: np.ndarray,
            target_clip: np.ndarray, t2: np.ndarray, alignment: np.ndarray, window: float, rate: float,
            chunk: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`plain_blend_speed_changes`' figures (N, J) in float32 arithmetic, and (N,) bounds on their error (m/s per frame).

    ``world`` (F, J, 3) are the world positions of ``table``'s frames
    (float64). Frames of one clip alone (the seams, ``s = 0``, ``s = Δt``)
    come from them, the others from a float32 blend and forward kinematics;
    samples within :data:`SNAP_FRAMES` of a native frame are taken as it.
    Positions are taken relative to each transition's source root at its
    first frame (speed changes do not depend on that origin), so they stay
    within the body's reach R of it (metres).

    The error bound, a priori in the usual model of rounding (each float32
    operation errs by at most u = 2⁻²⁴ relative): the local rotations of a
    level (rounded, slerped) and their product with the parent's err by at
    most 25u, so a joint at depth d of the tree has its world rotation off
    by at most 25du and its position by at most u(dR + (50d + 8)L), with L
    the longest chain of bone lengths (m); slerp's arccos is ill-conditioned
    only near θ = 0, where its error moves the result by about θ·δθ.
    Snapping moves a sample by at most SNAP_FRAMES of a frame, to first
    order SNAP_FRAMES times the largest distance a joint moves between two
    frames of a clip (m). A figure |p_{f+1} − 2p_f + p_{f−1}|·r
    is off by at most 4r times the positions' error; the bound is twice
    that. On the bandai1 S0 graph it is 5.3–5.4e-3 m/s per frame, the largest
    error found 4.4e-5.
    """
    joints = table.parents.size
    parents = table.parents
    count = source_clip.size
    # Bones of a fixed length (most skeletons' every joint but the root) are not gathered per sample.
    constant = np.all(table.translations == table.translations[:1], axis=(0, 2))
    constant[top] = True  # its translation is blended in float64 (root_a, root_b below)
    column = np.cumsum(~constant) - 1
    tables32 = (np.ascontiguousarray(table.rotations.transpose(2, 1, 0), dtype=np.float32),
                np.ascontiguousarray(table.translations[:, ~constant].transpose(2, 1, 0), dtype=np.float32))
    base = world[:, top]
    # Each frame's joints relative to its top joint: small numbers, exact enough in float32.
    relative = np.ascontiguousarray((world - base[:, None]).transpose(2, 1, 0), dtype=np.float32)
    # Upper bounds, by components (a 2-D reduction over frames is much faster than a norm per frame).
    flat = table.translations.reshape(table.translations.shape[0], -1)
    bones = np.maximum(flat.max(axis=0), -flat.min(axis=0)).reshape(joints, 3)
    chain, depth = np.zeros(joints), np.zeros(joints, dtype=np.int64)
    for joint in range(joints):
        if parents[joint] >= 0:
            chain[joint] = chain[parents[joint]] + np.linalg.norm(bones[joint])
            depth[joint] = depth[parents[joint]] + 1
    inside = np.ones(world.shape[0] - 1, dtype=bool)
    inside[table.offsets[1:-1] - 1] = False
    frame_steps = np.abs(world[1:] - world[:-1]).reshape(inside.size, -1).max(axis=1)
    step = np.sqrt(3.0) * float(frame_steps[inside].max(initial=0.0))
    deepest = float(depth.max())
    offsets = _blend_offsets(window, rate)
    frames = offsets.size
    weight = smoothstep(offsets / window)
    changes, tolerance = np.zeros((count, joints)), np.zeros(count)
    chunk = max(1, SCREEN_SAMPLES // frames) if chunk is None else int(chunk)

    def screen(start: int) -> tuple[np.ndarray, np.ndarray]:
        # One chunk of transitions: its rows of ``changes`` and ``tolerance``.
        rows = slice(start, min(start + chunk, count))
        size = rows.stop - rows.start
        # Sample k = s · size + n: frame s of transition n, so one frame of every transition is contiguous.
        brackets_a = _brackets(table, np.tile(source_clip[rows], frames), (t1[None, rows] + offsets[:, None]).ravel(),
                               SNAP_FRAMES)
        brackets_b = _brackets(table, np.tile(target_clip[rows], frames),
                               (t2[None, rows] - window + offsets[:, None]).ravel(), SNAP_FRAMES)
        origin = table.translations[brackets_a[0][:size], top]
        positions = np.empty((3, joints, frames, size), dtype=np.float32)
        alone_a = (weight <= 0.0) & brackets_a[3].reshape(frames, size).all(axis=1)
        alone_b = (weight >= 1.0) & brackets_b[3].reshape(frames, size).all(axis=1) & ~alone_a
        for alone, brackets, target in ((alone_a, brackets_a, False), (alone_b, brackets_b, True)):
            samples = (np.flatnonzero(alone)[:, None] * size + np.arange(size)).ravel()
            row = brackets[0][samples]
            moved, shift = np.take(relative, row, axis=2), base[row]
            if target:
                # The target's frames moved by the alignment, a rigid motion about Y (its rotation part unused here).
                move = np.tile(alignment[rows], (int(alone.sum()), 1))
                moved[0], moved[2] = rotate_xz(move[:, 0].astype(np.float32), moved[0], moved[2])
                shift = apply_rigid_to_root(move, shift, np.zeros((samples.size, 4)))[0]
            shift = shift - np.tile(origin, (int(alone.sum()), 1))
            positions[:, :, alone] = (moved + shift.T.astype(np.float32)[:, None]).reshape(3, joints, -1, size)
        posed = ~(alone_a | alone_b)
        samples = (np.flatnonzero(posed)[:, None] * size + np.arange(size)).ravel()
        rotations_a, translations_a, root_a = _local32(table, tables32, brackets_a, samples, top)
        rotations_b, translations_b, root_b = _local32(table, tables32, brackets_b, samples, top)
        move = np.tile(alignment[rows], (int(posed.sum()), 1))
        root_b, turned = apply_rigid_to_root(move, root_b, rotations_b[:, top].T.astype(np.float64))
        rotations_b[:, top] = turned.T
        blend = np.repeat(weight[posed], size)
        root_position = (root_a * (1.0 - blend)[:, None] + root_b * blend[:, None]
                         - np.tile(origin, (int(posed.sum()), 1))).T.astype(np.float32)
        blend32 = blend.astype(np.float32)
        mixed = (blend > 0.0) & (blend < 1.0)
        if mixed.all():
            rotations = _slerp32(rotations_a, rotations_b, blend32)
        else:
            rotations = np.where(blend >= 1.0, rotations_b, rotations_a)
            rotations[:, :, mixed] = _slerp32(rotations_a[:, :, mixed], rotations_b[:, :, mixed], blend32[mixed])
        world_rotations = np.empty_like(rotations)
        out = np.empty((3, joints, samples.size), dtype=np.float32)
        for joint in range(joints):
            parent = parents[joint]
            if constant[joint]:
                bone = table.translations[0, joint].astype(np.float32)[:, None]
            else:
                bone = translations_a[:, column[joint]] * (1.0 - blend32) + translations_b[:, column[joint]] * blend32
            if parent < 0:
                world_rotations[:, joint] = rotations[:, joint]
                out[:, joint] = root_position if joint == top else bone
                continue
            out[:, joint] = out[:, parent] + _rotate32(world_rotations[:, parent], bone) if bone.any() else out[:, parent]
            world_rotations[:, joint] = _multiply32(world_rotations[:, parent], rotations[:, joint])
        positions[:, :, posed] = out.reshape(3, joints, -1, size)
        jerk = positions[:, :, 2:] - 2.0 * positions[:, :, 1:-1] + positions[:, :, :-2]
        peak = (jerk[0] * jerk[0] + jerk[1] * jerk[1] + jerk[2] * jerk[2]).max(axis=1)
        flat = positions.reshape(-1, size)
        reach = np.sqrt(3.0) * np.maximum(flat.max(axis=0), -flat.min(axis=0)).astype(np.float64)
        error = ROUNDING * (deepest * reach + (50.0 * deepest + 8.0) * chain.max()) + SNAP_FRAMES * step
        return (np.sqrt(peak) * np.float32(rate)).T, 2.0 * 4.0 * rate * error

    starts = range(0, count, chunk)
    # On threads: numpy releases the GIL in the chunks' array passes, and the screen is too short to pay for forking.
    parts = shared_map(screen, starts, local_workers(), processes=False)
    for start, (chunk_changes, chunk_tolerance) in zip(starts, parts):
        changes[start:start + chunk_changes.shape[0]] = chunk_changes
        tolerance[start:start + chunk_changes.shape[0]] = chunk_tolerance
    return changes, tolerance


def _margins(changes: np.ndarray, bounds: np.ndarray, root: int, measured: np.ndarray) -> np.ndarray:
    """(N,) how far (m/s per frame) each transition stays under the nearer of its two bounds (negative: over)."""
    root_margin = bounds[root] - changes[:, root]
    joint_margin = bounds[measured].max(initial=0.0) - changes[:, measured].max(axis=1, initial=0.0)
    return np.minimum(root_margin, joint_margin)


def within_source_bounds(changes: np.ndarray, clips: Sequence[Clip], rate: float) -> np.ndarray:
    """(N,) booleans: transitions whose per-joint speed changes ``changes`` (N, J) meet the clips' bounds.

    The test of the smoothness goal: the body root's largest per-frame
    speed change at most the root's largest within ``clips`` (at ``rate``
    Hz), and every measured joint's at most the largest of any measured
    joint within them (:func:`source_speed_bounds`); the same 1e-9 m/s
    slack as :attr:`TransitionSmoothness.over_bound`.
    """
    root, measured = measured_joints(clips[0])
    return _margins(np.asarray(changes, dtype=np.float64), source_speed_bounds(clips, rate), root, measured) >= -1e-9


def smooth_candidates(clips: Sequence[Clip], source_clip: np.ndarray, source_frame: np.ndarray, target_clip: np.ndarray,
                      target_frame: np.ndarray, alignment: np.ndarray, blend_window: float, rate: float) -> np.ndarray:
    """(N,) booleans: the candidate transitions whose plain blend meets the clips' bounds (:func:`within_source_bounds`).

    Arguments as :func:`plain_blend_speed_changes`. A float32 screen
    (:func:`_screen`) settles every transition further than its error
    bound from a bound; the others are measured again exactly, so the
    answer is the exact test's.
    """
    source_clip = np.asarray(source_clip, dtype=np.int64)
    target_clip = np.asarray(target_clip, dtype=np.int64)
    if source_clip.size == 0:
        return np.ones(0, dtype=bool)
    root, measured = measured_joints(clips[0])
    table = JointFrames.of(clips, range(clips[0].joint_count))
    world = _world_positions(table.parents, table.translations, table.rotations)
    bounds = _clip_statistics(clips, rate, world)[0]
    if source_clip.size == 0:
        return np.zeros(0, dtype=bool)
    t1 = np.asarray(source_frame, dtype=np.float64) / table.rates[source_clip]
    t2 = np.asarray(target_frame, dtype=np.float64) / table.rates[target_clip]
    moves = np.asarray(alignment, dtype=np.float64).reshape(source_clip.size, 3)
    changes, tolerance = _screen(table, world, clips[0].root_joint, source_clip, t1, target_clip, t2, moves,
                                 float(blend_window), float(rate))
    margins = _margins(changes, bounds, root, measured)
    close = np.flatnonzero(np.abs(margins + 1e-9) <= tolerance)
    if close.size:
        again = [np.asarray(value)[close] for value in (source_clip, source_frame, target_clip, target_frame, moves)]
        exact = plain_blend_speed_changes(clips, *again, blend_window, rate, exact=True)
        margins[close] = _margins(exact, bounds, root, measured)
    return margins >= -1e-9

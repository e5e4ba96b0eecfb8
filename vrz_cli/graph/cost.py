"""The transition cost Θ of motion graphs: the analysis grid, its features and Θ of given pairs.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds, quaternions x, y, z, w). Reading of the formula (Wang and
Bodenheimer 2003, eq. 3.6, as VRZula formulates it):

* ``Θ(t1, t2) = Σ_i u_i |P1(t1 + s_i), P2(t2 − Δt + s_i)|`` over
  ``s = (0, Δt/2, Δt)`` with ``u = (2/5, 1/5, 2/5)`` and the posture
  distance of :mod:`vrz_cli.graph.features`: the blend runs over
  ``[t1, t1 + Δt]`` of the source clip and ``[t2 − Δt, t2]`` of the target,
  so a transition edge goes from node (clip 1, t1) to node (clip 2, t2) and
  lasts ``Δt`` seconds.
* Θ is evaluated on an *analysis grid*: every clip resampled near 30 Hz, at
  the rate that puts ``Δt/2`` on a whole number of samples, so the three
  samples of Θ fall on grid frames.
* The searches evaluate Θ blockwise in float32 (:mod:`vrz_cli.graph.blocks`,
  never a dense N×N matrix).
* With the ``thesis`` metric (:mod:`vrz_cli.graph.features`) the root term
  of sample ``s`` compares root positions relative to the blend window's
  start, so each of the three samples has its own root feature
  (:attr:`AnalysisGrid.root_tables`); the ``vrz`` velocity term is the same
  for all three.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.graph.clip import Clip, JointFrames, blend_frame_count, check_same_skeleton
from vrz_cli.graph.contacts import CONTACT_HEIGHT_FACTOR, CONTACT_SPEED_FACTOR, contact_tables, runs_ahead
from vrz_cli.graph.features import (
    ROOT_WEIGHTS,
    PostureFeatures,
    check_metric,
    feature_distance,
    posture_features,
    resolve_weights,
    table_features,
)

__all__ = [
    "DEFAULT_BLEND_WINDOW",
    "DEFAULT_THRESHOLD",
    "DEFAULT_THRESHOLDS",
    "SAMPLE_WEIGHTS",
    "AnalysisGrid",
    "analysis_grid",
    "direct_theta",
    "transition_costs",
]

DEFAULT_BLEND_WINDOW = 0.3
"""Blend window Δt in seconds."""

DEFAULT_THRESHOLD = 0.45
"""Default θ_max for Θ (radians plus s/m·m/s, see the module docstring); tuned on CMU walks."""

DEFAULT_THRESHOLDS: dict[str, float] = {"vrz": DEFAULT_THRESHOLD, "thesis": 0.1}
"""Default θ_max per metric. The thesis Θ is radians of normalised joint weight plus 0.1/m × metres of root
position; 0.1 gives a walk library a graph of about the vrz default's density (docs/motion-graphs.md)."""

SAMPLE_WEIGHTS = (0.4, 0.2, 0.4)
"""Weights u of the three samples (0, Δt/2, Δt) of the transition cost."""


@dataclass(frozen=True, eq=False)
class AnalysisGrid:
    """All clips resampled at one rate and concatenated, with their features.

    ``rate`` (Hz) makes ``half`` samples span Δt/2. Sample ``n`` belongs to
    clip ``clip_of[n]`` at ``times[n]`` seconds; clip ``c`` has samples
    ``starts[c] …`` (clips are laid out by speed, not in index order). A transition (row ``a``,
    column ``b``) blends source samples ``a … a + 2·half`` into target samples
    ``b − 2·half … b``; ``row_valid``/``column_valid`` say where that stays
    inside the clips; within one clip, jumps shorter than ``minimum_jump``
    samples are no-ops. ``contacts[c]`` are the native-frame foot contacts of
    clip ``c`` (:func:`foot_contacts`), ``contact_speeds[c]`` their speeds (m/s).
    """

    clips: tuple[Clip, ...]
    rate: float
    half: int
    blend_window: float
    starts: np.ndarray
    clip_of: np.ndarray
    times: np.ndarray
    features: PostureFeatures
    row_valid: np.ndarray
    column_valid: np.ndarray
    minimum_jump: int
    contacts: tuple[np.ndarray, ...]
    contact_speeds: tuple[np.ndarray, ...]
    chain: JointFrames

    @property
    def size(self) -> int:
        return int(self.clip_of.shape[0])

    @property
    def metric(self) -> str:
        return self.features.metric

    @cached_property
    def root_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """Float32 weighted root features (S, N, 3) and their squared norms (S, N); S = 1 (vrz) or 3 (thesis, one per Θ sample)."""
        samples = 3 if self.features.metric == "thesis" else 1
        roots = np.stack([self.features.root_terms(sample) for sample in range(samples)]).astype(np.float32)
        return roots, np.einsum("snc,snc->sn", roots, roots)

    @cached_property
    def float32_tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        rotations = self.features.rotations.astype(np.float32)
        left = np.ascontiguousarray(rotations.transpose(1, 0, 2))
        right = np.ascontiguousarray(rotations.transpose(1, 2, 0))
        # Sample 0's root feature; for the thesis metric its distance (the
        # root height difference) bounds every sample's root term from below.
        velocities = self.root_tables[0][0]
        squared = self.root_tables[1][0]
        # One sign per joint brings every sample into a hemisphere around the
        # joint's mean; where that hemisphere is narrow enough, all pairwise
        # dot products are non-negative and the |·| pass can be skipped.
        needs_abs = self._needs_abs()
        return left, right, velocities, squared, (2.0 * self.features.weights).astype(np.float32), needs_abs

    @cached_property
    def gather_tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Float32 rotations (N, K, 4), weighted root features of sample 0 (N, 3) and doubled weights (K,) for pair gathers.

        :func:`direct_theta` takes each sample's root features from :attr:`root_tables`.
        """
        return (self.features.rotations.astype(np.float32), self.root_tables[0][0],
                (2.0 * self.features.weights).astype(np.float32))

    def _needs_abs(self) -> np.ndarray:
        rotations = self.features.rotations
        mean = quat.normalize(rotations.mean(axis=0))
        closeness = np.einsum("nkc,kc->nk", rotations, mean)
        return ~(np.min(closeness, axis=0) > math.cos(math.pi / 4) + 1e-6)

    @cached_property
    def native_contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Native-frame contact tables over all clips, concatenated at ``offsets``.

        Returns ``(offsets (C+1,), foot (F,), points (F,), run (F, 2, P),
        speed (F, 2, P))``: ``foot`` is the foot (0 left, 1 right) planted
        alone at a frame or −1, ``points`` the bit mask of its planted contact
        points (1 ankle, 2 toe), ``run[f, foot, point]`` how many consecutive
        frames from ``f`` on that point stays planted, ``speed`` its speed.
        """
        offsets = np.concatenate(([0], np.cumsum([clip.frame_count for clip in self.clips]))).astype(np.int64)
        feet, masks, runs = [], [], []
        for planted in self.contacts:
            foot_planted = planted.any(axis=2)
            alone = foot_planted.sum(axis=1) == 1
            foot = np.where(alone, np.argmax(foot_planted, axis=1), -1)
            point_bits = (1 << np.arange(planted.shape[2]))
            chosen = planted[np.arange(planted.shape[0]), np.maximum(foot, 0)]
            masks.append(np.where(foot >= 0, chosen @ point_bits, 0).astype(np.int64))
            feet.append(foot)
            runs.append(runs_ahead(planted))
        speeds = np.concatenate(self.contact_speeds)
        return offsets, np.concatenate(feet), np.concatenate(masks), np.concatenate(runs), speeds

    @cached_property
    def sample_contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per-sample contact tables for both ends of a transition.

        As a source (row ``a``, native frame t1 nearest ``times[a]``) and as a
        target (column ``b``, blend start frame ``t2 − Δt``): the single
        planted foot (−1 if none or both) and its planted-point bit mask;
        plus the contact points' speeds (N, 2, P) at t1 and at t2.
        """
        samples = np.arange(self.size)
        source_clip, source_frame, target_clip, target_frame, start_frame = self.native_transition_frames(samples, samples)
        offsets, foot, masks, _, speeds = self.native_contacts
        source_index = offsets[source_clip] + source_frame
        start_index = offsets[target_clip] + start_frame
        return (foot[source_index], masks[source_index], speeds[source_index],
                foot[start_index], masks[start_index], speeds[offsets[target_clip] + target_frame])

    @cached_property
    def contact_codes(self) -> tuple[np.ndarray, np.ndarray]:
        """Per sample as a source and as a target (N,) int64: a bit for each contact point planted with its foot alone.

        Bit ``foot · P + point`` (``P`` contact points a foot), 0 when no foot
        or both are planted. A pair (row, column) is clean (:meth:`contact_pairs`'s
        ``ok``) exactly when the row's source code and the column's target code share a bit.
        """
        source_foot, source_mask, source_speed, target_foot, target_mask, _ = self.sample_contacts
        points = source_speed.shape[-1]

        def code(foot: np.ndarray, mask: np.ndarray) -> np.ndarray:
            return np.where(foot >= 0, mask << (points * np.maximum(foot, 0)), 0).astype(np.int64)

        return code(source_foot, source_mask), code(target_foot, target_mask)

    def contact_reach(self, distance: int) -> tuple[np.ndarray, np.ndarray]:
        """:attr:`contact_codes` spread ``distance`` samples either way: per sample, the OR of the codes within ± distance.

        A pair (row, column) has a clean pair within ``distance`` samples on
        both axes exactly when its row's spread source code and its column's
        spread target code share a bit. uint8 while the codes fit (the block
        engine ANDs them over whole windows), else int64. Computed once per distance.
        """
        distance = int(distance)
        known = self._contact_reaches.get(distance)
        if known is not None:
            return known
        samples = np.arange(self.size)
        low, high = np.maximum(samples - distance, 0), np.minimum(samples + distance + 1, self.size)

        def spread(codes: np.ndarray) -> np.ndarray:
            result = np.zeros_like(codes)
            for bit in range(int(codes.max(initial=0)).bit_length()):
                counts = np.concatenate(([0], np.cumsum((codes >> bit) & 1)))
                result |= (counts[high] > counts[low]).astype(np.int64) << bit
            return result

        source, target = (spread(codes) for codes in self.contact_codes)
        if max(int(source.max(initial=0)), int(target.max(initial=0))) < 256:
            source, target = source.astype(np.uint8), target.astype(np.uint8)
        self._contact_reaches[distance] = (source, target)
        return source, target

    @cached_property
    def _contact_reaches(self) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """:meth:`contact_reach`'s results by distance (the tile test, the coarse pass and every share of tiles ask)."""
        return {}

    def contact_pairs(self, rows: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """For transitions (row, column): ``(ok, foot, point, slide)``.

        ``ok`` when the same single foot is planted at the source frame t1 and
        at the target's blend start, with a contact point planted in both;
        ``point`` is the first such point (0 ankle, 1 toe). ``slide`` (m/s) is
        that point's speed at t1 in the source plus at t2 in the target: the
        velocity the foot pin takes out of the root at the two ends.
        """
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        source_foot, source_mask, source_speed, target_foot, target_mask, target_speed = self.sample_contacts
        chosen_foot = source_foot[rows]
        common = source_mask[rows] & target_mask[columns]
        ok = (chosen_foot >= 0) & (chosen_foot == target_foot[columns]) & (common > 0)
        point = np.where(common & 1, 0, 1)
        safe_foot = np.maximum(chosen_foot, 0)
        slide = source_speed[rows, safe_foot, point] + target_speed[columns, safe_foot, point]
        return ok, chosen_foot, point, slide

    def mask_invalid(self, theta: np.ndarray, rows: np.ndarray, columns: np.ndarray) -> None:
        """Set ``theta`` (len(rows), len(columns)) to +inf where :meth:`valid_pairs` is false, in place.

        Whole invalid rows and columns are cleared by slices; only blocks that
        meet one clip on both axes need the dense no-op test.
        """
        size = self.size
        safe_rows = np.clip(rows, 0, size - 1)
        safe_columns = np.clip(columns, 0, size - 1)
        row_ok = (rows >= 0) & (rows < size) & self.row_valid[safe_rows]
        column_ok = (columns >= 0) & (columns < size) & self.column_valid[safe_columns]
        theta[~row_ok, :] = np.inf
        theta[:, ~column_ok] = np.inf
        # A clip's samples are contiguous, so no-op jumps only occur where the
        # row and column ranges come within a jump of each other.
        reach = 2 * self.half + self.minimum_jump
        if rows[0] - reach < columns[-1] and columns[0] - reach < rows[-1]:
            row_clips = self.clip_of[safe_rows]
            column_clips = self.clip_of[safe_columns]
            same = row_clips[:, None] == column_clips[None, :]
            jump = np.abs(columns[None, :] - rows[:, None] - 2 * self.half) < self.minimum_jump
            np.putmask(theta, same & jump, np.inf)

    def valid_pairs(self, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """Which (row, column) pairs are transitions: in range, and not a near no-op within one clip."""
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        inside = (rows >= 0) & (rows < self.size) & (columns >= 0) & (columns < self.size)
        safe_rows = np.where(inside, rows, 0)
        safe_columns = np.where(inside, columns, 0)
        valid = inside & self.row_valid[safe_rows] & self.column_valid[safe_columns]
        same_clip = self.clip_of[safe_rows] == self.clip_of[safe_columns]
        no_op = same_clip & (np.abs(safe_columns - safe_rows - 2 * self.half) < self.minimum_jump)
        return valid & ~no_op

    def native_transition_frames(self, rows: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(source clip, source frame t1, target clip, target frame t2, target blend start frame) in native frames."""
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        source_clip = self.clip_of[rows]
        target_clip = self.clip_of[columns]
        source_rate = np.array([clip.frames_per_second for clip in self.clips])[source_clip]
        target_rate = np.array([clip.frames_per_second for clip in self.clips])[target_clip]
        target_count = np.array([clip.frame_count for clip in self.clips])[target_clip]
        source_count = np.array([clip.frame_count for clip in self.clips])[source_clip]
        source_frame = np.clip(np.rint(self.times[rows] * source_rate).astype(np.int64), 0, source_count - 1)
        target_frame = np.clip(np.rint(self.times[columns] * target_rate).astype(np.int64), 0, target_count - 1)
        start_frame = np.clip(np.rint(target_frame - self.blend_window * target_rate).astype(np.int64), 0, target_count - 1)
        return source_clip, source_frame, target_clip, target_frame, start_frame


def analysis_grid(
    clips: Sequence[Clip],
    *,
    blend_window: float,
    analysis_rate: float,
    joint_weights,
    velocity_weight: float | None,
    minimum_jump: float,
    height_factor: float = CONTACT_HEIGHT_FACTOR,
    speed_factor: float = CONTACT_SPEED_FACTOR,
    metric: str = "vrz",
) -> AnalysisGrid:
    """The analysis grid of ``clips`` (see :class:`AnalysisGrid`) with the features of ``metric``.

    ``velocity_weight`` is λ of the root term (None: :data:`ROOT_WEIGHTS` of the metric).
    ``blend_window`` (s) is rounded to a whole number of the clips' frames (at least one).
    """
    check_metric(metric)
    if velocity_weight is None:
        velocity_weight = ROOT_WEIGHTS[metric]
    if not clips:
        raise UsageError("a motion graph needs at least one clip")
    if not (blend_window > 0.0 and math.isfinite(blend_window)):
        raise UsageError(f"blend_window must be a positive number of seconds, got {blend_window!r}")
    if not (analysis_rate > 0.0 and math.isfinite(analysis_rate)):
        raise UsageError(f"analysis_rate must be positive, got {analysis_rate!r}")
    check_same_skeleton(clips)
    # A transition plays at the clips' rate, so its window is a whole number of their frames: 0.3 s at
    # 25 fps would end on a half frame, a step the per-frame speeds would read as a jolt. 0.3 s at 30 and
    # 120 fps stays 0.3 s exactly.
    frame_rate = float(clips[0].frames_per_second)
    blend_window = blend_frame_count(blend_window, frame_rate) / frame_rate
    for clip in clips:
        if min(clip.foot_joints) < 0:
            raise BadDataError(f"clip {clip.name!r} does not name its foot joints (foot_joints={clip.foot_joints!r})")
        if clip.duration + 1e-9 < blend_window:
            raise BadDataError(
                f"clip {clip.name!r} lasts {clip.duration!r} s, shorter than the blend window of {blend_window!r} s"
            )
    # The rate nearest the requested one (not above it) at which Δt/2 is a
    # whole number of samples, so Θ's three samples are grid samples.
    half = max(1, int(math.floor(analysis_rate * blend_window / 2.0 + 1e-9)))
    rate = 2.0 * half / blend_window
    weights = resolve_weights(clips[0], joint_weights, metric)
    counts = np.array([int(math.floor(clip.duration * rate + 1e-9)) + 1 for clip in clips], dtype=np.int64)
    # Clips are laid out slowest first, so the velocity bound of the complete
    # search can skip whole stretches of slow-against-fast blocks.
    speeds = [float(np.mean(np.hypot(*np.diff(clip.local_translations[:, clip.root_joint][:, [0, 2]], axis=0).T)))
              * clip.frames_per_second for clip in clips]
    layout = np.argsort(speeds, kind="stable")
    starts = np.zeros(len(clips), dtype=np.int64)
    starts[layout] = np.concatenate(([0], np.cumsum(counts[layout])[:-1]))
    clip_of = np.repeat(layout, counts[layout])
    local = np.arange(int(counts.sum())) - np.repeat(starts[layout], counts[layout])
    times = local / rate
    last = np.repeat(counts[layout] - 1, counts[layout])
    row_valid = local <= last - 2 * half
    column_valid = local >= 2 * half
    table = JointFrames.of(clips, list(np.flatnonzero(weights > 0.0)) + [clips[0].root_joint])
    features = table_features(table, clip_of, times, weights, clips[0].root_joint, 1.0 / rate, velocity_weight,
                              metric=metric, blend_window=float(blend_window))
    rotations = features.rotations
    # Hemisphere of each joint around its library mean: makes signed dot
    # products equal |dot| wherever the rotations cluster (see _needs_abs).
    mean = quat.normalize(rotations.mean(axis=0))
    signs = np.where(np.einsum("nkc,kc->nk", rotations, mean) < 0.0, -1.0, 1.0)
    features = replace(features, rotations=rotations * signs[..., None], velocity_weight=float(velocity_weight))
    chain = JointFrames.feet_chains(clips)
    tables = contact_tables(clips, height_factor, speed_factor, chain)
    contacts = tuple(table[0] for table in tables)
    contact_speeds = tuple(table[1] for table in tables)
    return AnalysisGrid(
        clips=tuple(clips),
        rate=rate,
        half=half,
        blend_window=float(blend_window),
        starts=starts,
        clip_of=clip_of,
        times=times,
        features=features,
        row_valid=row_valid,
        column_valid=column_valid,
        minimum_jump=int(math.ceil(minimum_jump * rate)),
        contacts=contacts,
        contact_speeds=contact_speeds,
        chain=chain,
    )


def direct_theta(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, *, chunk: int = 32768) -> np.ndarray:
    """Θ for (row, column) sample pairs from gathered float32 features, in chunks of bounded memory.

    Exact for the grid's metric: each Θ sample uses its own root features (:attr:`AnalysisGrid.root_tables`).
    """
    rows = np.asarray(rows, dtype=np.int64).reshape(-1)
    columns = np.asarray(columns, dtype=np.int64).reshape(-1)
    rotations, _, weights = grid.gather_tables
    roots = grid.root_tables[0]
    result = np.empty(rows.shape[0])
    half = grid.half
    last = grid.size - 1
    for start in range(0, rows.shape[0], chunk):
        row_chunk = rows[start:start + chunk]
        column_chunk = columns[start:start + chunk]
        total = np.zeros(row_chunk.shape[0], dtype=np.float32)
        for sample, weight in enumerate(SAMPLE_WEIGHTS):
            source = np.clip(row_chunk + sample * half, 0, last)
            target = np.clip(column_chunk - (2 - sample) * half, 0, last)
            dots = np.abs(np.einsum("pkc,pkc->pk", rotations[source], rotations[target]))
            np.minimum(dots, 1.0, out=dots)
            distance = np.arccos(dots, out=dots) @ weights
            velocities = roots[min(sample, roots.shape[0] - 1)]
            distance += np.linalg.norm(velocities[source] - velocities[target], axis=-1)
            total += np.float32(weight) * distance
        result[start:start + chunk] = total
    return result


def transition_costs(
    clips: Sequence[Clip],
    pairs: Sequence[tuple[int, float, int, float]],
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    joint_weights=None,
    velocity_weight: float | None = None,
    velocity_step: float = 1.0 / 30.0,
    metric: str = "vrz",
) -> np.ndarray:
    """Θ for explicit transitions ``(source clip, t1 s, target clip, t2 s)``, float64, directly from the clips.

    Each of the three samples is posture-compared at ``t1 + s`` and
    ``t2 − Δt + s`` seconds; nothing is snapped to the analysis grid. The
    thesis root positions of sample ``s`` are relative to ``t1`` and ``t2 − Δt``.
    """
    check_metric(metric)
    weights = resolve_weights(clips[0], joint_weights, metric)
    costs = np.zeros(len(pairs))
    for index, (source, source_time, target, target_time) in enumerate(pairs):
        offsets = blend_window * np.array([0.0, 0.5, 1.0])
        common = dict(joint_weights=weights, velocity_weight=velocity_weight, velocity_step=velocity_step, metric=metric,
                      blend_window=blend_window)
        features_a = posture_features(clips[source], source_time + offsets, **common)
        features_b = posture_features(clips[target], target_time - blend_window + offsets, **common)
        costs[index] = float(sum(weight * feature_distance(features_a, sample, features_b, sample, sample)
                                 for sample, weight in enumerate(SAMPLE_WEIGHTS)))
    return costs

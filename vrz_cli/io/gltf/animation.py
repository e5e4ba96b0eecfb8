"""glTF animations sampled onto a frame grid as :class:`CharacterClip` objects, in joint order.

One clip per animation, except that animations on one timeline that drive
different nodes (COLLADA2GLTF's one animation per joint, as in Khronos Cesium
Man) are merged into one clip by default (:func:`animation_groups`). A clip
keys only the joints its channels drive.

Input times are seconds; the grid is ``frame / frames_per_second``. Rotations
are x, y, z, w, slerped for LINEAR; CUBICSPLINE is Hermite with tangents
scaled by the key interval.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.gait import gait_name
from vrz_cli.core.limits import check_frame_rate, check_joint_samples
from vrz_cli.errors import BadDataError, ParseError, UsageError
from vrz_cli.io.gltf.fields import float_accessor, json_array, json_index, json_object, unique_identifiers
from vrz_cli.io.gltf.read import GltfDocument, json_pointer
from vrz_cli.io.gltf.skeleton import ScalePlan

logger = logging.getLogger(__name__)

__all__ = ["DEFAULT_FRAME_RATE", "FRAME_RATES", "MERGE_MODES", "CharacterClip", "animation_groups", "frame_rate", "read_clips",
           "sample_channel"]


FRAME_RATES = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0)


DEFAULT_FRAME_RATE = 60.0


MERGE_MODES = ("auto", "never", "all")
"""How glTF animations become clips (:func:`animation_groups`); the first is the default."""


@dataclass(frozen=True, eq=False)
class CharacterClip:
    """One animation on the frame grid: ``translations`` (F, J, 3), ``rotations``
    (F, J, 4, x y z w), ``scales`` (F, J, 3) joint-local, for every joint;
    ``blend_shape_weights`` (F, S) for the character's blend-shape tokens (all
    meshes, in order). ``joints``: the joints the clip's channels drive, in
    joint order (None: every joint), the ones a SkelAnimation keys;
    ``source_animations``: the glTF animation indices merged into it."""

    name: str
    source_name: str
    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray
    blend_shape_weights: np.ndarray | None
    joints: tuple[int, ...] | None = None
    source_animations: tuple[int, ...] = ()

    @property
    def frame_count(self) -> int:
        return int(self.translations.shape[0])


def frame_rate(doc: GltfDocument, requested: float | None) -> float:
    if requested is not None:
        return check_frame_rate(requested)
    times = []
    for animation_index, animation in enumerate(json_array(doc.json, "animations", doc.source)):
        samplers = animation.get("samplers") if isinstance(animation, dict) else None
        for sampler_index, sampler in enumerate(samplers if isinstance(samplers, list) else []):
            if isinstance(sampler, dict) and "input" in sampler:
                times.append(float_accessor(doc, sampler["input"], json_pointer(doc.source, "animations", animation_index, "samplers", sampler_index, "input"), 1))
    if not times:
        return DEFAULT_FRAME_RATE
    all_times = np.concatenate(times)
    for rate in FRAME_RATES:
        frames = all_times * rate
        if np.max(np.abs(frames - np.round(frames))) < 1e-2:
            return rate
    return DEFAULT_FRAME_RATE


def sample_channel(times: np.ndarray, values: np.ndarray, interpolation: str, grid: np.ndarray, rotation: bool) -> np.ndarray:
    """Values (K, C) of one sampler at the grid times (F,) in seconds: (F, C)."""
    key_count = len(times)
    if interpolation == "CUBICSPLINE":
        in_tangents, points, out_tangents = values[0::3], values[1::3], values[2::3]
    else:
        points = values
    if key_count == 1:
        result = np.repeat(points[:1], len(grid), axis=0)
        return quat.normalize(result) if rotation else result
    segment = np.clip(np.searchsorted(times, grid, side="right") - 1, 0, key_count - 2)
    start, end = times[segment], times[segment + 1]
    duration = end - start
    local = np.clip((grid - start) / np.where(duration > 0, duration, 1.0), 0.0, 1.0)
    before, after = grid <= times[0], grid >= times[-1]
    if interpolation == "STEP":
        result = points[np.where(after, key_count - 1, segment)]
    elif interpolation == "CUBICSPLINE":
        s = local[:, None]
        s2, s3 = s * s, s * s * s
        span = duration[:, None]
        result = ((2 * s3 - 3 * s2 + 1) * points[segment] + (s3 - 2 * s2 + s) * span * out_tangents[segment]
                  + (-2 * s3 + 3 * s2) * points[segment + 1] + (s3 - s2) * span * in_tangents[segment + 1])
    elif rotation:
        result = quat.slerp(points[segment], points[segment + 1], local)
    else:
        result = points[segment] + local[:, None] * (points[segment + 1] - points[segment])
    result = np.where(before[:, None], points[0], np.where(after[:, None], points[-1], result))
    return quat.normalize(result) if rotation else result


@dataclass(frozen=True)
class _Animation:
    """One glTF animation's usable channels ``(node, path, times, values, interpolation)`` and its time span (seconds)."""

    index: int
    where: str
    name: str | None
    channels: tuple
    start: float
    end: float

    @property
    def nodes(self) -> frozenset[int]:
        return frozenset(channel[0] for channel in self.channels)

    @property
    def source_name(self) -> str:
        return self.name or f"animation{self.index}"


def _parse_animation(doc: GltfDocument, animation_index: int, animation, joint_of_node: dict[int, int],
                     mesh_weight_slots: dict[int, tuple[int, int]], nodes_json: list, warned: set[int]) -> _Animation:
    where = json_pointer(doc.source, "animations", animation_index)
    animation = json_object(animation, where)
    samplers = animation.get("samplers")
    channels = animation.get("channels")
    if not isinstance(samplers, list) or not isinstance(channels, list):
        raise ParseError("animation needs samplers and channels arrays", where=where)
    parsed = []
    for channel_index, channel in enumerate(channels):
        channel_where = f"{where}/channels/{channel_index}"
        channel = json_object(channel, channel_where)
        target = json_object(channel.get("target"), f"{channel_where}/target")
        path = target.get("path")
        if path not in ("translation", "rotation", "scale", "weights"):
            if isinstance(path, str):
                logger.warning("%s: animation path %r is not supported; ignored", channel_where, path)
                continue
            raise ParseError(f"channel target path {path!r} is not a glTF path", where=f"{channel_where}/target/path")
        if "node" not in target:
            continue
        node = json_index(target.get("node"), len(nodes_json), "node", f"{channel_where}/target/node")
        sampler_index = json_index(channel.get("sampler"), len(samplers), "sampler", f"{channel_where}/sampler")
        sampler_where = f"{where}/samplers/{sampler_index}"
        sampler = json_object(samplers[sampler_index], sampler_where)
        interpolation = sampler.get("interpolation", "LINEAR")
        if interpolation not in ("LINEAR", "STEP", "CUBICSPLINE"):
            raise ParseError(f"unknown interpolation {interpolation!r}", where=f"{sampler_where}/interpolation")
        times = float_accessor(doc, sampler.get("input"), f"{sampler_where}/input", 1)
        if len(times) == 0 or np.any(np.diff(times) <= 0.0) or times[0] < 0.0:
            raise ParseError("animation input times must be >= 0 and strictly increasing", where=f"{sampler_where}/input")
        output = float_accessor(doc, sampler.get("output"), f"{sampler_where}/output")
        rows = 3 * len(times) if interpolation == "CUBICSPLINE" else len(times)
        if path == "weights":
            if node not in mesh_weight_slots:
                continue
            first, count = mesh_weight_slots[node]
            values = output.reshape(-1)
            if len(values) != rows * count:
                raise ParseError(f"weights output has {len(values)} values for {rows} keys × {count} targets", where=f"{sampler_where}/output")
            values = values.reshape(rows, count)
        else:
            width = 4 if path == "rotation" else 3
            values = output.reshape(len(output), -1)
            if values.shape != (rows, width):
                raise ParseError(f"{path} output has shape {values.shape!r}, expected ({rows}, {width})", where=f"{sampler_where}/output")
            if node not in joint_of_node:
                if node not in warned:
                    logger.warning("%s: animation drives node %d, which is not part of the skeleton; ignored", channel_where, node)
                    warned.add(node)
                continue
        parsed.append((node, path, times, values, interpolation))
    name = animation.get("name") if isinstance(animation.get("name"), str) and animation.get("name") else None
    start = min((float(channel[2][0]) for channel in parsed), default=0.0)
    end = max((float(channel[2][-1]) for channel in parsed), default=0.0)
    return _Animation(animation_index, where, name, tuple(parsed), start, end)


def animation_groups(spans, mode: str, tolerance: float) -> list[list[int]]:
    """Which animations become one clip: lists of animation indices, in file order.

    ``spans`` are ``(start, end, nodes)`` per animation (seconds, and the set
    of nodes its channels drive). ``never``: one clip per animation. ``all``:
    one clip of every animation. ``auto``: an animation joins the first
    group whose time span matches its own within ``tolerance`` seconds and
    whose nodes it shares none of (COLLADA2GLTF writes one animation per
    joint on one timeline); animations without channels stay alone.
    """
    if mode not in MERGE_MODES:
        raise UsageError(f"merge_animations must be {', '.join(MERGE_MODES[:-1])} or {MERGE_MODES[-1]}, got {mode!r}",
                         parameters=("merge_animations",))
    if mode == "never" or not spans:
        return [[index] for index in range(len(spans))]
    if mode == "all":
        return [list(range(len(spans)))]
    groups: list[tuple[float, float, set, list[int]]] = []
    for index, (start, end, nodes) in enumerate(spans):
        home = None
        if nodes:
            home = next((group for group in groups if group[2] and abs(group[0] - start) <= tolerance
                         and abs(group[1] - end) <= tolerance and not (group[2] & nodes)), None)
        if home is None:
            groups.append((start, end, set(nodes), [index]))
        else:
            home[2].update(nodes)
            home[3].append(index)
    return [group[3] for group in groups]


def _merged_name(parts: list[_Animation], parents: np.ndarray | None, translations: np.ndarray, rotations: np.ndarray) -> str:
    """The clip name of animations merged into one (docs/design.md, "Animations on one timeline").

    Their common name, or the name tokens they all begin with ("Walk_Hips",
    "Walk_Legs" → "Walk"); unnamed parts are named for what the motion does
    (:func:`vrz_cli.core.gait.gait_name`: "walk", "run"), else after the first part.
    """
    names = [part.name for part in parts if part.name]
    if names:
        if len(set(names)) == 1:
            return names[0]
        token_lists = [[token for token in re.split(r"[^0-9A-Za-z]+", name) if token] for name in names]
        common = []
        for tokens in zip(*token_lists):
            if len(set(tokens)) != 1:
                break
            common.append(tokens[0])
        return "_".join(common) if common else names[0]
    gait = gait_name(parents, translations, rotations) if parents is not None else None
    return gait or parts[0].source_name


def read_clips(doc: GltfDocument, joint_of_node: dict[int, int], node_trs, plan: ScalePlan, joint_nodes: list[int],
               mesh_weight_slots: dict[int, tuple[int, int]], default_weights: np.ndarray, frames_per_second: float,
               merge: str = "auto", joint_parents: np.ndarray | None = None) -> list[CharacterClip]:
    """The glTF animations sampled on the frame grid, in joint order, merged into clips as ``merge`` says.

    ``merge`` is one of :data:`MERGE_MODES` (:func:`animation_groups`); two
    animations of one clip that drive the same node and path: the later wins
    (with a warning). ``joint_parents`` lets unnamed merged clips be named for
    their motion. Each clip keys the joints its channels drive
    (:attr:`CharacterClip.joints`).
    """
    source = doc.source
    node_translations, node_rotations, node_scales = node_trs
    nodes_json = json_array(doc.json, "nodes", source)
    warned: set[int] = set()
    animations = [_parse_animation(doc, index, animation, joint_of_node, mesh_weight_slots, nodes_json, warned)
                  for index, animation in enumerate(json_array(doc.json, "animations", source))]
    groups = animation_groups([(a.start, a.end, a.nodes) for a in animations], merge, 0.5 / frames_per_second)
    clips = []
    names_taken: set[str] = set()
    joint_count = len(joint_nodes)
    for group in groups:
        parts = [animations[index] for index in group]
        where = parts[0].where
        channels = [channel for part in parts for channel in part.channels]
        targets = [(channel[0], channel[1]) for channel in channels]
        if len(set(targets)) < len(targets):
            logger.warning("%s: merged animations %s drive the same node and path; the later one wins", where,
                           ", ".join(str(part.index) for part in parts))
        duration = max(part.end for part in parts)
        frame_count = int(round(duration * frames_per_second)) + 1
        # Before the arrays: a last key at 1e9 s or a huge rate must not exhaust memory.
        check_joint_samples(frame_count, joint_count + len(default_weights), f"animation {parts[0].index}",
                            where=where, error=BadDataError)
        grid = np.arange(frame_count) / frames_per_second
        translations = np.broadcast_to(node_translations[joint_nodes], (frame_count, joint_count, 3)).copy()
        rotations = np.broadcast_to(node_rotations[joint_nodes], (frame_count, joint_count, 4)).copy()
        scales = np.broadcast_to(node_scales[joint_nodes], (frame_count, joint_count, 3)).copy()
        weights = np.broadcast_to(default_weights, (frame_count, len(default_weights))).copy() if len(default_weights) else None
        for node, path, times, values, interpolation in channels:
            sampled = sample_channel(times, values, interpolation, grid, rotation=path == "rotation")
            if path == "weights":
                first, count = mesh_weight_slots[node]
                weights[:, first: first + count] = sampled
            elif path == "translation":
                translations[:, joint_of_node[node]] = sampled
            elif path == "rotation":
                rotations[:, joint_of_node[node]] = sampled
            else:
                scales[:, joint_of_node[node]] = sampled
        translations, rotations, scales = plan.apply(translations, rotations, scales)
        if not (np.all(np.isfinite(translations)) and np.all(np.isfinite(rotations)) and np.all(np.isfinite(scales))):
            raise BadDataError("animation values overflow (huge translations or scales)", where=where)
        rotations = quat.make_continuous(rotations)
        if len(parts) == 1:
            source_name = parts[0].source_name
        else:
            source_name = _merged_name(parts, joint_parents, translations, rotations)
            logger.info("%s: animations %s share one timeline (%.3g s) and drive different nodes; merged into clip %r",
                        source, _index_ranges(group), duration, source_name)
        name = unique_identifiers([source_name], "clip_", names_taken)[0]
        keyed = sorted({joint_of_node[node] for node, path, *_ in channels if path != "weights"})
        # A clip that drives only blend-shape weights keeps every joint (at rest): readers expect a joint list.
        joints = tuple(keyed) if keyed and len(keyed) < joint_count else None
        clips.append(CharacterClip(name, source_name, translations, rotations, scales, weights, joints, tuple(group)))
    return clips


def _index_ranges(indices: list[int]) -> str:
    """``0–18`` for consecutive indices, else ``0, 2, 5``."""
    if len(indices) > 2 and indices == list(range(indices[0], indices[-1] + 1)):
        return f"{indices[0]}–{indices[-1]}"
    return ", ".join(str(index) for index in indices)

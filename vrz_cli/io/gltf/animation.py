"""glTF animations sampled onto a frame grid: one :class:`CharacterClip` per animation, in joint order.

Input times are seconds; the grid is ``frame / frames_per_second``. Rotations
are x, y, z, w, slerped for LINEAR; CUBICSPLINE is Hermite with tangents
scaled by the key interval.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.limits import check_frame_rate, check_joint_samples
from vrz_cli.errors import BadDataError, ParseError
from vrz_cli.io.gltf.fields import float_accessor, json_array, json_index, json_object, unique_identifiers
from vrz_cli.io.gltf.read import GltfDocument, json_pointer
from vrz_cli.io.gltf.skeleton import ScalePlan

logger = logging.getLogger(__name__)

__all__ = ["DEFAULT_FRAME_RATE", "FRAME_RATES", "CharacterClip", "frame_rate", "read_clips", "sample_channel"]


FRAME_RATES = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0)


DEFAULT_FRAME_RATE = 60.0


@dataclass(frozen=True)
class CharacterClip:
    """One animation on the frame grid: ``translations`` (F, J, 3), ``rotations``
    (F, J, 4, x y z w), ``scales`` (F, J, 3) joint-local; ``blend_shape_weights``
    (F, S) for the character's blend-shape tokens (all meshes, in order)."""

    name: str
    source_name: str
    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray
    blend_shape_weights: np.ndarray | None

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


def read_clips(doc: GltfDocument, joint_of_node: dict[int, int], node_trs, plan: ScalePlan, joint_nodes: list[int],
                mesh_weight_slots: dict[int, tuple[int, int]], default_weights: np.ndarray, frames_per_second: float) -> list[CharacterClip]:
    """Every glTF animation sampled on the frame grid, in joint order."""
    source = doc.source
    node_translations, node_rotations, node_scales = node_trs
    nodes_json = json_array(doc.json, "nodes", source)
    clips = []
    names_taken: set[str] = set()
    warned: set[int] = set()
    for animation_index, animation in enumerate(json_array(doc.json, "animations", source)):
        where = json_pointer(source, "animations", animation_index)
        animation = json_object(animation, where)
        samplers = animation.get("samplers")
        channels = animation.get("channels")
        if not isinstance(samplers, list) or not isinstance(channels, list):
            raise ParseError("animation needs samplers and channels arrays", where=where)
        parsed = []
        duration = 0.0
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
            duration = max(duration, float(times[-1]))
            parsed.append((node, path, times, values, interpolation))
        frame_count = int(round(duration * frames_per_second)) + 1
        # Before the arrays: a last key at 1e9 s or a huge rate must not exhaust memory.
        check_joint_samples(frame_count, len(joint_nodes) + len(default_weights), f"animation {animation_index}",
                            where=where, error=BadDataError)
        grid = np.arange(frame_count) / frames_per_second
        joint_count = len(joint_nodes)
        translations = np.broadcast_to(node_translations[joint_nodes], (frame_count, joint_count, 3)).copy()
        rotations = np.broadcast_to(node_rotations[joint_nodes], (frame_count, joint_count, 4)).copy()
        scales = np.broadcast_to(node_scales[joint_nodes], (frame_count, joint_count, 3)).copy()
        weights = np.broadcast_to(default_weights, (frame_count, len(default_weights))).copy() if len(default_weights) else None
        for node, path, times, values, interpolation in parsed:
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
        source_name = animation.get("name") if isinstance(animation.get("name"), str) and animation.get("name") else f"animation{animation_index}"
        name = unique_identifiers([source_name], "clip_", names_taken)[0]
        clips.append(CharacterClip(name, source_name, translations, quat.make_continuous(rotations), scales, weights))
    return clips

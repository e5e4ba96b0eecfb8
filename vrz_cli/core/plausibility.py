"""Pose-plausibility checks of a retargeted clip against its source, pure numpy.

Foot slip and bone lengths say little about what a viewer sees. These
checks measure the pose itself, per clip:

* **twist**: the local twist of every mapped joint about its bone axis,
  relative to its rest rotation, against the source joint's twist and
  against :data:`TWIST_LIMITS_DEG` (H-Anim joint names);
* **orientation**: the pelvis (``humanoid_root``) and head (``skullbase``)
  world rotations, relative to their rest rotations and expressed in the
  source pelvis's heading frame (yaw removed), against the source's;
* **effectors**: wrists and ankles relative to their limb roots (shoulder,
  hip), in the pelvis heading frame, divided by the limb length (upper +
  lower bone), against the source's;
* **floor**: the skinned mesh's lowest point per foot during the foot's
  contacts, and the lowest point overall (anything below the floor);
* **speed**: the largest per-frame joint speed in leg lengths per second,
  against the source's.

Inputs are :class:`Track` objects: a skeleton's rest pose, H-Anim names and
a clip's joint-local rotations with their forward kinematics, skel space
Y up, metres, at the clip's own frame rate. The source is sampled at the
target's frame times (nearest frame). Skinned vertices come in as arrays
(see :func:`floor_heights`); skinning itself is the caller's business.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vrz_cli.core import quat
# The bone axes and the swing–twist split are the retargeting's own (retarget_twist), so that the check
# measures twist about the bones the retarget keeps it about.
from vrz_cli.core.retarget_twist import axis_in_joint, bone_axes, bone_child, twist_angles
from vrz_cli.core.skeleton import Skeleton

TWIST_LIMITS_DEG: dict[str, float] = {
    # Axial rotation one joint may carry, generous (a rig's joint may stand for
    # several anatomical ones): spine ~30° per segment, neck and skull 60°,
    # clavicle 45°, humeral rotation 90°, forearm pronation/supination 90°
    # (rigs carry it on the elbow or the wrist), hip rotation 45°, tibial
    # rotation 30°, ankle and toes 30°.
    "sacroiliac": 30.0,
    "vl5": 30.0, "vl4": 30.0, "vl3": 30.0, "vl2": 30.0, "vl1": 30.0,
    "vt12": 30.0, "vt11": 30.0, "vt10": 30.0, "vt9": 30.0, "vt8": 30.0, "vt7": 30.0,
    "vt6": 30.0, "vt5": 30.0, "vt4": 30.0, "vt3": 30.0, "vt2": 30.0, "vt1": 30.0,
    "vc7": 60.0, "vc6": 60.0, "vc5": 60.0, "vc4": 60.0, "vc3": 60.0, "vc2": 60.0, "vc1": 60.0,
    "skullbase": 60.0,
    "l_sternoclavicular": 45.0, "r_sternoclavicular": 45.0,
    "l_acromioclavicular": 45.0, "r_acromioclavicular": 45.0,
    "l_shoulder": 90.0, "r_shoulder": 90.0,
    "l_elbow": 90.0, "r_elbow": 90.0,
    "l_radiocarpal": 90.0, "r_radiocarpal": 90.0,
    "l_hip": 45.0, "r_hip": 45.0,
    "l_knee": 30.0, "r_knee": 30.0,
    "l_talocrural": 30.0, "r_talocrural": 30.0,
    "l_metatarsophalangeal": 30.0, "r_metatarsophalangeal": 30.0,
}
"""Largest plausible local twist (degrees, either way) per H-Anim joint; joints not listed are not limited."""


@dataclass(frozen=True)
class Limits:
    """The thresholds a clip must keep (see the module docstring).

    ``twist_excess_deg``: a joint's |twist| over the source's |twist| at the
    same frame; ``orientation_deg``: pelvis/head rotation away from the
    source's; ``floor_contact_m``: (lowest, highest) lowest skinned point of a
    foot during each of its contacts, relative to the floor; ``floor_below_m``:
    nothing lower than this at any frame; ``effector_fraction``: wrist/ankle
    offset from the source's, in limb lengths; ``speed_ratio``: largest joint
    speed (leg lengths/s) over the source's.
    """

    twist_excess_deg: float = 20.0
    orientation_deg: float = 10.0
    floor_contact_m: tuple[float, float] = (-0.01, 0.02)
    floor_below_m: float = -0.02
    effector_fraction: float = 0.10
    speed_ratio: float = 1.5
    twist_limits_deg: dict[str, float] = field(default_factory=lambda: dict(TWIST_LIMITS_DEG))


@dataclass(frozen=True, eq=False)
class Track:
    """One skeleton's clip: rest pose, H-Anim names (``""`` where none), joint-local
    rotations (F, J, 4, x y z w), world rotations (F, J, 4) and positions (F, J, 3) in
    metres, skel space Y up, at ``frames_per_second``."""

    skeleton: Skeleton
    hanim: tuple[str, ...]
    local_rotations: np.ndarray
    world_rotations: np.ndarray
    world_positions: np.ndarray
    frames_per_second: float

    @property
    def frame_count(self) -> int:
        return int(self.local_rotations.shape[0])

    def index(self, hanim_name: str) -> int | None:
        return self.hanim.index(hanim_name) if hanim_name in self.hanim else None


@dataclass(frozen=True, eq=False)
class FloorHeights:
    """Per-frame lowest skinned point (metres, skel-space Y): overall (F,) and per foot side (F,)."""

    lowest: np.ndarray
    feet: dict[str, np.ndarray]


@dataclass(frozen=True)
class Report:
    """The measurements (plain JSON-able values) and one line per broken limit."""

    measurements: dict
    warnings: tuple[str, ...]

    @property
    def plausible(self) -> bool:
        return not self.warnings


LIMBS = {
    "l_radiocarpal": ("l_shoulder", "l_elbow", "l_radiocarpal"),
    "r_radiocarpal": ("r_shoulder", "r_elbow", "r_radiocarpal"),
    "l_talocrural": ("l_hip", "l_knee", "l_talocrural"),
    "r_talocrural": ("r_hip", "r_knee", "r_talocrural"),
}
"""Effector → (limb root, middle joint, effector), H-Anim names."""


def heading_rotations(world_rotations: np.ndarray, forward_rest: np.ndarray) -> np.ndarray:
    """(F, 4) yaw-only rotations (about +Y) turning the rest forward ``forward_rest`` (3,) to where
    ``world_rotations`` (F, 4, relative to rest) turn it, projected on the floor."""
    forward = quat.rotate(world_rotations, np.broadcast_to(forward_rest, world_rotations.shape[:-1] + (3,)))
    rest_yaw = np.arctan2(forward_rest[0], forward_rest[2])
    yaw = np.arctan2(forward[..., 0], forward[..., 2]) - rest_yaw
    return quat.from_axis_angle(np.broadcast_to(np.array([0.0, 1.0, 0.0]), yaw.shape + (3,)), yaw)


def source_frames(source: Track, target: Track) -> np.ndarray:
    """Index of the source frame nearest each target frame's time (clipped to the source's frames)."""
    times = np.arange(target.frame_count) / target.frames_per_second
    return np.clip(np.rint(times * source.frames_per_second).astype(np.int64), 0, source.frame_count - 1)


def _rest_world(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    from vrz_cli.core.skeleton import forward_kinematics

    rotations, positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    return rotations[0], positions[0]


def _bone_child(skeleton: Skeleton, joint: int, mapped, source_parents=None, pairs=None) -> int | None:
    """:func:`vrz_cli.core.retarget_twist.bone_child` (the joint the bone of ``joint`` points at)."""
    return bone_child(skeleton, joint, mapped, source_parents, pairs)


def _axis_in_joint(skeleton: Skeleton, rest_world: np.ndarray, positions: np.ndarray, joint: int, child: int) -> np.ndarray | None:
    """Unit bone direction from ``joint`` to ``child`` in the joint's rest frame (None for a zero-length bone)."""
    return axis_in_joint(rest_world, positions, joint, child)


def measure_twists(source: Track, target: Track, pairs: dict[int, int], limits: Limits) -> tuple[dict, list[str]]:
    """Per mapped target joint: largest |twist| (degrees) of target and source, the largest excess of the
    target's |twist| over the source's at the same frame, and the anatomical limit."""
    frames = source_frames(source, target)
    result, warnings = {}, []
    for joint, (axis, source_axis) in sorted(bone_axes(source.skeleton, target.skeleton, pairs, target.hanim).items()):
        name = target.hanim[joint] or target.skeleton.joint_names[joint]
        delta = quat.multiply(quat.conjugate(target.skeleton.rest_rotations[joint])[None], target.local_rotations[:, joint])
        target_twist = np.degrees(np.abs(twist_angles(delta, axis)))
        partner = pairs[joint]
        source_delta = quat.multiply(quat.conjugate(source.skeleton.rest_rotations[partner])[None],
                                     source.local_rotations[frames, partner])
        source_twist = np.degrees(np.abs(twist_angles(source_delta, source_axis)))
        excess = target_twist - source_twist
        worst = int(np.argmax(excess))
        limit = limits.twist_limits_deg.get(target.hanim[joint])
        entry = {"target_max_deg": round(float(target_twist.max()), 2), "source_max_deg": round(float(source_twist.max()), 2),
                 "excess_max_deg": round(float(excess[worst]), 2), "frame": worst}
        if limit is not None:
            entry["anatomical_limit_deg"] = limit
        result[name] = entry
        if excess[worst] > limits.twist_excess_deg:
            warnings.append(f"{name}: local twist {target_twist[worst]:.1f}° at frame {worst}, source {source_twist[worst]:.1f}° "
                            f"(more than {limits.twist_excess_deg:g}° over)")
        if limit is not None and target_twist.max() > limit and target_twist.max() > source_twist.max() + 1e-6:
            warnings.append(f"{name}: local twist {target_twist.max():.1f}° beyond the anatomical {limit:g}°")
    return result, warnings


def _forward_rest(track: Track) -> np.ndarray:
    """The rest pose's facing direction on the floor: lateral (right hip → left hip, else right → left
    shoulder) × up. H-Anim's left is +X when the figure faces +Z."""
    positions = track.skeleton.rest_world_positions()
    for left, right in (("l_hip", "r_hip"), ("l_shoulder", "r_shoulder")):
        i, j = track.index(left), track.index(right)
        if i is not None and j is not None:
            lateral = positions[i] - positions[j]
            forward = np.cross(lateral, np.array([0.0, 1.0, 0.0]))
            if np.linalg.norm(forward[[0, 2]]) > 1e-6:
                forward[1] = 0.0
                return forward / np.linalg.norm(forward)
    return np.array([0.0, 0.0, 1.0])


def _relative_world(track: Track, joint: int, frames: np.ndarray | None = None, facing: np.ndarray | None = None) -> np.ndarray:
    """World rotation of ``joint`` relative to its rest; ``facing`` (a yaw) first turns the rest to face as the other track's."""
    rest_world, _ = _rest_world(track.skeleton)
    world = track.world_rotations[:, joint] if frames is None else track.world_rotations[frames, joint]
    relative = quat.multiply(world, quat.conjugate(rest_world[joint])[None])
    return relative if facing is None else quat.multiply(relative, quat.conjugate(facing)[None])


def _facing(source: Track, target: Track) -> np.ndarray:
    """The yaw turning the target's rest facing onto the source's (VRM 0.x figures face −Z, CMU's +Z)."""
    a, b = _forward_rest(target), _forward_rest(source)
    angle = np.arctan2(b[0], b[2]) - np.arctan2(a[0], a[2])
    return quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), float(angle))


def measure_orientations(source: Track, target: Track, limits: Limits) -> tuple[dict, list[str], np.ndarray | None]:
    """Pelvis and head rotation (relative to rest) in the heading frame, target against source (degrees).

    Also returns the source pelvis heading rotations (F, 4) at target frames, or None without a pelvis.
    """
    frames = source_frames(source, target)
    result, warnings = {}, []
    heading = None
    source_pelvis, target_pelvis = source.index("humanoid_root"), target.index("humanoid_root")
    if source_pelvis is not None and target_pelvis is not None:
        source_delta = _relative_world(source, source_pelvis, frames)
        heading = heading_rotations(source_delta, _forward_rest(source))
    for label, name in (("pelvis", "humanoid_root"), ("head", "skullbase")):
        i, j = source.index(name), target.index(name)
        if i is None or j is None:
            continue
        source_delta = _relative_world(source, i, frames)
        target_delta = _relative_world(target, j, facing=_facing(source, target))
        if heading is not None:
            inverse = quat.conjugate(heading)
            source_delta, target_delta = quat.multiply(inverse, source_delta), quat.multiply(inverse, target_delta)
        angles = np.degrees(quat.angle_between(source_delta, target_delta))
        worst = int(np.argmax(angles))
        result[label] = {"max_deg": round(float(angles[worst]), 2), "mean_deg": round(float(angles.mean()), 2), "frame": worst}
        if angles[worst] > limits.orientation_deg:
            warnings.append(f"{label} orientation {angles[worst]:.1f}° away from the source's at frame {worst} "
                            f"(limit {limits.orientation_deg:g}°)")
    return result, warnings, heading


def _limb_length(track: Track, chain) -> float | None:
    indices = [track.index(name) for name in chain]
    if any(index is None for index in indices):
        return None
    positions = track.skeleton.rest_world_positions()
    return float(np.linalg.norm(positions[indices[1]] - positions[indices[0]])
                 + np.linalg.norm(positions[indices[2]] - positions[indices[1]]))


def measure_effectors(source: Track, target: Track, heading: np.ndarray | None, limits: Limits) -> tuple[dict, list[str]]:
    """Wrists and ankles relative to their limb roots in the heading frame, per limb length: the largest
    distance (limb lengths) between the target's and the source's."""
    frames = source_frames(source, target)
    result, warnings = {}, []
    inverse = quat.conjugate(heading) if heading is not None else None
    for effector, chain in LIMBS.items():
        source_length, target_length = _limb_length(source, chain), _limb_length(target, chain)
        if not source_length or not target_length:
            continue
        root_s, end_s = source.index(chain[0]), source.index(effector)
        root_t, end_t = target.index(chain[0]), target.index(effector)
        source_offset = (source.world_positions[frames, end_s] - source.world_positions[frames, root_s]) / source_length
        target_offset = (target.world_positions[:, end_t] - target.world_positions[:, root_t]) / target_length
        if inverse is not None:
            source_offset, target_offset = quat.rotate(inverse, source_offset), quat.rotate(inverse, target_offset)
        distance = np.linalg.norm(target_offset - source_offset, axis=-1)
        worst = int(np.argmax(distance))
        result[effector] = {"max_limb_lengths": round(float(distance[worst]), 4),
                            "mean_limb_lengths": round(float(distance.mean()), 4), "frame": worst}
        if distance[worst] > limits.effector_fraction:
            warnings.append(f"{effector} {distance[worst]:.2f} limb lengths away from the source's (relative to "
                            f"{chain[0]}) at frame {worst} (limit {limits.effector_fraction:g})")
    return result, warnings


def floor_heights(points: np.ndarray, foot_vertices: dict[str, np.ndarray]) -> FloorHeights:
    """Lowest skinned point per frame from skinned vertices ``points`` (F, V, 3), metres, Y up.

    ``foot_vertices`` maps a foot side to the indices of the vertices that foot
    carries. Callers with many vertices may pass frames in slices and
    concatenate with :func:`join_floor_heights`.
    """
    points = np.asarray(points, dtype=np.float64)
    heights = points[..., 1]
    lowest = heights.min(axis=1) if heights.shape[1] else np.full(heights.shape[0], np.inf)
    feet = {side: heights[:, indices].min(axis=1) for side, indices in foot_vertices.items() if len(indices)}
    return FloorHeights(lowest, feet)


def join_floor_heights(parts) -> FloorHeights:
    """:class:`FloorHeights` of consecutive frame slices joined into one."""
    parts = list(parts)
    sides = set(parts[0].feet) if parts else set()
    return FloorHeights(np.concatenate([part.lowest for part in parts]),
                        {side: np.concatenate([part.feet[side] for part in parts]) for side in sides})


def contact_runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) frame ranges of the True runs of ``flags`` (F,)."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], np.asarray(flags, dtype=np.int8), [0]))))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def measure_floor(heights: FloorHeights, contacts: dict[str, np.ndarray], limits: Limits, floor: float = 0.0) -> tuple[dict, list[str]]:
    """Each contact's lowest foot point (the foot reaches the floor, not into it) and the lowest point overall."""
    low, high = limits.floor_contact_m
    result, warnings = {"lowest_m": round(float(heights.lowest.min() - floor), 4),
                        "lowest_frame": int(np.argmin(heights.lowest))}, []
    if result["lowest_m"] < limits.floor_below_m:
        warnings.append(f"mesh {-result['lowest_m'] * 100:.1f} cm below the floor at frame {result['lowest_frame']} "
                        f"(limit {-limits.floor_below_m * 100:g} cm)")
    for side, flags in sorted(contacts.items()):
        foot = heights.feet.get(side)
        if foot is None or not np.any(flags):
            continue
        runs = contact_runs(flags[: len(foot)])
        lows = np.array([foot[start:stop].min() - floor for start, stop in runs])
        result[side] = {"contacts": len(runs), "contact_lowest_min_m": round(float(lows.min()), 4),
                        "contact_lowest_max_m": round(float(lows.max()), 4),
                        "contact_lowest_median_m": round(float(np.median(foot[flags[: len(foot)]] - floor)), 4)}
        for (start, _), value in zip(runs, lows):
            if not low <= value <= high:
                warnings.append(f"{side} foot's lowest point {value * 100:+.1f} cm from the floor during the contact "
                                f"at frame {start} (limits {low * 100:+g} … {high * 100:+g} cm)")
                break
    return result, warnings


def measure_speed(source: Track, target: Track, pairs: dict[int, int], source_leg: float, target_leg: float,
                  limits: Limits) -> tuple[dict, list[str]]:
    """Largest per-frame speed of a mapped joint, leg lengths per second, target against source."""
    from vrz_cli.core.motion import point_speeds

    mapped_target = np.array(sorted(pairs), dtype=np.int64)
    mapped_source = np.array([pairs[j] for j in mapped_target], dtype=np.int64)
    if mapped_target.size == 0 or target.frame_count < 2 or source.frame_count < 2:
        return {}, []
    target_speed = point_speeds(target.world_positions[:, mapped_target], target.frames_per_second) / target_leg
    source_speed = point_speeds(source.world_positions[:, mapped_source], source.frames_per_second) / source_leg
    frame, column = np.unravel_index(int(np.argmax(target_speed)), target_speed.shape)
    joint = int(mapped_target[column])
    name = target.hanim[joint] or target.skeleton.joint_names[joint]
    result = {"target_max_legs_per_s": round(float(target_speed.max()), 3),
              "source_max_legs_per_s": round(float(source_speed.max()), 3), "joint": name, "frame": int(frame)}
    if target_speed.max() > limits.speed_ratio * source_speed.max():
        warnings = [f"{name} moves at {target_speed.max():.2f} leg lengths/s at frame {frame}, the source's fastest joint "
                    f"{source_speed.max():.2f} (limit {limits.speed_ratio:g}×)"]
    else:
        warnings = []
    return result, warnings


def check_clip(source: Track, target: Track, pairs: dict[int, int], *, source_leg: float, target_leg: float,
               heights: FloorHeights | None = None, contacts: dict[str, np.ndarray] | None = None,
               floor: float = 0.0, limits: Limits | None = None) -> Report:
    """All checks of the module docstring; ``pairs`` maps target joint → source joint indices.

    ``heights`` (the skinned mesh's lowest points, :func:`floor_heights`) and
    ``contacts`` (per-foot (F,) bools at the target's frames) enable the floor
    check; ``floor`` is its height in metres.
    """
    limits = limits or Limits()
    measurements, warnings = {}, []
    measurements["twist"], found = measure_twists(source, target, pairs, limits)
    warnings += found
    measurements["orientation"], found, heading = measure_orientations(source, target, limits)
    warnings += found
    measurements["effectors"], found = measure_effectors(source, target, heading, limits)
    warnings += found
    if heights is not None:
        measurements["floor"], found = measure_floor(heights, contacts or {}, limits, floor)
        warnings += found
    measurements["speed"], found = measure_speed(source, target, pairs, source_leg, target_leg, limits)
    warnings += found
    return Report(measurements, tuple(warnings))


def plausibility_lines(measurements: dict) -> list[str]:
    """Human-readable lines of :attr:`Report.measurements` (the ``retarget --report`` summary)."""
    lines = []
    twist = measurements.get("twist") or {}
    if twist:
        name, worst = max(twist.items(), key=lambda item: item[1]["excess_max_deg"])
        lines.append(f"local twist: largest excess over the source {worst['excess_max_deg']:.1f}° ({name}; "
                     f"largest twist of any joint {max(entry['target_max_deg'] for entry in twist.values()):.1f}°)")
    orientation = measurements.get("orientation") or {}
    if orientation:
        lines.append("orientation in the heading frame, from the source's: "
                     + ", ".join(f"{label} {entry['max_deg']:.1f}°" for label, entry in orientation.items()))
    effectors = measurements.get("effectors") or {}
    if effectors:
        name, worst = max(effectors.items(), key=lambda item: item[1]["max_limb_lengths"])
        lines.append(f"hands and feet from the source's (relative to the limb roots): largest {worst['max_limb_lengths']:.3f} "
                     f"limb lengths ({name})")
    floor = measurements.get("floor")
    if floor:
        contacts = [floor[side] for side in ("left", "right") if side in floor]
        text = f"lowest skinned point {floor['lowest_m'] * 100:+.1f} cm (frame {floor['lowest_frame']})"
        if contacts:
            low = min(entry["contact_lowest_min_m"] for entry in contacts)
            high = max(entry["contact_lowest_max_m"] for entry in contacts)
            text += f"; contact feet's lowest points {low * 100:+.1f} … {high * 100:+.1f} cm"
        lines.append(text)
    speed = measurements.get("speed")
    if speed:
        lines.append(f"fastest joint {speed['target_max_legs_per_s']:.2f} leg lengths/s ({speed['joint']}), "
                     f"source {speed['source_max_legs_per_s']:.2f}")
    return lines

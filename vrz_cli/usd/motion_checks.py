"""``vrz validate --motion``: pose-plausibility rules on every clip (SkelAnimation) of an asset.

One rule class per check, in the manner of :mod:`vrz_cli.usd.checks`; each
applies to SkelAnimation prims and holds the clip against what a body does
(:mod:`vrz_cli.core.clip_checks`, with the limits of
:mod:`vrz_cli.core.plausibility`). A broken limit is a ``warning``, the
measurements of each clip an ``info`` finding. The rules are not in
:data:`vrz_cli.usd.checks.RULES`: they pose every frame (and skin the mesh
for the floor), so ``validate`` runs them only when asked
(:func:`motion_rules`).

The clip is posed on the asset's first Skeleton; joints the clip does not
key keep their rest transform. Clips are checked as stored, a leading
calibration frame included: a player shows it, so its jump also counts as
speed (and may confuse the first contact). The floor is the rest pose's lowest foot
point when the rest pose stands on the ground plane (within 10 % of a leg of
y = 0, like characters and the H-Anim references), else y = 0 (a BVH rest
pose hangs from the hips at the origin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pxr import UsdSkel

from vrz_cli.core.calibration import check_leading_frame
from vrz_cli.core.clip_checks import fastest_joint, skinned_floor_heights, twists_beyond_limits
from vrz_cli.core.plausibility import Limits, Track, measure_floor
from vrz_cli.core.retargeting import detect_contacts, foot_joints, leg_length
from vrz_cli.core.skeleton import forward_kinematics
from vrz_cli.usd.checks import PrimRule
from vrz_cli.usd.integument import bound_meshes
from vrz_cli.usd.motion import hanim_joint_names
from vrz_cli.usd.skel import animation_in_skeleton_order, bind_transforms, find_skeletons, read_animation, read_skeleton

__all__ = ["CalibrationFrameRule", "FloorRule", "JointSpeedRule", "MotionData", "TwistLimitRule", "motion_rules"]

# Within this share of a leg of y = 0, the rest pose stands on the ground plane and its feet are the floor.
STANDING_REST_LEGS = 0.1


@dataclass(frozen=True, eq=False)
class _Clip:
    """One clip posed on the skeleton, or ``problem`` when it cannot be."""

    track: Track | None
    translations: np.ndarray | None = None
    problem: str | None = None


class MotionData:
    """What the motion rules of one validation share: the skeleton, its meshes and each clip's pose (read once)."""

    def __init__(self) -> None:
        self._stage = None
        self._clips: dict[str, _Clip] = {}
        self._meshes = None

    def _reset(self, stage) -> None:
        if stage is not self._stage:
            self._stage, self._clips, self._meshes = stage, {}, None
            skeletons = find_skeletons(stage)
            self.skel_prim = skeletons[0] if skeletons else None
            if self.skel_prim is not None:
                self.skeleton = read_skeleton(self.skel_prim)
                self.hanim = tuple(hanim_joint_names(self.skel_prim, self.skeleton.joint_count))
                self.feet = foot_joints(self.hanim)
                self.leg = leg_length(self.skeleton, self.hanim) if self.feet else self.skeleton.height() / 2

    def clip(self, prim) -> _Clip:
        """The clip of SkelAnimation ``prim`` posed on the asset's skeleton."""
        self._reset(prim.GetStage())
        key = str(prim.GetPath())
        if key not in self._clips:
            self._clips[key] = self._read(prim)
        return self._clips[key]

    def _read(self, prim) -> _Clip:
        if self.skel_prim is None:
            return _Clip(None, problem="the asset has no Skeleton to pose the clip on")
        animation = read_animation(prim)
        if not animation["joints"]:
            return _Clip(None, problem="the clip keys no joints")
        translations, rotations = animation_in_skeleton_order(animation, self.skeleton.joint_paths(), self.skeleton)
        if not (np.all(np.isfinite(translations)) and np.all(np.isfinite(rotations))):
            return _Clip(None, problem="the clip contains NaN or infinite values")
        world_rotations, world_positions = forward_kinematics(self.skeleton.parents, rotations, translations)
        rate = prim.GetStage().GetTimeCodesPerSecond() or 24.0
        return _Clip(Track(self.skeleton, self.hanim, rotations, world_rotations, world_positions, float(rate)), translations)

    def meshes(self, stage):
        """The meshes bound to the skeleton and its bind transforms (read once)."""
        self._reset(stage)
        if self._meshes is None:
            self._meshes = (bound_meshes(stage, self.skel_prim, self.skeleton.joint_paths()),
                            bind_transforms(self.skel_prim, self.skeleton.joint_count))
        return self._meshes


class _ClipRule(PrimRule):
    """A motion rule: applies to SkelAnimation prims and reads them through a shared :class:`MotionData`."""

    applies_to = "SkelAnimation"
    phase = 1

    def __init__(self, data: MotionData, limits: Limits | None = None) -> None:
        self.data = data
        self.limits = limits or Limits()

    def applies(self, prim):
        return prim.IsA(UsdSkel.Animation)


class CalibrationFrameRule(_ClipRule):
    """Frame 0 is a calibration pose (CMU's T-pose) that starts, and on each loop flashes, the clip."""

    name = "motion-calibration"

    def check(self, prim, context):
        clip = self.data.clip(prim)
        if clip.track is None:
            yield str(prim.GetPath()), "warning", f"motion not checked: {clip.problem}"
            return
        found = check_leading_frame(clip.track.local_rotations, clip.track.skeleton.rest_rotations, clip.track.frames_per_second)
        if found.found:
            yield (str(prim.GetPath()), "warning", f"{found.describe()}; the clip starts with a T-pose "
                   "(import-bvh --drop-calibration-frame removes it)")


class TwistLimitRule(_ClipRule):
    """No joint twists about its bone axis beyond its anatomical limit (H-Anim names)."""

    name = "motion-twist"

    def check(self, prim, context):
        clip = self.data.clip(prim)
        if clip.track is None:
            return
        measured, warnings = twists_beyond_limits(clip.track, self.limits)
        where = str(prim.GetPath())
        if measured:
            name, worst = max(measured.items(), key=lambda item: item[1]["max_deg"] - item[1]["anatomical_limit_deg"])
            yield where, "info", (f"local twist: closest to its limit {name} {worst['max_deg']:.1f}° "
                                  f"(limit {worst['anatomical_limit_deg']:g}°) over {len(measured)} limited joints")
        for warning in warnings:
            yield where, "warning", warning


class JointSpeedRule(_ClipRule):
    """No joint moves faster than a body can (:data:`vrz_cli.core.clip_checks.SPEED_LIMIT_LEGS_PER_S`)."""

    name = "motion-speed"

    def check(self, prim, context):
        clip = self.data.clip(prim)
        if clip.track is None:
            return
        measured, warnings = fastest_joint(clip.track, self.data.leg)
        where = str(prim.GetPath())
        if measured:
            yield where, "info", (f"fastest joint {measured['joint']} {measured['max_legs_per_s']:.2f} leg lengths/s "
                                  f"({measured['max_mps']:.2f} m/s) at frame {measured['frame']}")
        for warning in warnings:
            yield where, "warning", warning


class FloorRule(_ClipRule):
    """The skinned mesh reaches the floor during foot contacts and never goes below it."""

    name = "motion-floor"

    def check(self, prim, context):
        clip = self.data.clip(prim)
        if clip.track is None:
            return
        data = self.data
        meshes, bind = data.meshes(prim.GetStage())
        track = clip.track
        heights = skinned_floor_heights(meshes, bind, data.skeleton, data.feet, track.world_rotations, track.world_positions)
        if heights is None:
            return
        rest = skinned_floor_heights(meshes, bind, data.skeleton, data.feet,
                                     *forward_kinematics(data.skeleton.parents, data.skeleton.rest_rotations[None],
                                                         data.skeleton.rest_translations[None]))
        rest_lowest = float(min((values[0] for values in rest.feet.values()), default=rest.lowest[0]))
        floor = rest_lowest if abs(rest_lowest) <= STANDING_REST_LEGS * data.leg else 0.0
        contacts = {side: detect_contacts(track.world_positions[:, chain[2]], track.frames_per_second, data.leg)
                    for side, chain in data.feet.items()}
        measured, warnings = measure_floor(heights, contacts, self.limits, floor)
        where = str(prim.GetPath())
        text = f"lowest skinned point {measured['lowest_m'] * 100:+.1f} cm from the floor (y = {floor:.3f} m) at frame {measured['lowest_frame']}"
        sides = [measured[side] for side in ("left", "right") if side in measured]
        if sides:
            text += (f"; contact feet's lowest points {min(s['contact_lowest_min_m'] for s in sides) * 100:+.1f} … "
                     f"{max(s['contact_lowest_max_m'] for s in sides) * 100:+.1f} cm")
        yield where, "info", text
        for warning in warnings:
            yield where, "warning", warning


def motion_rules(limits: Limits | None = None) -> list[PrimRule]:
    """Fresh motion rules sharing one :class:`MotionData` (one validation of one asset)."""
    data = MotionData()
    return [CalibrationFrameRule(data, limits), TwistLimitRule(data, limits), JointSpeedRule(data, limits), FloorRule(data, limits)]

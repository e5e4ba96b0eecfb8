"""The skeleton and motion layers of mocap assets: clips, their provenance and contact flags.

What ``import-bvh``, ``export-bvh`` and ``retarget`` read and write beyond
plain UsdSkel (:mod:`vrz_cli.usd.skel`):

* on the Skeleton, the BVH provenance: ``vrz:sourceMetersPerUnit`` (metres per
  unit of the imported file) and ``vrz:bvhChannels`` (one space-separated
  channel list per joint, in joint order);
* on each SkelAnimation under ``/<root>/Motion``, customData ``vrz:source``
  (file name), ``vrz:framesPerSecond`` and ``vrz:frameCount``;
* on retargeted clips, per-foot contact flags as bool time samples
  ``vrz:contact:<side>`` at time codes ``0 … F-1``.

Arrays follow :mod:`vrz_cli.usd.skel`: joint-local (F, J, 3) translations
and (F, J, 4) rotations (x, y, z, w), stage units (metres).
"""

from __future__ import annotations

import numpy as np
from pxr import Sdf, UsdGeom, Vt

from vrz_cli.core.skeleton import Skeleton
from vrz_cli.hanim.naming import Naming, site_names_for_tips
from vrz_cli.usd.humanoid import Site, apply_humanoid_api, write_sites
from vrz_cli.usd.skel import MOTION_SCOPE, SKELETON_PRIM, bind_animation, set_frame_samples, write_animation, write_skeleton
from vrz_cli.usd.stage import Asset


def write_skeleton_layer(asset: Asset, skeleton: Skeleton, naming: Naming, tips, *, source_meters_per_unit: float,
                         channels) -> None:
    """The skeleton layer of a mocap import: Skeleton, H-Anim names, BVH provenance and ``_tip`` sites.

    ``tips`` are ``(parent joint index, offset (3,) in metres)`` end sites;
    ``channels`` one tuple of BVH channel names per joint.
    """
    root_path = asset.default_prim.GetPath()
    skel_path = root_path.AppendChild(SKELETON_PRIM)
    with asset.controller("skeleton") as controller:
        stage = controller.stage
        skel = write_skeleton(stage, skel_path, skeleton)
        prim = skel.GetPrim()
        apply_humanoid_api(prim, naming, skeleton.source_names)
        prim.CreateAttribute("vrz:sourceMetersPerUnit", Sdf.ValueTypeNames.Double, custom=True,
                             variability=Sdf.VariabilityUniform).Set(float(source_meters_per_unit))
        prim.CreateAttribute("vrz:bvhChannels", Sdf.ValueTypeNames.StringArray, custom=True,
                             variability=Sdf.VariabilityUniform).Set(Vt.StringArray([" ".join(entry) for entry in channels]))
        site_names = site_names_for_tips(skeleton.joint_names, naming.hanim_joints, [parent for parent, _ in tips])
        sites = [Site(name, parent, offset) for name, (parent, offset) in zip(site_names, tips)]
        write_sites(stage, root_path, skel_path, skeleton.joint_names, naming.segments(), sites)


def clip_path(asset: Asset, clip: str):
    """The Sdf path of clip ``clip``: ``/<root>/Motion/<clip>``."""
    return asset.default_prim.GetPath().AppendChild(MOTION_SCOPE).AppendChild(clip)


def write_motion_clip(asset: Asset, skeleton: Skeleton, clip: str, local_translations: np.ndarray,
                      local_rotations: np.ndarray, *, frames_per_second: float, source_name: str, bind: bool) -> None:
    """One imported clip in the motion layer, with its provenance; ``bind`` makes it the Skeleton's animation source."""
    root_path = asset.default_prim.GetPath()
    with asset.controller("motion") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(MOTION_SCOPE))
        path = clip_path(asset, clip)
        animation = write_animation(stage, path, skeleton.joint_paths(), local_translations, local_rotations)
        prim = animation.GetPrim()
        prim.SetCustomDataByKey("vrz:source", source_name)
        prim.SetCustomDataByKey("vrz:framesPerSecond", float(frames_per_second))
        prim.SetCustomDataByKey("vrz:frameCount", int(local_rotations.shape[0]))
        if bind:
            bind_animation(stage, root_path.AppendChild(SKELETON_PRIM), path)


def write_retargeted_clips(asset: Asset, skel_path, joint_paths: list[str], clips) -> list[str]:
    """Retargeted clips ``(name, translations, rotations, contacts)`` as ``<name>_retargeted`` SkelAnimations.

    ``contacts`` maps a foot side to (F,) bools, authored as time samples of
    ``vrz:contact:<side>``. The first clip becomes the animation source of
    the Skeleton at ``skel_path``. Returns the new clip names.
    """
    names = []
    root_path = asset.default_prim.GetPath()
    with asset.controller("motion") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(MOTION_SCOPE))
        for index, (name, translations, rotations, contacts) in enumerate(clips):
            path = root_path.AppendChild(MOTION_SCOPE).AppendChild(f"{name}_retargeted")
            animation = write_animation(stage, path, joint_paths, translations, rotations)
            for side, flags in contacts.items():
                attribute = animation.GetPrim().CreateAttribute(f"vrz:contact:{side}", Sdf.ValueTypeNames.Bool, custom=True)
                set_frame_samples(attribute, [bool(value) for value in flags])
            names.append(path.name)
            if index == 0:
                bind_animation(stage, skel_path, path)
    return names


def source_meters_per_unit(skel_prim) -> float | None:
    """Metres per unit of the file the skeleton was imported from (``vrz:sourceMetersPerUnit``), or None."""
    attribute = skel_prim.GetAttribute("vrz:sourceMetersPerUnit")
    if attribute and attribute.HasAuthoredValue():
        return float(attribute.Get())
    return None


def bvh_channels(skel_prim, joint_count: int) -> list[tuple[str, ...]] | None:
    """The recorded BVH channel layout, one tuple per joint, or None when absent or of another joint count."""
    attribute = skel_prim.GetAttribute("vrz:bvhChannels")
    if attribute and attribute.HasAuthoredValue():
        layout = [tuple(entry.split()) for entry in attribute.Get()]
        if len(layout) == joint_count:
            return layout
    return None


def hanim_convention(skel_prim) -> str:
    """The skeleton's ``hanim:convention`` ("" when none)."""
    attribute = skel_prim.GetAttribute("hanim:convention")
    return (attribute.Get() if attribute else None) or ""


def hanim_joint_names(skel_prim, joint_count: int) -> tuple[str, ...]:
    """``hanim:joints`` per joint ("" for unmapped), or all "" when absent or of another length."""
    attribute = skel_prim.GetAttribute("hanim:joints")
    names = list(attribute.Get() or []) if attribute else []
    return tuple(names) if len(names) == joint_count else ("",) * joint_count


def has_time_samples(animation_prim) -> bool:
    """Whether a SkelAnimation has rotation or translation time samples."""
    return any(animation_prim.GetAttribute(name).GetNumTimeSamples() for name in ("rotations", "translations"))

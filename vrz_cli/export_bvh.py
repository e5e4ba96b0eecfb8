"""The ``export-bvh`` step: one clip of an asset back to a BVH file.

The channel layout and unit come from what ``import-bvh`` recorded on the
Skeleton (``vrz:bvhChannels``, ``vrz:sourceMetersPerUnit``); skeletons from
other sources get 6 channels on the roots and ``Zrotation Xrotation
Yrotation`` elsewhere, in metres unless ``units`` says otherwise. End sites
come from the skeleton's end-effector HAnimSites. A Z-up stage is rotated
back to BVH's Y up.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.io import bvh as bvh_codec
from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.usd.stage import Asset
from vrz_cli.core.units import UNITS
from vrz_cli.usd.skel import read_animation, read_skeleton

_ROOT_CHANNELS = ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
_JOINT_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")


@dataclass(frozen=True)
class ExportBvhOptions:
    """``clip``: SkelAnimation name (default: the skeleton's bound animation);
    ``units``: "source" (the unit the asset was imported from) or a unit name."""

    clip: str | None = None
    units: str = "source"


@dataclass(frozen=True)
class ExportBvhResult:
    path: Path
    frames: int
    joints: int


def find_skeleton_prim(asset: Asset):
    from pxr import UsdSkel

    for prim in asset.stage.Traverse():
        if prim.IsA(UsdSkel.Skeleton):
            return prim
    raise BadDataError("asset has no Skeleton", where=asset.root_path)


def find_clip(asset: Asset, skel_prim, clip: str | None):
    """The SkelAnimation prim named ``clip``, else the bound one, else the first."""
    from pxr import UsdSkel

    animations = [prim for prim in asset.stage.Traverse() if prim.IsA(UsdSkel.Animation)]
    if clip is not None:
        for prim in animations:
            if prim.GetName() == clip:
                return prim
        names = ", ".join(prim.GetName() for prim in animations) or "none"
        raise UsageError(f"no clip named {clip!r} (clips: {names})", where=asset.root_path)
    source = UsdSkel.BindingAPI(skel_prim).GetAnimationSourceRel()
    targets = source.GetTargets() if source else []
    if targets and asset.stage.GetPrimAtPath(targets[0]):
        return asset.stage.GetPrimAtPath(targets[0])
    if not animations:
        raise BadDataError("asset has no clips", where=asset.root_path)
    return animations[0]


def animation_in_skeleton_order(animation: dict, joint_paths: list[str], skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(F, J, 3) translations and (F, J, 4) rotations ordered like the skeleton.

    Skeleton joints the animation does not drive keep their rest transform.
    """
    frame_count = len(animation["times"])
    translations = np.broadcast_to(skeleton.rest_translations, (frame_count, skeleton.joint_count, 3)).copy()
    rotations = np.broadcast_to(skeleton.rest_rotations, (frame_count, skeleton.joint_count, 4)).copy()
    lookup = {path: index for index, path in enumerate(joint_paths)}
    source_columns, target_columns = [], []
    for column, token in enumerate(animation["joints"]):
        if token in lookup:
            source_columns.append(column)
            target_columns.append(lookup[token])
    translations[:, target_columns] = animation["translations"][:, source_columns]
    rotations[:, target_columns] = animation["rotations"][:, source_columns]
    return translations, quat.make_continuous(rotations)


def export_bvh(asset_path: str | os.PathLike, output: str | os.PathLike, options: ExportBvhOptions = ExportBvhOptions()) -> ExportBvhResult:
    from pxr import UsdGeom

    asset = Asset.open(asset_path)
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    clip_prim = find_clip(asset, skel_prim, options.clip)
    animation = read_animation(clip_prim)
    joint_paths = skeleton.joint_paths()
    translations, rotations = animation_in_skeleton_order(animation, joint_paths, skeleton)
    stage_meters = UsdGeom.GetStageMetersPerUnit(asset.stage)
    if options.units == "source":
        recorded = skel_prim.GetAttribute("vrz:sourceMetersPerUnit")
        file_meters = float(recorded.Get()) if recorded and recorded.HasAuthoredValue() else 1.0
    elif options.units in UNITS:
        file_meters = UNITS[options.units]
    else:
        raise UsageError(f"unknown unit {options.units!r}")
    to_file_units = stage_meters / file_meters
    # BVH rotation channels hold the whole joint-local rotation, like UsdSkel's
    # animation rotations, so rest rotations need no conversion: OFFSET is the
    # rest translation.
    rest = skeleton.rest_translations.copy()
    if str(UsdGeom.GetStageUpAxis(asset.stage)) == "Z":
        to_y_up = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), -np.pi / 2)
        roots = skeleton.parents < 0
        rotations[:, roots] = quat.multiply(to_y_up, rotations[:, roots])
        translations[:, roots] = quat.rotate(to_y_up, translations[:, roots])
        rest[roots] = quat.rotate(to_y_up, rest[roots])
    channels = _channel_layout(skel_prim, skeleton)
    end_sites = _end_sites(asset, skel_prim, skeleton)
    fps = asset.stage.GetTimeCodesPerSecond() or 24.0
    bvh_codec.write_bvh(
        output,
        list(skeleton.source_names),
        skeleton.parents,
        rest * to_file_units,
        channels,
        [(parent, offset * to_file_units) for parent, offset in end_sites],
        translations * to_file_units,
        rotations,
        1.0 / fps,
    )
    return ExportBvhResult(Path(output), len(animation["times"]), skeleton.joint_count)


def _channel_layout(skel_prim, skeleton) -> list[tuple[str, ...]]:
    recorded = skel_prim.GetAttribute("vrz:bvhChannels")
    if recorded and recorded.HasAuthoredValue():
        layout = [tuple(entry.split()) for entry in recorded.Get()]
        if len(layout) == skeleton.joint_count:
            return layout
    return [_ROOT_CHANNELS if parent < 0 else _JOINT_CHANNELS for parent in skeleton.parents]


def _end_sites(asset: Asset, skel_prim, skeleton) -> list[tuple[int, np.ndarray]]:
    from vrz_cli.usd.schemas import HANIM_SITE

    lookup = {name: index for index, name in enumerate(skeleton.joint_names)}
    sites = []
    for prim in asset.stage.Traverse():
        if prim.GetTypeName() != HANIM_SITE or prim.GetAttribute("hanim:siteKind").Get() != "endEffector":
            continue
        targets = prim.GetRelationship("hanim:skeleton").GetTargets()
        if not targets or targets[0] != skel_prim.GetPath():
            continue
        joint = prim.GetAttribute("hanim:joint").Get()
        if joint in lookup:
            sites.append((lookup[joint], np.array(prim.GetAttribute("hanim:offset").Get(), dtype=np.float64)))
    return sites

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

from vrz_cli.core import quat
from vrz_cli.core.units import UNITS
from vrz_cli.errors import UsageError
from vrz_cli.io import bvh as bvh_codec
from vrz_cli.io.atomic import check_output_file, output_lock
from vrz_cli.usd.motion import bvh_channels, source_meters_per_unit
from vrz_cli.usd.skel import animation_in_skeleton_order, end_sites, find_clip, find_skeleton_prim, read_animation, read_skeleton
from vrz_cli.usd.stage import Asset

UNIT_CHOICES = ("source", *UNITS)
"""Values of :attr:`ExportBvhOptions.units`: the asset's source unit, or a unit of :data:`vrz_cli.core.units.UNITS`."""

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
    """``path``: the BVH written; ``frames`` and ``joints`` it holds."""

    path: Path
    frames: int
    joints: int

    def summary_lines(self) -> list[str]:
        return [f"{self.path}: {self.frames} frames, {self.joints} joints"]


def export_bvh(asset_path: str | os.PathLike, output: str | os.PathLike, options: ExportBvhOptions = ExportBvhOptions()) -> ExportBvhResult:
    """Write one clip of the asset at ``asset_path`` to the BVH file ``output`` (Y up, 1 / fps frame time)."""
    asset = Asset.open(asset_path)
    # Never one of the asset's own files; a regular file or a new path only.
    output = check_output_file(output, asset.own_files())
    with output_lock(output):
        return _export(asset, output, options)


def _export(asset: Asset, output: Path, options: ExportBvhOptions) -> ExportBvhResult:
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    clip_prim = find_clip(asset, skel_prim, options.clip)
    animation = read_animation(clip_prim)
    joint_paths = skeleton.joint_paths()
    translations, rotations = animation_in_skeleton_order(animation, joint_paths, skeleton)
    if options.units == "source":
        file_meters = source_meters_per_unit(skel_prim) or 1.0
    elif options.units in UNITS:
        file_meters = UNITS[options.units]
    else:
        raise UsageError(f"unknown unit {options.units!r}", parameters=("units",))
    to_file_units = asset.meters_per_unit / file_meters
    # BVH rotation channels hold the whole joint-local rotation, like UsdSkel's
    # animation rotations, so rest rotations need no conversion: OFFSET is the
    # rest translation.
    rest = skeleton.rest_translations.copy()
    if asset.up_axis == "Z":
        to_y_up = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), -np.pi / 2)
        roots = skeleton.parents < 0
        rotations[:, roots] = quat.multiply(to_y_up, rotations[:, roots])
        translations[:, roots] = quat.rotate(to_y_up, translations[:, roots])
        rest[roots] = quat.rotate(to_y_up, rest[roots])
    channels = (bvh_channels(skel_prim, skeleton.joint_count)
                or [_ROOT_CHANNELS if parent < 0 else _JOINT_CHANNELS for parent in skeleton.parents])
    sites = end_sites(asset.stage, skel_prim, skeleton)
    fps = asset.time_codes_per_second or 24.0
    bvh_codec.write_bvh(
        output,
        list(skeleton.source_names),
        skeleton.parents,
        rest * to_file_units,
        channels,
        [(parent, offset * to_file_units) for parent, offset in sites],
        translations * to_file_units,
        rotations,
        1.0 / fps,
    )
    return ExportBvhResult(Path(output), len(animation["times"]), skeleton.joint_count)

"""The ``import-bvh`` step: BVH motion capture into a layered humanoid asset.

One asset per file. The skeleton layer gets a UsdSkel Skeleton (joints as
path tokens, parents first; rest and bind transforms from the OFFSETs),
HAnimHumanoidAPI names and ``_tip`` sites from the End Sites; the motion
layer one SkelAnimation per clip; the integument layer the generated
mannequin with its skin binding.

Everything is converted to metres (``metersPerUnit = 1``); the source unit is
recorded on the Skeleton (``vrz:sourceMetersPerUnit``) together with the BVH
channel layout (``vrz:bvhChannels``), so ``export-bvh`` writes the file back
in its own units and channel orders.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.io import bvh as bvh_codec
from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.usd.humanoid import Naming, Site, apply_humanoid_api, resolve_naming, site_names_for_tips, write_sites
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.usd.stage import USDC_THRESHOLD, Asset, StageSettings, make_identifier
from vrz_cli.core.units import detect_unit, meters_per_unit
from vrz_cli.usd.skel import MOTION_SCOPE, SKELETON_PRIM, read_skeleton, write_animation, write_skeleton

logger = logging.getLogger(__name__)



@dataclass(frozen=True)
class ImportBvhOptions:
    """Options of ``vrz import-bvh``.

    ``units``: m, cm, mm, in, cmu or None (detect from the skeleton height);
    ``scale``: metres per file unit, overriding ``units``. ``up_axis``: Y keeps
    the BVH's Y-up frame, Z rotates it +90° about X. ``layer_format``: usda,
    usdc or auto (crate above ~50k joint samples). ``skin``: the mannequin's
    skinning mode, or None for no mannequin.
    """

    units: str | None = None
    scale: float | None = None
    up_axis: str = "Y"
    position_channels: str = "replace"
    lenient: bool = False
    layer_format: str = "auto"
    convention: str | None = None
    mapping_file: str | None = None
    skin: str | None = "smooth"
    clip_name: str | None = None
    force: bool = False


@dataclass(frozen=True)
class ImportResult:
    asset_path: Path
    clip: str
    frames: int
    seconds: float
    frames_per_second: float
    convention: str
    meters_per_unit_source: float
    unit: str


@dataclass(frozen=True)
class ConvertedMotion:
    """A BVH converted to vrz's frame: metres, the requested up axis."""

    skeleton: Skeleton
    local_translations: np.ndarray
    local_rotations: np.ndarray
    tips: tuple[tuple[int, np.ndarray], ...]
    frames_per_second: float
    source_meters_per_unit: float
    unit: str
    channels: tuple[tuple[str, ...], ...]


def clip_name_for(path: str | os.PathLike) -> str:
    """A SkelAnimation prim name for a file: its stem as an identifier (``01_01`` → ``clip_01_01``)."""
    return make_identifier(Path(path).stem, "clip_")


def _rest_extent(bvh_file) -> float:
    """Largest extent of the rest-pose joints and end sites, in file units."""
    skeleton = Skeleton(
        tuple(f"j{i}" for i in range(len(bvh_file.joint_names))),
        bvh_file.parents,
        bvh_file.offsets,
        np.tile(quat.IDENTITY, (len(bvh_file.joint_names), 1)),
    )
    positions = skeleton.rest_world_positions()
    tips = [positions[site.parent] + site.offset for site in bvh_file.end_sites]
    if tips:
        positions = np.concatenate((positions, np.array(tips)))
    if len(positions) < 2:
        return 0.0
    return float(np.max(positions.max(axis=0) - positions.min(axis=0)))


def convert_bvh(bvh_file, options: ImportBvhOptions) -> ConvertedMotion:
    """Units, axes and rotations of a parsed BVH, as numpy arrays."""
    if options.position_channels not in ("replace", "add"):
        raise UsageError(f"--position-channels must be replace or add, got {options.position_channels!r}")
    if options.up_axis not in ("Y", "Z"):
        raise UsageError(f"--up-axis must be Y or Z, got {options.up_axis!r}")
    scale = meters_per_unit(options.units, options.scale)
    unit = options.units or ("custom" if options.scale is not None else None)
    if scale is None:
        extent = _rest_extent(bvh_file)
        unit, scale = detect_unit(extent)
        logger.info("%s: detected unit %r (%.6g m per unit) from a skeleton extent of %.4g units",
                    bvh_file.source, unit, scale, extent)
    local_translations, local_rotations = bvh_codec.local_transforms(
        bvh_file, position_channels=options.position_channels, scale=scale
    )
    rest_translations = bvh_file.offsets * scale
    _check_lengths(bvh_file, scale, rest_translations, local_translations)
    rest_rotations = np.tile(quat.IDENTITY, (len(bvh_file.joint_names), 1))
    if options.up_axis == "Z":
        # BVH is Y up; rotating the roots by +90° about X maps +Y to +Z.
        to_z_up = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), np.pi / 2)
        roots = bvh_file.parents < 0
        local_rotations[:, roots] = quat.multiply(to_z_up, local_rotations[:, roots])
        local_translations[:, roots] = quat.rotate(to_z_up, local_translations[:, roots])
        rest_rotations[roots] = quat.multiply(to_z_up, rest_rotations[roots])
        rest_translations[roots] = quat.rotate(to_z_up, rest_translations[roots])
    skeleton = Skeleton(
        bvh_codec.sanitize_joint_names(bvh_file.joint_names),
        bvh_file.parents,
        rest_translations,
        rest_rotations,
        source_names=tuple(bvh_file.joint_names),
    )
    tips = tuple((site.parent, np.asarray(site.offset, dtype=np.float64) * scale) for site in bvh_file.end_sites)
    return ConvertedMotion(
        skeleton=skeleton,
        local_translations=local_translations,
        local_rotations=quat.make_continuous(local_rotations),
        tips=tips,
        frames_per_second=bvh_file.frames_per_second,
        source_meters_per_unit=scale,
        unit=unit,
        channels=bvh_file.channels,
    )


# Nothing a motion-capture skeleton does needs coordinates beyond 100 km; past
# that, float32 storage (USD, glTF) loses the motion or overflows.
_MAX_COORDINATE_M = 1e5


def _check_lengths(bvh_file, scale: float, rest_translations: np.ndarray, local_translations: np.ndarray) -> None:
    tips = np.array([site.offset for site in bvh_file.end_sites], dtype=np.float64).reshape(-1, 3) * scale
    checks = (
        ("an OFFSET", rest_translations, bvh_file.joint_lines),
        ("an End Site OFFSET", tips, tuple(site.line for site in bvh_file.end_sites)),
    )
    for label, values, lines in checks:
        if not values.size:
            continue
        magnitudes = np.max(np.abs(values), axis=-1)
        bad = np.flatnonzero(~(magnitudes <= _MAX_COORDINATE_M))
        if bad.size:
            raise BadDataError(f"{label} is out of range ({float(magnitudes[bad[0]])!r} m after unit conversion)",
                               where=bvh_file.source, line=lines[bad[0]] if len(lines) > bad[0] else None)
    if local_translations.size:
        per_frame = np.max(np.abs(local_translations), axis=(1, 2))
        bad = np.flatnonzero(~(per_frame <= _MAX_COORDINATE_M))
        if bad.size:
            raise BadDataError(f"a position channel is out of range ({float(per_frame[bad[0]])!r} m after unit conversion)",
                               where=bvh_file.source, line=bvh_file.motion_line + int(bad[0]))


def _layer_format(options: ImportBvhOptions, motion: ConvertedMotion) -> str:
    if options.layer_format in ("usda", "usdc"):
        return options.layer_format
    if options.layer_format != "auto":
        raise UsageError(f"--format must be usda, usdc or auto, got {options.layer_format!r}")
    samples = motion.local_rotations.shape[0] * motion.local_rotations.shape[1]
    return "usdc" if samples > USDC_THRESHOLD else "usda"


def write_skeleton_layer(asset: Asset, motion: ConvertedMotion, naming: Naming) -> None:
    from pxr import Vt

    root_path = asset.default_prim.GetPath()
    skel_path = root_path.AppendChild(SKELETON_PRIM)
    with asset.controller("skeleton") as controller:
        stage = controller.stage
        skel = write_skeleton(stage, skel_path, motion.skeleton)
        prim = skel.GetPrim()
        apply_humanoid_api(prim, naming, motion.skeleton.source_names)
        prim.CreateAttribute("vrz:sourceMetersPerUnit", _sdf_type("double"), custom=True, variability=_uniform()).Set(
            float(motion.source_meters_per_unit)
        )
        prim.CreateAttribute("vrz:bvhChannels", _sdf_type("string[]"), custom=True, variability=_uniform()).Set(
            Vt.StringArray([" ".join(channels) for channels in motion.channels])
        )
        site_names = site_names_for_tips(motion.skeleton.joint_names, naming.hanim_joints, [p for p, _ in motion.tips])
        sites = [Site(name, parent, offset) for name, (parent, offset) in zip(site_names, motion.tips)]
        write_sites(stage, root_path, skel_path, motion.skeleton.joint_names, naming.segments(), sites)


def write_motion_clip(asset: Asset, motion: ConvertedMotion, clip: str, *, source_name: str, bind: bool) -> None:
    from pxr import Sdf, UsdGeom, UsdSkel

    root_path = asset.default_prim.GetPath()
    with asset.controller("motion") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(MOTION_SCOPE))
        clip_path = root_path.AppendChild(MOTION_SCOPE).AppendChild(clip)
        animation = write_animation(
            stage, clip_path, motion.skeleton.joint_paths(), motion.local_translations, motion.local_rotations
        )
        prim = animation.GetPrim()
        prim.SetCustomDataByKey("vrz:source", source_name)
        prim.SetCustomDataByKey("vrz:framesPerSecond", float(motion.frames_per_second))
        prim.SetCustomDataByKey("vrz:frameCount", int(motion.local_rotations.shape[0]))
        if bind:
            skel_prim = stage.OverridePrim(root_path.AppendChild(SKELETON_PRIM))
            UsdSkel.BindingAPI.Apply(skel_prim)
            UsdSkel.BindingAPI(skel_prim).CreateAnimationSourceRel().SetTargets([Sdf.Path(clip_path)])


def write_mannequin_layer(asset: Asset, skeleton: Skeleton, tips, mode: str) -> None:
    from vrz_cli.core import mannequin
    from vrz_cli.usd.integument import write_skinned_mesh

    mesh = mannequin.build_mannequin(skeleton, mode=mode, tips=tips)
    root_path = asset.default_prim.GetPath()
    with asset.controller("integument") as controller:
        write_skinned_mesh(
            controller.stage,
            root_path.AppendChild("Mannequin"),
            root_path.AppendChild(SKELETON_PRIM),
            mesh,
            custom_data={"vrz:mannequin": mode},
        )


def _sdf_type(name: str):
    from pxr import Sdf

    return Sdf.ValueTypeNames.Find(name)


def _uniform():
    from pxr import Sdf

    return Sdf.VariabilityUniform


def import_bvh(path: str | os.PathLike, output_dir: str | os.PathLike, options: ImportBvhOptions = ImportBvhOptions()) -> ImportResult:
    """Import one BVH file as a new asset ``<output_dir>/<stem>/<stem>.usda``."""
    path = Path(path)
    bvh_file = bvh_codec.read_bvh(path, lenient=options.lenient)
    if bvh_file.frame_count == 0:
        raise BadDataError("the file has no motion frames", where=path)
    motion = convert_bvh(bvh_file, options)
    naming = resolve_naming(motion.skeleton.source_names, convention=options.convention, mapping_file=options.mapping_file)
    asset_name = Path(path).stem
    clip = options.clip_name or clip_name_for(path)
    settings = StageSettings(
        up_axis=options.up_axis,
        meters_per_unit=1.0,
        time_codes_per_second=motion.frames_per_second,
        motion_format=_layer_format(options, motion),
    )
    folder = Path(output_dir) / asset_name
    with Asset.create(folder, settings, force=options.force) as asset:
        write_skeleton_layer(asset, motion, naming)
        write_motion_clip(asset, motion, clip, source_name=path.name, bind=True)
        if options.skin:
            write_mannequin_layer(asset, motion.skeleton, motion.tips, options.skin)
        asset.update_time_range(0, motion.local_rotations.shape[0] - 1)
    frames = int(motion.local_rotations.shape[0])
    return ImportResult(
        asset_path=folder / f"{asset_name}.usda",
        clip=clip,
        frames=frames,
        seconds=frames / motion.frames_per_second,
        frames_per_second=motion.frames_per_second,
        convention=naming.convention,
        meters_per_unit_source=motion.source_meters_per_unit,
        unit=motion.unit,
    )


def _same_skeleton(existing: Skeleton, incoming: Skeleton) -> str | None:
    """Why two skeletons differ, or None when clips of one fit the other."""
    if existing.joint_names != incoming.joint_names:
        return "joint names differ"
    if not np.array_equal(existing.parents, incoming.parents):
        return "hierarchies differ"
    size = max(existing.height(), 1e-9)
    deviation = float(np.max(np.abs(existing.rest_translations - incoming.rest_translations))) if existing.joint_count else 0.0
    if deviation > 1e-3 * size:
        return f"joint offsets differ by up to {deviation:.4g} m"
    return None


def add_bvh_clip(path: str | os.PathLike, asset_path: str | os.PathLike, options: ImportBvhOptions = ImportBvhOptions()) -> ImportResult:
    """``--into``: add a BVH file's motion as a new clip of an existing asset with the same skeleton."""
    path = Path(path)
    asset = Asset.open(asset_path)
    bvh_file = bvh_codec.read_bvh(path, lenient=options.lenient)
    if bvh_file.frame_count == 0:
        raise BadDataError("the file has no motion frames", where=path)
    skel_prim = asset.stage.GetPrimAtPath(asset.default_prim.GetPath().AppendChild(SKELETON_PRIM))
    if not skel_prim:
        raise BadDataError("asset has no skeleton to add clips to", where=asset.root_path)
    existing = read_skeleton(skel_prim)
    source_scale = skel_prim.GetAttribute("vrz:sourceMetersPerUnit").Get()
    if options.units is None and options.scale is None and source_scale:
        options = _replace(options, scale=float(source_scale))
    motion = convert_bvh(bvh_file, options)
    reason = _same_skeleton(existing, motion.skeleton)
    if reason:
        raise BadDataError(f"skeleton does not match the asset's: {reason}", where=path)
    if abs(motion.frames_per_second - asset.time_codes_per_second) > 1e-9:
        raise BadDataError(
            f"frame rate {motion.frames_per_second:g} fps differs from the asset's {asset.time_codes_per_second:g}", where=path
        )
    clip = options.clip_name or clip_name_for(path)
    clip_path = asset.default_prim.GetPath().AppendChild(MOTION_SCOPE).AppendChild(clip)
    if asset.stage.GetPrimAtPath(clip_path) and not options.force:
        raise UsageError(f"clip {clip!r} exists in the asset (use --force to replace it)", where=asset.root_path)
    write_motion_clip(asset, motion, clip, source_name=path.name, bind=False)
    frames = int(motion.local_rotations.shape[0])
    stage_end = asset.stage.GetEndTimeCode()
    asset.update_time_range(0, max(stage_end, frames - 1))
    return ImportResult(
        asset_path=asset.root_path,
        clip=clip,
        frames=frames,
        seconds=frames / motion.frames_per_second,
        frames_per_second=motion.frames_per_second,
        convention=skel_prim.GetAttribute("hanim:convention").Get() or "",
        meters_per_unit_source=motion.source_meters_per_unit,
        unit=motion.unit,
    )


def _replace(options: ImportBvhOptions, **changes) -> ImportBvhOptions:
    from dataclasses import replace

    return replace(options, **changes)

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
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.calibration import check_leading_frame, frames_phrase
from vrz_cli.core.motion import skeleton_mismatch
from vrz_cli.core.limits import check_frame_rate
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.core.units import detect_unit, meters_per_unit, rest_extent
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.io import bvh as bvh_codec
from vrz_cli.usd import motion as usd_motion
from vrz_cli.hanim.naming import resolve_naming
from vrz_cli.core.mannequin import DEFAULT_SKIN_MODE
from vrz_cli.usd.integument import write_mannequin_layer
from vrz_cli.usd.skel import SKELETON_PRIM, read_skeleton
from vrz_cli.core.names import make_identifier
from vrz_cli.usd.stage import Asset, StageSettings, motion_layer_format

logger = logging.getLogger(__name__)

UP_AXES = ("Y", "Z")
"""Values of :attr:`ImportBvhOptions.up_axis`."""
POSITION_CHANNELS = ("replace", "add")
"""Values of :attr:`ImportBvhOptions.position_channels`."""


@dataclass(frozen=True)
class ImportBvhOptions:
    """Options of ``vrz import-bvh``.

    ``units``: m, cm, mm, in, cmu or None (detect from the skeleton height);
    ``scale``: metres per file unit, overriding ``units``. ``up_axis``: Y keeps
    the BVH's Y-up frame, Z rotates it +90° about X. ``layer_format``: usda,
    usdc or auto (crate above ~50k joint samples). ``skin``: the mannequin's
    skinning mode, or None for no mannequin. ``drop_calibration_frame``:
    leave out a leading calibration frame (CMU's T-pose,
    :mod:`vrz_cli.core.calibration`); it is detected and reported either way.
    """

    units: str | None = None
    scale: float | None = None
    up_axis: Literal["Y", "Z"] = "Y"
    position_channels: Literal["replace", "add"] = "replace"
    lenient: bool = False
    layer_format: Literal["auto", "usda", "usdc"] = "auto"
    convention: str | None = None
    mapping_file: str | None = None
    skin: str | None = DEFAULT_SKIN_MODE
    clip_name: str | None = None
    drop_calibration_frame: bool = False
    force: bool = False


@dataclass(frozen=True)
class ImportResult:
    """One imported clip: ``asset_path`` (root layer), clip name, ``frames`` at
    ``frames_per_second`` (``seconds`` long), the naming ``convention`` ("" for
    none), the source's metres per unit and unit name; ``added``: the clip was
    added to an existing asset (:func:`add_bvh_clip`); ``calibration_frame``:
    ``"kept"`` or ``"dropped"`` when the file starts with a calibration segment, else ``""``;
    ``calibration_frames``: that segment's length (frames 0 … n − 1), else 0."""

    asset_path: Path
    clip: str
    frames: int
    seconds: float
    frames_per_second: float
    convention: str
    meters_per_unit_source: float
    unit: str
    added: bool = False
    calibration_frame: str = ""
    calibration_frames: int = 0

    def summary_lines(self) -> list[str]:
        calibration = (f"; calibration {frames_phrase(self.calibration_frames)} {self.calibration_frame}"
                       if self.calibration_frame else "")
        if self.added:
            return [f"{self.asset_path}: added clip {self.clip} ({self.frames} frames, {self.seconds:.2f} s{calibration})"]
        return [f"{self.asset_path}: clip {self.clip} ({self.frames} frames, {self.seconds:.2f} s, "
                f"{self.convention or 'no preset'}{calibration})"]


@dataclass(frozen=True, eq=False)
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


def convert_bvh(bvh_file, options: ImportBvhOptions) -> ConvertedMotion:
    """Units, axes and rotations of a parsed BVH, as numpy arrays."""
    if options.position_channels not in POSITION_CHANNELS:
        raise UsageError(f"position_channels must be replace or add, got {options.position_channels!r}",
                         parameters=("position_channels",))
    if options.up_axis not in UP_AXES:
        raise UsageError(f"up_axis must be Y or Z, got {options.up_axis!r}", parameters=("up_axis",))
    scale = meters_per_unit(options.units, options.scale)
    unit = options.units or ("custom" if options.scale is not None else None)
    if scale is None:
        extent = rest_extent(bvh_file.parents, bvh_file.offsets, ((site.parent, site.offset) for site in bvh_file.end_sites))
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
        # local_transforms made the rotations continuous; the products may land a root in the other hemisphere.
        local_rotations = quat.make_continuous(local_rotations)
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
        local_rotations=local_rotations,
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


def _calibration(path: Path, motion: ConvertedMotion, options: ImportBvhOptions) -> tuple[ConvertedMotion, str, int]:
    """The motion without a leading calibration segment when ``drop_calibration_frame``; "kept", "dropped" or "",
    and the segment's frame count (0 without one)."""
    check = check_leading_frame(motion.local_rotations, motion.skeleton.rest_rotations, motion.frames_per_second)
    if not check.found:
        return motion, "", 0
    skip = check.frames
    if options.drop_calibration_frame:
        logger.info("%s: %s; dropped", path, check.describe())
        return replace(motion, local_translations=motion.local_translations[skip:],
                       local_rotations=motion.local_rotations[skip:]), "dropped", skip
    logger.info("%s: %s; kept in the clip (retarget and build-graph leave it out; the drop-calibration-frame option removes it at import)",
                path, check.describe())
    return motion, "kept", skip


def _layer_format(options: ImportBvhOptions, motion: ConvertedMotion) -> str:
    return motion_layer_format(options.layer_format, motion.local_rotations.shape[0] * motion.local_rotations.shape[1])


def write_skeleton_layer(asset: Asset, motion: ConvertedMotion, naming) -> None:
    """The skeleton layer: Skeleton, H-Anim names, BVH provenance (unit, channels) and ``_tip`` sites."""
    usd_motion.write_skeleton_layer(asset, motion.skeleton, naming, motion.tips,
                                    source_meters_per_unit=motion.source_meters_per_unit, channels=motion.channels)


def write_motion_clip(asset: Asset, motion: ConvertedMotion, clip: str, *, source_name: str, bind: bool) -> None:
    """The motion as SkelAnimation ``clip``; ``bind`` makes it the Skeleton's animation source."""
    usd_motion.write_motion_clip(asset, motion.skeleton, clip, motion.local_translations, motion.local_rotations,
                                 frames_per_second=motion.frames_per_second, source_name=source_name, bind=bind)


def import_bvh(path: str | os.PathLike, output_dir: str | os.PathLike, options: ImportBvhOptions = ImportBvhOptions()) -> ImportResult:
    """Import one BVH file as a new asset ``<output_dir>/<stem>/<stem>.usda``."""
    path = Path(path)
    bvh_file = bvh_codec.read_bvh(path, lenient=options.lenient)
    if bvh_file.frame_count == 0:
        raise BadDataError("the file has no motion frames", where=path)
    check_frame_rate(bvh_file.frames_per_second, what="the frame rate (1 / Frame Time)", where=path, error=BadDataError)
    motion, calibration, calibration_count = _calibration(path, convert_bvh(bvh_file, options), options)
    naming = resolve_naming(motion.skeleton.source_names, convention=options.convention, mapping_file=options.mapping_file)
    explicit = bool(options.mapping_file) or options.convention not in (None, "auto")
    if not (explicit or naming.convention):
        # No preset fits: name the joints by the skeleton's structure (rest pose, else the motion).
        # Imported only then: the recogniser's modules are ~20 ms of a command's start-up.
        from vrz_cli.hanim.recognise import with_structure

        naming = with_structure(naming, motion.skeleton, explicit=explicit, what=str(path), tips=motion.tips,
                                rotations=motion.local_rotations, translations=motion.local_translations)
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
        calibration_frame=calibration,
        calibration_frames=calibration_count,
    )


def _same_skeleton(existing: Skeleton, incoming: Skeleton) -> str | None:
    """Why two skeletons differ, or None when clips of one fit the other (:func:`vrz_cli.core.motion.skeleton_mismatch`)."""
    return skeleton_mismatch(existing.joint_names, existing.parents, existing.rest_translations, incoming.joint_names,
                             incoming.parents, incoming.rest_translations, size=existing.height())


def add_bvh_clip(path: str | os.PathLike, asset_path: str | os.PathLike, options: ImportBvhOptions = ImportBvhOptions()) -> ImportResult:
    """Add a BVH file's motion as a new clip of the existing asset at ``asset_path`` (same skeleton, frame rate)."""
    path = Path(path)
    asset = Asset.open(asset_path)
    bvh_file = bvh_codec.read_bvh(path, lenient=options.lenient)
    if bvh_file.frame_count == 0:
        raise BadDataError("the file has no motion frames", where=path)
    check_frame_rate(bvh_file.frames_per_second, what="the frame rate (1 / Frame Time)", where=path, error=BadDataError)
    skel_prim = asset.stage.GetPrimAtPath(asset.default_prim.GetPath().AppendChild(SKELETON_PRIM))
    if not skel_prim:
        raise BadDataError("asset has no skeleton to add clips to", where=asset.root_path)
    existing = read_skeleton(skel_prim)
    source_scale = usd_motion.source_meters_per_unit(skel_prim)
    if options.units is None and options.scale is None and source_scale:
        options = replace(options, scale=source_scale)
    motion, calibration, calibration_count = _calibration(path, convert_bvh(bvh_file, options), options)
    reason = _same_skeleton(existing, motion.skeleton)
    if reason:
        raise BadDataError(f"skeleton does not match the asset's: {reason}", where=path)
    if abs(motion.frames_per_second - asset.time_codes_per_second) > 1e-9:
        raise BadDataError(
            f"frame rate {motion.frames_per_second:g} fps differs from the asset's {asset.time_codes_per_second:g}", where=path
        )
    clip = options.clip_name or clip_name_for(path)
    if asset.stage.GetPrimAtPath(usd_motion.clip_path(asset, clip)) and not options.force:
        raise UsageError(f"clip {clip!r} exists in the asset (use force=True to replace it)", where=asset.root_path,
                         parameters=("force",))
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
        convention=usd_motion.hanim_convention(skel_prim),
        meters_per_unit_source=motion.source_meters_per_unit,
        unit=motion.unit,
        added=True,
        calibration_frame=calibration,
        calibration_frames=calibration_count,
    )

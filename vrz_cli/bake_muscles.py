"""The ``bake-muscles`` step: action-line lengths, spring forces and volume-preserving muscle meshes for a clip.

For every frame of the clip the step poses the skeleton, computes each
action line's path (:mod:`vrz_cli.core.muscle_path`, wrapping over the
asset's wrap objects), its length, velocity and spring force, and the
deformation of its closed mesh (:mod:`vrz_cli.core.muscle_deform`), and
writes them into the **musculature layer only**, through its Controller
(:mod:`vrz_cli.usd.muscle_bake` says where). Everything is vectorised over
frames × muscles.

Muscles come from the asset (``vrz import-osim``, or a previous
``--muscles`` bake) or from a muscle file (``muscles_file``,
:mod:`vrz_cli.io.muscles_toml`), which attaches action lines to any H-Anim
skeleton by segment names and replaces the musculature the asset had.

Meshes (``mesh``): ``auto`` generates each muscle's own shape (``fan`` where
its ``muscle:shape`` says fanShaped, else fusiform); ``fusiform`` or ``fan``
generate that shape for every muscle; ``ellipsoid`` is Scheepers' model (an
ellipsoid belly per muscle, stretched by the attachments' distance); ``none``
writes the action-line samples only; a ``.glb`` path takes one closed mesh
per muscle from that file, found by node or mesh name (scene space = skel
space at rest), generating the others. The rest length is the path length at
the skeleton's rest pose unless the data gives one. Every mesh's
divergence-theorem volume is checked at every frame before anything is
written (``volume_tolerance``, relative).

Parameters per muscle, from the muscle file, else the asset, else defaults:
stiffness ``k_s`` = F_max / l_opt (N/m; 1000 N/m without them), damping
``k_d`` = ``damping_time`` · k_s, twist weight ξ = ``twist_weight``, belly
radius from F_max at 60 N/cm², width/height ratio 1.

``report`` also writes ``muscle-report.png`` (length and force over time of
``report_muscles``, by default the six with the largest force range) and
``muscle-report.csv`` (every muscle, every frame) into the output asset.
Nothing is half-written: a bad muscle (a segment the skeleton lacks, a NaN
or zero-length line at some frame) stops the step before the layer is saved,
and a new output only appears once complete.
"""

from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.muscle_deform import (DEFORMATION_MODES, DegenerateMuscleError, check_lines, default_stiffness,
                                        deformation_transforms, mesh_volume, rest_orientations, spring_forces,
                                        volume_preserving_scales)
from vrz_cli.core.muscle_mesh import MuscleMesh, belly_radius, boundary_edges, muscle_mesh
from vrz_cli.core.triangles import vertex_normals
from vrz_cli.core.muscle_path import MusclePathError, Musculature, coordinates_from_transforms, endpoints, path_geometry
from vrz_cli.core.skeleton import forward_kinematics, trs_matrices
from vrz_cli.errors import BadDataError, UsageError, VrzError

logger = logging.getLogger(__name__)

MESH_CHOICES = ("auto", "fusiform", "fan", "ellipsoid", "none")
"""Values of ``mesh`` besides a path to a ``.glb`` file."""
REPORT_PNG = "muscle-report.png"
REPORT_CSV = "muscle-report.csv"
DEFAULT_REPORT_MUSCLES = 6
MAX_MUSCLE_FRAMES = 20_000_000
"""Largest bake (muscles × frames): memory is about 160 bytes per muscle-frame at the peak, plus the samples written."""


@dataclass(frozen=True)
class BakeMusclesOptions:
    """``clip``: the SkelAnimation to bake (default: the skeleton's bound clip, else the first).
    ``muscles_file``: a muscle file (TOML) replacing the asset's muscles. ``mesh``: one of
    :data:`MESH_CHOICES` or a ``.glb`` path. ``twist_weight``: ξ for muscles that give none.
    ``damping_time``: seconds; k_d = damping_time · k_s where the data gives no damping.
    ``report``: write the PNG plot and the CSV; ``report_muscles``: the muscles to plot.
    ``volume_tolerance``: the largest relative volume change accepted at any frame.
    ``force`` replaces an existing output folder."""

    clip: str | None = None
    muscles_file: str | os.PathLike | None = None
    mesh: str = "auto"
    twist_weight: float = 0.5
    damping_time: float = 0.01
    report: bool = False
    report_muscles: tuple[str, ...] = ()
    volume_tolerance: float = 1e-9
    force: bool = False


@dataclass(frozen=True)
class BakeMusclesResult:
    """What was baked: the asset's root layer, the clip, frame and muscle counts, the mesh kind and
    deformation mode, per-muscle rest lengths (m) and force ranges (N), the largest relative volume
    change over all frames and meshes (None without meshes), the report files and step timings (s)."""

    asset_path: Path
    clip: str
    frames: int
    muscles: tuple[str, ...]
    mesh: str
    mode: str
    rest_lengths: tuple[float, ...]
    force_ranges: tuple[tuple[float, float], ...]
    max_volume_error: float | None
    report_files: tuple[Path, ...] = ()
    timings: dict = field(default_factory=dict)

    def summary_lines(self) -> list[str]:
        lines = [f"{self.asset_path}: {len(self.muscles)} muscles baked over {self.frames} frames of clip {self.clip!r} "
                 f"(mesh {self.mesh}, {self.mode})"]
        if self.max_volume_error is not None:
            lines.append(f"  volume preserved: largest relative change {self.max_volume_error:.2e}")
        if self.force_ranges:
            low = min(r[0] for r in self.force_ranges)
            high = max(r[1] for r in self.force_ranges)
            lines.append(f"  forces {low:.1f} … {high:.1f} N")
        for path in self.report_files:
            lines.append(f"  report: {path}")
        return lines


@dataclass(frozen=True, eq=False)
class _Pose:
    """Skel-space joint transforms in metres: ``world`` (F, J, 4, 4), ``rotations`` (F, J, 4), and the rest pose."""

    times: np.ndarray
    world: np.ndarray
    rotations: np.ndarray
    rest_world: np.ndarray
    rest_rotations: np.ndarray


@dataclass(frozen=True, eq=False)
class _Settings:
    """Per-muscle bake parameters in SI units."""

    shapes: tuple[str, ...]
    stiffness: np.ndarray
    damping: np.ndarray
    twist: np.ndarray
    ratio: np.ndarray
    radius: np.ndarray


def _pose(skeleton, translations, rotations, times, meters: float) -> _Pose:
    world_rotations, world_positions = forward_kinematics(skeleton.parents, rotations, translations)
    rest_rotations, rest_positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None],
                                                        skeleton.rest_translations[None])
    return _Pose(np.asarray(times, dtype=np.float64), trs_matrices(world_positions * meters, world_rotations),
                 world_rotations, trs_matrices(rest_positions * meters, rest_rotations), rest_rotations)


def _where(error, muscles, times) -> str:
    return f"muscle {muscles[error.muscle]!r} at frame {error.frame} (time code {float(times[error.frame]):g})"


@dataclass(frozen=True, eq=False)
class LineSamples:
    """Per frame × muscle, SI units: path ``lengths`` (F, M) m, ``velocities`` m/s, ``forces`` N, attachment
    ``origins``/``insertions`` (F, M, 3) m; the rest pose's ``rest_lengths`` (M,) and attachments (M, 3)."""

    rest_lengths: np.ndarray
    lengths: np.ndarray
    velocities: np.ndarray
    forces: np.ndarray
    origins: np.ndarray
    insertions: np.ndarray
    rest_origins: np.ndarray
    rest_insertions: np.ndarray


def line_samples(musculature: Musculature, pose: _Pose, stiffness: np.ndarray, damping: np.ndarray, *,
                 rest_lengths_given=None, time_codes_per_second: float = 60.0) -> LineSamples:
    """Lengths, velocities and spring forces of every muscle at every frame (and at rest).

    ``rest_lengths_given`` (M,) metres or None per muscle: the data's rest
    length, else the path length at the rest pose. A NaN or zero-length line
    (or attachments that meet) is a :class:`BadDataError` naming the muscle and
    the frame.
    """
    names = musculature.muscle_names
    needs = bool(musculature.needs_coordinates)
    coordinates = coordinates_from_transforms(musculature, pose.world) if needs else None
    rest_coordinates = coordinates_from_transforms(musculature, pose.rest_world) if needs else None
    try:
        # lengths and attachments from one pass over the world path points, for the clip and the rest pose
        lengths, origins, insertions = path_geometry(musculature, pose.world, coordinates, check=False)
        rest, rest_origins, rest_insertions = (values[0] for values in path_geometry(
            musculature, pose.rest_world, rest_coordinates, check=False))
    except MusclePathError as error:
        raise BadDataError(str(error)) from None
    given = np.array([np.nan if value is None else float(value) for value in (rest_lengths_given or [None] * len(names))])
    rest = np.where(np.isfinite(given) & (given > 0), given, rest)
    try:
        check_lines(rest[None], np.linalg.norm(rest_insertions - rest_origins, axis=-1)[None])
    except DegenerateMuscleError as error:
        raise BadDataError(f"muscle {names[error.muscle]!r} at the rest pose: {error}") from None
    try:
        check_lines(lengths, np.linalg.norm(insertions - origins, axis=-1))
    except DegenerateMuscleError as error:
        raise BadDataError(f"{_where(error, names, pose.times)}: {error}") from None
    seconds = (pose.times - pose.times[0]) / time_codes_per_second
    velocities, forces = spring_forces(lengths, rest, stiffness, damping, seconds)
    return LineSamples(rest, lengths, velocities, forces, origins, insertions, rest_origins, rest_insertions)


def muscle_transforms(musculature: Musculature, pose: _Pose, lines: LineSamples, twist_weights: np.ndarray, meshes,
                      mode: str):
    """The deformation of every mesh at every frame (:func:`vrz_cli.core.muscle_deform.deformation_transforms`)."""
    first = np.array([musculature.joint_index(line.points[0].segment) for line in musculature.action_lines], dtype=np.int64)
    last = np.array([musculature.joint_index(line.points[-1].segment) for line in musculature.action_lines], dtype=np.int64)
    return deformation_transforms(
        lines.origins, lines.insertions, lines.lengths, lines.rest_lengths, lines.rest_origins, lines.rest_insertions,
        pose.rotations, pose.rotations, pose.rest_rotations[0], pose.rest_rotations[0], twist_weights, mode=mode,
        rest_extents=np.array([mesh.extents() for mesh in meshes]).reshape(-1, 3), origin_joints=first, insertion_joints=last)


def volume_errors(meshes, transforms) -> np.ndarray:
    """(M,) the largest relative change of each mesh's divergence-theorem volume over all frames.

    Every frame of every mesh, through :func:`vrz_cli.core.muscle_deform.volume_moments` (the same
    triangle sum as moving the points, reordered; O(frames) per mesh).
    """
    from vrz_cli.core.muscle_deform import deformed_volumes

    errors = np.zeros(len(meshes))
    for index, mesh in enumerate(meshes):
        rest = mesh_volume(mesh.points, mesh.triangles)
        volumes = deformed_volumes(mesh.points, mesh.triangles, transforms, index)
        errors[index] = float(np.max(np.abs(volumes - rest)) / abs(rest))
    return errors


def _settings(musculature: Musculature, entries, authored, chords, options: BakeMusclesOptions) -> _Settings:
    count = len(musculature.action_lines)
    force = np.array([line.max_isometric_force for line in musculature.action_lines], dtype=np.float64)
    fibre = np.array([line.optimal_fiber_length for line in musculature.action_lines], dtype=np.float64)
    stiffness = default_stiffness(force, fibre)
    damping = options.damping_time * stiffness
    twist = np.full(count, float(options.twist_weight))
    ratio = np.ones(count)
    radius = np.array([belly_radius(force[m], chords[m]) for m in range(count)])
    shapes = ["fusiform"] * count
    for m in range(count):
        given = dict(authored[m]) if authored else {}
        if entries:
            given.update(entries[m].parameters)
        stiffness[m] = given.get("stiffness", stiffness[m]) or stiffness[m]
        damping[m] = given.get("damping", options.damping_time * stiffness[m])
        twist[m] = given.get("twist_weight", twist[m])
        ratio[m] = given.get("width_height_ratio", ratio[m]) or ratio[m]
        radius[m] = given.get("radius", radius[m]) or radius[m]
        shapes[m] = "fan" if given.get("shape") in ("fan", "fanShaped") else "fusiform"
    return _Settings(tuple(shapes), stiffness, damping, twist, ratio, radius)


def _meshes(musculature: Musculature, settings: _Settings, rest_origins, rest_insertions, rest_lengths, mesh: str,
            given) -> list[MuscleMesh]:
    """One closed mesh per muscle in its muscle frame, metres."""
    orientations = rest_orientations(rest_insertions - rest_origins)
    centres = 0.5 * (rest_origins + rest_insertions)
    result = []
    for m, line in enumerate(musculature.action_lines):
        chord = float(np.linalg.norm(rest_insertions[m] - rest_origins[m]))
        if given is not None and line.name in given:
            found = given[line.name]
            open_edges = boundary_edges(found.triangles)
            if open_edges:
                raise BadDataError(f"mesh {line.name!r} is not closed ({open_edges} open edges); its volume is undefined")
            local = quat.rotate(quat.conjugate(orientations[m]), found.points - centres[m])
            if mesh_volume(local, found.triangles) <= 0:
                raise BadDataError(f"mesh {line.name!r} is wound inwards or flat (volume ≤ 0)")
            result.append(MuscleMesh(local, found.triangles, vertex_normals(local, found.triangles)))
            continue
        shape = mesh if mesh in ("fusiform", "fan", "ellipsoid") else settings.shapes[m]
        fibre = line.optimal_fiber_length
        fraction = fibre / (fibre + line.tendon_slack_length) if fibre > 0 else 0.7
        fraction = float(np.clip(fraction * rest_lengths[m] / max(chord, 1e-9), 0.35, 0.9))
        radius = min(float(settings.radius[m]), 0.25 * chord)
        result.append(muscle_mesh(shape, chord, radius, width_height_ratio=float(settings.ratio[m]), belly_fraction=fraction))
    return result


def bake_muscles(asset_path: str | os.PathLike, output: str | os.PathLike,
                 options: BakeMusclesOptions = BakeMusclesOptions()) -> BakeMusclesResult:
    """Bake the muscles of the asset at ``asset_path`` for one clip; write the result at ``output``.

    ``output`` equal to the asset (its folder or root layer) writes in place;
    any other folder receives a copy of the asset with the new musculature
    layer (an existing one only with ``options.force``).
    """
    from vrz_cli.io.atomic import output_lock
    from vrz_cli.usd.asset_folder import check_new_output
    from vrz_cli.usd.stage import Asset

    mesh = str(options.mesh)
    if mesh not in MESH_CHOICES and not mesh.lower().endswith(".glb"):
        raise UsageError(f"mesh must be one of {', '.join(MESH_CHOICES)} or a .glb file, got {mesh!r}", parameters=("mesh",))
    if not 0.0 <= options.twist_weight <= 1.0:
        raise UsageError(f"twist_weight must be within 0…1, got {options.twist_weight!r}", parameters=("twist_weight",))
    if not options.damping_time >= 0.0:
        raise UsageError(f"damping_time must be ≥ 0 s, got {options.damping_time!r}", parameters=("damping_time",))
    started = time.perf_counter()
    muscle_file = None
    if options.muscles_file is not None:
        from vrz_cli.io.muscles_toml import read_muscle_file

        muscle_file = read_muscle_file(options.muscles_file)
    given = None
    if mesh.lower().endswith(".glb"):
        from vrz_cli.io.muscle_glb import read_muscle_meshes

        given = read_muscle_meshes(mesh)
    source_root = Asset.resolve_root(asset_path)
    output = Path(output)
    in_place = output.resolve() in (source_root.parent.resolve(), source_root.resolve())
    if in_place:
        asset = Asset.open(source_root)
        with output_lock(source_root.parent):
            result = _bake_into(asset, options, muscle_file, given, started)
        asset.close()
        return result
    check_new_output(output, options.force)
    with Asset.derive(source_root, output, force=options.force) as asset:
        try:
            result = _bake_into(asset, options, muscle_file, given, started)
        except VrzError as error:
            # Name the asset the user gave, not its staged copy.
            if error.where:
                error.where = error.where.replace(str(asset.root_path), str(source_root)).replace(
                    str(asset.folder), str(source_root.parent))
            raise
    return replace(result, asset_path=output / result.asset_path.name,
                   report_files=tuple(output / path.name for path in result.report_files))


def _bake_into(asset, options: BakeMusclesOptions, muscle_file, given, started: float) -> BakeMusclesResult:
    from pxr import Sdf

    from vrz_cli.usd import muscle_bake
    from vrz_cli.usd.musculature import MUSCULATURE_PRIM, find_action_lines, read_musculature, write_musculature
    from vrz_cli.usd.skel import animation_in_skeleton_order, find_clip, find_skeleton_prim, read_animation, read_skeleton
    from vrz_cli.usd.stage import motion_layer_format

    mesh = str(options.mesh)
    meters = asset.meters_per_unit
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    clip_prim = find_clip(asset, skel_prim, options.clip)
    animation = read_animation(clip_prim)
    if len(animation["times"]) == 0:
        raise BadDataError(f"clip {clip_prim.GetName()!r} has no samples", where=str(clip_prim.GetPath()))
    translations, rotations = animation_in_skeleton_order(animation, skeleton.joint_paths(), skeleton)
    pose = _pose(skeleton, translations, rotations, animation["times"], meters)
    stage = asset.stage
    root_path = asset.default_prim.GetPath()
    entries = None
    authored = None
    if muscle_file is not None:
        from vrz_cli.io.muscles_toml import bind_muscles

        hanim_joints = list(skel_prim.GetAttribute("hanim:joints").Get() or []) if skel_prim.GetAttribute("hanim:joints") else []
        hanim_segments = list(skel_prim.GetAttribute("hanim:segments").Get() or []) if skel_prim.GetAttribute("hanim:segments") else []
        models, entries = bind_muscles(muscle_file, skeleton.joint_names, hanim_joints, pose.rest_rotations[0], hanim_segments)
        try:
            musculature = Musculature(tuple(skeleton.joint_names), models)
        except MusclePathError as error:
            raise BadDataError(str(error), where=muscle_file.path) from None
        rest_given = [entry.number("rest_length") for entry in entries]
    else:
        if not find_action_lines(stage):
            raise BadDataError("asset has no muscles (ActionLine prims); give a muscle file (muscles_file=…)",
                               where=asset.root_path, parameters=("muscles_file",))
        musculature = read_musculature(stage, skeleton.joint_names, meters_per_unit=meters)
        rest_given = [line.rest_length for line in musculature.action_lines]
        authored = [_authored_parameters(prim, meters) for prim in find_action_lines(stage)]
    names = musculature.muscle_names
    size = len(names) * len(pose.times)
    if size > MAX_MUSCLE_FRAMES:
        raise BadDataError(f"{len(names)} muscles × {len(pose.times)} frames is {size} muscle-frames, more than "
                           f"{MAX_MUSCLE_FRAMES}; bake a shorter clip or fewer muscles", where=asset.root_path)
    rest_origins, rest_insertions = (values[0] for values in endpoints(
        musculature, pose.rest_world,
        coordinates_from_transforms(musculature, pose.rest_world) if musculature.needs_coordinates else None))
    chords = np.linalg.norm(rest_insertions - rest_origins, axis=-1)
    settings = _settings(musculature, entries, authored, chords, options)
    mode = "ellipsoid" if mesh == "ellipsoid" else DEFORMATION_MODES[0]
    timings = {"read": time.perf_counter() - started}
    computed = time.perf_counter()
    lines = line_samples(musculature, pose, settings.stiffness, settings.damping, rest_lengths_given=rest_given,
                         time_codes_per_second=asset.time_codes_per_second)
    meshes = transforms = None
    if mesh != "none":
        meshes = _meshes(musculature, settings, lines.rest_origins, lines.rest_insertions, lines.rest_lengths, mesh, given)
        if given is not None:
            missing = [name for name in names if name not in given]
            if missing:
                logger.warning("%d muscles have no mesh in %s and get a generated one: %s", len(missing), mesh,
                               ", ".join(missing[:10]) + (" …" if len(missing) > 10 else ""))
        transforms = muscle_transforms(musculature, pose, lines, settings.twist, meshes, mode)
    timings["compute"] = time.perf_counter() - computed
    rest, lengths, velocities, forces = lines.rest_lengths, lines.lengths, lines.velocities, lines.forces
    max_error = None
    if meshes is not None:
        checked = time.perf_counter()
        errors = volume_errors(meshes, transforms)
        max_error = float(errors.max()) if errors.size else 0.0
        worst = int(np.argmax(errors)) if errors.size else 0
        if errors.size and errors[worst] > options.volume_tolerance:
            raise BadDataError(f"muscle {names[worst]!r}: mesh volume changes by {errors[worst]:.3g} (relative), more than "
                               f"volume_tolerance={options.volume_tolerance!r}", parameters=("volume_tolerance",))
        timings["volume check"] = time.perf_counter() - checked

    report = None
    if options.report:
        report = _report(names, pose.times, asset.time_codes_per_second, lengths, forces, velocities, options.report_muscles)

    written = time.perf_counter()
    unit = 1.0 / meters
    samples = muscle_bake.BakeSamples(
        times=pose.times, lengths=lengths * unit, velocities=velocities * unit, forces=forces,
        scales=transforms.scales if transforms is not None else volume_preserving_scales(lengths / rest),
        translations=None if transforms is None else transforms.translations * unit,
        orientations=None if transforms is None else transforms.orientations)
    parameters = [muscle_bake.MuscleParameters(float(rest[m] * unit), float(settings.stiffness[m] * meters),
                                               float(settings.damping[m] * meters), float(settings.ratio[m]),
                                               float(settings.twist[m]), settings.shapes[m]) for m in range(len(names))]
    sample_count = lengths.size * (4 + (0 if meshes is None else 3))
    if motion_layer_format("auto", sample_count) == "usdc":
        asset.set_layer_format("musculature", "usdc")
    with asset.controller("musculature") as controller:
        layer = controller.layer
        scope_path = root_path.AppendChild(MUSCULATURE_PRIM)
        if muscle_file is not None:
            # A muscle file replaces the musculature the asset had (this layer is the step's own).
            root_spec = layer.GetPrimAtPath(root_path)
            if root_spec is not None and MUSCULATURE_PRIM in root_spec.nameChildren:
                del root_spec.nameChildren[MUSCULATURE_PRIM]
            hanim_names = dict(zip(skeleton.joint_names, _hanim_segments(skel_prim)))
            line_paths = write_musculature(stage, root_path, skel_prim.GetPath(), musculature, meters_per_unit=meters,
                                           hanim_segments=hanim_names)
            for m, line_path in enumerate(line_paths.values()):
                stage.GetPrimAtPath(line_path).GetAttribute("muscle:shape").Set(
                    "fanShaped" if settings.shapes[m] == "fan" else "fusiform")
            paths = [line_paths[name] for name in names]
        else:
            paths = [prim.GetPath() for prim in find_action_lines(stage)]
        local_meshes = None
        if meshes is not None:
            local_meshes = [MuscleMesh(m.points * unit, m.triangles, m.normals) for m in meshes]
        muscle_bake.write_bake(stage, layer, scope_path, [Sdf.Path(str(p)) for p in paths], samples, parameters,
                               local_meshes, clip=clip_prim.GetName(), mesh_kind=mesh if given is None else "glb",
                               mode=mode, colors=_colors(len(names)))
    timings["write"] = time.perf_counter() - written
    report_files: tuple[Path, ...] = ()
    if report is not None:
        from vrz_cli.io.atomic import write_bytes

        png, csv = report
        report_files = (write_bytes(asset.folder / REPORT_PNG, png), write_bytes(asset.folder / REPORT_CSV, csv))
    else:
        # A report of an earlier bake no longer describes this one.
        for name in (REPORT_PNG, REPORT_CSV):
            stale = asset.folder / name
            if stale.is_file() and not stale.is_symlink():
                stale.unlink()
    timings["total"] = time.perf_counter() - started
    return BakeMusclesResult(
        asset_path=asset.root_path, clip=clip_prim.GetName(), frames=int(lengths.shape[0]), muscles=names,
        mesh=mesh if given is None else "glb", mode=mode if meshes is not None else "action lines only",
        rest_lengths=tuple(float(v) for v in rest), force_ranges=tuple(zip(forces.min(axis=0).tolist(), forces.max(axis=0).tolist())),
        max_volume_error=max_error, report_files=report_files, timings=timings)


def _hanim_segments(skel_prim) -> list[str]:
    attribute = skel_prim.GetAttribute("hanim:segments")
    return [str(v) for v in (attribute.Get() or [])] if attribute else []


def _authored_parameters(prim, meters: float) -> dict:
    """The bake parameters an ActionLine already carries (SI units), to reuse them."""
    result = {}
    for name, key, scale in (("muscle:stiffness", "stiffness", 1.0 / meters), ("muscle:damping", "damping", 1.0 / meters),
                             ("muscle:widthHeightRatio", "width_height_ratio", 1.0), ("muscle:twistWeight", "twist_weight", 1.0)):
        attribute = prim.GetAttribute(name)
        if attribute and attribute.HasAuthoredValue():
            value = float(attribute.Get())
            if np.isfinite(value) and value > 0 or (key == "twist_weight" and 0.0 <= value <= 1.0):
                result[key] = value * scale
    shape = prim.GetAttribute("muscle:shape")
    if shape and shape.HasAuthoredValue():
        result["shape"] = str(shape.Get())
    return result


def _colors(count: int) -> np.ndarray:
    """Muscle reds, a little different each so neighbours can be told apart."""
    shade = 0.85 + 0.15 * np.sin(np.arange(count) * 2.399)
    return np.stack((0.62 * shade, 0.10 + 0.05 * (np.arange(count) % 3), 0.12 * shade), axis=-1)


def _report(names, times, time_codes_per_second, lengths, forces, velocities, chosen) -> tuple[bytes, bytes]:
    """The PNG plot (length and force over time of the chosen muscles) and the CSV of every muscle, as bytes."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    names = list(names)
    if chosen:
        unknown = [name for name in chosen if name not in names]
        if unknown:
            raise UsageError(f"report_muscles names {unknown[0]!r}, which is not a muscle of the asset",
                             parameters=("report_muscles",))
        columns = [names.index(name) for name in chosen]
    else:
        spread = forces.max(axis=0) - forces.min(axis=0)
        columns = sorted(np.argsort(-spread)[:DEFAULT_REPORT_MUSCLES].tolist())
    seconds = (np.asarray(times) - times[0]) / time_codes_per_second
    figure = Figure(figsize=(10, 7), dpi=100)
    length_axes, force_axes = figure.subplots(2, 1, sharex=True)
    for column in columns:
        length_axes.plot(seconds, lengths[:, column], label=names[column])
        force_axes.plot(seconds, forces[:, column], label=names[column])
    length_axes.set_ylabel("length (m)")
    force_axes.set_ylabel("force (N)")
    force_axes.set_xlabel("time (s)")
    length_axes.set_title("Action-line length and spring force")
    length_axes.legend(loc="upper right", fontsize="small", ncol=2)
    for axes in (length_axes, force_axes):
        axes.grid(True, alpha=0.3)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    rows = ["muscle,frame,time_code,time_s,length_m,velocity_m_per_s,force_n"]
    for m, name in enumerate(names):
        for frame in range(lengths.shape[0]):
            rows.append(f"{name},{frame},{times[frame]:g},{seconds[frame]:.6f},{lengths[frame, m]:.9g},"
                        f"{velocities[frame, m]:.9g},{forces[frame, m]:.9g}")
    return buffer.getvalue(), ("\n".join(rows) + "\n").encode("utf-8")

"""The ``vrz`` command: thin click adapters over the library.

Each command turns flags into an options dataclass and makes one library
call. Errors from the library (:class:`vrz_cli.errors.VrzError`) and click's
usage errors become one stderr line ``vrz <cmd>: error: <what> (<where>)``
with exit code 1 (bad data) or 2 (bad usage); ``--debug`` shows tracebacks.
The CLI owns stdout (results) and stderr (logging, progress bars).
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

import click

from vrz_cli import __version__
from vrz_cli.errors import VrzError

logger = logging.getLogger("vrz_cli")


_NO_ARGS_HELP = getattr(click.exceptions, "NoArgsIsHelpError", ())


class _State:
    debug = False


class _StderrHandler(logging.Handler):
    """Writes to whatever ``sys.stderr`` is at the time of the record (CliRunner swaps it)."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            sys.stderr.write(self.format(record) + "\n")
        except Exception:
            self.handleError(record)


def _setup_logging(verbose: int, quiet: bool) -> None:
    level = logging.WARNING if quiet else (logging.DEBUG if verbose > 1 else logging.INFO)
    handler = _StderrHandler()
    handler.setFormatter(logging.Formatter("vrz: %(levelname)s: %(message)s"))
    package_logger = logging.getLogger("vrz_cli")
    package_logger.handlers[:] = [handler]
    package_logger.setLevel(level)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="vrz")
@click.option("--debug", is_flag=True, help="Show tracebacks for errors.")
@click.option("-v", "--verbose", count=True, help="More log output (repeat for debug logs).")
@click.option("-q", "--quiet", is_flag=True, help="Only warnings and errors on stderr.")
def cli(debug: bool, verbose: int, quiet: bool) -> None:
    """vrz: virtual humanoids as layered OpenUSD stages and glTF 2.0."""
    _State.debug = debug
    _setup_logging(verbose, quiet)


def _echo_json(value) -> None:
    click.echo(json.dumps(value, indent=2, sort_keys=True))


# -- import-bvh ------------------------------------------------------------
@cli.command("import-bvh")
@click.argument("inputs", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("-o", "--output", "output_dir", type=click.Path(path_type=Path), help="Output folder (one asset per file).")
@click.option("--into", "into_asset", type=click.Path(exists=True, path_type=Path), help="Add the clips to this existing asset.")
@click.option("--units", type=click.Choice(["auto", "m", "cm", "mm", "in", "cmu"]), default="auto", show_default=True)
@click.option("--scale", type=float, help="Metres per file unit (overrides --units).")
@click.option("--up-axis", type=click.Choice(["Y", "Z"]), default="Y", show_default=True)
@click.option("--position-channels", type=click.Choice(["replace", "add"]), default="replace", show_default=True,
              help="Whether position channels replace the OFFSET (real data) or add to it.")
@click.option("--lenient", is_flag=True, help="Truncate to the complete frames instead of failing on a frame count mismatch.")
@click.option("--format", "layer_format", type=click.Choice(["auto", "usda", "usdc"]), default="auto", show_default=True,
              help="Motion layer format; auto uses crate for large clips.")
@click.option("--convention", type=click.Choice(["auto", "cmu-mb", "cmu-3dsmax", "biovision", "vrm", "mixamo"]),
              default="auto", show_default=True, help="Joint naming preset for H-Anim names.")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML joint mapping file.")
@click.option("--skin", type=click.Choice(["smooth", "rigid", "stitched", "none"]), default="smooth", show_default=True,
              help="Generated mannequin skinning mode.")
@click.option("--glb", is_flag=True, help="Also export a GLB beside each asset.")
@click.option("--jobs", "-j", type=click.IntRange(min=1), default=1, show_default=True, help="Parallel processes for batches.")
@click.option("--scheduler", help="Dask distributed scheduler address (tcp://HOST:PORT) to run the batch on.")
@click.option("--manifest", type=click.Path(path_type=Path), help="JSON-lines manifest (default OUTPUT/manifest.jsonl).")
@click.option("--force", is_flag=True, help="Replace existing outputs instead of skipping them.")
def import_bvh_command(inputs, output_dir, into_asset, units, scale, up_axis, position_channels, lenient, layer_format,
                       convention, mapping_file, skin, glb, jobs, scheduler, manifest, force) -> None:
    """Import BVH files (or folders of them) as layered USD humanoid assets."""
    from vrz_cli.batch import BatchOptions, run_batch
    from vrz_cli.errors import UsageError
    from vrz_cli.import_bvh import ImportBvhOptions, add_bvh_clip

    options = ImportBvhOptions(
        units=None if units == "auto" else units,
        scale=scale,
        up_axis=up_axis,
        position_channels=position_channels,
        lenient=lenient,
        layer_format=layer_format,
        convention=None if convention == "auto" else convention,
        mapping_file=mapping_file,
        skin=None if skin == "none" else skin,
        force=force,
    )
    if into_asset is not None:
        if output_dir is not None:
            raise UsageError("give -o or --into, not both")
        for path in inputs:
            result = add_bvh_clip(path, into_asset, options)
            click.echo(f"{result.asset_path}: added clip {result.clip} ({result.frames} frames, {result.seconds:.2f} s)")
        return
    if output_dir is None:
        raise UsageError("missing -o/--output")
    batch = BatchOptions(import_options=options, jobs=jobs, scheduler=scheduler, glb=glb, force=force,
                         manifest=manifest)
    summary = run_batch(list(inputs), output_dir, batch, progress=_progress_factory())
    for record in summary.records:
        if record["status"] == "ok":
            outputs = ", ".join(record["outputs"])
            click.echo(f"{record['input']}: {outputs} ({record['frames']} frames, {record['seconds']:.2f} s, "
                       f"{record['convention'] or 'no preset'})")
        elif record["status"] == "skipped":
            click.echo(f"{record['input']}: skipped (output exists; --force to redo)")
    if summary.failed:
        for record in summary.records:
            if record["status"] == "error":
                click.echo(f"vrz import-bvh: error: {record['error']}", err=True)
        if len(summary.records) > 1:
            click.echo(f"vrz import-bvh: {len(summary.failed)} of {len(summary.records)} files failed", err=True)
        sys.exit(1)


def _progress_factory():
    """A callback for the batch runner that drives a rich progress bar on stderr."""
    if not sys.stderr.isatty():
        return None
    from rich.progress import Progress

    class _Bar:
        def __init__(self) -> None:
            self.progress = None
            self.task = None

        def start(self, total: int) -> None:
            self.progress = Progress(transient=True)
            self.progress.start()
            self.task = self.progress.add_task("importing", total=total)

        def advance(self, record) -> None:
            self.progress.advance(self.task)

        def stop(self) -> None:
            if self.progress is not None:
                self.progress.stop()

    return _Bar()


# -- import-character --------------------------------------------------------
def _lod_ratios(text: str | None) -> tuple[float, ...]:
    from vrz_cli.errors import UsageError

    if not text:
        return ()
    try:
        return tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise UsageError(f"--lod takes comma-separated ratios such as 0.5,0.2, got {text!r}") from None


@cli.command("import-character")
@click.argument("input_path", metavar="FILE", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Asset folder to write.")
@click.option("--convention", type=click.Choice(["auto", "cmu-mb", "cmu-3dsmax", "biovision", "vrm", "vrm0", "mixamo"]),
              default="auto", show_default=True, help="Joint naming preset for H-Anim names (VRM files use their humanoid map).")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML joint mapping file.")
@click.option("--max-texture", type=click.IntRange(min=1), help="Downscale textures larger than this many pixels.")
@click.option("--lod", "lod", metavar="RATIOS", help="Levels of detail as triangle ratios, e.g. 0.5,0.2.")
@click.option("--uv", type=click.Choice(["keep", "auto"]), default="keep", show_default=True,
              help="auto: xatlas UVs for meshes that have none.")
@click.option("--fps", "frames_per_second", type=float, help="Time-code grid for the clips (default: the keyframes' rate).")
@click.option("--format", "layer_format", type=click.Choice(["auto", "usda", "usdc"]), default="auto", show_default=True,
              help="Motion layer format; auto uses crate for long clips.")
@click.option("--force", is_flag=True, help="Replace an existing asset.")
def import_character_command(input_path, output, convention, mapping_file, max_texture, lod, uv, frames_per_second,
                             layer_format, force) -> None:
    """Import a glTF/GLB/VRM character (skin, meshes, materials, morph targets, clips) as a layered asset."""
    from vrz_cli.import_character import ImportCharacterOptions, import_character

    options = ImportCharacterOptions(
        convention=None if convention == "auto" else convention,
        mapping_file=mapping_file,
        max_texture=max_texture,
        lod=_lod_ratios(lod),
        uv=uv,
        frames_per_second=frames_per_second,
        layer_format=layer_format,
        force=force,
    )
    result = import_character(input_path, output, options)
    click.echo(f"{result.asset_path}: {result.joints} joints, {result.meshes} meshes, {result.vertices} vertices, "
               f"{result.triangles} triangles, {result.blend_shapes} blend shapes, {result.materials} materials, "
               f"{result.textures} textures, {len(result.clips)} clips at {result.frames_per_second:g} fps; "
               f"naming {result.convention or 'none'} ({result.hanim_mapped} H-Anim joints)"
               + (f"; visemes from {', '.join(result.viseme_sets)}" if result.viseme_sets else ""))
    for level in result.lods:
        click.echo(f"  {level.name}: {level.triangles} of {level.source_triangles} triangles (ratio {level.ratio:g}), "
                   f"Hausdorff distance {level.hausdorff:.4g} m")


# -- export-bvh --------------------------------------------------------------
@cli.command("export-bvh")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--clip", help="Clip (SkelAnimation) name; default: the bound one.")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--units", type=click.Choice(["source", "m", "cm", "mm", "in", "cmu"]), default="source", show_default=True)
def export_bvh_command(asset, clip, output, units) -> None:
    """Write a clip of an asset back to BVH."""
    from vrz_cli.export_bvh import ExportBvhOptions, export_bvh

    result = export_bvh(asset, output, ExportBvhOptions(clip=clip, units=units))
    click.echo(f"{output}: {result.frames} frames, {result.joints} joints")


# -- export-gltf -------------------------------------------------------------
@cli.command("export-gltf")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--clip", help="Export only this clip.")
@click.option("--all-clips", is_flag=True, help="Export every clip (the default when --clip is not given).")
@click.option("--skin", type=click.Choice(["asset", "smooth", "rigid", "stitched", "none"]), default="asset", show_default=True,
              help="Mesh: the asset's integument, a generated mannequin, or none.")
@click.option("--validate/--no-validate", default=True, show_default=True, help="Run the Khronos glTF-Validator on the result.")
def export_gltf_command(asset, output, clip, all_clips, skin, validate) -> None:
    """Export an asset as a binary glTF 2.0 (GLB) with skin and animations."""
    from vrz_cli.errors import UsageError
    from vrz_cli.export_gltf import ExportGltfOptions, export_gltf

    if clip and all_clips:
        raise UsageError("give --clip or --all-clips, not both")
    result = export_gltf(asset, output, ExportGltfOptions(clip=clip, skin=skin, validate=validate))
    click.echo(f"{output}: {result.joints} joints, {result.vertices} vertices, {result.animations} animations"
               + (f", validator: {result.validator_errors} errors, {result.validator_warnings} warnings" if validate else ""))
    for lod_file in result.lod_files:
        click.echo(f"{lod_file.path}: LOD {lod_file.variant}, {lod_file.vertices} vertices, {lod_file.triangles} triangles")


# -- retarget -----------------------------------------------------------------
@cli.command("retarget")
@click.argument("source", type=click.Path(exists=True, path_type=Path))
@click.option("--to", "target", required=True, type=click.Path(exists=True, path_type=Path), help="Target asset (its skeleton).")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML [joints] target = \"source\" pairs.")
@click.option("--clip", help="Source clip name (default: the bound clip).")
@click.option("--all-clips", is_flag=True, help="Retarget every clip of the source.")
@click.option("--ground-height", type=float, help="Source ground height in metres (default: lowest foot in the first frames).")
@click.option("--no-cleanup", is_flag=True, help="Skip footskate cleanup.")
@click.option("--report", is_flag=True, help="Print the measurements and write OUT/retarget-report.json.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path))
@click.option("--force", is_flag=True)
def retarget_command(source, target, mapping_file, clip, all_clips, ground_height, no_cleanup, report, output, force) -> None:
    """Retarget clips of SOURCE onto the skeleton of --to; OUT is the target asset with the new clips."""
    from vrz_cli.errors import UsageError
    from vrz_cli.retarget import RetargetOptions, retarget

    if clip and all_clips:
        raise UsageError("give --clip or --all-clips, not both")
    result = retarget(source, target, output, RetargetOptions(clip=clip, all_clips=all_clips, mapping_file=mapping_file,
                                                              ground_height=ground_height, cleanup=not no_cleanup,
                                                              report=report, force=force))
    for entry in result.report["clips"]:
        click.echo(f"{result.asset_path}: clip {entry['clip']}_retargeted ({entry['frames']} frames, leg ratio {entry['leg_ratio']:.3f})")
        if report:
            for side, slip in sorted(entry["foot_slip"].items()):
                click.echo(f"  {side} foot slip during contact: {slip['target_before_mps']:.4f} m/s before cleanup, "
                           f"{slip['target_after_mps']:.4f} after (source {slip.get('source_mps', float('nan')):.4f})")
            bones = entry["bone_length_error_m"]
            bones_text = "bone lengths kept (error < 1e-9 m)" if bones < 1e-9 else f"bone length error {bones:.2e} m"
            click.echo(f"  {bones_text}, end-effector error {entry['end_effector_error_per_leg_length']:.3f} leg lengths")
    first = result.report["clips"][0] if result.report["clips"] else {}
    unmapped = first.get("unmapped_target_joints", [])
    ambiguous = first.get("ambiguous_target_joints", [])
    click.echo(f"unmapped target joints ({len(unmapped)}): {', '.join(unmapped) or 'none'}")
    if ambiguous:
        click.echo(f"ambiguous target joints ({len(ambiguous)}): {', '.join(ambiguous)}")


# -- validate ----------------------------------------------------------------
@cli.command("validate")
@click.argument("paths", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Findings as JSON.")
def validate_command(paths, as_json) -> None:
    """Validate assets, USD files and glTF/GLB files; exit 1 on errors."""
    from vrz_cli.validate import validate_path

    findings = []
    for path in paths:
        findings.extend(validate_path(path))
    if as_json:
        _echo_json([finding.to_dict() for finding in findings])
    else:
        for finding in findings:
            click.echo(str(finding))
        errors = sum(1 for f in findings if f.severity == "error")
        warnings = sum(1 for f in findings if f.severity == "warning")
        click.echo(f"{len(paths)} checked: {errors} errors, {warnings} warnings", err=True)
    if any(f.severity == "error" for f in findings):
        sys.exit(1)


# -- info ----------------------------------------------------------------------
@cli.command("info")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Machine-readable summary.")
def info_command(asset, as_json) -> None:
    """Summarise an asset: layers, joints, clips, blend shapes, sites, muscles."""
    from vrz_cli.info import asset_info, format_info

    summary = asset_info(asset)
    if as_json:
        _echo_json(summary)
    else:
        click.echo(format_info(summary))


# -- hanim -----------------------------------------------------------------------
@cli.group("hanim")
def hanim_group() -> None:
    """H-Anim tables and reference skeletons."""


@hanim_group.command("skeleton")
@click.option("--loa", type=click.IntRange(0, 4), default=1, show_default=True, help="Level of articulation.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Asset folder to write.")
@click.option("--skin", type=click.Choice(["smooth", "rigid", "stitched", "none"]), default="smooth", show_default=True)
@click.option("--force", is_flag=True)
def hanim_skeleton_command(loa, output, skin, force) -> None:
    """Write an H-Anim reference skeleton (standard pose, adult proportions)."""
    from vrz_cli.hanim.reference import ReferenceOptions, write_reference_skeleton

    result = write_reference_skeleton(output, ReferenceOptions(loa=loa, skin=None if skin == "none" else skin, force=force))
    click.echo(f"{result.asset_path}: H-Anim LOA-{loa}, {result.joints} joints, {result.sites} sites")


@hanim_group.command("joints")
@click.option("--loa", type=click.IntRange(0, 4), default=1, show_default=True)
def hanim_joints_command(loa) -> None:
    """List the joints of an LOA as joint : segment : parent."""
    from vrz_cli.hanim import names as hanim

    for joint in hanim.joints(loa):
        click.echo(f"{joint.name} : {joint.segment} : {joint.parent or '-'}")


# -- speech-sync -----------------------------------------------------------------
@cli.command("speech-sync")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--text", help="What the character says.")
@click.option("--text-file", type=click.Path(exists=True, dir_okay=False, path_type=Path), help="UTF-8 file with the text.")
@click.option("--engine", type=click.Choice(["espeak", "festival", "festival-batch"]), default="espeak", show_default=True,
              help="eSpeak NG in process, Festival's warm server, or a cold Festival per sentence.")
@click.option("--voice", help="Engine voice (default: US English).")
@click.option("--emotion", help="Blend an emotion in: happy, sad, angry, surprised or relaxed.")
@click.option("--audio", type=click.Path(dir_okay=False, path_type=Path), help="Align this WAV recording of the text instead of synthesising.")
@click.option("--add-face", is_flag=True, help="Generate a parametric head with viseme blend shapes on the head joint.")
@click.option("--fps", type=float, help="Weight samples per second (default: the asset's frame rate).")
@click.option("--lead-ms", type=float, default=20.0, show_default=True, help="Visual lead over the audio, 0-40 ms.")
@click.option("--audio-latency", type=float, default=0.0, show_default=True, help="Audio device/network latency, seconds.")
@click.option("--video-latency", type=float, default=0.0, show_default=True, help="Video device/network latency, seconds.")
@click.option("--listener-distance", type=float, default=0.0, show_default=True, help="Listener distance, metres (343 m/s).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset folder (the asset itself: in place).")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def speech_sync_command(asset, text, text_file, engine, voice, emotion, audio, add_face, fps, lead_ms, audio_latency,
                        video_latency, listener_distance, output, force) -> None:
    """Make an asset speak: audio, phones and lip-sync blend-shape weights in its speech layer."""
    from vrz_cli.speech.coarticulation import CoarticulationOptions
    from vrz_cli.errors import UsageError
    from vrz_cli.speech_sync import SpeechSyncOptions, read_text_file, speech_sync

    if (text is None) == (text_file is None):
        raise UsageError("give --text or --text-file (one of them)")
    if not 0.0 <= lead_ms <= 40.0:
        raise UsageError(f"--lead-ms must be between 0 and 40, got {lead_ms!r}")
    options = SpeechSyncOptions(
        text=text if text is not None else read_text_file(text_file),
        engine=engine,
        voice=voice,
        audio=audio,
        emotion=emotion,
        add_face=add_face,
        frames_per_second=fps,
        coarticulation=CoarticulationOptions(
            visual_lead_seconds=lead_ms / 1000.0,
            audio_latency_seconds=audio_latency,
            video_latency_seconds=video_latency,
            listener_distance_m=listener_distance,
        ),
        force=force,
    )
    result = speech_sync(asset, output, options)
    click.echo(f"{result.asset_path}: {result.words} words, {result.phones} phones, {result.duration_seconds:.2f} s of audio"
               f" ({' '.join(filter(None, (result.engine, result.voice)))}); {result.frames} frames at {result.frames_per_second:g} fps on"
               f" {result.animation_path}; {len(result.blend_shapes)} blend shapes"
               + ("; added a face" if result.face_added else ""))
    click.echo(f"{result.audio_path}: time codes {result.audio_start_time_code:g}-{result.end_time_code:g},"
               f" visual offset {result.total_offset_seconds * 1000:.1f} ms")


# -- motion graphs ---------------------------------------------------------------
def _seconds(text: str) -> float:
    from vrz_cli.errors import UsageError

    try:
        return float(str(text).strip().removesuffix("s"))
    except ValueError:
        raise UsageError(f"expected seconds such as 0.3 or 0.3s, got {text!r}") from None


@cli.command("build-graph")
@click.argument("assets", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--strategy", type=click.Choice(["S0", "SR", "SD"], case_sensitive=False), default="S0", show_default=True,
              help="S0 complete search, SR random pairs, SD direction classes.")
@click.option("--cycle", is_flag=True, help="Add SC: each clip's end back to its beginning.")
@click.option("--edges", "max_edges", type=click.IntRange(min=1), help="Transition budget of SR (default 1000).")
@click.option("--threshold", type=float, help="θ_max for the transition cost (default 0.45).")
@click.option("--blend", default="0.3", show_default=True, help="Blend window Δt, seconds.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of SR and SD.")
@click.option("--label", "labels", multiple=True, metavar="CLIP=LABEL",
              help="Style label for clips or assets matching CLIP (shell pattern); repeatable. Default: the clip name.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="The new graph asset folder.")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def build_graph_command(assets, strategy, cycle, max_edges, threshold, blend, seed, labels, output, force) -> None:
    """Build a motion graph over every clip of ASSETS (one skeleton) into a new asset."""
    from vrz_cli.errors import UsageError
    from vrz_cli.graph_steps import BuildGraphOptions, build_graph

    pairs = []
    for text in labels:
        pattern, separator, label = text.partition("=")
        if not separator or not pattern or not label:
            raise UsageError(f"--label must be CLIP=LABEL, got {text!r}")
        pairs.append((pattern, label))
    options = BuildGraphOptions(strategy=strategy.upper(), cycle=cycle, max_edges=max_edges, blend_window=_seconds(blend),
                                seed=seed, labels=tuple(pairs), force=force,
                                **({} if threshold is None else {"threshold": threshold}))
    result = build_graph(assets, output, options)
    candidates = ", ".join(f"{name} {count}" for name, count in result.candidates.items())
    click.echo(f"{result.asset_path}: motion graph ({'+'.join(result.strategies)}) of {result.nodes} nodes and {result.edges} edges "
               f"({result.transitions} transitions) over {len(result.clips)} clips, {result.clip_seconds:.2f} s")
    click.echo(f"  candidates: {candidates}; {result.merged} proximal duplicates merged")
    for clip, label, dropped in zip(result.clips, result.labels, result.dropped_frames):
        click.echo(f"  clip {clip}: label {label}" + (", calibration frame 0 left out" if dropped else ""))
    if result.pruned is not None:
        pruned = result.pruned
        click.echo(f"  pruned to the largest of {pruned.components} strongly connected components: removed {pruned.removed_nodes} nodes, "
                   f"{pruned.removed_edges} edges ({pruned.removed_transitions} transitions), {pruned.removed_clip_seconds:.2f} s of clips"
                   + (f"; clips without nodes: {', '.join(pruned.clips_without_nodes)}" if pruned.clips_without_nodes else ""))


@cli.command("synth")
@click.argument("graph_asset", type=click.Path(exists=True, path_type=Path))
@click.option("--navigate", metavar="X,Z[,HEADING]", help="Walk to (X, Z) metres, optionally arriving with HEADING degrees about +Y.")
@click.option("--pose", metavar="CLIP:FRAME", help="Reach a posture like FRAME of CLIP (name or index).")
@click.option("--style", metavar="LABEL", help="Reach edges labelled LABEL and stay on them for --duration.")
@click.option("--from", "start", metavar="NODE|CLIP:FRAME", help="Start node (default 0).")
@click.option("--xi", type=click.FloatRange(0.0, 1.0), default=0.8, show_default=True, help="Weight of position against heading.")
@click.option("--tolerance", type=click.FloatRange(min=0.0, min_open=True), default=0.3, show_default=True,
              help="Goal radius, metres.")
@click.option("--duration", type=float, default=2.0, show_default=True, help="Seconds of the style to reach.")
@click.option("--name", default="synth", show_default=True, help="Name of the new clip.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset folder.")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def synth_command(graph_asset, navigate, pose, style, start, xi, tolerance, duration, name, output, force) -> None:
    """Synthesise motion on the stored motion graph of GRAPH_ASSET into a copy of it."""
    import math

    from vrz_cli.errors import UsageError
    from vrz_cli.graph_steps import SynthOptions, synth

    goal = heading = None
    if navigate is not None:
        parts = navigate.split(",")
        try:
            values = [float(part) for part in parts]
        except ValueError:
            values = []
        if len(values) not in (2, 3):
            raise UsageError(f"--navigate must be X,Z or X,Z,HEADING, got {navigate!r}")
        goal = (values[0], values[1])
        heading = math.radians(values[2]) if len(values) == 3 else None
    result = synth(graph_asset, output, SynthOptions(goal=goal, goal_heading=heading, pose=pose, style=style, start=start, xi=xi,
                                                      tolerance=tolerance, style_duration=duration, name=name, force=force))
    click.echo(f"{result.asset_path}: {result.query} from node {result.start_node}: clip {result.animation_path.rsplit('/', 1)[-1]}, "
               f"{result.frames} frames at {result.frames_per_second:g} fps ({result.duration:.2f} s)")
    click.echo(f"  path of {result.edges} edges ({result.transitions} transitions, Ξ_Q {result.quality:.3f}), "
               f"{result.travel:.2f} m of root travel, ends at x {result.end[1]:.2f} m, z {result.end[2]:.2f} m")
    click.echo(f"  {'reached' if result.reached else 'not reached'}; residual error {result.residual_error:.3f}")


@cli.command("graph-eval")
@click.argument("graph_assets", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--extent", type=float, default=20.0, show_default=True, help="Side of the square of goals.")
@click.option("--resolution", type=click.IntRange(min=2), default=9, show_default=True, help="Goals per side.")
@click.option("--tolerance", type=float, default=0.1, show_default=True, help="Goal radius.")
@click.option("--target", "target_error", type=float, default=0.1, show_default=True, help="Mean error the size table looks for.")
@click.option("--unit", type=click.Choice(["m", "height"]), default="m", show_default=True,
              help="Unit of extent, tolerance, target and errors: metres or skeleton heights.")
@click.option("--sweep", type=click.IntRange(1, 5), default=5, show_default=True, help="Graph sizes per strategy.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Report folder.")
@click.option("--force", is_flag=True, help="Write into an existing report folder.")
def graph_eval_command(graph_assets, extent, resolution, tolerance, target_error, unit, sweep, output, force) -> None:
    """Navigate from the origin to a grid of goals; write heat maps, sweeps and a report."""
    from vrz_cli.graph_steps import GraphEvalOptions, graph_eval

    result = graph_eval(graph_assets, output, GraphEvalOptions(extent=extent, resolution=resolution, tolerance=tolerance,
                                                               target_error=target_error, unit=unit, sweep=sweep, force=force))
    for database in result.report["databases"]:
        stored = database["stored"]
        click.echo(f"{database['name']}: stored {stored['strategies']} graph, {stored['edges']} edges, mean error "
                   f"{stored['mean_error']:.3f} {unit}, {100 * stored['reached']:.0f} % reached")
        for family, row in database["at_target"].items():
            click.echo(f"  {family}: mean error {row['mean_error']:.3f} {unit} with {row['edges']} edges")
    click.echo(f"{result.report_path}: {len(result.images)} images")


# -- demo ------------------------------------------------------------------------
@cli.command("demo")
@click.option("-o", "--output", "output_dir", type=click.Path(path_type=Path), default=Path("out/demo"), show_default=True)
@click.option("--no-validate", is_flag=True, help="Skip the validators.")
def demo_command(output_dir, no_validate) -> None:
    """Run the main job on the bundled sample and print what it made."""
    from vrz_cli.demo import run_demo

    report = run_demo(output_dir, validate=not no_validate)
    for line in report.lines:
        click.echo(line)
    if report.failed:
        sys.exit(1)


def _command_name(argv: list[str]) -> str:
    names = [arg for arg in argv if not arg.startswith("-")]
    if not names:
        return "vrz"
    if names[0] == "hanim" and len(names) > 1:
        return f"vrz hanim {names[1]}"
    return f"vrz {names[0]}"


def _run(argv: list[str]) -> int:
    """Run the command line ``argv``; returns the exit code after printing any error as one line."""
    command = _command_name(argv)
    debug = "--debug" in argv
    try:
        result = click.Group.main(cli, args=argv, prog_name="vrz", standalone_mode=False)
        return result if isinstance(result, int) else 0
    except VrzError as error:
        if debug:
            raise
        click.echo(f"{command}: error: {error}", err=True)
        return error.exit_code
    except click.exceptions.Abort:
        click.echo(f"{command}: error: aborted", err=True)
        return 130
    except click.ClickException as error:
        if isinstance(error, _NO_ARGS_HELP):
            error.show()
            return 2
        click.echo(f"{command}: error: {error.format_message()}", err=True)
        return 2 if isinstance(error, click.UsageError) else error.exit_code
    except click.exceptions.Exit as exit_:
        return exit_.exit_code
    except KeyboardInterrupt:
        click.echo(f"{command}: error: interrupted", err=True)
        return 130
    except Exception as error:  # an internal bug: still one line, unless --debug
        if debug:
            raise
        click.echo(f"{command}: error: internal error: {type(error).__name__}: {error} (rerun with --debug)", err=True)
        return 1


def _main_method(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
    # click's CliRunner and the console script both call cli.main(); routing it
    # through _run gives both the same one-line errors and exit codes.
    argv = list(sys.argv[1:] if args is None else args)
    sys.exit(_run(argv))


cli.main = _main_method.__get__(cli)


def main(argv: list[str] | None = None) -> None:
    """Console entry point."""
    sys.exit(_run(list(sys.argv[1:] if argv is None else argv)))


if __name__ == "__main__":
    main()

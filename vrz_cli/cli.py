"""The ``vrz`` command: thin click adapters over the library.

Each command turns flags into an options dataclass and makes one library
call; flag defaults and choice lists come from the step's ``Options``
dataclass and the library's registries, and the command prints the result's
``summary_lines()``. Errors from the library (:class:`vrz_cli.errors.VrzError`)
and click's usage errors become one stderr line
``vrz <cmd>: error: <what> (<where>)``, with the library parameters the
message names (``force``) shown as this command's flags (``--force``). Exit
codes are those of :mod:`vrz_cli.errors`: 1 bad data, 2 bad usage (also an
existing output or a permission error), 3 an internal error;
``--debug`` shows tracebacks. The CLI owns stdout (results) and stderr
(logging, progress bars).
"""

from __future__ import annotations

import dataclasses
import json
import logging
import re
import sys
from pathlib import Path

import click

from vrz_cli import __version__, hanim
from vrz_cli.core.mannequin import SKIN_MODES
from vrz_cli.core.units import UNITS
from vrz_cli.errors import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE, VrzError
from vrz_cli.export_bvh import UNIT_CHOICES, ExportBvhOptions
from vrz_cli.import_bvh import POSITION_CHANNELS, UP_AXES, ImportBvhOptions
from vrz_cli.usd.stage import MOTION_LAYER_FORMATS
from vrz_cli.speech.engines import available_engines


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


def _echo_lines(lines) -> None:
    for line in lines:
        click.echo(line)


def _default(options_class, name: str):
    """The default of field ``name`` of an options dataclass: the one place it is set."""
    for item in dataclasses.fields(options_class):
        if item.name == name:
            if item.default is not dataclasses.MISSING:
                return item.default
            return item.default_factory()
    raise KeyError(f"{options_class.__name__} has no field {name!r}")


# -- import-bvh ------------------------------------------------------------
@cli.command("import-bvh")
@click.argument("inputs", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("-o", "--output", "output_dir", type=click.Path(path_type=Path), help="Output folder (one asset per file).")
@click.option("--into", "into_asset", type=click.Path(exists=True, path_type=Path), help="Add the clips to this existing asset.")
@click.option("--units", type=click.Choice(["auto", *UNITS]), default=_default(ImportBvhOptions, "units") or "auto",
              show_default=True)
@click.option("--scale", type=float, help="Metres per file unit (overrides --units).")
@click.option("--up-axis", type=click.Choice(UP_AXES), default=_default(ImportBvhOptions, "up_axis"), show_default=True)
@click.option("--position-channels", type=click.Choice(POSITION_CHANNELS), default=_default(ImportBvhOptions, "position_channels"),
              show_default=True, help="Whether position channels replace the OFFSET (real data) or add to it.")
@click.option("--lenient", is_flag=True, help="Truncate to the complete frames instead of failing on a frame count mismatch.")
@click.option("--format", "layer_format", type=click.Choice(MOTION_LAYER_FORMATS), default=_default(ImportBvhOptions, "layer_format"),
              show_default=True, help="Motion layer format; auto uses crate for large clips.")
@click.option("--convention", type=click.Choice(["auto", *hanim.preset_names()]),
              default="auto", show_default=True, help="Joint naming preset for H-Anim names.")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML joint mapping file.")
# The default mode first in --help, as before the list came from the library.
@click.option("--skin", type=click.Choice([*sorted(SKIN_MODES, key=("smooth", "rigid", "stitched").index), "none"]),
              default=_default(ImportBvhOptions, "skin") or "none", show_default=True, help="Generated mannequin skinning mode.")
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
    from vrz_cli.import_bvh import add_bvh_clip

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
            _echo_lines(add_bvh_clip(path, into_asset, options).summary_lines())
        return
    if output_dir is None:
        raise UsageError("missing -o/--output")
    batch = BatchOptions(import_options=options, jobs=jobs, scheduler=scheduler, glb=glb, force=force,
                         manifest=manifest)
    summary = run_batch(list(inputs), output_dir, batch, progress=_progress_factory())
    _echo_lines(summary.summary_lines(force_hint="--force"))
    if summary.failed:
        for record in summary.failed:
            click.echo(f"vrz import-bvh: error: {record['error']}", err=True)
        if len(summary.records) > 1:
            click.echo(f"vrz import-bvh: {len(summary.failed)} of {len(summary.records)} files failed", err=True)
        sys.exit(EXIT_INTERNAL if summary.internal_failures else 1)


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
@click.option("--convention", type=click.Choice(["auto", *hanim.preset_names()]),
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
    for line in result.summary_lines():
        click.echo(line)


# -- export-bvh --------------------------------------------------------------
@cli.command("export-bvh")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--clip", help="Clip (SkelAnimation) name; default: the bound one.")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--units", type=click.Choice(UNIT_CHOICES), default=_default(ExportBvhOptions, "units"), show_default=True)
def export_bvh_command(asset, clip, output, units) -> None:
    """Write a clip of an asset back to BVH."""
    from vrz_cli.export_bvh import export_bvh

    _echo_lines(export_bvh(asset, output, ExportBvhOptions(clip=clip, units=units)).summary_lines())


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
    _echo_lines(result.summary_lines())


# -- validate ----------------------------------------------------------------
@cli.command("validate")
@click.argument("paths", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Findings as JSON.")
def validate_command(paths, as_json) -> None:
    """Validate assets, USD files and glTF/GLB files; exit 1 on errors."""
    from vrz_cli.validate import validate

    result = validate(paths)
    if as_json:
        _echo_json([finding.to_dict() for finding in result.findings])
    else:
        _echo_lines(result.summary_lines())
        click.echo(result.totals_line(), err=True)
    if result.failed:
        sys.exit(1)


# -- info ----------------------------------------------------------------------
@cli.command("info")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Machine-readable summary.")
def info_command(asset, as_json) -> None:
    """Summarise an asset: layers, joints, clips, blend shapes, sites, muscles."""
    from vrz_cli.info import info

    result = info(asset)
    if as_json:
        _echo_json(result.summary)
    else:
        _echo_lines(result.summary_lines())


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
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton

    result = hanim_skeleton(output, HanimSkeletonOptions(loa=loa, skin=None if skin == "none" else skin, force=force))
    for line in result.summary_lines():
        click.echo(line)


@hanim_group.command("joints")
@click.option("--loa", type=click.IntRange(0, 4), default=1, show_default=True)
def hanim_joints_command(loa) -> None:
    """List the joints of an LOA as joint : segment : parent."""
    for joint in hanim.joints(loa):
        click.echo(f"{joint.name} : {joint.segment} : {joint.parent or '-'}")


# -- speech-sync -----------------------------------------------------------------
@cli.command("speech-sync")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--text", help="What the character says.")
@click.option("--text-file", type=click.Path(exists=True, dir_okay=False, path_type=Path), help="UTF-8 file with the text.")
@click.option("--engine", type=click.Choice(available_engines()), default="espeak", show_default=True,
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
    for line in result.summary_lines():
        click.echo(line)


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
    from vrz_cli.build_graph import BuildGraphOptions, build_graph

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
    for line in result.summary_lines():
        click.echo(line)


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
    from vrz_cli.synth import SynthOptions, synth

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
    for line in result.summary_lines():
        click.echo(line)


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
    from vrz_cli.graph_eval import GraphEvalOptions, graph_eval

    result = graph_eval(graph_assets, output, GraphEvalOptions(extent=extent, resolution=resolution, tolerance=tolerance,
                                                               target_error=target_error, unit=unit, sweep=sweep, force=force))
    for line in result.summary_lines():
        click.echo(line)


# -- demo ------------------------------------------------------------------------
@cli.command("demo")
@click.option("-o", "--output", "output_dir", type=click.Path(path_type=Path), default=Path("out/demo"), show_default=True)
@click.option("--no-validate", is_flag=True, help="Skip the validators.")
def demo_command(output_dir, no_validate) -> None:
    """Run the main job on the bundled sample and print what it made."""
    from vrz_cli.demo import run_demo

    report = run_demo(output_dir, validate=not no_validate)
    _echo_lines(report.summary_lines())
    if report.failed:
        sys.exit(1)


def _command_name(argv: list[str]) -> str:
    names = [arg for arg in argv if not arg.startswith("-")]
    if not names:
        return "vrz"
    if names[0] == "hanim" and len(names) > 1:
        return f"vrz hanim {names[1]}"
    return f"vrz {names[0]}"


# Options fields whose flag is not named after them (the flag's click name differs).
_FLAG_ALIASES = {"style_duration": "--duration", "goal": "--navigate", "frames_per_second": "--fps"}


def _flags_for(argv: list[str]) -> dict[str, str]:
    """Library parameter name → flag: the flags of every command, those of the command in ``argv`` winning."""
    def long_flags(command: click.Command) -> dict[str, str]:
        flags = {}
        for param in command.params:
            names = [opt for opt in param.opts if opt.startswith("--")] if isinstance(param, click.Option) else []
            if names and param.name:
                flags[param.name] = names[0]
        return flags

    flags: dict[str, str] = dict(_FLAG_ALIASES)
    pending = [cli]
    while pending:
        command = pending.pop()
        if isinstance(command, click.Group):
            pending.extend(command.commands.values())
        for name, flag in long_flags(command).items():
            flags.setdefault(name, flag)
    command = cli
    for word in (arg for arg in argv if not arg.startswith("-")):
        if not isinstance(command, click.Group) or word not in command.commands:
            break
        command = command.commands[word]
        flags.update(long_flags(command))
    return flags


def cli_message(error: VrzError, argv: list[str]) -> str:
    """The error as the CLI shows it: each library parameter it names (``force=True``, ``mapping_file``) as its flag."""
    message = error.message
    if error.parameters:
        flags = _flags_for(argv)
        for name in error.parameters:
            flag = flags.get(name)
            if flag:
                message = re.sub(rf"(?<![\w-]){re.escape(name)}(=True)?(?![\w-])", flag, message)
    return f"{message} ({error.where})" if error.where else message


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
        click.echo(f"{command}: error: {cli_message(error, argv)}", err=True)
        return error.exit_code
    except click.exceptions.Abort:
        click.echo(f"{command}: error: aborted", err=True)
        return EXIT_INTERRUPTED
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
        return EXIT_INTERRUPTED
    except PermissionError as error:  # a path the user may not read or write: usage, like a missing input
        if debug:
            raise
        target = f" ({error.filename})" if error.filename else ""
        click.echo(f"{command}: error: permission denied{target}", err=True)
        return EXIT_USAGE
    except Exception as error:  # an internal bug: still one line, unless --debug
        if debug:
            raise
        click.echo(f"{command}: error: internal error: {type(error).__name__}: {error} (rerun with --debug)", err=True)
        return EXIT_INTERNAL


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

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
import importlib
import json
import logging
import re
import sys
from pathlib import Path

import click

# Only light modules at import time: ``vrz --help`` and every command pay for
# what is imported here. The step modules (and numpy, and the optional
# dependencies behind them) load in the command that runs; choice lists and
# defaults that live in them are read through _library() when click first
# needs them (that command's run or its --help). tests/test_startup.py checks.
from vrz_cli import __version__
from vrz_cli.errors import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE, VrzError


_NO_ARGS_HELP = getattr(click.exceptions, "NoArgsIsHelpError", ())


class _FiniteRange(click.FloatRange):
    """A float range that also refuses nan and ±inf (a bad value is a usage error, exit 2)."""

    def convert(self, value, param, ctx):
        import math

        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return number


POSITIVE = _FiniteRange(min=0.0, min_open=True)
FINITE = _FiniteRange()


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


class _LazyGroup(click.Group):
    """A group whose commands in :data:`LAZY_COMMANDS` live in ``vrz_cli.commands`` and load only when run or listed.

    ``vrz --help`` lists them by loading each adapter module; those modules import
    click and this module only, so listing stays cheap (tests/test_startup.py).
    """

    def list_commands(self, ctx):
        return sorted({*super().list_commands(ctx), *LAZY_COMMANDS})

    def get_command(self, ctx, name):
        command = super().get_command(ctx, name)
        if command is None and name in LAZY_COMMANDS:
            module_name, attribute = LAZY_COMMANDS[name].split(":")
            command = getattr(importlib.import_module(module_name), attribute)
            self.add_command(command, name)
        return command


# Command name -> "module:attribute" of its click adapter in vrz_cli/commands/.
LAZY_COMMANDS: dict[str, str] = {
    "import-osim": "vrz_cli.commands.import_osim:command",
    "bake-muscles": "vrz_cli.commands.bake_muscles:bake_muscles_command",
    "map": "vrz_cli.commands.map:map_command",
    "track": "vrz_cli.commands.track:track_command",
    "serve": "vrz_cli.commands.serve:serve_command",
}


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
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


class _Deferred:
    """A value computed from a library module when click first asks for it (once)."""

    def __init__(self, module: str, compute) -> None:
        self._module = module
        self._compute = compute
        self._value = self

    def value(self):
        if self._value is self:
            self._value = self._compute(importlib.import_module(self._module))
        return self._value


class _LibraryChoice(click.Choice):
    """A ``click.Choice`` whose list comes from a library module, imported when the list is first needed."""

    def __init__(self, module: str, compute, case_sensitive: bool = True) -> None:  # noqa: super() would read the list
        self._deferred = _Deferred(module, lambda loaded: tuple(compute(loaded)))
        self.case_sensitive = case_sensitive

    @property
    def choices(self) -> tuple:
        return self._deferred.value()


class _Option(click.Option):
    """A ``click.Option`` whose default may be a :class:`_Deferred` (resolved for help and for the run alike)."""

    def get_default(self, ctx, call: bool = True):
        value = super().get_default(ctx, call=call)
        return value.value() if isinstance(value, _Deferred) else value


def _parameter_default(function, name: str):
    """The default of parameter ``name`` of a library function (for steps whose options are keyword arguments)."""
    import inspect

    return inspect.signature(function).parameters[name].default


def _options_default(module: str, options_class: str, name: str, none_as=None) -> _Deferred:
    """The default of ``module.options_class.name`` (None shown as ``none_as``), read when first needed."""
    def compute(loaded):
        value = _default(getattr(loaded, options_class), name)
        return none_as if value is None and none_as is not None else value

    return _Deferred(module, compute)


def _coarticulation_default(name: str, scale: float = 1.0) -> _Deferred:
    """The default of ``CoarticulationOptions.name`` times ``scale`` (seconds shown as milliseconds: 1000)."""
    return _Deferred("vrz_cli.speech.coarticulation",
                     lambda module: _default(module.CoarticulationOptions, name) * scale)


def _preset_choices() -> _LibraryChoice:
    return _LibraryChoice("vrz_cli.hanim.presets", lambda presets: ["auto", *presets.preset_names()])


def _mannequin_skin_choices() -> _LibraryChoice:
    """The mannequin's skinning modes, the default one first (as --help has always listed it), then "none" (no mannequin)."""
    return _LibraryChoice("vrz_cli.core.mannequin", lambda mannequin: [
        *sorted(mannequin.SKIN_MODES, key=lambda mode: mode != mannequin.DEFAULT_SKIN_MODE), "none"])


# -- import-bvh ------------------------------------------------------------
@cli.command("import-bvh")
@click.argument("inputs", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("-o", "--output", "output_dir", type=click.Path(path_type=Path), help="Output folder (one asset per file).")
@click.option("--into", "into_asset", type=click.Path(exists=True, path_type=Path), help="Add the clips to this existing asset.")
@click.option("--units", cls=_Option, type=_LibraryChoice("vrz_cli.core.units", lambda units: ["auto", *units.UNITS]),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "units", "auto"), show_default=True)
@click.option("--scale", type=POSITIVE, help="Metres per file unit (overrides --units).")
@click.option("--up-axis", cls=_Option, type=_LibraryChoice("vrz_cli.import_bvh", lambda step: step.UP_AXES),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "up_axis"), show_default=True)
@click.option("--position-channels", cls=_Option, type=_LibraryChoice("vrz_cli.import_bvh", lambda step: step.POSITION_CHANNELS),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "position_channels"),
              show_default=True, help="Whether position channels replace the OFFSET (real data) or add to it.")
@click.option("--lenient", is_flag=True, help="Truncate to the complete frames instead of failing on a frame count mismatch.")
@click.option("--drop-calibration-frame", is_flag=True,
              help="Leave out a leading calibration frame (CMU's T-pose; reported either way).")
@click.option("--format", "layer_format", cls=_Option,
              type=_LibraryChoice("vrz_cli.usd.stage", lambda stage: stage.MOTION_LAYER_FORMATS),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "layer_format"),
              show_default=True, help="Motion layer format; auto uses crate for large clips.")
@click.option("--convention", cls=_Option, type=_preset_choices(),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "convention", "auto"),
              show_default=True, help="Joint naming preset for H-Anim names.")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML joint mapping file.")
@click.option("--skin", cls=_Option, type=_mannequin_skin_choices(),
              default=_options_default("vrz_cli.import_bvh", "ImportBvhOptions", "skin", "none"), show_default=True, help="Generated mannequin skinning mode.")
@click.option("--glb", is_flag=True, help="Also export a GLB beside each asset.")
@click.option("--validate/--no-validate", default=None,
              help="With --glb: require (or skip) the glTF-Validator check; default: check when it is installed.")
# BatchOptions.jobs, typed here because reading it would load the batch runner for every import-bvh
# (and its --help); tests/test_cli.py checks the two agree.
@click.option("--jobs", "-j", type=click.IntRange(min=1), default=1, show_default=True,
              help="Parallel processes for batches (at most the CPUs and the files).")
@click.option("--scheduler", help="Dask distributed scheduler address (tcp://HOST:PORT) to run the batch on.")
@click.option("--manifest", type=click.Path(path_type=Path), help="JSON-lines manifest (default OUTPUT/manifest.jsonl).")
@click.option("--force", is_flag=True, help="Replace existing outputs instead of skipping them.")
def import_bvh_command(inputs, output_dir, into_asset, units, scale, up_axis, position_channels, lenient,
                       drop_calibration_frame, layer_format, convention, mapping_file, skin, glb, validate, jobs, scheduler,
                       manifest, force) -> None:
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
        drop_calibration_frame=drop_calibration_frame,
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
                         manifest=manifest, validate=validate)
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
@click.option("--convention", cls=_Option, type=_preset_choices(),
              default=_options_default("vrz_cli.import_character", "ImportCharacterOptions", "convention", "auto"),
              show_default=True, help="Joint naming preset for H-Anim names (VRM files use their humanoid map).")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML joint mapping file.")
@click.option("--max-texture", type=click.IntRange(min=1), help="Downscale textures larger than this many pixels.")
@click.option("--lod", "lod", metavar="RATIOS", help="Levels of detail as triangle ratios, e.g. 0.5,0.2.")
@click.option("--uv", cls=_Option, type=_LibraryChoice("vrz_cli.import_character", lambda step: step.UV_MODES),
              default=_options_default("vrz_cli.import_character", "ImportCharacterOptions", "uv"), show_default=True,
              help="auto: xatlas UVs for meshes that have none.")
@click.option("--fps", "frames_per_second", type=POSITIVE, help="Time-code grid for the clips (default: the keyframes' rate).")
@click.option("--merge-animations", cls=_Option, type=_LibraryChoice("vrz_cli.io.gltf.animation", lambda animation: animation.MERGE_MODES),
              default=_options_default("vrz_cli.import_character", "ImportCharacterOptions", "merge_animations"), show_default=True,
              help="auto: animations on one timeline that drive different nodes become one clip; never; all: one clip.")
@click.option("--format", "layer_format", cls=_Option,
              type=_LibraryChoice("vrz_cli.usd.stage", lambda stage: stage.MOTION_LAYER_FORMATS),
              default=_options_default("vrz_cli.import_character", "ImportCharacterOptions", "layer_format"),
              show_default=True, help="Motion layer format; auto uses crate for long clips.")
@click.option("--force", is_flag=True, help="Replace an existing asset.")
@click.option("--allow-outside", "allow_outside", multiple=True, metavar="PATH",
              type=click.Path(exists=True, file_okay=False, path_type=Path),
              help="Also read buffer and image files from this folder (repeatable); by default only the file's own folder.")
@click.option("--max-image-pixels", type=click.IntRange(min=1),
              help="Refuse images of more pixels (width × height) than this  [default: 67108864 = 8192 × 8192].")
def import_character_command(input_path, output, convention, mapping_file, max_texture, lod, uv, frames_per_second,
                             merge_animations, layer_format, force, allow_outside, max_image_pixels) -> None:
    """Import a glTF/GLB/VRM character (skin, meshes, materials, morph targets, clips) as a layered asset."""
    from vrz_cli.import_character import ImportCharacterOptions, import_character

    options = ImportCharacterOptions(
        convention=None if convention == "auto" else convention,
        mapping_file=mapping_file,
        max_texture=max_texture,
        lod=_lod_ratios(lod),
        uv=uv,
        frames_per_second=frames_per_second,
        merge_animations=merge_animations,
        layer_format=layer_format,
        force=force,
        allow_outside=tuple(allow_outside),
        **({"max_image_pixels": max_image_pixels} if max_image_pixels is not None else {}),
    )
    result = import_character(input_path, output, options)
    for line in result.summary_lines():
        click.echo(line)


# -- export-bvh --------------------------------------------------------------
@cli.command("export-bvh")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--clip", help="Clip (SkelAnimation) name; default: the bound one.")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--units", cls=_Option, type=_LibraryChoice("vrz_cli.export_bvh", lambda step: step.UNIT_CHOICES),
              default=_options_default("vrz_cli.export_bvh", "ExportBvhOptions", "units"), show_default=True)
def export_bvh_command(asset, clip, output, units) -> None:
    """Write a clip of an asset back to BVH."""
    from vrz_cli.export_bvh import ExportBvhOptions, export_bvh

    _echo_lines(export_bvh(asset, output, ExportBvhOptions(clip=clip, units=units)).summary_lines())


# -- export-gltf -------------------------------------------------------------
@cli.command("export-gltf")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--clip", help="Export only this clip.")
@click.option("--all-clips", is_flag=True, help="Export every clip (the default when --clip is not given).")
@click.option("--skin", cls=_Option, type=_LibraryChoice("vrz_cli.export_gltf", lambda step: step.SKIN_CHOICES),
              default=_options_default("vrz_cli.export_gltf", "ExportGltfOptions", "skin"), show_default=True,
              help="Mesh: the asset's integument, a generated mannequin, or none.")
@click.option("--validate/--no-validate", default=None,
              help="Require (or skip) the Khronos glTF-Validator check; default: check when Node and the validator are installed.")
@click.option("--compress", cls=_Option, type=_LibraryChoice("vrz_cli.export_gltf", lambda step: step.COMPRESS_CHOICES),
              default=_options_default("vrz_cli.export_gltf", "ExportGltfOptions", "compress"), show_default=True,
              help="meshopt: EXT_meshopt_compression (smaller; needs a loader with a meshopt decoder).")
@click.option("--textures", cls=_Option, type=_LibraryChoice("vrz_cli.export_gltf", lambda step: step.TEXTURE_CHOICES),
              default=_options_default("vrz_cli.export_gltf", "ExportGltfOptions", "textures"), show_default=True,
              help="keep: the image format that came in (WebP via EXT_texture_webp); png or webp: every texture so.")
def export_gltf_command(asset, output, clip, all_clips, skin, validate, compress, textures) -> None:
    """Export an asset as a binary glTF 2.0 (GLB) with skin and animations."""
    from vrz_cli.errors import UsageError
    from vrz_cli.export_gltf import ExportGltfOptions, export_gltf

    if clip and all_clips:
        raise UsageError("give --clip or --all-clips, not both")
    result = export_gltf(asset, output, ExportGltfOptions(clip=clip, skin=skin, validate=validate, compress=compress,
                                                          textures=textures))
    click.echo(f"{output}: {result.joints} joints, {result.vertices} vertices, {result.animations} animations"
               + (f", validator: {result.validator_errors} errors, {result.validator_warnings} warnings"
                  if result.validator_errors is not None else ""))
    for lod_file in result.lod_files:
        click.echo(f"{lod_file.path}: LOD {lod_file.variant}, {lod_file.vertices} vertices, {lod_file.triangles} triangles")


# -- retarget -----------------------------------------------------------------
@cli.command("retarget")
@click.argument("source", type=click.Path(exists=True, path_type=Path))
@click.option("--to", "target", required=True, type=click.Path(exists=True, path_type=Path), help="Target asset (its skeleton).")
@click.option("--map", "mapping_file", type=click.Path(exists=True, dir_okay=False), help="TOML [joints] target = \"source\" pairs.")
@click.option("--clip", help="Source clip name (default: the bound clip).")
@click.option("--all-clips", is_flag=True, help="Retarget every clip of the source.")
@click.option("--ground-height", type=FINITE, help="Source ground height in metres (default: lowest foot in the first frames).")
@click.option("--no-cleanup", is_flag=True, help="Skip footskate cleanup.")
@click.option("--report", is_flag=True, help="Print the measurements and write OUT/retarget-report.json.")
@click.option("--keep-calibration-frame", is_flag=True, help="Retarget a leading calibration frame too (CMU's T-pose; left out by default).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path))
@click.option("--force", is_flag=True)
def retarget_command(source, target, mapping_file, clip, all_clips, ground_height, no_cleanup, report, keep_calibration_frame,
                     output, force) -> None:
    """Retarget clips of SOURCE onto the skeleton of --to; OUT is the target asset with the new clips."""
    from vrz_cli.errors import UsageError
    from vrz_cli.retarget import RetargetOptions, retarget

    if clip and all_clips:
        raise UsageError("give --clip or --all-clips, not both")
    result = retarget(source, target, output, RetargetOptions(clip=clip, all_clips=all_clips, mapping_file=mapping_file,
                                                              ground_height=ground_height, cleanup=not no_cleanup,
                                                              report=report, keep_calibration_frame=keep_calibration_frame,
                                                              force=force))
    _echo_lines(result.summary_lines())


# -- validate ----------------------------------------------------------------
@cli.command("validate")
@click.argument("paths", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Findings as JSON.")
@click.option("--allow-outside", "allow_outside", multiple=True, metavar="PATH",
              type=click.Path(exists=True, file_okay=False, path_type=Path),
              help="Also let glTF buffer and image URIs point into this folder (repeatable).")
@click.option("--motion", is_flag=True, help="Also check every clip's poses: twist limits, joint speed, feet on the floor, T-pose frame.")
@click.option("--strict", is_flag=True, help="Exit 1 on warnings too (by default only errors fail).")
def validate_command(paths, as_json, allow_outside, motion, strict) -> None:
    """Validate assets, USD files and glTF/GLB files; exit 1 on errors (with --strict, on warnings too)."""
    from vrz_cli.validate import validate

    result = validate(paths, allow_outside=allow_outside, motion=motion, strict=strict)
    for line in result.error_lines():  # paths that could not be opened: one line each, the rest still checked
        click.echo(f"vrz validate: error: {line}", err=True)
    if as_json:
        _echo_json([finding.to_dict() for finding in result.findings])
    else:
        _echo_lines(result.summary_lines())
        click.echo(result.totals_line(), err=True)
    if result.failed:
        sys.exit(1)


# -- info ----------------------------------------------------------------------
@cli.command("info")
@click.argument("assets", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Machine-readable summary (a list for several assets).")
def info_command(assets, as_json) -> None:
    """Summarise assets: layers, joints, clips, blend shapes, sites, muscles.

    An asset that cannot be read is one error line; the others are still shown,
    and the exit code is the largest of the failures'.
    """
    from vrz_cli.info import info_each

    results = info_each(assets)
    if len(results) == 1 and isinstance(results[0], VrzError):
        raise results[0]
    summaries = [result.summary for result in results if not isinstance(result, VrzError)]
    for result in results:
        if isinstance(result, VrzError):
            click.echo(f"vrz info: error: {cli_message(result, ['info'])}", err=True)
    if as_json:
        _echo_json(summaries[0] if len(assets) == 1 else summaries)
    else:
        texts = ["\n".join(result.summary_lines()) for result in results if not isinstance(result, VrzError)]
        click.echo("\n\n".join(texts))
    failures = [result.exit_code for result in results if isinstance(result, VrzError)]
    if failures:
        sys.exit(max(failures))


# -- hanim -----------------------------------------------------------------------
@cli.group("hanim")
def hanim_group() -> None:
    """H-Anim tables and reference skeletons."""


@hanim_group.command("skeleton")
@click.option("--loa", cls=_Option, type=click.IntRange(0, 4),
              default=_options_default("vrz_cli.hanim_skeleton", "HanimSkeletonOptions", "loa"), show_default=True,
              help="Level of articulation.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Asset folder to write.")
@click.option("--skin", cls=_Option, type=_mannequin_skin_choices(),
              default=_options_default("vrz_cli.hanim_skeleton", "HanimSkeletonOptions", "skin", "none"), show_default=True)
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
    from vrz_cli import hanim

    for joint in hanim.joints(loa):
        click.echo(f"{joint.name} : {joint.segment} : {joint.parent or '-'}")


# -- speech-sync -----------------------------------------------------------------
@cli.command("speech-sync")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--text", help="What the character says.")
@click.option("--text-file", type=click.Path(exists=True, dir_okay=False, path_type=Path), help="UTF-8 file with the text.")
# The engine list is read when first needed, so engines registered before then are offered too.
@click.option("--engine", cls=_Option, type=_LibraryChoice("vrz_cli.speech.engines", lambda engines: engines.available_engines()),
              default=_options_default("vrz_cli.speech_sync", "SpeechSyncOptions", "engine"), show_default=True,
              help="eSpeak NG in process, Festival's warm server, or a cold Festival per sentence.")
@click.option("--voice", help="Engine voice (default: US English).")
@click.option("--emotion", help="Blend an emotion in: happy, sad, angry, surprised or relaxed.")
@click.option("--audio", type=click.Path(dir_okay=False, path_type=Path), help="Align this WAV recording of the text instead of synthesising.")
@click.option("--add-face", is_flag=True, help="Generate a parametric head with viseme blend shapes on the head joint.")
# speech-sync's library checks these values itself (UsageError, exit 2) with messages naming them.
@click.option("--fps", type=float, help="Weight samples per second (default: the asset's frame rate).")
@click.option("--lead-ms", cls=_Option, type=float, default=_coarticulation_default("visual_lead_seconds", 1000.0),
              show_default=True, help="Visual lead over the audio, 0-40 ms.")
@click.option("--audio-latency", cls=_Option, type=float, default=_coarticulation_default("audio_latency_seconds"),
              show_default=True, help="Audio device/network latency, seconds.")
@click.option("--video-latency", cls=_Option, type=float, default=_coarticulation_default("video_latency_seconds"),
              show_default=True, help="Video device/network latency, seconds.")
@click.option("--listener-distance", cls=_Option, type=float, default=_coarticulation_default("listener_distance_m"),
              show_default=True, help="Listener distance, metres (343 m/s).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset folder (the asset itself: in place).")
@click.option("--max-characters", cls=_Option, type=click.IntRange(min=1),
              default=_options_default("vrz_cli.speech_sync", "SpeechSyncOptions", "max_characters"), show_default=True,
              help="Longest text spoken in one run (about 1,000 characters a minute).")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def speech_sync_command(asset, text, text_file, engine, voice, emotion, audio, add_face, fps, lead_ms, audio_latency,
                        video_latency, listener_distance, output, max_characters, force) -> None:
    """Make an asset speak: audio, phones and lip-sync blend-shape weights in its speech layer."""
    from vrz_cli.speech.coarticulation import MAX_VISUAL_LEAD_SECONDS, CoarticulationOptions
    from vrz_cli.errors import UsageError
    from vrz_cli.speech_sync import SpeechSyncOptions, read_text_file, speech_sync

    if (text is None) == (text_file is None):
        raise UsageError("give --text or --text-file (one of them)")
    if not 0.0 <= lead_ms <= MAX_VISUAL_LEAD_SECONDS * 1000.0:
        raise UsageError(f"--lead-ms must be between 0 and {MAX_VISUAL_LEAD_SECONDS * 1000.0:g}, got {lead_ms!r}")
    options = SpeechSyncOptions(
        text=text if text is not None else read_text_file(text_file, max_characters),
        max_characters=max_characters,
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

    import math

    try:
        seconds = float(str(text).strip().removesuffix("s"))
    except ValueError:
        seconds = math.nan
    if not (math.isfinite(seconds) and seconds >= 0.0):
        raise UsageError(f"expected seconds such as 0.3 or 0.3s, got {text!r}")
    return seconds


@cli.command("build-graph")
@click.argument("assets", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--strategy", cls=_Option, type=_LibraryChoice("vrz_cli.build_graph", lambda step: step.STRATEGY_CHOICES, case_sensitive=False),
              default=_options_default("vrz_cli.build_graph", "BuildGraphOptions", "strategy"), show_default=True,
              help="S0 complete search, SR random pairs, SD direction classes.")
@click.option("--cycle", is_flag=True, help="Add SC: each clip's end back to its beginning.")
@click.option("--edges", "max_edges", type=click.IntRange(min=1), help="Transition budget of SR (default 1000).")
@click.option("--threshold", type=POSITIVE, help="θ_max for the transition cost (default 0.45).")
# --blend is text (0.3 or 0.3s, see _seconds); its default is the library's number written out.
@click.option("--blend", cls=_Option, show_default=True, help="Blend window Δt, seconds.",
              default=_Deferred("vrz_cli.build_graph", lambda step: str(_default(step.BuildGraphOptions, "blend_window"))))
@click.option("--seed", cls=_Option, type=int, default=_options_default("vrz_cli.build_graph", "BuildGraphOptions", "seed"),
              show_default=True, help="Seed of SR and SD.")
@click.option("--label", "labels", multiple=True, metavar="CLIP=LABEL",
              help="Style label for clips or assets matching CLIP (shell pattern); repeatable. Default: the clip name.")
@click.option("--keep-calibration-frame", is_flag=True, help="Keep a leading calibration frame (CMU's T-pose; left out by default).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="The new graph asset folder.")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def build_graph_command(assets, strategy, cycle, max_edges, threshold, blend, seed, labels, keep_calibration_frame, output,
                        force) -> None:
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
                                seed=seed, labels=tuple(pairs), keep_calibration_frame=keep_calibration_frame, force=force,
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
@click.option("--xi", cls=_Option, type=_FiniteRange(0.0, 1.0), default=_options_default("vrz_cli.synth", "SynthOptions", "xi"),
              show_default=True, help="Weight of position against heading.")
@click.option("--tolerance", cls=_Option, type=POSITIVE, default=_options_default("vrz_cli.synth", "SynthOptions", "tolerance"),
              show_default=True, help="Goal radius, metres.")
@click.option("--duration", cls=_Option, type=POSITIVE,
              default=_options_default("vrz_cli.synth", "SynthOptions", "style_duration"), show_default=True,
              help="Seconds of the style to reach.")
@click.option("--name", cls=_Option, default=_options_default("vrz_cli.synth", "SynthOptions", "name"), show_default=True,
              help="Name of the new clip.")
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
@click.option("--extent", cls=_Option, type=POSITIVE, default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "extent"),
              show_default=True, help="Side of the square of goals.")
@click.option("--resolution", cls=_Option, type=click.IntRange(min=2),
              default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "resolution"), show_default=True,
              help="Goals per side.")
@click.option("--tolerance", cls=_Option, type=POSITIVE,
              default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "tolerance"), show_default=True,
              help="Goal radius.")
@click.option("--target", "target_error", cls=_Option, type=POSITIVE,
              default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "target_error"), show_default=True,
              help="Mean error the size table looks for.")
@click.option("--unit", cls=_Option, type=_LibraryChoice("vrz_cli.graph_eval", lambda step: step.UNITS),
              default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "unit"), show_default=True,
              help="Unit of extent, tolerance, target and errors: metres or skeleton heights.")
@click.option("--sweep", cls=_Option, type=click.IntRange(1, 5),
              default=_options_default("vrz_cli.graph_eval", "GraphEvalOptions", "sweep"), show_default=True,
              help="Graph sizes per strategy.")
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
@click.option("-o", "--output", "output_dir", cls=_Option, type=click.Path(path_type=Path), show_default=True,
              default=_Deferred("vrz_cli.demo", lambda demo: Path(_parameter_default(demo.run_demo, "output_dir"))))
@click.option("--no-validate", is_flag=True, help="Skip the validators.")
@click.option("--keep-calibration-frame", is_flag=True, help="Keep the CMU samples' leading T-pose frame (dropped by default).")
@click.option("--pictures", "pictures", type=click.Path(path_type=Path, file_okay=False), default=None,
              help="Also draw every GLB as a PNG in this folder (three.js in headless Chromium; replaces PNGs of the same names).")
def demo_command(output_dir, no_validate, keep_calibration_frame, pictures) -> None:
    """Run the main job on the bundled sample and print what it made."""
    from vrz_cli.demo import run_demo

    report = run_demo(output_dir, validate=not no_validate, keep_calibration_frame=keep_calibration_frame,
                      pictures=pictures)
    _echo_lines(report.summary_lines())
    if report.failed:
        sys.exit(1)


def _command_name(argv: list[str]) -> str:
    names = [arg for arg in argv if not arg.startswith("-")]
    if not names:
        return "vrz"
    if names[0] == "hanim" and len(names) > 1:
        return f"vrz hanim {names[1]}"
    # `vrz track STREAM …` runs `track stream`; named subcommands are part of the command's name.
    if names[0] == "track" and len(names) > 1 and names[1] in ("stream", "simulate", "live"):
        return f"vrz track {names[1]}"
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
    text = f"{message} ({error.where})" if error.where else message
    # Names from files reach messages and locations; a newline, NUL or
    # terminal escape among them must not break the one error line.
    return text if text.isprintable() else "".join(
        character if character.isprintable() else character.encode("unicode_escape").decode("ascii") for character in text)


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

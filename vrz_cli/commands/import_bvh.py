"""``vrz ``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from vrz_cli.cli import POSITIVE, _Option, _LibraryChoice, _options_default, _preset_choices, _mannequin_skin_choices, _echo_lines
from vrz_cli.errors import EXIT_INTERNAL


@click.command("import-bvh")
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

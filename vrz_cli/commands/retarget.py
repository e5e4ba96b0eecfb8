"""``vrz retarget``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import FINITE, _echo_lines


@click.command("retarget")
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

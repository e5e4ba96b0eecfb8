"""``vrz map``: the click adapter of :mod:`vrz_cli.map_joints`."""

from __future__ import annotations

import click

from vrz_cli.cli import _LibraryChoice, _Option, _echo_lines, _options_default


@click.command("map")
@click.argument("skeleton", metavar="SKELETON_OR_ASSET", type=click.Path(exists=True, path_type=str))
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=str), help="Mapping file (TOML) to write.")
@click.option("--loa", cls=_Option,
              type=_LibraryChoice("vrz_cli.map_joints", lambda step: [str(loa) for loa in step.MAP_LOAS]),
              default=_options_default("vrz_cli.map_joints", "MapOptions", "loa"), show_default=True,
              help="1: the 18 LOA-1 joints only; 2: LOA-2 wherever the skeleton has the detail.")
@click.option("--base", type=_LibraryChoice("vrz_cli.hanim.presets", lambda presets: presets.preset_names()),
              help="Preset the mapping extends: its joints stay the preset's, the others come from the structure.")
@click.option("--check", "check", type=click.Path(exists=True, dir_okay=False, path_type=str), metavar="MAP.toml",
              help="Apply this mapping file to SKELETON_OR_ASSET and report what it leaves unmapped.")
@click.option("--force", is_flag=True, help="Replace an existing mapping file.")
def map_command(skeleton, output, loa, base, check, force) -> None:
    """Name a humanoid's joints by structure and write a reviewable H-Anim mapping (TOML, --map format)."""
    from vrz_cli.errors import UsageError
    from vrz_cli.map_joints import MapOptions, check_mapping, map_joints

    if check is not None:
        if output is not None:
            raise UsageError("give -o or --check, not both")
        _echo_lines(check_mapping(check, skeleton).summary_lines())
        return
    if output is None:
        raise UsageError("missing -o/--output (or --check MAP.toml)")
    _echo_lines(map_joints(skeleton, output, MapOptions(loa=int(loa), base=base, force=force)).summary_lines())

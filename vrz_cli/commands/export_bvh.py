"""``vrz export-bvh``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _Option, _LibraryChoice, _options_default, _echo_lines


@click.command("export-bvh")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--clip", help="Clip (SkelAnimation) name; default: the bound one.")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--units", cls=_Option, type=_LibraryChoice("vrz_cli.export_bvh", lambda step: step.UNIT_CHOICES),
              default=_options_default("vrz_cli.export_bvh", "ExportBvhOptions", "units"), show_default=True)
def export_bvh_command(asset, clip, output, units) -> None:
    """Write a clip of an asset back to BVH."""
    from vrz_cli.export_bvh import ExportBvhOptions, export_bvh

    _echo_lines(export_bvh(asset, output, ExportBvhOptions(clip=clip, units=units)).summary_lines())

"""``vrz export-gltf``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _Option, _LibraryChoice, _options_default


@click.command("export-gltf")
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

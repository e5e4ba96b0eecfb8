"""``vrz import-character``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import POSITIVE, _Option, _LibraryChoice, _options_default, _preset_choices


def _lod_ratios(text: str | None) -> tuple[float, ...]:
    from vrz_cli.errors import UsageError

    if not text:
        return ()
    try:
        return tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise UsageError(f"--lod takes comma-separated ratios such as 0.5,0.2, got {text!r}") from None


@click.command("import-character")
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

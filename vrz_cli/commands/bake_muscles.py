"""``vrz bake-muscles``: the click adapter of :mod:`vrz_cli.bake_muscles`."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _echo_lines, _FiniteRange, _Option, _options_default

_STEP = "vrz_cli.bake_muscles"


@click.command("bake-muscles")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--clip", help="Clip to bake (default: the bound clip, else the first).")
@click.option("--muscles", "muscles_file", type=click.Path(exists=True, dir_okay=False, path_type=Path),
              help="Muscle file (TOML): action lines by H-Anim segment names and offsets; replaces the asset's muscles.")
@click.option("--mesh", cls=_Option, default=_options_default(_STEP, "BakeMusclesOptions", "mesh"), show_default=True,
              metavar="auto|fusiform|fan|ellipsoid|none|FILE.glb",
              help="Muscle meshes: each muscle's own shape (auto), one shape for all, Scheepers ellipsoids, "
                   "action lines only, or closed meshes from a GLB (by node name).")
@click.option("--twist-weight", "twist_weight", cls=_Option, type=click.FloatRange(0.0, 1.0),
              default=_options_default(_STEP, "BakeMusclesOptions", "twist_weight"), show_default=True,
              help="ξ: how much of the insertion segment's twist the muscle takes (0: the origin's).")
@click.option("--damping-time", "damping_time", cls=_Option, type=_FiniteRange(min=0.0),
              default=_options_default(_STEP, "BakeMusclesOptions", "damping_time"), show_default=True,
              help="Seconds; damping = this × stiffness where the data gives none.")
@click.option("--report", is_flag=True, help="Also write OUT/muscle-report.png (length and force over time) and OUT/muscle-report.csv.")
@click.option("--report-muscles", "report_muscles", metavar="NAME[,NAME…]",
              help="Muscles to plot (default: the six with the largest force range).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset (the input itself: in place).")
@click.option("--force", is_flag=True, help="Replace an existing output asset.")
def bake_muscles_command(asset, clip, muscles_file, mesh, twist_weight, damping_time, report, report_muscles, output,
                         force) -> None:
    """Bake action-line lengths, spring forces and volume-preserving muscle meshes for a clip."""
    from vrz_cli.bake_muscles import BakeMusclesOptions, bake_muscles

    chosen = tuple(name.strip() for name in (report_muscles or "").split(",") if name.strip())
    result = bake_muscles(asset, output, BakeMusclesOptions(
        clip=clip, muscles_file=muscles_file, mesh=mesh, twist_weight=twist_weight, damping_time=damping_time,
        report=report or bool(chosen), report_muscles=chosen, force=force))
    _echo_lines(result.summary_lines())

"""``vrz import-osim``: the click adapter of :mod:`vrz_cli.import_osim`."""

from __future__ import annotations

import click

from vrz_cli.cli import _echo_lines, _Option, _options_default


@click.command("import-osim")
@click.argument("model", type=click.Path(dir_okay=False, path_type=str))
@click.option("-o", "--output", required=True, type=click.Path(file_okay=False, path_type=str),
              help="Output asset folder.")
@click.option("--motion", type=click.Path(dir_okay=False, path_type=str), default=None,
              help="OpenSim coordinates file (.mot/.sto) to add as a clip.")
@click.option("--opensim-names", is_flag=True, help="Keep the OpenSim body names instead of H-Anim joint names.")
@click.option("--fps", cls=_Option, type=click.FloatRange(min=0, min_open=True),
              default=_options_default("vrz_cli.import_osim", "ImportOsimOptions", "time_codes_per_second"),
              show_default=True, help="Time codes per second when no motion sets it.")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def command(model, output, motion, opensim_names, fps, force) -> None:
    """Import an OpenSim model (bodies, muscles, wrap objects) as a layered asset."""
    from vrz_cli.import_osim import ImportOsimOptions, import_osim

    options = ImportOsimOptions(motion=motion, hanim_names=not opensim_names, force=force, time_codes_per_second=fps)
    _echo_lines(import_osim(model, output, options).summary_lines())

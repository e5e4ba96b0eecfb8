"""``vrz info``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from vrz_cli.errors import VrzError

from vrz_cli.cli import cli_message, _echo_json


@click.command("info")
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

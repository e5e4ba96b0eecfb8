"""``vrz validate``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from vrz_cli.cli import _echo_json, _echo_lines


@click.command("validate")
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

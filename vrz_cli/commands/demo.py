"""``vrz demo``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from vrz_cli.cli import _Option, _Deferred, _parameter_default, _echo_lines


@click.command("demo")
@click.option("-o", "--output", "output_dir", cls=_Option, type=click.Path(path_type=Path), show_default=True,
              default=_Deferred("vrz_cli.demo", lambda demo: Path(_parameter_default(demo.run_demo, "output_dir"))))
@click.option("--no-validate", is_flag=True, help="Skip the validators.")
@click.option("--keep-calibration-frame", is_flag=True, help="Keep the CMU samples' leading T-pose frame (dropped by default).")
@click.option("--pictures", "pictures", type=click.Path(path_type=Path, file_okay=False), default=None,
              help="Also draw every GLB as a PNG in this folder (three.js in headless Chromium; replaces PNGs of the same names).")
def demo_command(output_dir, no_validate, keep_calibration_frame, pictures) -> None:
    """Run the main job on the bundled sample and print what it made."""
    from vrz_cli.demo import run_demo

    report = run_demo(output_dir, validate=not no_validate, keep_calibration_frame=keep_calibration_frame,
                      pictures=pictures)
    _echo_lines(report.summary_lines())
    if report.failed:
        sys.exit(1)

"""``vrz hanim``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _Option, _options_default, _mannequin_skin_choices


@click.group("hanim")
def hanim_group() -> None:
    """H-Anim tables and reference skeletons."""


@hanim_group.command("skeleton")
@click.option("--loa", cls=_Option, type=click.IntRange(0, 4),
              default=_options_default("vrz_cli.hanim_skeleton", "HanimSkeletonOptions", "loa"), show_default=True,
              help="Level of articulation.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Asset folder to write.")
@click.option("--skin", cls=_Option, type=_mannequin_skin_choices(),
              default=_options_default("vrz_cli.hanim_skeleton", "HanimSkeletonOptions", "skin", "none"), show_default=True)
@click.option("--force", is_flag=True)
def hanim_skeleton_command(loa, output, skin, force) -> None:
    """Write an H-Anim reference skeleton (standard pose, adult proportions)."""
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton

    result = hanim_skeleton(output, HanimSkeletonOptions(loa=loa, skin=None if skin == "none" else skin, force=force))
    for line in result.summary_lines():
        click.echo(line)


@hanim_group.command("joints")
@click.option("--loa", type=click.IntRange(0, 4), default=1, show_default=True)
def hanim_joints_command(loa) -> None:
    """List the joints of an LOA as joint : segment : parent."""
    from vrz_cli import hanim

    for joint in hanim.joints(loa):
        click.echo(f"{joint.name} : {joint.segment} : {joint.parent or '-'}")

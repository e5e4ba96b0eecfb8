"""``vrz info``: a summary of an asset's layers, joints, clips, meshes, sites and muscles.

The summary is a plain dict (``--json`` prints it, see
:func:`vrz_cli.usd.asset_info.asset_summary`); prim paths in it are stage
paths and file names are relative to the asset folder, so the output is the
same wherever the asset lives. :func:`info_each` summarises several assets;
one that cannot be read (a truncated or garbage layer, no asset at all) is
its error, and the others are still summarised.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from vrz_cli.errors import VrzError
from vrz_cli.usd.asset_info import asset_summary


@dataclass(frozen=True)
class InfoResult:
    """``summary``: the asset's summary dict (JSON values)."""

    summary: dict

    def summary_lines(self) -> list[str]:
        """The summary as aligned text for people, one line per item."""
        return format_info(self.summary).split("\n")


def asset_info(path: str | os.PathLike) -> dict:
    """The summary dict of the asset at ``path`` (an asset folder or its root layer)."""
    return asset_summary(path)


def info(path: str | os.PathLike) -> InfoResult:
    """Summarise the asset at ``path``."""
    return InfoResult(asset_summary(path))


def info_each(paths) -> list[InfoResult | VrzError]:
    """:func:`info` of each path in order; an asset that cannot be summarised is its :class:`VrzError`."""
    results: list[InfoResult | VrzError] = []
    for path in paths:
        try:
            results.append(info(path))
        except VrzError as error:
            results.append(error)
    return results


def format_info(summary: dict) -> str:
    """The summary as aligned text for people."""
    lines = [
        f"{summary['asset']}  ({summary['defaultPrim']}, up {summary['upAxis']}, {summary['metersPerUnit']:g} m/unit, "
        f"{summary['timeCodesPerSecond']:g} time codes/s, {summary['startTimeCode']:g}–{summary['endTimeCode']:g})",
        "layers:",
    ]
    for layer in summary["layers"]:
        lines.append(f"  {layer['entity']:<12} {layer['file']:<18} {layer['prims']:>5} prims  {layer['bytes'] or 0:>10} bytes")
    for skeleton in summary["skeletons"]:
        text = f"skeleton {skeleton['path']}: {skeleton['joints']} joints"
        if "hanimConvention" in skeleton:
            convention = skeleton['hanimConvention']
            # "structure": no preset fitted and the recogniser (vrz_cli.hanim.recognise) named the joints.
            method = ("recognised by structure" if convention == "structure" else
                      f"convention {convention}" if convention else "convention none")
            text += f", H-Anim names for {skeleton['hanimMapped']} ({method}, LOA {skeleton['hanimLoa']})"
        lines.append(text)
    for clip in summary["clips"]:
        lines.append(f"clip {clip['name']}: {clip['frames']} frames ({clip['start']:g}–{clip['end']:g}), {clip['seconds']:.3f} s"
                     if clip["frames"] else f"clip {clip['name']}: no samples")
    for mesh in summary["meshes"]:
        text = f"mesh {mesh['path']}: {mesh['points']} points, {mesh['faces']} faces"
        if mesh["skinned"]:
            text += ", skinned"
        if mesh["uvs"]:
            text += ", UVs"
        if mesh["blendShapes"]:
            text += f", {len(mesh['blendShapes'])} blend shapes"
        if mesh.get("visemeSet"):
            text += f", visemes ({mesh['visemeSet']}): {' '.join(mesh['visemes'])}"
        if mesh.get("mannequin"):
            text += f", generated mannequin ({mesh['mannequin']})"
        lines.append(text)
    if summary["sites"]:
        lines.append(f"sites ({len(summary['sites'])}): " + ", ".join(site["name"] for site in summary["sites"]))
    for muscle in summary["muscles"]:
        text = f"muscle {muscle.get('name') or muscle['path']}: {muscle['shape']}"
        if muscle.get("restLength") is not None:
            unit = " m" if summary["metersPerUnit"] == 1 else f" units ({summary['metersPerUnit']:g} m)"
            text += f", rest length {muscle['restLength']:.4g}{unit}"
        if muscle.get("forceMin") is not None:
            text += f", force {muscle['forceMin']:.1f} … {muscle['forceMax']:.1f} N over {muscle['samples']} frames"
        lines.append(text)
    lines.append(f"muscles: {len(summary['muscles'])}, speech: {len(summary['speech'])}, motion graphs: {len(summary['graphs'])}")
    return "\n".join(lines)

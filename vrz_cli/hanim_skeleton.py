"""The ``hanim skeleton`` step: an H-Anim reference humanoid as a layered asset.

The skeleton comes from :func:`vrz_cli.hanim.reference_skeleton` (metres, +Y
up, facing +Z, left side at +X, the H-Anim default standing pose, identity
rest rotations). Joints are named with their H-Anim names, so the
HAnimHumanoidAPI names equal the joint names and the LOA is the requested
one. The sites of the tables and the limb tips become HAnimSite prims in the
skeleton layer, and the generated mannequin goes into the integument layer.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli import hanim
from vrz_cli.core.mannequin import DEFAULT_SKIN_MODE
from vrz_cli.hanim.naming import Naming
from vrz_cli.usd.humanoid import Site, write_humanoid_skeleton
from vrz_cli.usd.integument import write_mannequin_layer
from vrz_cli.usd.stage import Asset, StageSettings


@dataclass(frozen=True)
class HanimSkeletonOptions:
    """``loa``: level of articulation 0–4. ``skin``: the mannequin's skinning
    mode (:data:`vrz_cli.core.mannequin.SKIN_MODES`), or None for no
    mannequin. ``force`` replaces an existing output folder.
    ``time_codes_per_second`` is the stage's time base.
    """

    loa: int = 1
    skin: str | None = DEFAULT_SKIN_MODE
    force: bool = False
    time_codes_per_second: float = 60.0


@dataclass(frozen=True)
class HanimSkeletonResult:
    """The written asset's root layer, its LOA and how many joints and sites it has."""

    asset_path: Path
    loa: int
    joints: int
    sites: int

    def summary_lines(self) -> list[str]:
        return [f"{self.asset_path}: H-Anim LOA-{self.loa}, {self.joints} joints, {self.sites} sites"]


def hanim_skeleton(output: str | os.PathLike, options: HanimSkeletonOptions = HanimSkeletonOptions()) -> HanimSkeletonResult:
    """Write the H-Anim reference skeleton of ``options.loa`` as the asset folder ``output``."""
    reference = hanim.reference_skeleton(options.loa)
    skeleton = reference.to_skeleton()
    sites = [
        Site(site.name, int(site.joint), np.asarray(site.offset, dtype=np.float64), hanim.USD_SITE_KINDS[site.kind])
        for site in reference.sites
    ]
    naming = Naming("hanim", tuple(skeleton.joint_names))
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=options.time_codes_per_second)
    folder = Path(output)
    with Asset.create(folder, settings, force=options.force) as asset:
        with asset.controller("skeleton") as controller:
            write_humanoid_skeleton(controller.stage, asset.default_prim.GetPath(), skeleton, naming, sites, loa=options.loa)
        if options.skin:
            tips = [(site.joint, site.offset) for site in sites if site.kind == "endEffector"]
            write_mannequin_layer(asset, skeleton, tips, options.skin)
    return HanimSkeletonResult(folder / f"{folder.name}.usda", int(options.loa), skeleton.joint_count, len(sites))

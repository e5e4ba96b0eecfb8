"""``vrz hanim skeleton``: an H-Anim reference humanoid as a layered asset.

The skeleton comes from :func:`vrz_cli.hanim.names.reference_skeleton` (metres, Y
up, facing +Z, the H-Anim default standing pose); joints are named with their
H-Anim names, so the HAnimHumanoidAPI names equal the joint names and the
LOA is the requested one. Sites from the tables become HAnimSite prims, and
the generated mannequin goes into the integument layer.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.hanim import names as hanim
from vrz_cli.core import quat
from vrz_cli.usd.humanoid import Naming, Site, apply_humanoid_api, write_sites
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.usd.stage import Asset, StageSettings
from vrz_cli.usd.skel import SKELETON_PRIM, write_skeleton


@dataclass(frozen=True)
class ReferenceOptions:
    loa: int = 1
    skin: str | None = "smooth"
    force: bool = False
    time_codes_per_second: float = 60.0


@dataclass(frozen=True)
class ReferenceResult:
    asset_path: Path
    joints: int
    sites: int


def reference_skeleton(loa: int) -> tuple[Skeleton, list[Site]]:
    """The H-Anim reference skeleton of an LOA as a :class:`Skeleton` plus its sites."""
    reference = hanim.reference_skeleton(loa)
    parents = np.asarray(reference.parents, dtype=np.int64)
    positions = np.asarray(reference.rest_positions, dtype=np.float64)
    translations = positions.copy()
    has_parent = parents >= 0
    translations[has_parent] = positions[has_parent] - positions[parents[has_parent]]
    skeleton = Skeleton(tuple(reference.joint_names), parents, translations, quat.identity((len(parents),)))
    sites = []
    for name, joint, offset in reference.sites:
        kind = hanim.USD_SITE_KINDS.get(hanim.site_kind(name) or "other", "landmark")
        sites.append(Site(name, int(joint), np.asarray(offset, dtype=np.float64), kind))
    return skeleton, sites


def write_reference_skeleton(output: str | os.PathLike, options: ReferenceOptions = ReferenceOptions()) -> ReferenceResult:
    skeleton, sites = reference_skeleton(options.loa)
    naming = Naming("hanim", tuple(skeleton.joint_names))
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=options.time_codes_per_second)
    folder = Path(output)
    with Asset.create(folder, settings, force=options.force) as asset:
        root_path = asset.default_prim.GetPath()
        skel_path = root_path.AppendChild(SKELETON_PRIM)
        with asset.controller("skeleton") as controller:
            skel = write_skeleton(controller.stage, skel_path, skeleton)
            apply_humanoid_api(skel.GetPrim(), naming, skeleton.source_names)
            skel.GetPrim().GetAttribute("hanim:loa").Set(int(options.loa))
            write_sites(controller.stage, root_path, skel_path, skeleton.joint_names, naming.segments(), sites)
        if options.skin:
            from vrz_cli.import_bvh import write_mannequin_layer

            tips = [(site.joint, site.offset) for site in sites if site.kind == "endEffector"]
            write_mannequin_layer(asset, skeleton, tips, options.skin)
    return ReferenceResult(folder / f"{folder.name}.usda", skeleton.joint_count, len(sites))

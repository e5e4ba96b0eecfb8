"""H-Anim annotation of a skeleton in USD: HAnimHumanoidAPI and HAnimSite prims.

Shared by every step that creates a skeleton layer (BVH import, character
import, the H-Anim reference skeleton). Sites are stored under
``/<Root>/Sites`` with joint-local offsets in stage units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pxr import Gf, Sdf, UsdGeom, Vt

from vrz_cli import hanim
from vrz_cli.core.names import first_claims, unique_names, valid_identifier
from vrz_cli.errors import BadDataError
from vrz_cli.usd.schemas import HANIM_HUMANOID_API, HANIM_SITE
from vrz_cli.usd.skel import SKELETON_PRIM, write_skeleton


@dataclass(frozen=True)
class Site:
    """A site bound to joint ``joint`` (index) at ``offset`` in that joint's frame."""

    name: str
    joint: int
    offset: np.ndarray
    kind: str = "endEffector"


@dataclass(frozen=True)
class Naming:
    """H-Anim names of a skeleton: convention, per-joint names ("" when unmapped)."""

    convention: str
    hanim_joints: tuple[str, ...]

    def segments(self) -> tuple[str, ...]:
        return tuple(hanim.segment_for_joint(name) or "" if name else "" for name in self.hanim_joints)

    def level_of_articulation(self) -> int:
        """The highest LOA whose joints are all present, or -1."""
        present = set(self.hanim_joints)
        level = -1
        for loa in range(5):
            if set(hanim.joint_names(loa)) <= present:
                level = loa
            else:
                break
        return level


def resolve_naming(source_names, *, convention: str | None = None, mapping_file=None) -> Naming:
    """H-Anim names for ``source_names`` from a mapping file, a named preset or detection."""
    if mapping_file is not None:
        mapping = hanim.load_mapping_file(mapping_file)
        name = "custom"
    elif convention and convention != "auto":
        mapping = hanim.preset(convention)
        name = convention
    else:
        detected, _score = hanim.detect_convention(list(source_names))
        if detected is None:
            return Naming("", first_claims(hanim.canonical_joint_name(n) or "" for n in source_names))
        mapping = hanim.PRESETS[detected]
        name = detected
    return Naming(name, tuple(hanim.map_joint_names(list(source_names), mapping)))


def site_names_for_tips(joint_names, hanim_joints, tip_parents) -> list[str]:
    """H-Anim ``_tip`` site names for end sites, unique and valid identifiers."""
    bases = []
    for parent in tip_parents:
        hanim_name = hanim_joints[parent]
        bases.append(valid_identifier(hanim.end_effector_site(hanim_name) if hanim_name else f"{joint_names[parent]}_tip"))
    return unique_names(bases)


def apply_humanoid_api(skel_prim, naming: Naming, source_names) -> None:
    """Apply HAnimHumanoidAPI to a Skeleton prim and author its names."""
    if not skel_prim.ApplyAPI(HANIM_HUMANOID_API):
        raise BadDataError("could not apply HAnimHumanoidAPI", where=str(skel_prim.GetPath()))
    skel_prim.GetAttribute("hanim:version").Set(hanim.HANIM_VERSION)
    skel_prim.GetAttribute("hanim:loa").Set(naming.level_of_articulation())
    skel_prim.GetAttribute("hanim:convention").Set(naming.convention)
    skel_prim.GetAttribute("hanim:joints").Set(Vt.TokenArray(list(naming.hanim_joints)))
    skel_prim.GetAttribute("hanim:segments").Set(Vt.TokenArray(list(naming.segments())))
    skel_prim.GetAttribute("hanim:sourceJointNames").Set(Vt.StringArray(list(source_names)))


def write_sites(stage, root_path, skel_path, joint_names, hanim_segments, sites) -> None:
    """Define HAnimSite prims under ``<root>/Sites``."""
    scope = UsdGeom.Scope.Define(stage, root_path.AppendChild("Sites"))
    for site in sites:
        prim = stage.DefinePrim(scope.GetPath().AppendChild(site.name), HANIM_SITE)
        prim.GetAttribute("hanim:siteKind").Set(site.kind)
        prim.GetAttribute("hanim:joint").Set(joint_names[site.joint])
        prim.GetAttribute("hanim:segment").Set(hanim_segments[site.joint] or "")
        offset = Gf.Vec3f(*(float(v) for v in site.offset))
        prim.GetAttribute("hanim:offset").Set(offset)
        prim.GetRelationship("hanim:skeleton").SetTargets([Sdf.Path(skel_path)])


def write_humanoid_skeleton(stage, root_path, skeleton, naming: Naming, sites, *, loa: int | None = None):
    """Define ``<root>/Skel`` from ``skeleton`` with its H-Anim names and sites; returns the UsdSkel.Skeleton.

    ``naming`` gives the HAnimHumanoidAPI names, ``sites`` (:class:`Site`)
    become HAnimSite prims under ``<root>/Sites``. ``loa`` overrides the level
    of articulation the names imply (the LOA-4 foot renames make an LOA-4
    skeleton miss LOA-3 names, so a reference skeleton states its own).
    """
    skel_path = root_path.AppendChild(SKELETON_PRIM)
    skel = write_skeleton(stage, skel_path, skeleton)
    apply_humanoid_api(skel.GetPrim(), naming, skeleton.source_names)
    if loa is not None:
        skel.GetPrim().GetAttribute("hanim:loa").Set(int(loa))
    write_sites(stage, root_path, skel_path, skeleton.joint_names, naming.segments(), sites)
    return skel

"""H-Anim annotation of a skeleton in USD: HAnimHumanoidAPI and HAnimSite prims.

Shared by every step that creates a skeleton layer (BVH import, character
import, the H-Anim reference skeleton). Sites are stored under
``/<Root>/Sites`` with joint-local offsets in stage units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, Vt

from vrz_cli import hanim
from vrz_cli.errors import BadDataError
from vrz_cli.hanim.naming import Naming
from vrz_cli.usd.schemas import HANIM_HUMANOID_API, HANIM_SITE
from vrz_cli.usd.skel import SKELETON_PRIM, write_skeleton


@dataclass(frozen=True, eq=False)
class Site:
    """A site bound to joint ``joint`` (index) at ``offset`` in that joint's frame."""

    name: str
    joint: int
    offset: np.ndarray
    kind: str = "endEffector"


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
    sites = list(sites)
    if not sites:
        return
    # Defining prims one by one through the stage recomposes the growing Sites
    # scope after each (quadratic: 8,000 sites took 25 s); the same specs
    # authored in one Sdf change block take linear time.
    definition = Usd.SchemaRegistry().FindConcretePrimDefinition(HANIM_SITE)
    edit_target = stage.GetEditTarget()
    layer = edit_target.GetLayer()
    skeleton_target = edit_target.MapToSpecPath(Sdf.Path(skel_path))
    with Sdf.ChangeBlock():
        for site in sites:
            spec = Sdf.CreatePrimInLayer(layer, edit_target.MapToSpecPath(scope.GetPath().AppendChild(site.name)))
            spec.specifier = Sdf.SpecifierDef
            spec.typeName = HANIM_SITE
            values = (
                ("hanim:siteKind", site.kind),
                ("hanim:joint", joint_names[site.joint]),
                ("hanim:segment", hanim_segments[site.joint] or ""),
                ("hanim:offset", Gf.Vec3f(*(float(v) for v in site.offset))),
            )
            for name, value in values:
                attribute = definition.GetAttributeDefinition(name)
                Sdf.AttributeSpec(spec, name, attribute.GetTypeName(), attribute.GetVariability()).default = value
            relationship = Sdf.RelationshipSpec(spec, "hanim:skeleton", False)
            relationship.targetPathList.explicitItems = [skeleton_target]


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

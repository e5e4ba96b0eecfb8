"""What an asset holds, read from its composed stage: layers, skeletons, clips, meshes, sites, muscles, speech, graphs.

The summary is a plain dict of JSON values. Times are time codes (frames);
``seconds`` divide by ``timeCodesPerSecond``; lengths are in stage units.

Reading is defensive: :meth:`~vrz_cli.usd.stage.Asset.open` opens the root
layer and each sublayer on its own first, so a truncated or garbage layer is
one :class:`~vrz_cli.errors.BadDataError` naming that layer instead of USD's
multi-line C++ text, and :func:`~vrz_cli.usd.layer_files.quiet_usd` keeps USD's own
diagnostics off stderr (they go to the debug log).
"""

from __future__ import annotations

import logging
import os

from pxr import Tf, UsdGeom, UsdSkel

from vrz_cli.core.mesh import uv_name
from vrz_cli.errors import BadDataError
from vrz_cli.usd.schemas import ACTION_LINE, HANIM_HUMANOID_API, HANIM_SITE, MOTION_GRAPH, SPEECH, VISEME_SET_API
from vrz_cli.usd.layer_files import printable_path, quiet_usd, tf_message
from vrz_cli.usd.stage import Asset

logger = logging.getLogger(__name__)


def open_asset(path: str | os.PathLike) -> Asset:
    """Open an asset for reading (see :meth:`vrz_cli.usd.stage.Asset.open`, which checks every layer first)."""
    return Asset.open(path)


def asset_summary(path: str | os.PathLike) -> dict:
    """The summary dict of the asset at ``path`` (see :mod:`vrz_cli.info`); prim paths are stage paths.

    Raises :class:`~vrz_cli.errors.BadDataError` for an asset USD cannot read (see :func:`open_asset`).
    """
    asset = open_asset(path)
    try:
        with quiet_usd():
            return _summary(asset)
    except Tf.ErrorException as error:
        raise BadDataError(f"cannot read the asset: {tf_message(error)}", where=printable_path(asset.root_path)) from None


def _summary(asset: Asset) -> dict:
    stage = asset.stage
    summary: dict = {
        "asset": asset.root_path.name,
        "defaultPrim": str(asset.default_prim.GetPath()) if asset.default_prim else None,
        "upAxis": str(UsdGeom.GetStageUpAxis(stage)),
        "metersPerUnit": UsdGeom.GetStageMetersPerUnit(stage),
        "timeCodesPerSecond": stage.GetTimeCodesPerSecond(),
        "startTimeCode": stage.GetStartTimeCode(),
        "endTimeCode": stage.GetEndTimeCode(),
        "layers": [],
        "skeletons": [],
        "clips": [],
        "meshes": [],
        "sites": [],
        "muscles": [],
        "speech": [],
        "graphs": [],
    }
    for entity in asset.entities():
        layer = asset.layer(entity)
        prim_count = 0

        def count(spec_path):
            nonlocal prim_count
            if spec_path.IsPrimPath():
                prim_count += 1

        layer.Traverse(layer.pseudoRoot.path, count)
        file_path = asset.layer_path(entity)
        summary["layers"].append({
            "entity": entity,
            "file": file_path.name,
            "bytes": file_path.stat().st_size if file_path.is_file() else None,
            "prims": prim_count,
        })
    fps = stage.GetTimeCodesPerSecond() or 1.0
    for prim in stage.Traverse():
        relative = str(prim.GetPath())
        if prim.IsA(UsdSkel.Skeleton):
            joints = list(UsdSkel.Skeleton(prim).GetJointsAttr().Get() or [])
            entry = {"path": relative, "joints": len(joints)}
            if prim.HasAPI(HANIM_HUMANOID_API):
                names = list(prim.GetAttribute("hanim:joints").Get() or [])
                entry.update(
                    hanimConvention=prim.GetAttribute("hanim:convention").Get() or "",
                    hanimLoa=prim.GetAttribute("hanim:loa").Get(),
                    hanimMapped=sum(1 for name in names if name),
                )
            animation_source = UsdSkel.BindingAPI(prim).GetAnimationSourceRel()
            targets = animation_source.GetTargets() if animation_source else []
            entry["animationSource"] = str(targets[0]) if targets else None
            summary["skeletons"].append(entry)
        elif prim.IsA(UsdSkel.Animation):
            animation = UsdSkel.Animation(prim)
            times = sorted(set(animation.GetRotationsAttr().GetTimeSamples()) | set(animation.GetTranslationsAttr().GetTimeSamples()))
            blend_shapes = list(animation.GetBlendShapesAttr().Get() or [])
            summary["clips"].append({
                "path": relative,
                "name": prim.GetName(),
                "joints": len(animation.GetJointsAttr().Get() or []),
                "frames": len(times),
                "start": times[0] if times else None,
                "end": times[-1] if times else None,
                "seconds": (times[-1] - times[0] + 1) / fps if times else 0.0,
                "blendShapes": len(blend_shapes),
                "source": prim.GetCustomDataByKey("vrz:source"),
            })
        elif prim.IsA(UsdGeom.Mesh):
            mesh = UsdGeom.Mesh(prim)
            binding = UsdSkel.BindingAPI(prim)
            blend_shapes = list(binding.GetBlendShapesAttr().Get() or []) if prim.HasAPI(UsdSkel.BindingAPI) else []
            counts = mesh.GetFaceVertexCountsAttr().Get() or []
            entry = {
                "path": relative,
                "points": len(mesh.GetPointsAttr().Get() or []),
                "faces": len(counts),
                "skinned": bool(prim.HasAPI(UsdSkel.BindingAPI) and binding.GetJointIndicesPrimvar().HasAuthoredValue()),
                "blendShapes": blend_shapes,
                "uvs": bool(UsdGeom.PrimvarsAPI(mesh).HasPrimvar(uv_name(0))),
                "mannequin": prim.GetCustomDataByKey("vrz:mannequin"),
            }
            if prim.HasAPI(VISEME_SET_API):
                entry["visemeSet"] = prim.GetAttribute("viseme:set").Get()
                entry["visemes"] = sorted(set(prim.GetAttribute("viseme:names").Get() or []))
            thumbnail = prim.GetCustomDataByKey("vrz:thumbnail")
            if thumbnail:
                entry["thumbnail"] = thumbnail
            summary["meshes"].append(entry)
        elif prim.GetTypeName() == HANIM_SITE:
            summary["sites"].append({"name": prim.GetName(), "joint": prim.GetAttribute("hanim:joint").Get(),
                                     "kind": prim.GetAttribute("hanim:siteKind").Get()})
        elif prim.GetTypeName() == ACTION_LINE:
            from vrz_cli.usd.muscle_bake import muscle_outputs

            # restLength in stage units, force range in N over the baked samples (None before vrz bake-muscles).
            summary["muscles"].append({"path": relative, "name": prim.GetName(), "shape": prim.GetAttribute("muscle:shape").Get(),
                                       **muscle_outputs(prim)})
        elif prim.GetTypeName() == SPEECH:
            summary["speech"].append({"path": relative, "text": prim.GetAttribute("speech:text").Get(),
                                      "engine": prim.GetAttribute("speech:engine").Get()})
        elif prim.GetTypeName() == MOTION_GRAPH:
            summary["graphs"].append({"path": relative,
                                      "nodes": len(prim.GetAttribute("graph:nodeClips").Get() or []),
                                      "edges": len(prim.GetAttribute("graph:edgeSources").Get() or [])})
    return summary

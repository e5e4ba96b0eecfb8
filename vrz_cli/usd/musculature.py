"""Static muscle definitions in USD: attachment sites, ActionLine and WrapObject prims, and reading them back.

Layout under the default prim (authored in the musculature layer)::

    /<Root>/Musculature                 Scope; vrz:coordinates (JSON, see below)
        Attachments/<point>_pt          HAnimSite, siteKind muscleAttachment
        ActionLines/<muscle>            ActionLine: origin, viaPoints, insertion
        WrapObjects/<object>            WrapObject

Lengths are written in stage units (``metersPerUnit``) and read back in
metres; :func:`read_musculature` returns the
:class:`~vrz_cli.core.muscle_path.Musculature` of an asset, with path points
bound to the skeleton joints their sites name (``hanim:joint``).

``vrz:coordinates`` on the Musculature scope is a JSON list of the source
model's coordinates that conditional and moving points read
(:class:`~vrz_cli.core.muscle_path.Coordinate` fields; ranges in radians or
metres, axes unit vectors, frames row-major 3×3).
"""

from __future__ import annotations

import json
from dataclasses import asdict

from pxr import Gf, Sdf, UsdGeom, Vt

from vrz_cli.core import osim_functions
from vrz_cli.core.muscle_path import (ActionLineModel, Coordinate, MusclePathError, Musculature, PathPoint, PathWrap,
                                      WrapObject)
from vrz_cli.core.names import make_identifier
from vrz_cli.errors import BadDataError
from vrz_cli.usd.schemas import ACTION_LINE, HANIM_SITE, WRAP_OBJECT

MUSCULATURE_PRIM = "Musculature"
ATTACHMENTS = "Attachments"
ACTION_LINES = "ActionLines"
WRAP_OBJECTS = "WrapObjects"
COORDINATES_ATTRIBUTE = "vrz:coordinates"


def _prim_name(name: str, suffix: str = "") -> str:
    return make_identifier(f"{name}{suffix}", "m_")


def _unique(name: str, taken: set) -> str:
    candidate, number = name, 2
    while candidate in taken:
        candidate, number = f"{name}_{number}", number + 1
    taken.add(candidate)
    return candidate


def write_musculature(stage, root_path, skel_path, musculature: Musculature, *, meters_per_unit: float = 1.0,
                      hanim_segments: dict | None = None) -> dict[str, Sdf.Path]:
    """Define the prims of ``musculature`` under ``<root>/Musculature`` at the stage's edit target.

    ``skel_path`` is the Skeleton the sites and wrap objects bind to;
    ``hanim_segments`` maps joint names to H-Anim segment names for
    ``hanim:segment``. Returns the ActionLine path of each muscle by name.
    """
    scale = 1.0 / float(meters_per_unit)
    hanim_segments = hanim_segments or {}
    root_path = Sdf.Path(str(root_path))
    scope = UsdGeom.Scope.Define(stage, root_path.AppendChild(MUSCULATURE_PRIM))
    attachments = UsdGeom.Scope.Define(stage, scope.GetPath().AppendChild(ATTACHMENTS)).GetPath()
    lines_scope = UsdGeom.Scope.Define(stage, scope.GetPath().AppendChild(ACTION_LINES)).GetPath()
    if musculature.coordinates:
        scope.GetPrim().CreateAttribute(COORDINATES_ATTRIBUTE, Sdf.ValueTypeNames.String, custom=True,
                                        variability=Sdf.VariabilityUniform).Set(
            json.dumps([asdict(c) for c in musculature.coordinates]))
    skeleton_target = [Sdf.Path(str(skel_path))]
    wrap_paths = {}
    if musculature.wrap_objects:
        wraps_scope = UsdGeom.Scope.Define(stage, scope.GetPath().AppendChild(WRAP_OBJECTS)).GetPath()
        taken: set = set()
        for wrap in musculature.wrap_objects:
            prim = stage.DefinePrim(wraps_scope.AppendChild(_unique(_prim_name(wrap.name), taken)), WRAP_OBJECT)
            wrap_paths[wrap.name] = prim.GetPath()
            prim.SetCustomDataByKey("vrz:sourceName", wrap.name)
            values = {
                "muscle:wrapKind": wrap.kind, "hanim:joint": wrap.segment,
                "muscle:translation": Gf.Vec3d(*(v * scale for v in wrap.translation)),
                "muscle:rotation": Gf.Vec3d(*wrap.rotation),
                "muscle:radius": wrap.radius * scale, "muscle:length": wrap.length * scale,
                "muscle:dimensions": Gf.Vec3d(*(v * scale for v in wrap.dimensions)),
                "muscle:innerRadius": wrap.inner_radius * scale, "muscle:outerRadius": wrap.outer_radius * scale,
                "muscle:quadrant": wrap.quadrant, "muscle:active": bool(wrap.active),
            }
            for name, value in values.items():
                prim.GetAttribute(name).Set(value)
            prim.GetRelationship("hanim:skeleton").SetTargets(skeleton_target)
    site_names: set = set()
    line_names: set = set()
    paths = {}
    for line in musculature.action_lines:
        site_paths = []
        for point in line.points:
            name = _unique(_prim_name(point.name, "" if point.name.endswith("_pt") else "_pt"), site_names)
            prim = stage.DefinePrim(attachments.AppendChild(name), HANIM_SITE)
            site_paths.append(prim.GetPath())
            prim.SetCustomDataByKey("vrz:sourceName", point.name)
            prim.GetAttribute("hanim:siteKind").Set("muscleAttachment")
            prim.GetAttribute("hanim:joint").Set(point.segment)
            prim.GetAttribute("hanim:segment").Set(hanim_segments.get(point.segment, ""))
            prim.GetAttribute("hanim:offset").Set(Gf.Vec3f(*(v * scale for v in point.location)))
            prim.GetRelationship("hanim:skeleton").SetTargets(skeleton_target)
            if point.kind != "fixed":
                prim.GetAttribute("muscle:pointKind").Set(point.kind)
            if point.kind == "conditional":
                prim.GetAttribute("muscle:coordinate").Set(point.coordinate)
                prim.GetAttribute("muscle:activeRange").Set(Gf.Vec2d(*point.active_range))
            elif point.kind == "moving":
                prim.GetAttribute("muscle:movingCoordinates").Set(Vt.TokenArray(list(point.moving_coordinates)))
                # the functions give metres; scaled into stage units on the way out, back on the way in
                functions = [osim_functions.to_dict(osim_functions.Function("multiplier", scale=scale, inner=f))
                             if scale != 1.0 else osim_functions.to_dict(f) for f in point.moving_functions]
                prim.GetAttribute("muscle:movingFunctions").Set(json.dumps(functions))
        prim = stage.DefinePrim(lines_scope.AppendChild(_unique(_prim_name(line.name), line_names)), ACTION_LINE)
        paths[line.name] = prim.GetPath()
        prim.SetCustomDataByKey("vrz:sourceName", line.name)
        prim.GetRelationship("muscle:origin").SetTargets([site_paths[0]])
        prim.GetRelationship("muscle:viaPoints").SetTargets(site_paths[1:-1])
        prim.GetRelationship("muscle:insertion").SetTargets([site_paths[-1]])
        values = {
            "muscle:maxIsometricForce": line.max_isometric_force,
            "muscle:optimalFiberLength": line.optimal_fiber_length * scale,
            "muscle:tendonSlackLength": line.tendon_slack_length * scale,
            "muscle:pennationAngle": line.pennation_angle,
            "muscle:model": line.muscle_type,
        }
        if line.rest_length is not None:
            values["muscle:restLength"] = line.rest_length * scale
        for name, value in values.items():
            prim.GetAttribute(name).Set(value)
        if line.wraps:
            prim.GetRelationship("muscle:wrapObjects").SetTargets([wrap_paths[w.wrap_object] for w in line.wraps])
            prim.GetAttribute("muscle:wrapMethods").Set(Vt.TokenArray([w.method for w in line.wraps]))
            prim.GetAttribute("muscle:wrapRanges").Set(Vt.Vec2iArray([Gf.Vec2i(*w.range) for w in line.wraps]))
    return paths


# --------------------------------------------------------------------------- reading


def find_action_lines(stage) -> list:
    """Every ActionLine prim of the stage, in traversal order."""
    return [prim for prim in stage.Traverse() if prim.GetTypeName() == ACTION_LINE]


def _source_name(prim) -> str:
    name = prim.GetCustomDataByKey("vrz:sourceName")
    return str(name) if name else prim.GetName()


def _authored(prim, name: str, default=None):
    attribute = prim.GetAttribute(name)
    if not attribute or not attribute.HasAuthoredValue():
        return default
    return attribute.Get()


def _read_point(site, meters: float, where: str) -> PathPoint:
    if site.GetTypeName() != HANIM_SITE:
        raise BadDataError(f"{where} targets {str(site.GetPath())!r}, which is not an HAnimSite")
    joint = site.GetAttribute("hanim:joint").Get() or ""
    offset = tuple(float(v) * meters for v in (site.GetAttribute("hanim:offset").Get() or (0.0, 0.0, 0.0)))
    kind = site.GetAttribute("muscle:pointKind").Get() or "fixed"
    name = _source_name(site)
    try:
        if kind == "conditional":
            low, high = site.GetAttribute("muscle:activeRange").Get()
            return PathPoint(name, str(joint), offset, "conditional",
                             coordinate=str(site.GetAttribute("muscle:coordinate").Get() or ""),
                             active_range=(float(low), float(high)))
        if kind == "moving":
            coordinates = tuple(str(c) for c in (site.GetAttribute("muscle:movingCoordinates").Get() or ()))
            data = json.loads(site.GetAttribute("muscle:movingFunctions").Get() or "[]")
            functions = [osim_functions.from_dict(item) for item in data] if isinstance(data, list) else []
            if meters != 1.0:
                functions = [osim_functions.Function("multiplier", scale=meters, inner=f) for f in functions]
            return PathPoint(name, str(joint), offset, "moving", moving_coordinates=coordinates,
                             moving_functions=tuple(functions))
        return PathPoint(name, str(joint), offset)
    except (ValueError, TypeError) as error:
        raise BadDataError(f"{where}: site {str(site.GetPath())!r}: {error}") from None


def read_musculature(stage, joint_names, *, meters_per_unit: float | None = None) -> Musculature:
    """The :class:`Musculature` of every ActionLine on ``stage`` over the skeleton joints ``joint_names``.

    Lengths come back in metres. A site bound to a joint the skeleton lacks, a
    missing origin or insertion, or a malformed moving-point function is a
    :class:`BadDataError` naming the muscle.
    """
    meters = float(meters_per_unit if meters_per_unit is not None else UsdGeom.GetStageMetersPerUnit(stage))
    lines = []
    wraps: dict[str, WrapObject] = {}
    for prim in find_action_lines(stage):
        name = _source_name(prim)
        where = f"muscle {name!r}"
        targets = []
        for relationship, required in (("muscle:origin", True), ("muscle:viaPoints", False), ("muscle:insertion", True)):
            found = prim.GetRelationship(relationship).GetTargets() if prim.GetRelationship(relationship) else []
            if required and len(found) != 1:
                raise BadDataError(f"{where}: {relationship} must target one HAnimSite, it targets {len(found)}",
                                   where=str(prim.GetPath()))
            targets.extend(found)
        points = []
        for target in targets:
            site = stage.GetPrimAtPath(target)
            if not site:
                raise BadDataError(f"{where}: site {str(target)!r} does not exist", where=str(prim.GetPath()))
            points.append(_read_point(site, meters, where))
        path_wraps = []
        wrap_targets = prim.GetRelationship("muscle:wrapObjects").GetTargets() if prim.GetRelationship("muscle:wrapObjects") else []
        methods = list(_authored(prim, "muscle:wrapMethods", []) or [])
        ranges = list(_authored(prim, "muscle:wrapRanges", []) or [])
        for index, target in enumerate(wrap_targets):
            wrap_prim = stage.GetPrimAtPath(target)
            if not wrap_prim or wrap_prim.GetTypeName() != WRAP_OBJECT:
                raise BadDataError(f"{where}: muscle:wrapObjects targets {str(target)!r}, which is not a WrapObject",
                                   where=str(prim.GetPath()))
            wrap = _read_wrap(wrap_prim, meters)
            wraps.setdefault(wrap.name, wrap)
            method = str(methods[index]) if index < len(methods) else "hybrid"
            span = tuple(int(v) for v in ranges[index]) if index < len(ranges) else (-1, -1)
            path_wraps.append(PathWrap(wrap.name, method, span))
        rest = _authored(prim, "muscle:restLength")
        try:
            lines.append(ActionLineModel(
                name, tuple(points),
                max_isometric_force=float(_authored(prim, "muscle:maxIsometricForce", 0.0)),
                optimal_fiber_length=float(_authored(prim, "muscle:optimalFiberLength", 0.0)) * meters,
                tendon_slack_length=float(_authored(prim, "muscle:tendonSlackLength", 0.0)) * meters,
                rest_length=None if rest is None or rest <= 0 else float(rest) * meters,
                wraps=tuple(path_wraps),
                pennation_angle=float(_authored(prim, "muscle:pennationAngle", 0.0)),
                muscle_type=str(_authored(prim, "muscle:model", "") or "")))
        except MusclePathError as error:
            raise BadDataError(str(error), where=str(prim.GetPath())) from None
    coordinates = _read_coordinates(stage)
    try:
        return Musculature(tuple(str(n) for n in joint_names), tuple(lines), tuple(wraps.values()), coordinates)
    except MusclePathError as error:
        raise BadDataError(str(error)) from None


def _read_wrap(prim, meters: float) -> WrapObject:
    def value(name, default=0.0):
        got = prim.GetAttribute(name).Get()
        return default if got is None else got

    try:
        return WrapObject(
            _source_name(prim), str(value("hanim:joint", "")), str(value("muscle:wrapKind", "cylinder")),
            translation=tuple(float(v) * meters for v in value("muscle:translation", (0, 0, 0))),
            rotation=tuple(float(v) for v in value("muscle:rotation", (0, 0, 0))),
            radius=float(value("muscle:radius")) * meters, length=float(value("muscle:length")) * meters,
            dimensions=tuple(float(v) * meters for v in value("muscle:dimensions", (0, 0, 0))),
            inner_radius=float(value("muscle:innerRadius")) * meters,
            outer_radius=float(value("muscle:outerRadius")) * meters,
            quadrant=str(value("muscle:quadrant", "all")), active=bool(value("muscle:active", True)))
    except MusclePathError as error:
        raise BadDataError(str(error), where=str(prim.GetPath())) from None


def _read_coordinates(stage) -> tuple[Coordinate, ...]:
    default = stage.GetDefaultPrim()
    scope = default.GetChild(MUSCULATURE_PRIM) if default else None
    attribute = scope.GetAttribute(COORDINATES_ATTRIBUTE) if scope else None
    text = attribute.Get() if attribute else None
    if not text:
        return ()
    try:
        items = json.loads(text)
        return tuple(Coordinate(**{key: tuple(v) if isinstance(v, list) else v for key, v in item.items()})
                     for item in items)
    except (ValueError, TypeError) as error:
        raise BadDataError(f"{COORDINATES_ATTRIBUTE} of {str(scope.GetPath())!r} is not a list of coordinates: {error}") from None


def musculature_summary(stage) -> list[tuple[str, int, float]]:
    """(name, path point count, max isometric force N) of each ActionLine, for listings."""
    rows = []
    for prim in find_action_lines(stage):
        via = prim.GetRelationship("muscle:viaPoints").GetTargets() if prim.GetRelationship("muscle:viaPoints") else []
        rows.append((_source_name(prim), 2 + len(via), float(_authored(prim, "muscle:maxIsometricForce", 0.0))))
    return rows


__all__ = ["MUSCULATURE_PRIM", "write_musculature", "read_musculature", "find_action_lines", "musculature_summary",
           ]

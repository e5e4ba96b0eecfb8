"""``vrz validate``: USD's own validators, vrz's schema checks and the Khronos glTF-Validator.

Every check collects findings; none stops at the first. A finding prints as
``path: severity: message`` where path is a file, ``file#/json/pointer`` or
``file:/Prim/Path``.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.hanim import names as hanim
from vrz_cli.errors import VrzError
from vrz_cli.usd.schemas import ACTION_LINE, HANIM_HUMANOID_API, HANIM_SITE, MOTION_GRAPH, SPEECH, missing_schema_types
from vrz_cli.usd.stage import ENTITIES, Asset

logger = logging.getLogger(__name__)

SEVERITIES = ("error", "warning", "info")
_GLTF_SUFFIXES = {".glb", ".gltf", ".vrm"}
_USD_SUFFIXES = {".usd", ".usda", ".usdc", ".usdz"}


@dataclass(frozen=True)
class Finding:
    path: str
    severity: str
    message: str
    check: str = ""

    def __str__(self) -> str:
        return f"{self.path}: {self.severity}: {self.message}"

    def to_dict(self) -> dict:
        return {"path": self.path, "severity": self.severity, "message": self.message, "check": self.check}


class _Collector:
    def __init__(self, base: str) -> None:
        self.base = base
        self.findings: list[Finding] = []

    def add(self, where: str | None, severity: str, message: str, check: str) -> None:
        path = self.base if not where else f"{self.base}:{where}"
        self.findings.append(Finding(path, severity, message, check))


def validate_path(path: str | os.PathLike) -> list[Finding]:
    """Validate an asset folder, a USD file or a glTF/GLB/VRM file."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_file() and suffix in _GLTF_SUFFIXES:
        return validate_gltf_file(path)
    if path.is_dir() or suffix in _USD_SUFFIXES:
        return validate_usd(path)
    return [Finding(str(path), "error", f"unsupported file type {suffix!r} (expected an asset, USD or glTF)", "input")]


# -- glTF ------------------------------------------------------------------------
def validate_gltf_file(path: Path) -> list[Finding]:
    from vrz_cli.io.gltf.validator import validate_gltf

    try:
        report = validate_gltf(path)
    except VrzError as error:
        return [Finding(str(path), "error", str(error), "gltf-validator")]
    findings = []
    for message in report.messages:
        severity = message.severity if message.severity in ("error", "warning") else "info"
        where = f"{path}#{message.pointer}" if message.pointer else str(path)
        findings.append(Finding(where, severity, f"{message.code}: {message.message}", "gltf-validator"))
    return findings


# -- USD ---------------------------------------------------------------------------
def validate_usd(path: Path) -> list[Finding]:
    try:
        asset = Asset.open(path)
    except VrzError as error:
        return [Finding(str(path), "error", error.message, "open")]
    collector = _Collector(str(asset.root_path))
    for name in missing_schema_types():
        collector.add(None, "error", f"schema {name!r} is not registered with USD", "schemas")
    _check_layout(asset, collector)
    _run_usd_validators(asset.stage, collector)
    _check_schemas(asset.stage, collector)
    return collector.findings


def _check_layout(asset: Asset, collector: _Collector) -> None:
    from pxr import UsdGeom, UsdSkel

    stage = asset.stage
    root_layer = stage.GetRootLayer()
    default_prim = stage.GetDefaultPrim()
    if not default_prim:
        collector.add(None, "error", "root layer has no defaultPrim", "layout")
    elif not default_prim.IsA(UsdSkel.Root):
        collector.add(str(default_prim.GetPath()), "error", f"defaultPrim is a {default_prim.GetTypeName()!r}, not a SkelRoot", "layout")
    for key in (UsdGeom.Tokens.upAxis, UsdGeom.Tokens.metersPerUnit):
        if not root_layer.pseudoRoot.HasInfo(key):
            collector.add(None, "error", f"stage metadata {key!r} is not authored", "layout")
    entities = asset.entities()
    missing = [entity for entity in ENTITIES if entity not in entities]
    if missing:
        collector.add(None, "warning", f"asset has no layer for {', '.join(missing)}", "layout")
    for entity in entities:
        if not asset.layer_path(entity).is_file():
            collector.add(None, "error", f"sublayer {entity!r} is missing on disk", "layout")


def _run_usd_validators(stage, collector: _Collector) -> None:
    from pxr import UsdValidation

    registry = UsdValidation.ValidationRegistry()
    validators = [v for v in registry.GetOrLoadAllValidators() if not v.GetMetadata().name.startswith("usdUtilsValidators:Usdz")]
    context = UsdValidation.ValidationContext(validators)
    for error in context.Validate(stage):
        error_type = error.GetType()
        severity = {
            UsdValidation.ValidationErrorType.Error: "error",
            UsdValidation.ValidationErrorType.Warn: "warning",
        }.get(error_type, "info")
        where = None
        sites = error.GetSites()
        if sites:
            site = sites[0]
            if site.IsPrim() or site.IsProperty():
                where = str((site.GetProperty() if site.IsProperty() else site.GetPrim()).GetPath())
        validator = error.GetValidator()
        name = validator.GetMetadata().name if validator else "usd"
        collector.add(where, severity, f"{name}: {error.GetMessage()}", "usd-validation")


def _check_schemas(stage, collector: _Collector) -> None:
    from pxr import UsdSkel

    skeleton_joints: dict[str, list[str]] = {}
    for prim in stage.Traverse():
        if prim.IsA(UsdSkel.Skeleton):
            joints = [str(token) for token in (UsdSkel.Skeleton(prim).GetJointsAttr().Get() or [])]
            skeleton_joints[str(prim.GetPath())] = joints
            _check_humanoid(prim, joints, collector)
    for prim in stage.Traverse():
        type_name = prim.GetTypeName()
        if type_name == HANIM_SITE:
            _check_site(prim, skeleton_joints, collector)
        elif type_name == ACTION_LINE:
            _check_action_line(prim, collector)
        elif type_name == SPEECH:
            _check_speech(prim, collector)
        elif type_name == MOTION_GRAPH:
            _check_motion_graph(prim, collector)
        elif prim.HasAPI(UsdSkel.BindingAPI) and prim.GetTypeName() == "Mesh":
            _check_skin(prim, skeleton_joints, collector)


def _check_humanoid(prim, joints: list[str], collector: _Collector) -> None:
    where = str(prim.GetPath())
    if not prim.HasAPI(HANIM_HUMANOID_API):
        collector.add(where, "info", "skeleton has no HAnimHumanoidAPI (no H-Anim names)", "hanim")
        return
    names = list(prim.GetAttribute("hanim:joints").Get() or [])
    if names and len(names) != len(joints):
        collector.add(where, "error", f"hanim:joints has {len(names)} entries for {len(joints)} joints", "hanim")
    unknown = [name for name in names if name and not hanim.is_known_joint(name)]
    for name in unknown:
        collector.add(where, "error", f"unknown H-Anim joint name {name!r}", "hanim")
    mapped = [name for name in names if name]
    duplicates = sorted({name for name in mapped if mapped.count(name) > 1})
    for name in duplicates:
        collector.add(where, "error", f"H-Anim joint {name!r} is claimed by several joints", "hanim")
    loa = prim.GetAttribute("hanim:loa").Get()
    if loa is not None and not -1 <= int(loa) <= 4:
        collector.add(where, "error", f"hanim:loa must be -1…4, got {loa!r}", "hanim")
    for attribute_name in ("hanim:segments", "hanim:sourceJointNames", "hanim:lowerLimits", "hanim:upperLimits", "hanim:stiffness"):
        value = prim.GetAttribute(attribute_name).Get() if prim.GetAttribute(attribute_name) else None
        if value is not None and len(value) not in (0, len(joints)):
            collector.add(where, "error", f"{attribute_name} has {len(value)} entries for {len(joints)} joints", "hanim")


def _check_site(prim, skeleton_joints: dict[str, list[str]], collector: _Collector) -> None:
    where = str(prim.GetPath())
    name = prim.GetName()
    if not any(name.endswith(suffix) or f"{suffix}_" in name for suffix in ("_tip", "_view", "_pt")) and not hanim.is_known_site(name):
        collector.add(where, "warning", f"site name {name!r} has no H-Anim suffix (_tip, _view, _pt)", "hanim-site")
    targets = prim.GetRelationship("hanim:skeleton").GetTargets() if prim.GetRelationship("hanim:skeleton") else []
    joint = prim.GetAttribute("hanim:joint").Get()
    if not targets:
        collector.add(where, "error", "site is not bound to a skeleton (hanim:skeleton)", "hanim-site")
        return
    joints = skeleton_joints.get(str(targets[0]))
    if joints is None:
        collector.add(where, "error", f"hanim:skeleton targets {str(targets[0])!r}, which is not a Skeleton", "hanim-site")
        return
    leaf_names = {token.rsplit("/", 1)[-1] for token in joints} | set(joints)
    if not joint or joint not in leaf_names:
        collector.add(where, "error", f"site is bound to joint {joint!r}, which the skeleton does not have", "hanim-site")


def _check_action_line(prim, collector: _Collector) -> None:
    where = str(prim.GetPath())
    stage = prim.GetStage()
    for relationship in ("muscle:origin", "muscle:insertion", "muscle:viaPoints"):
        targets = prim.GetRelationship(relationship).GetTargets()
        if relationship != "muscle:viaPoints" and len(targets) != 1:
            collector.add(where, "error", f"{relationship} must target one site, targets {len(targets)}", "action-line")
        for target in targets:
            site = stage.GetPrimAtPath(target)
            if not site or site.GetTypeName() != HANIM_SITE:
                collector.add(where, "error", f"{relationship} targets {str(target)!r}, which is not an HAnimSite", "action-line")


def _check_speech(prim, collector: _Collector) -> None:
    where = str(prim.GetPath())
    phones = list(prim.GetAttribute("speech:phones").Get() or [])
    starts = np.array(prim.GetAttribute("speech:phoneStartTimes").Get() or [], dtype=np.float64)
    ends = np.array(prim.GetAttribute("speech:phoneEndTimes").Get() or [], dtype=np.float64)
    if not (len(phones) == len(starts) == len(ends)):
        collector.add(where, "error", f"phones/start/end times have {len(phones)}/{len(starts)}/{len(ends)} entries", "speech")
        return
    if np.any(ends < starts):
        collector.add(where, "error", f"phone {int(np.argmax(ends < starts))} ends before it starts", "speech")
    if len(starts) > 1 and (np.any(np.diff(starts) < 0) or np.any(starts[1:] < ends[:-1] - 1e-9)):
        collector.add(where, "error", "phone times are not monotonic", "speech")
    visemes = prim.GetAttribute("speech:visemes").Get()
    if visemes is not None and len(visemes) not in (0, len(phones)):
        collector.add(where, "error", f"speech:visemes has {len(visemes)} entries for {len(phones)} phones", "speech")


def _check_motion_graph(prim, collector: _Collector) -> None:
    where = str(prim.GetPath())

    def values(name):
        attribute = prim.GetAttribute(name)
        return list(attribute.Get() or []) if attribute else []

    node_clips, node_frames = values("graph:nodeClips"), values("graph:nodeFrames")
    if len(node_clips) != len(node_frames):
        collector.add(where, "error", "graph:nodeClips and graph:nodeFrames differ in length", "motion-graph")
    edge_arrays = {name: values(name) for name in ("graph:edgeSources", "graph:edgeTargets", "graph:edgeKinds", "graph:edgeCosts", "graph:edgeDurations")}
    lengths = {len(array) for array in edge_arrays.values()}
    if len(lengths) > 1:
        collector.add(where, "error", f"edge arrays differ in length: {sorted(lengths)}", "motion-graph")
    for name in ("graph:edgeSources", "graph:edgeTargets"):
        bad = [index for index in edge_arrays[name] if not 0 <= index < len(node_clips)]
        if bad:
            collector.add(where, "error", f"{name} refers to missing node {bad[0]!r}", "motion-graph")
    clip_count = len(prim.GetRelationship("graph:clips").GetTargets()) if prim.GetRelationship("graph:clips") else 0
    bad_clips = [clip for clip in node_clips if not 0 <= clip < clip_count]
    if bad_clips:
        collector.add(where, "error", f"graph:nodeClips refers to missing clip {bad_clips[0]!r}", "motion-graph")


def _check_skin(prim, skeleton_joints: dict[str, list[str]], collector: _Collector) -> None:
    from pxr import UsdSkel

    where = str(prim.GetPath())
    binding = UsdSkel.BindingAPI(prim)
    targets = binding.GetSkeletonRel().GetTargets() if binding.GetSkeletonRel() else []
    indices_primvar, weights_primvar = binding.GetJointIndicesPrimvar(), binding.GetJointWeightsPrimvar()
    if not indices_primvar or not weights_primvar or not indices_primvar.HasAuthoredValue():
        return
    joint_count = len(binding.GetJointsAttr().Get() or []) or len(skeleton_joints.get(str(targets[0]), []) if targets else [])
    indices = np.array(indices_primvar.Get(), dtype=np.int64)
    weights = np.array(weights_primvar.Get(), dtype=np.float64)
    if joint_count and len(indices) and (indices.min() < 0 or indices.max() >= joint_count):
        collector.add(where, "error", f"jointIndices out of range 0…{joint_count - 1}", "skin")
    element_size = indices_primvar.GetElementSize() or 1
    if len(weights) % element_size == 0 and len(weights):
        sums = weights.reshape(-1, element_size).sum(axis=1)
        worst = float(np.max(np.abs(sums - 1.0)))
        if worst > 1e-3:
            collector.add(where, "error", f"joint weights do not sum to 1 (worst {worst:.3g} off)", "skin")

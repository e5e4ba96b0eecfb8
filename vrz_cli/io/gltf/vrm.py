"""VRM avatars: the humanoid bone map (VRM 0.x ``VRM``, VRM 1.0 ``VRMC_vrm``), expressions and viseme mappings.

Bone names are VRM's (``hips``, ``leftUpperArm`` …); the H-Anim presets
``vrm0`` and ``vrm`` map them. Expression weights are 0…1 (VRM 0.x stores
percentages, converted here).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vrz_cli.errors import ParseError
from vrz_cli.io.gltf.fields import json_object
from vrz_cli.io.gltf.read import GltfDocument, json_pointer

__all__ = ["VisemeMapping", "check_humanoid_hierarchy", "viseme_mapping", "vrm_expressions", "vrm_humanoid"]


_VRM_REQUIRED_BONES = {
    0: ("hips", "spine", "chest", "neck", "head", "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm",
        "rightLowerArm", "rightHand", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg", "rightLowerLeg",
        "rightFoot"),
    1: ("hips", "spine", "head", "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm", "rightLowerArm",
        "rightHand", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg", "rightLowerLeg", "rightFoot"),
}


@dataclass(frozen=True)
class VisemeMapping:
    """A VisemeSetAPI mapping: parallel viseme ``names``, blend-shape ``targets``, ``weights``."""

    vocabulary: str
    source: str
    names: tuple[str, ...]
    targets: tuple[str, ...]
    weights: tuple[float, ...]


def vrm_humanoid(doc: GltfDocument, node_count: int) -> tuple[int | None, dict[int, str]]:
    """``(vrm_version, {node: bone})`` from ``VRM.humanoid`` (0.x) or ``VRMC_vrm.humanoid`` (1.0)."""
    source = doc.source
    extensions = doc.json.get("extensions") or {}
    if not isinstance(extensions, dict):
        return None, {}
    if "VRMC_vrm" in extensions:
        version, base = 1, ("extensions", "VRMC_vrm", "humanoid", "humanBones")
        humanoid = json_object(extensions["VRMC_vrm"], json_pointer(source, *base[:2])).get("humanoid")
    elif "VRM" in extensions:
        version, base = 0, ("extensions", "VRM", "humanoid", "humanBones")
        humanoid = json_object(extensions["VRM"], json_pointer(source, *base[:2])).get("humanoid")
    else:
        return None, {}
    if not isinstance(humanoid, dict) or "humanBones" not in humanoid:
        raise ParseError("broken VRM humanoid map: no humanBones", where=json_pointer(source, *base[:3]))
    bones = humanoid["humanBones"]
    entries: list[tuple[str, Any, tuple]] = []
    if version == 1:
        if not isinstance(bones, dict):
            raise ParseError("broken VRM humanoid map: VRMC_vrm humanBones must be an object", where=json_pointer(source, *base))
        for bone, entry in bones.items():
            node = entry.get("node") if isinstance(entry, dict) else None
            entries.append((bone, node, (*base, bone, "node")))
    else:
        if not isinstance(bones, list):
            raise ParseError("broken VRM humanoid map: VRM humanBones must be an array", where=json_pointer(source, *base))
        for position, entry in enumerate(bones):
            bone = entry.get("bone") if isinstance(entry, dict) else None
            node = entry.get("node") if isinstance(entry, dict) else None
            if not isinstance(bone, str):
                raise ParseError(f"broken VRM humanoid map: bone name {bone!r}", where=json_pointer(source, *base, position, "bone"))
            entries.append((bone, node, (*base, position, "node")))
    from vrz_cli import hanim

    known = set(hanim.PRESETS["vrm" if version == 1 else "vrm0"].joints)
    bone_of_node: dict[int, str] = {}
    node_of_bone: dict[str, int] = {}
    for bone, node, pointer in entries:
        where = json_pointer(source, *pointer)
        if bone not in known:
            raise ParseError(f"broken VRM humanoid map: unknown bone {bone!r}", where=where)
        if isinstance(node, bool) or not isinstance(node, int) or not 0 <= node < node_count:
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} refers to node {node!r} ({node_count} nodes)", where=where)
        if bone in node_of_bone:
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} is listed twice", where=where)
        if node in bone_of_node:
            raise ParseError(f"broken VRM humanoid map: node {node} is both {bone_of_node[node]!r} and {bone!r}", where=where)
        bone_of_node[node] = bone
        node_of_bone[bone] = node
    missing = [bone for bone in _VRM_REQUIRED_BONES[version] if bone not in node_of_bone]
    if missing:
        raise ParseError(f"broken VRM humanoid map: required bones missing: {', '.join(missing)}", where=json_pointer(source, *base))
    return version, bone_of_node


def check_humanoid_hierarchy(doc: GltfDocument, bone_of_node: dict[int, str], parents: np.ndarray, version: int) -> None:
    """Every humanoid bone but the hips must lie below the hips node."""
    hips = next(node for node, bone in bone_of_node.items() if bone == "hips")
    for node, bone in bone_of_node.items():
        if node == hips:
            continue
        ancestor = parents[node]
        while ancestor >= 0 and ancestor != hips:
            ancestor = parents[ancestor]
        if ancestor != hips:
            base = ("extensions", "VRMC_vrm" if version == 1 else "VRM", "humanoid", "humanBones")
            raise ParseError(f"broken VRM humanoid map: bone {bone!r} (node {node}) is not below the hips (node {hips})",
                             where=json_pointer(doc.source, *base))


def _as_list(value: Any) -> list:
    return value if isinstance(value, list) else []


def _as_dict(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _bind_weight(value: Any, default: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return default
    return float(value)


def vrm_expressions(doc: GltfDocument, mesh_of_gltf_mesh: dict[int, list[int]], mesh_of_node: dict[int, int],
                     tokens: list[list[str]]) -> dict[int, dict[str, list[tuple[str, float]]]]:
    """VRM expressions per character mesh: ``{mesh: {expression: [(token, weight 0…1)]}}`` (also empty ones).

    Expressions are optional metadata: malformed entries are skipped, not fatal.
    """
    extensions = _as_dict(doc.json.get("extensions"))
    result: dict[int, dict[str, list[tuple[str, float]]]] = {}
    expressions: list[tuple[str, list[tuple[list[int], int, float]]]] = []
    if isinstance(extensions.get("VRMC_vrm"), dict):
        table = _as_dict(extensions["VRMC_vrm"].get("expressions"))
        for group in ("preset", "custom"):
            for name, expression in _as_dict(table.get(group)).items():
                binds = []
                for bind in _as_list(_as_dict(expression).get("morphTargetBinds")):
                    bind = _as_dict(bind)
                    node, index = bind.get("node"), bind.get("index")
                    if isinstance(node, int) and isinstance(index, int) and not isinstance(node, bool):
                        meshes = [mesh_of_node[node]] if node in mesh_of_node else []
                        binds.append((meshes, index, _bind_weight(bind.get("weight"), 1.0)))
                expressions.append((str(name), binds))
    elif isinstance(extensions.get("VRM"), dict):
        master = _as_dict(extensions["VRM"].get("blendShapeMaster"))
        for group in _as_list(master.get("blendShapeGroups")):
            group = _as_dict(group)
            preset = group.get("presetName")
            name = preset if isinstance(preset, str) and preset and preset != "unknown" else group.get("name")
            if not isinstance(name, str) or not name:
                continue
            binds = []
            for bind in _as_list(group.get("binds")):
                bind = _as_dict(bind)
                mesh, index = bind.get("mesh"), bind.get("index")
                if isinstance(mesh, int) and isinstance(index, int) and not isinstance(mesh, bool):
                    # VRM 0.x weights are percentages.
                    binds.append((mesh_of_gltf_mesh.get(mesh, []), index, _bind_weight(bind.get("weight"), 100.0) / 100.0))
            expressions.append((name, binds))
    for name, binds in expressions:
        for meshes, target, weight in binds:
            for mesh in meshes:
                if 0 <= target < len(tokens[mesh]):
                    result.setdefault(mesh, {}).setdefault(name, []).append((tokens[mesh][target], weight))
    if expressions:
        for mesh in range(len(tokens)):
            if tokens[mesh]:
                table = result.setdefault(mesh, {})
                for name, _ in expressions:
                    table.setdefault(name, [])
    return result


def viseme_mapping(source_names: Sequence[str], tokens: Sequence[str], expressions: Mapping[str, list[tuple[str, float]]]) -> VisemeMapping | None:
    """The 15-viseme mapping of one mesh, from its target names or its VRM expressions."""
    from vrz_cli.speech.character_visemes import character_viseme_mapping

    found = character_viseme_mapping(tokens, source_names=source_names, expressions=expressions)
    entries = [(viseme, token, weight) for viseme, pairs in found.mapping.items() for token, weight in pairs]
    if found.convention == "none" or not entries:
        return None
    names, targets, weights = zip(*entries)
    return VisemeMapping("oculus15", found.convention, tuple(names), tuple(targets), tuple(weights))

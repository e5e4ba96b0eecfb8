"""The motion-graph steps ``build-graph``, ``synth`` and ``graph-eval``.

This is the asset edge of :mod:`vrz_cli.graph.motion_graph` and
:mod:`vrz_cli.graph.search`:

* ``build-graph`` reads every SkelAnimation of one or more assets that share
  one skeleton, writes a new asset (the first input's skeleton and
  integument, all clips in its motion layer) and stores the graph in its
  graph layer as a ``MotionGraph`` prim whose ``graph:clips`` relationship
  targets those SkelAnimations, in clip-index order.
* ``synth`` reads that prim back (no rebuild: nodes, edges, alignments and
  foot pins are all stored), answers a navigation, pose or style query and
  writes a copy of the asset with the synthesised SkelAnimation added to
  its motion layer and bound to the skeleton.
* ``graph-eval`` navigates from the origin to a grid of goals and writes
  heat maps, a mean-error-vs-edges sweep and a Markdown + JSON report.

Conventions: Y up, metres, seconds; quaternions x, y, z, w (w last); a clip's
frame ``f`` is its time code ``f`` at the asset's ``timeCodesPerSecond``.
Headings are radians about +Y in the library (the CLI takes degrees). The
humanoid starts with the start node's root at the origin, heading 0.
"""

from __future__ import annotations

import contextlib
import fnmatch
import json
import logging
import math
import os
import time
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.graph import motion_graph as mg
from vrz_cli.graph import search
from vrz_cli.io.atomic import write_bytes, write_text
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.export_bvh import animation_in_skeleton_order, find_skeleton_prim
from vrz_cli.usd.schemas import MOTION_GRAPH
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.usd.stage import ENTITIES, USDC_THRESHOLD, Asset, StageSettings, make_identifier
from vrz_cli.usd.skel import MOTION_SCOPE, read_animation, read_skeleton, write_animation

logger = logging.getLogger(__name__)

GRAPH_PRIM = "MotionGraph"
"""Name of the MotionGraph prim under the asset's default prim."""

SEARCH_OPTIONS = {"nodes_per_cell": 4}
"""Search settings of ``synth`` and ``graph-eval``.

Four nodes per (cell, heading) bin instead of the library's two: nodes of a
dense graph lie a few centimetres apart, and with two the start bin fills
before the search has left it.
"""

STRATEGY_SWEEPS = {
    "S0+SC": ("threshold factor", (0.6, 0.8, 1.0, 1.4, 2.0)),
    "SR+SC": ("edge budget", (25, 50, 100, 200, 400)),
    "SD+SC": ("representatives", ((2, 1), (4, 2), (8, 2), (16, 4), (32, 4))),
}
"""Graph sizes ``graph-eval`` builds per strategy: θ as a multiple of the stored one, SR's edge budget, SD's representatives."""

_HANIM_ROLES = {
    "l_hip": "hip", "r_hip": "hip", "l_knee": "knee", "r_knee": "knee",
    "l_shoulder": "shoulder", "r_shoulder": "shoulder", "l_elbow": "elbow", "r_elbow": "elbow",
}


# ---------------------------------------------------------------------------
# Clips from assets


@dataclass(frozen=True, eq=False)
class SkeletonInfo:
    """The skeleton of an asset as a motion graph needs it.

    ``feet`` and ``toes`` are (left, right) joint indices found by the
    H-Anim names on the Skeleton (``hanim:joints``); ``toes`` may be None.
    """

    prim_path: str
    skeleton: Skeleton
    hanim_names: tuple[str, ...]
    root_joint: int
    feet: tuple[int, int]
    toes: tuple[int, int] | None


def skeleton_info(asset: Asset) -> SkeletonInfo:
    """Skeleton, H-Anim names and feet of ``asset``; the stage must be Y up in metres."""
    from pxr import UsdGeom

    if str(UsdGeom.GetStageUpAxis(asset.stage)) != "Y" or abs(UsdGeom.GetStageMetersPerUnit(asset.stage) - 1.0) > 1e-9:
        raise UsageError("motion graphs need Y-up assets in metres (import with --up-axis Y)", where=asset.root_path)
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    attribute = skel_prim.GetAttribute("hanim:joints")
    names = tuple(str(name) for name in (attribute.Get() or [])) if attribute else ()
    if len(names) != skeleton.joint_count:
        names = ("",) * skeleton.joint_count

    def find(name: str) -> int:
        return names.index(name) if name in names else -1

    feet = (find("l_talocrural"), find("r_talocrural"))
    if min(feet) < 0:
        raise BadDataError("cannot tell the feet: the skeleton names no H-Anim l_talocrural and r_talocrural joints "
                           "(import with a naming --convention or --map)", where=str(skel_prim.GetPath()))
    toes = (find("l_metatarsophalangeal"), find("r_metatarsophalangeal"))
    return SkeletonInfo(
        prim_path=str(skel_prim.GetPath()), skeleton=skeleton, hanim_names=names,
        root_joint=int(np.flatnonzero(skeleton.parents < 0)[0]), feet=feet, toes=toes if min(toes) >= 0 else None,
    )


def posture_weights(info: SkeletonInfo) -> np.ndarray:
    """(J,) posture-distance weights from the H-Anim names, summing to 1 (:data:`vrz_cli.graph.motion_graph.ROLE_WEIGHTS`).

    The root weighs its tilt (``pelvis``); hips, knees, shoulders and elbows
    their role's weight each; ``spine`` is shared out over the ``vl*``/``vt*``
    vertebrae. Other joints get zero.
    """
    weights = np.zeros(info.skeleton.joint_count)
    weights[info.root_joint] += mg.ROLE_WEIGHTS["pelvis"]
    for index, name in enumerate(info.hanim_names):
        role = _HANIM_ROLES.get(name)
        if role is not None:
            weights[index] += mg.ROLE_WEIGHTS[role]
    spine = [index for index, name in enumerate(info.hanim_names) if name.startswith(("vl", "vt"))]
    if spine:
        weights[spine] += mg.ROLE_WEIGHTS["spine"] / len(spine)
    return weights / weights.sum()


def _same_skeleton(first: SkeletonInfo, other: SkeletonInfo) -> str | None:
    """Why ``other`` differs from ``first``, or None."""
    a, b = first.skeleton, other.skeleton
    if a.joint_paths() != b.joint_paths():
        return f"{b.joint_count} joints named {list(b.joint_names[:3])!r}… against {a.joint_count} named {list(a.joint_names[:3])!r}…"
    deviation = float(np.max(np.abs(a.rest_translations - b.rest_translations), initial=0.0))
    if deviation > 1e-3 * max(a.height(), 1e-9):
        return f"bone offsets differ by up to {deviation:.4g} m"
    return None


def calibration_frames(local_rotations: np.ndarray) -> int:
    """1 when frame 0 is a calibration pose (CMU's T-pose) the motion jumps out of, else 0.

    The largest joint rotation between frames 0 and 1 is compared with the
    largest between later neighbours: captured motion moves a few degrees a
    frame, a calibration frame tens of degrees in one step.
    """
    if local_rotations.shape[0] < 4:
        return 0
    steps = np.abs(np.einsum("fjc,fjc->fj", local_rotations[1:], local_rotations[:-1]))
    angles = 2.0 * np.arccos(np.minimum(steps, 1.0)).max(axis=1)
    typical = float(np.median(angles[1:]))
    return int(angles[0] > max(math.radians(20.0), 10.0 * typical))


@dataclass(frozen=True, eq=False)
class _SourceClip:
    name: str
    label: str
    local_translations: np.ndarray
    local_rotations: np.ndarray
    dropped_frames: int


def _asset_clips(asset: Asset, info: SkeletonInfo, rate: float) -> list[tuple[object, np.ndarray, np.ndarray, int]]:
    """(prim, translations, rotations, dropped calibration frames) of every SkelAnimation, resampled to ``rate``."""
    from pxr import UsdSkel

    from vrz_cli.retarget import resample

    prims = [prim for prim in asset.stage.Traverse() if prim.IsA(UsdSkel.Animation)]
    if not prims:
        raise BadDataError("asset has no clips (SkelAnimation prims)", where=asset.root_path)
    clips = []
    for prim in prims:
        translations, rotations = animation_in_skeleton_order(read_animation(prim), info.skeleton.joint_paths(), info.skeleton)
        dropped = calibration_frames(rotations)
        translations, rotations = resample(translations[dropped:], rotations[dropped:], asset.time_codes_per_second, rate)
        clips.append((prim, translations, rotations, dropped))
    return clips


def clip_from_prim(prim, info: SkeletonInfo, frames_per_second: float) -> mg.Clip:
    """A :class:`vrz_cli.graph.motion_graph.Clip` of a SkelAnimation, one frame per time code; its label from ``vrz:label``."""
    translations, rotations = animation_in_skeleton_order(read_animation(prim), info.skeleton.joint_paths(), info.skeleton)
    label_attribute = prim.GetAttribute("vrz:label")
    label = str(label_attribute.Get()) if label_attribute and label_attribute.HasAuthoredValue() else prim.GetName()
    return mg.Clip(
        name=prim.GetName(), parents=info.skeleton.parents, local_translations=translations, local_rotations=rotations,
        frames_per_second=frames_per_second, root_joint=info.root_joint, foot_joints=info.feet, toe_joints=info.toes,
        label=label, joint_names=tuple(info.skeleton.source_names),
    )


def _label_for(names: Sequence[str], labels: Sequence[tuple[str, str]], used: set[int]) -> str | None:
    for position, (pattern, label) in enumerate(labels):
        if any(fnmatch.fnmatchcase(name, pattern) for name in names):
            used.add(position)
            return label
    return None


# ---------------------------------------------------------------------------
# Layers


def copy_entity(source: Asset, target: Asset, entity: str, controller=None) -> bool:
    """Copy ``source``'s ``entity`` layer content under its default prim to ``target``'s default prim.

    Paths inside the copied prims (skin bindings, graph clips) are remapped to
    the new default prim. With ``controller`` (already open on ``entity``)
    the copy joins its edits; otherwise the layer is written through a
    controller of its own. Returns False when there was nothing to copy.
    """
    from pxr import Sdf

    if entity not in source.entities():
        return False
    source_layer = source.layer(entity)
    source_root = source.default_prim.GetPath()
    if not source_layer.GetPrimAtPath(source_root):
        return False

    def copy(layer) -> None:
        if not Sdf.CopySpec(source_layer, source_root, layer, target.default_prim.GetPath()):
            raise BadDataError(f"cannot copy the {entity!r} layer", where=source.layer_path(entity))

    if controller is not None:
        copy(controller.layer)
    else:
        with target.controller(entity) as own:
            copy(own.layer)
    return True


def _uniform_attribute(prim, name: str, type_name: str, value, *, custom: bool = False) -> None:
    from pxr import Sdf

    prim.CreateAttribute(name, Sdf.ValueTypeNames.Find(type_name), custom=custom, variability=Sdf.VariabilityUniform).Set(value)


def write_graph_prim(stage, path, graph: mg.MotionGraph, clip_paths: Sequence) -> object:
    """Define the ``MotionGraph`` prim at ``path``: every array of :meth:`MotionGraph.to_arrays` plus the posture weights.

    ``clip_paths`` are the SkelAnimation paths in clip-index order. The
    construction summary (candidates per strategy, merged duplicates, what
    pruning removed) goes into ``customData`` under ``vrz:construction``.
    """
    from pxr import Sdf, Vt

    prim = stage.DefinePrim(path, MOTION_GRAPH)
    prim.CreateRelationship("graph:clips", custom=False).SetTargets([Sdf.Path(str(clip)) for clip in clip_paths])
    arrays = graph.to_arrays()
    for key in ("nodeClips", "nodeFrames", "edgeSources", "edgeTargets", "edgePinFeet", "edgePinJoints"):
        _uniform_attribute(prim, f"graph:{key}", "int[]", Vt.IntArray.FromNumpy(np.ascontiguousarray(arrays[key], dtype=np.int32)))
    for key in ("edgeCosts", "edgeDurations", "edgeBlendWindows", "edgePinDurations"):
        _uniform_attribute(prim, f"graph:{key}", "float[]", Vt.FloatArray.FromNumpy(np.ascontiguousarray(arrays[key], dtype=np.float32)))
    for key in ("edgeKinds", "edgeLabels", "strategies", "edgeStrategies"):
        _uniform_attribute(prim, f"graph:{key}", "token[]", Vt.TokenArray([str(value) for value in arrays[key]]))
    _uniform_attribute(prim, "graph:edgeAlignments", "double3[]",
                       Vt.Vec3dArray.FromNumpy(np.ascontiguousarray(arrays["edgeAlignments"], dtype=np.float64).reshape(-1, 3)))
    _uniform_attribute(prim, "graph:threshold", "float", float(arrays["threshold"]))
    _uniform_attribute(prim, "graph:blendDuration", "float", float(arrays["blendDuration"]))
    _uniform_attribute(prim, "graph:seed", "int", int(arrays["seed"]))
    _uniform_attribute(prim, "graph:maxEdges", "int", int(arrays["maxEdges"]))
    parameters = graph.parameters
    _uniform_attribute(prim, "graph:jointWeights", "double[]",
                       Vt.DoubleArray.FromNumpy(np.ascontiguousarray(parameters["joint_weights"], dtype=np.float64)))
    _uniform_attribute(prim, "graph:velocityWeight", "double", float(parameters["velocity_weight"]))
    _uniform_attribute(prim, "graph:analysisRate", "double", float(parameters["analysis_rate"]))
    construction = {"candidates": {name: int(count) for name, count in parameters.get("candidates", {}).items()},
                    "merged": int(parameters.get("merged", 0))}
    if graph.pruned is not None:
        construction["pruned"] = {
            "components": graph.pruned.components, "removedNodes": graph.pruned.removed_nodes,
            "removedEdges": graph.pruned.removed_edges, "removedTransitions": graph.pruned.removed_transitions,
            "removedClipSeconds": float(graph.pruned.removed_clip_seconds),
            "clipsWithoutNodes": ", ".join(graph.pruned.clips_without_nodes),
        }
    prim.SetCustomDataByKey("vrz:construction", construction)
    return prim


@dataclass(frozen=True, eq=False)
class LoadedGraph:
    """A motion graph read back from an asset: the graph, its prim path, the clips' prim paths and the skeleton."""

    graph: mg.MotionGraph
    prim_path: str
    clip_paths: tuple[str, ...]
    info: SkeletonInfo


def read_motion_graph(asset: Asset) -> LoadedGraph:
    """The first ``MotionGraph`` prim of ``asset`` as a :class:`vrz_cli.graph.motion_graph.MotionGraph`, without rebuilding it."""
    prims = [prim for prim in asset.stage.Traverse() if prim.GetTypeName() == MOTION_GRAPH]
    if not prims:
        raise BadDataError("asset has no MotionGraph prim (make one with `vrz build-graph`)", where=asset.root_path)
    prim = prims[0]
    where = str(prim.GetPath())
    info = skeleton_info(asset)
    clip_paths = prim.GetRelationship("graph:clips").GetTargets() if prim.GetRelationship("graph:clips") else []
    if not clip_paths:
        raise BadDataError("graph:clips targets no SkelAnimation", where=where)
    clips = []
    for clip_path in clip_paths:
        clip_prim = asset.stage.GetPrimAtPath(clip_path)
        if not clip_prim:
            raise BadDataError(f"graph:clips targets {str(clip_path)!r}, which does not exist", where=where)
        clips.append(clip_from_prim(clip_prim, info, asset.time_codes_per_second))

    def value(name: str):
        attribute = prim.GetAttribute(f"graph:{name}")
        return attribute.Get() if attribute and attribute.HasAuthoredValue() else None

    arrays: dict[str, object] = {}
    for key in ("nodeClips", "nodeFrames", "edgeSources", "edgeTargets", "edgeKinds", "edgeCosts", "edgeDurations",
                "edgeBlendWindows"):
        stored = value(key)
        if stored is None:
            raise BadDataError(f"graph:{key} is missing", where=where)
        arrays[key] = np.array(stored)
    for key in ("edgeLabels", "strategies", "edgePinFeet", "edgePinJoints", "edgePinDurations", "edgeStrategies"):
        stored = value(key)
        if stored is not None:
            arrays[key] = np.array(stored)
    alignments = value("edgeAlignments")
    if alignments is not None:
        arrays["edgeAlignments"] = np.array(alignments, dtype=np.float64).reshape(-1, 3)
    edge_count = len(arrays["edgeSources"])
    for key, stored in arrays.items():
        if key.startswith("edge") and len(stored) != edge_count:
            raise BadDataError(f"graph:{key} has {len(stored)} entries for {edge_count} edges", where=where)
    parameters: dict[str, object] = {}
    for key, name in (("threshold", "threshold"), ("blendDuration", "blend_window"), ("seed", "seed"), ("maxEdges", "max_edges")):
        stored = value(key)
        if stored is not None:
            # float attributes: the decimal the user gave (0.3, not 0.30000001), so a rebuild samples the same grid.
            stored = float(f"{stored:.7g}") if key in ("threshold", "blendDuration") else int(stored)
            arrays[key] = stored
            parameters[name] = stored
    weights = value("jointWeights")
    if weights is not None and len(weights) == info.skeleton.joint_count:
        parameters["joint_weights"] = tuple(float(weight) for weight in weights)
    if value("velocityWeight") is not None:
        parameters["velocity_weight"] = float(value("velocityWeight"))
    if value("analysisRate"):
        parameters["analysis_rate"] = float(value("analysisRate"))
    graph = mg.MotionGraph.from_arrays(clips, arrays, parameters)
    return LoadedGraph(graph=graph, prim_path=where, clip_paths=tuple(str(path) for path in clip_paths), info=info)


def _check_output(output: Path, force: bool, inputs: Sequence[Path]) -> None:
    if output.name in ENTITIES:
        # The root layer <name>.usda would be the entity layer of the same name.
        raise UsageError(f"the output folder may not be named after a layer ({', '.join(ENTITIES)})", where=output)
    resolved = output.resolve()
    if any(resolved == Path(path).resolve() or resolved == Asset.resolve_root(path).parent.resolve() for path in inputs):
        raise UsageError("the output must be a new folder, not an input asset", where=output)
    if output.exists() and not force:
        raise UsageError("output exists (use --force to replace it)", where=output)


# ---------------------------------------------------------------------------
# build-graph


@dataclass(frozen=True)
class BuildGraphOptions:
    """Options of ``vrz build-graph``.

    ``strategy`` S0, SR or SD; ``cycle`` adds SC. ``max_edges`` is SR's
    transition budget. ``threshold`` is θ_max (radians of weighted joint
    rotation plus s/m × m/s of root velocity); ``blend_window`` Δt seconds.
    ``labels`` are (pattern, label) pairs matched (shell-style) against clip
    and asset names; clips without a match are labelled with their name.
    """

    strategy: str = "S0"
    cycle: bool = False
    max_edges: int | None = None
    threshold: float = mg.DEFAULT_THRESHOLD
    blend_window: float = mg.DEFAULT_BLEND_WINDOW
    seed: int = 0
    labels: tuple[tuple[str, str], ...] = ()
    force: bool = False


@dataclass(frozen=True)
class BuildGraphResult:
    asset_path: Path
    clips: tuple[str, ...]
    labels: tuple[str, ...]
    clip_seconds: float
    dropped_frames: tuple[int, ...]
    nodes: int
    edges: int
    transitions: int
    strategies: tuple[str, ...]
    candidates: dict
    merged: int
    pruned: mg.PruneReport | None
    build_seconds: float


def strategies_for(strategy: str, cycle: bool) -> tuple[str, ...]:
    name = str(strategy).upper()
    if name not in ("S0", "SR", "SD"):
        raise UsageError(f"--strategy must be S0, SR or SD, got {strategy!r}")
    return (name, "SC") if cycle else (name,)


def build_graph(inputs: Sequence[str | os.PathLike], output: str | os.PathLike,
                options: BuildGraphOptions = BuildGraphOptions()) -> BuildGraphResult:
    """Build a motion graph over every clip of ``inputs`` (one skeleton) into the new asset ``output``."""
    from pxr import Sdf, UsdGeom, UsdSkel

    if not inputs:
        raise UsageError("build-graph needs at least one input asset")
    strategies = strategies_for(options.strategy, options.cycle)
    if options.max_edges is not None and "SR" not in strategies:
        raise UsageError("--edges sets the budget of --strategy SR")
    output = Path(output)
    _check_output(output, options.force, [Path(path) for path in inputs])
    assets = [Asset.open(path) for path in inputs]
    infos = [skeleton_info(asset) for asset in assets]
    for asset, info in zip(assets[1:], infos[1:]):
        reason = _same_skeleton(infos[0], info)
        if reason:
            raise BadDataError(f"clips have different skeletons ({asset.name} against {assets[0].name}: {reason}); "
                               f"bring them onto one skeleton with `vrz retarget` first", where=asset.root_path)
    rate = assets[0].time_codes_per_second
    sources: list[_SourceClip] = []
    used_labels: set[int] = set()
    taken: set[str] = set()
    for asset, info in zip(assets, infos):
        for prim, translations, rotations, dropped in _asset_clips(asset, info, rate):
            name = prim.GetName()
            label = _label_for((name, asset.name), options.labels, used_labels) or name
            unique, number = name, 2
            while unique in taken:
                unique, number = f"{name}_{number}", number + 1
            taken.add(unique)
            if dropped:
                logger.debug("%s: frame 0 of clip %s is a calibration pose; left out", asset.root_path, name)
            sources.append(_SourceClip(unique, label, translations, rotations, dropped))
    unused = [pattern for position, (pattern, _) in enumerate(options.labels) if position not in used_labels]
    if unused:
        raise UsageError(f"--label {unused[0]!r} matches no clip or asset (clips: {', '.join(source.name for source in sources)})")
    samples = sum(source.local_rotations.shape[0] * source.local_rotations.shape[1] for source in sources)
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=rate,
                             motion_format="usdc" if samples > USDC_THRESHOLD else "usda")
    weights = posture_weights(infos[0])
    with Asset.create(output, settings, force=options.force) as asset:
        for entity in ("skeleton", "integument"):
            copy_entity(assets[0], asset, entity)
        root = asset.default_prim.GetPath()
        skel_path = Sdf.Path(infos[0].prim_path).ReplacePrefix(assets[0].default_prim.GetPath(), root)
        clip_paths = []
        with asset.controller("motion") as controller:
            stage = controller.stage
            UsdGeom.Scope.Define(stage, root.AppendChild(MOTION_SCOPE))
            joint_paths = infos[0].skeleton.joint_paths()
            for source in sources:
                clip_path = root.AppendChild(MOTION_SCOPE).AppendChild(make_identifier(source.name, "clip_"))
                animation = write_animation(stage, clip_path, joint_paths, source.local_translations, source.local_rotations)
                _uniform_attribute(animation.GetPrim(), "vrz:label", "token", source.label, custom=True)
                clip_paths.append(clip_path)
            skel_prim = stage.OverridePrim(skel_path)
            UsdSkel.BindingAPI.Apply(skel_prim)
            UsdSkel.BindingAPI(skel_prim).CreateAnimationSourceRel().SetTargets([clip_paths[0]])
        # The graph is built on the clips as stored (float32), so synth reads back exactly what was analysed.
        info = skeleton_info(asset)
        clips = [clip_from_prim(asset.stage.GetPrimAtPath(path), info, rate) for path in clip_paths]
        started = time.perf_counter()
        graph = mg.build_motion_graph(
            clips, strategies=strategies, threshold=float(options.threshold), blend_window=float(options.blend_window),
            seed=int(options.seed), max_edges=int(options.max_edges if options.max_edges is not None else 1000),
            joint_weights=weights,
        )
        build_seconds = time.perf_counter() - started
        logger.debug("motion graph built in %.3f s", build_seconds)
        with asset.controller("graph") as controller:
            write_graph_prim(controller.stage, root.AppendChild(GRAPH_PRIM), graph, clip_paths)
        asset.update_time_range(0, max(source.local_rotations.shape[0] for source in sources) - 1)
        asset_path = asset.root_path
    return BuildGraphResult(
        asset_path=output / asset_path.name,
        clips=tuple(path.name for path in clip_paths),
        labels=tuple(source.label for source in sources),
        clip_seconds=float(sum(clip.duration for clip in clips)),
        dropped_frames=tuple(source.dropped_frames for source in sources),
        nodes=graph.node_count, edges=graph.edge_count, transitions=graph.transition_count, strategies=strategies,
        candidates=dict(graph.parameters["candidates"]), merged=int(graph.parameters["merged"]), pruned=graph.pruned,
        build_seconds=build_seconds,
    )


# ---------------------------------------------------------------------------
# synth


@dataclass(frozen=True)
class SynthOptions:
    """Options of ``vrz synth``: exactly one of ``goal``, ``pose``, ``style``.

    ``goal`` (x, z) metres with optional ``goal_heading`` radians about +Y;
    ``pose`` "CLIP:FRAME" (clip name or index, native frame); ``style`` an
    edge label held for ``style_duration`` seconds. ``start`` is a node
    index or "CLIP:FRAME" (the nearest node of that clip; default node 0).
    ``xi`` weighs position against heading in Ξ_Δ; ``tolerance`` metres
    (and ``heading_tolerance`` radians) say when a goal is met. ``name`` is
    the new SkelAnimation's name.
    """

    goal: tuple[float, float] | None = None
    goal_heading: float | None = None
    pose: str | None = None
    style: str | None = None
    start: str | None = None
    xi: float = 0.8
    tolerance: float = 0.3
    heading_tolerance: float = math.radians(20.0)
    style_duration: float = 2.0
    name: str = "synth"
    force: bool = False


@dataclass(frozen=True)
class SynthResult:
    asset_path: Path
    animation_path: str
    query: str
    start_node: int
    frames: int
    frames_per_second: float
    duration: float
    edges: int
    transitions: int
    quality: float
    travel: float
    residual_error: float
    position_error: float
    reached: bool
    end: tuple[float, float, float]
    search_seconds: float


def _clip_index(graph: mg.MotionGraph, text: str) -> int:
    names = [clip.name for clip in graph.clips]
    if text in names:
        return names.index(text)
    try:
        index = int(text)
    except ValueError:
        raise UsageError(f"no clip {text!r} in the graph (clips: {', '.join(names)})") from None
    if not 0 <= index < len(names):
        raise UsageError(f"clip index {index!r} is outside 0…{len(names) - 1}")
    return index


def _clip_frame(graph: mg.MotionGraph, text: str, what: str) -> tuple[int, int]:
    clip_text, separator, frame_text = str(text).rpartition(":")
    if not separator:
        raise UsageError(f"{what} must be CLIP:FRAME, got {text!r}")
    clip = _clip_index(graph, clip_text)
    try:
        frame = int(frame_text)
    except ValueError:
        raise UsageError(f"{what} frame must be an integer, got {frame_text!r}") from None
    if not 0 <= frame < graph.clips[clip].frame_count:
        raise UsageError(f"{what} frame {frame!r} is outside clip {graph.clips[clip].name!r} (0…{graph.clips[clip].frame_count - 1})")
    return clip, frame


def start_node_for(graph: mg.MotionGraph, text: str | None) -> int:
    """Node index from ``--from``: an integer, or CLIP:FRAME (that clip's node nearest the frame)."""
    if text is None:
        return 0
    if ":" not in str(text):
        try:
            node = int(text)
        except ValueError:
            raise UsageError(f"--from must be a node index or CLIP:FRAME, got {text!r}") from None
        if not 0 <= node < graph.node_count:
            raise UsageError(f"--from node {node!r} is not a node of the graph (0…{graph.node_count - 1})")
        return node
    clip, frame = _clip_frame(graph, text, "--from")
    candidates = np.flatnonzero(graph.node_clips == clip)
    if candidates.size == 0:
        raise UsageError(f"clip {graph.clips[clip].name!r} has no nodes left after pruning")
    return int(candidates[np.argmin(np.abs(graph.node_frames[candidates] - frame))])


def _query(graph: mg.MotionGraph, options: SynthOptions):
    given = [options.goal is not None, options.pose is not None, options.style is not None]
    if sum(given) != 1:
        raise UsageError("give exactly one of --navigate, --pose and --style")
    if options.goal is not None:
        x, z = (float(value) for value in options.goal)
        if not (math.isfinite(x) and math.isfinite(z)):
            raise UsageError(f"--navigate needs finite coordinates, got {options.goal!r}")
        query = search.NavigationQuery(x, z, heading=options.goal_heading, tolerance=float(options.tolerance),
                                       heading_tolerance=float(options.heading_tolerance))
        heading = "" if options.goal_heading is None else f", heading {math.degrees(options.goal_heading):.4g}°"
        return query, f"navigate to ({x:g}, {z:g}){heading}"
    if options.pose is not None:
        clip, frame = _clip_frame(graph, options.pose, "--pose")
        return search.PoseQuery(clip, frame), f"pose {graph.clips[clip].name}:{frame}"
    labels = sorted(set(graph.edge_labels.tolist()) - {""})
    if options.style not in labels:
        raise UsageError(f"no edges labelled {options.style!r} (labels: {', '.join(labels)})")
    if not options.style_duration > 0.0:
        raise UsageError(f"--duration must be positive, got {options.style_duration!r}")
    return search.StyleQuery(options.style, float(options.style_duration)), f"style {options.style} for {options.style_duration:g} s"


def synth(graph_asset: str | os.PathLike, output: str | os.PathLike, options: SynthOptions = SynthOptions()) -> SynthResult:
    """Answer a query on the stored graph of ``graph_asset``; write ``output``, a copy with the new clip bound."""
    from pxr import Sdf, UsdGeom, UsdSkel

    output = Path(output)
    _check_output(output, options.force, [Path(graph_asset)])
    source = Asset.open(graph_asset)
    loaded = read_motion_graph(source)
    graph = loaded.graph
    query, description = _query(graph, options)
    start = start_node_for(graph, options.start)
    started = time.perf_counter()
    answer = search.synthesize(graph, query, start_node=start, xi=float(options.xi), **SEARCH_OPTIONS)
    search_seconds = time.perf_counter() - started
    logger.debug("query answered in %.4f s (%d passes, %d expansions)", search_seconds, answer.passes, answer.expansions)
    if not answer.reached:
        unit = {search.NavigationQuery: "m", search.StyleQuery: "s of the style missing"}.get(type(query), "(posture distance)")
        logger.warning("%s: goal not reached; the best path found leaves a residual error of %.4g %s",
                       description, answer.residual_error, unit)
    name = make_identifier(options.name, "clip_")
    if source.stage.GetPrimAtPath(source.default_prim.GetPath().AppendChild(MOTION_SCOPE).AppendChild(name)):
        raise UsageError(f"the asset has a clip named {name!r} already; choose another --name", where=graph_asset)
    translations, rotations = answer.local_translations, answer.local_rotations
    frames = int(translations.shape[0])
    samples = (sum(clip.frame_count for clip in graph.clips) + frames) * graph.clips[0].joint_count
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=source.time_codes_per_second,
                             motion_format="usdc" if samples > USDC_THRESHOLD else "usda")
    with Asset.create(output, settings, force=options.force) as asset:
        root = asset.default_prim.GetPath()
        for entity in ENTITIES:
            if entity != "motion":
                copy_entity(source, asset, entity)
        animation_path = root.AppendChild(MOTION_SCOPE).AppendChild(name)
        skel_path = Sdf.Path(loaded.info.prim_path).ReplacePrefix(source.default_prim.GetPath(), root)
        graph_path = Sdf.Path(loaded.prim_path).ReplacePrefix(source.default_prim.GetPath(), root)
        with asset.controller("motion") as controller:
            stage = controller.stage
            copy_entity(source, asset, "motion", controller)
            UsdGeom.Scope.Define(stage, root.AppendChild(MOTION_SCOPE))
            animation = write_animation(stage, animation_path, loaded.info.skeleton.joint_paths(), translations, rotations)
            prim = animation.GetPrim()
            prim.SetCustomDataByKey("vrz:synthesis", {
                "query": description, "startNode": start, "reached": bool(answer.reached),
                "residualError": float(answer.residual_error), "quality": float(answer.quality),
                "duration": float(answer.duration), "graph": str(graph_path),
            })
            _uniform_attribute(prim, "vrz:graphPath", "int[]", list(answer.path), custom=True)
            skel_prim = stage.OverridePrim(skel_path)
            UsdSkel.BindingAPI.Apply(skel_prim)
            UsdSkel.BindingAPI(skel_prim).CreateAnimationSourceRel().SetTargets([animation_path])
        asset.update_time_range(0, max(source.stage.GetEndTimeCode(), frames - 1))
        asset_path = asset.root_path
    root_xz = translations[:, graph.clips[0].root_joint][:, [0, 2]]
    travel = float(np.sum(np.linalg.norm(np.diff(root_xz, axis=0), axis=-1))) if frames > 1 else 0.0
    return SynthResult(
        asset_path=output / asset_path.name, animation_path=str(animation_path), query=description, start_node=start,
        frames=frames, frames_per_second=answer.frames_per_second, duration=(frames - 1) / answer.frames_per_second,
        edges=len(answer.path), transitions=sum(graph.edges[index].kind == "transition" for index in answer.path),
        quality=float(answer.quality), travel=travel, residual_error=float(answer.residual_error),
        position_error=float(answer.position_error), reached=bool(answer.reached),
        end=tuple(float(value) for value in answer.end), search_seconds=search_seconds,
    )


# ---------------------------------------------------------------------------
# graph-eval


@dataclass(frozen=True)
class GraphEvalOptions:
    """Options of ``vrz graph-eval``.

    Goals form a ``resolution`` × ``resolution`` grid over a square of side
    ``extent`` centred on the start; ``tolerance`` is when a goal counts as
    met, ``target_error`` the mean error the size table looks for. All four
    are in ``unit``: ``m`` (metres) or ``height`` (the skeleton's rest
    height). ``sweep`` is how many of the :data:`STRATEGY_SWEEPS` sizes are
    built per strategy (spread over the list).
    """

    extent: float = 20.0
    resolution: int = 9
    tolerance: float = 0.1
    target_error: float = 0.1
    unit: str = "m"
    sweep: int = 5
    force: bool = False


@dataclass(frozen=True)
class GraphEvalResult:
    report_path: Path
    json_path: Path
    images: tuple[Path, ...]
    report: dict


@dataclass(frozen=True, eq=False)
class _GridRun:
    errors: np.ndarray
    mean_error: float
    reached: float
    query_ms: np.ndarray
    path_seconds: np.ndarray


@contextlib.contextmanager
def _quiet_core():
    """Hold the core's per-build and per-query INFO lines back: an evaluation makes hundreds of them."""
    loggers = [logging.getLogger(mg.__name__), logging.getLogger(search.__name__)]
    levels = [core_logger.level for core_logger in loggers]
    for core_logger in loggers:
        core_logger.setLevel(max(logging.WARNING, core_logger.getEffectiveLevel()))
    try:
        yield
    finally:
        for core_logger, level in zip(loggers, levels):
            core_logger.setLevel(level)


def _error_grid(graph: mg.MotionGraph, axis_m: np.ndarray, tolerance_m: float) -> _GridRun:
    """Final root distances (R, R), metres, from the origin to goal (axis[j], axis[i]); per-query wall times in ms."""
    errors = np.zeros((axis_m.size, axis_m.size))
    times = np.zeros(errors.size)
    durations = np.zeros(errors.size)
    reached = 0
    search.synthesize(graph, search.NavigationQuery(0.0, 0.0), motion=False)  # builds the search tables once
    for row, goal_z in enumerate(axis_m):
        for column, goal_x in enumerate(axis_m):
            started = time.perf_counter()
            answer = search.synthesize(graph, search.NavigationQuery(float(goal_x), float(goal_z), tolerance=tolerance_m),
                                       motion=False, **SEARCH_OPTIONS)
            times[row * axis_m.size + column] = (time.perf_counter() - started) * 1000.0
            durations[row * axis_m.size + column] = answer.duration
            errors[row, column] = answer.position_error
            reached += answer.reached
    return _GridRun(errors=errors, mean_error=float(errors.mean()), reached=reached / errors.size, query_ms=times,
                    path_seconds=durations)


def _sweep_points(count: int) -> list[int]:
    if count < 1:
        raise UsageError(f"--sweep must be at least 1, got {count!r}")
    if count == 1:
        return [2]
    return sorted({int(round(value)) for value in np.linspace(0, 4, min(count, 5))})


def _summary(run: _GridRun, scale: float) -> dict:
    return {
        "mean_error": run.mean_error / scale,
        "max_error": float(run.errors.max()) / scale,
        "reached": run.reached,
        "query_median_ms": float(np.median(run.query_ms)),
        "query_p99_ms": float(np.percentile(run.query_ms, 99)),
        "mean_path_s": float(run.path_seconds.mean()),
    }


def graph_eval(graph_assets: Sequence[str | os.PathLike], output_dir: str | os.PathLike,
               options: GraphEvalOptions = GraphEvalOptions()) -> GraphEvalResult:
    """Evaluate navigation on the stored graphs and on S0+SC, SR+SC, SD+SC graphs of several sizes over the same clips."""
    if options.unit not in ("m", "height"):
        raise UsageError(f"--unit must be m or height, got {options.unit!r}")
    for name in ("extent", "tolerance", "target_error"):
        value = getattr(options, name)
        if not (math.isfinite(value) and value > 0.0):
            raise UsageError(f"{name} must be a positive number, got {value!r}")
    if int(options.resolution) < 2:
        raise UsageError(f"--resolution must be at least 2, got {options.resolution!r}")
    points = _sweep_points(int(options.sweep))
    output_dir = Path(output_dir)
    if output_dir.exists() and not options.force and any(output_dir.iterdir()):
        raise UsageError("report folder exists and is not empty (use --force to write into it)", where=output_dir)
    graphs = [(asset, read_motion_graph(asset)) for asset in (Asset.open(path) for path in graph_assets)]
    output_dir.mkdir(parents=True, exist_ok=True)
    images: list[Path] = []
    databases: list[dict] = []
    swept: dict[tuple, dict] = {}
    with _quiet_core():
        for asset, graph_entry in graphs:
            databases.append(_evaluate(asset, graph_entry, points, options, output_dir, images, swept))
    report = {
        "unit": options.unit,
        "unit_note": "metres" if options.unit == "m" else "skeleton rest heights",
        "extent": options.extent, "resolution": int(options.resolution), "tolerance": options.tolerance,
        "target_error": options.target_error,
        "start": "the start node's root at the origin with heading 0 (node 0: the first node of the first kept clip)",
        "error": "horizontal distance from the root's final position to the goal, from the edges' root paths",
        "search": dict(SEARCH_OPTIONS),
        "databases": databases,
    }
    json_path = write_text(output_dir / "report.json", json.dumps(report, indent=2, sort_keys=True) + "\n")
    report_path = write_text(output_dir / "report.md", format_report(report))
    return GraphEvalResult(report_path=report_path, json_path=json_path, images=tuple(images), report=report)


def _evaluate(asset: Asset, graph_entry: LoadedGraph, points: list[int], options: GraphEvalOptions, output_dir: Path,
              images: list[Path], swept: dict) -> dict:
    """The report entry of one graph asset: its stored graph's grid, and the sweep over its clips (once per clip set)."""
    graph = graph_entry.graph
    scale = float(graph_entry.info.skeleton.height()) if options.unit == "height" else 1.0
    axis_m = np.linspace(-0.5, 0.5, int(options.resolution)) * options.extent * scale
    tolerance_m = options.tolerance * scale
    stored = _error_grid(graph, axis_m, tolerance_m)
    stored_name = f"{asset.name}_stored.png"
    write_png(output_dir / stored_name, heat_map(stored.errors / scale, options.target_error * 10.0))
    images.append(output_dir / stored_name)
    entry = {
        "asset": str(asset.root_path),
        "name": asset.name,
        "clips": [clip.name for clip in graph.clips],
        "clip_seconds": float(sum(clip.duration for clip in graph.clips)),
        "frames_per_second": graph.frames_per_second,
        "skeleton_height_m": float(graph_entry.info.skeleton.height()),
        "stored": {"strategies": "+".join(graph.strategies), "threshold": float(graph.parameters["threshold"]),
                   "nodes": graph.node_count, "edges": graph.edge_count, "transitions": graph.transition_count,
                   "image": stored_name, **_summary(stored, scale)},
    }
    key = tuple((clip.name, clip.frame_count) for clip in graph.clips)
    if key not in swept:
        swept[key] = _sweep(asset.name, graph, points, axis_m, tolerance_m, scale, options, output_dir, images)
    entry.update(swept[key])
    return entry


def _sweep(name: str, graph: mg.MotionGraph, points: list[int], axis_m: np.ndarray, tolerance_m: float, scale: float,
           options: GraphEvalOptions, output_dir: Path, images: list[Path]) -> dict:
    """Build S0+SC, SR+SC and SD+SC graphs of the sweep sizes over ``graph``'s clips and evaluate each."""
    threshold = float(graph.parameters["threshold"])
    common = dict(blend_window=float(graph.parameters["blend_window"]), seed=int(graph.parameters.get("seed", 0)),
                  joint_weights=np.asarray(graph.parameters["joint_weights"], dtype=np.float64),
                  velocity_weight=float(graph.parameters.get("velocity_weight", 1.0)))
    sweeps: dict[str, list[dict]] = {}
    at_target: dict[str, dict] = {}
    for family, (parameter_name, values) in STRATEGY_SWEEPS.items():
        rows = []
        best_run = None
        for point in points:
            value = values[point]
            settings = dict(common, strategies=(family[:2], "SC"), threshold=threshold)
            if family == "S0+SC":
                settings["threshold"] = threshold * value
            elif family == "SR+SC":
                settings["max_edges"] = int(value)
            else:
                settings["representatives"] = tuple(value)
            row = {"parameter": parameter_name, "value": list(value) if isinstance(value, tuple) else value,
                   "threshold": settings["threshold"]}
            started = time.perf_counter()
            try:
                built = mg.build_motion_graph(graph.clips, **settings)
            except BadDataError as error:
                row.update(error=str(error))
                rows.append(row)
                continue
            row["build_s"] = time.perf_counter() - started
            run = _error_grid(built, axis_m, tolerance_m)
            row.update(nodes=built.node_count, edges=built.edge_count, transitions=built.transition_count, **_summary(run, scale))
            rows.append(row)
            if best_run is None or run.mean_error < best_run[0].mean_error:
                best_run = (run, row)
            if row["mean_error"] <= options.target_error and family not in at_target:
                at_target[family] = row
                best_run = (run, row)
        if best_run is not None:
            image = f"{name}_{family.replace('+', '_')}.png"
            write_png(output_dir / image, heat_map(best_run[0].errors / scale, options.target_error * 10.0))
            images.append(output_dir / image)
            best_run[1]["image"] = image
        sweeps[family] = rows
    plot = f"{name}_error_vs_edges.png"
    write_png(output_dir / plot, error_plot(sweeps, options.target_error))
    images.append(output_dir / plot)
    return {"sweeps": sweeps, "at_target": at_target, "plot": plot}


_PLOT_COLOURS = {"S0+SC": (214, 39, 40), "SR+SC": (44, 160, 44), "SD+SC": (31, 119, 180)}


def format_report(report: dict) -> str:
    """The Markdown report of :func:`graph_eval`."""
    unit = "m" if report["unit"] == "m" else "heights"
    lines = [
        "# Motion-graph navigation report",
        "",
        f"The humanoid starts with {report['start']} and navigates to each of {report['resolution']} × "
        f"{report['resolution']} goals spread over a {report['extent']:g} × {report['extent']:g} square centred on it. "
        f"Lengths are in {report['unit_note']}. The error is the {report['error']}; a goal counts as reached within "
        f"{report['tolerance']:g} {unit}. Search: {report['search']}.",
        "",
        "Heat maps: top view, the humanoid's forward (+Z) up and its left (+X) to the left, the start cell outlined; "
        f"colour from 0 (dark) to {10 * report['target_error']:g} {unit} or more (yellow), a cell per goal. "
        "Plots: mean error (log scale, 0.01 to 30) against edges (log scale); S0+SC red, SR+SC green, SD+SC blue; "
        "the grey line is the target error.",
    ]
    for database in report["databases"]:
        stored = database["stored"]
        lines += [
            "",
            f"## {database['name']}",
            "",
            f"{len(database['clips'])} clips ({', '.join(database['clips'])}), {database['clip_seconds']:.1f} s at "
            f"{database['frames_per_second']:g} fps; skeleton height {database['skeleton_height_m']:.2f} m.",
            "",
            f"Stored graph ({stored['strategies']}, θ = {stored['threshold']:.3g}): {stored['nodes']} nodes, "
            f"{stored['edges']} edges ({stored['transitions']} transitions); mean error {stored['mean_error']:.3f} {unit}, "
            f"{100 * stored['reached']:.0f} % of goals reached, paths of {stored['mean_path_s']:.1f} s on average; "
            f"query median {stored['query_median_ms']:.1f} ms, p99 {stored['query_p99_ms']:.1f} ms. ![stored]({stored['image']})",
            "",
            "| strategy | size parameter | edges | transitions | build (s) | mean error | reached | mean path (s) "
            "| query median (ms) | query p99 (ms) |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for family, rows in database["sweeps"].items():
            for row in rows:
                value = row["value"]
                if isinstance(value, float):
                    value = f"{value:g} (θ = {row['threshold']:.3g})"
                if "error" in row:
                    lines.append(f"| {family} | {row['parameter']} {value} | – | – | – | {row['error']} | – | – | – | – |")
                    continue
                lines.append(f"| {family} | {row['parameter']} {value} | {row['edges']} | {row['transitions']} | "
                             f"{row['build_s']:.3f} | {row['mean_error']:.3f} | {100 * row['reached']:.0f} % | "
                             f"{row['mean_path_s']:.1f} | {row['query_median_ms']:.1f} | {row['query_p99_ms']:.1f} |")
        lines += ["", f"Smallest graph per strategy with mean error ≤ {report['target_error']:g} {unit}:", "",
                  "| strategy | edges | build (s) | mean error |", "|---|---|---|---|"]
        for family in STRATEGY_SWEEPS:
            row = database["at_target"].get(family)
            if row is None:
                lines.append(f"| {family} | not reached in the sweep | – | – |")
            else:
                lines.append(f"| {family} | {row['edges']} | {row['build_s']:.3f} | {row['mean_error']:.3f} |")
        pictures = [f"![{family}]({rows_image})" for family, rows_image in
                    ((family, next((row["image"] for row in rows if "image" in row), None)) for family, rows in database["sweeps"].items())
                    if rows_image]
        lines += ["", " ".join(pictures), "", f"![mean error against edges]({database['plot']})"]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------
# Images (PNG by numpy and zlib, byte-identical for identical input)


_COLOUR_STOPS = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)], dtype=np.float64)


def colour_map(values: np.ndarray) -> np.ndarray:
    """RGB uint8 (…, 3) for values in [0, 1] (clamped), dark violet through teal to yellow."""
    position = np.clip(np.nan_to_num(np.asarray(values, dtype=np.float64), nan=1.0), 0.0, 1.0) * (len(_COLOUR_STOPS) - 1)
    lower = np.minimum(np.floor(position).astype(np.int64), len(_COLOUR_STOPS) - 2)
    fraction = (position - lower)[..., None]
    return np.rint(_COLOUR_STOPS[lower] * (1.0 - fraction) + _COLOUR_STOPS[lower + 1] * fraction).astype(np.uint8)


def heat_map(errors: np.ndarray, maximum: float, *, cell_pixels: int = 24) -> np.ndarray:
    """An RGB image (H, W, 3) of an error grid ``errors[i, j]`` at goal (x[j], z[i]) (ascending axes).

    Top view with +Z up and +X to the left (the humanoid's forward up, its
    left to the left); errors from 0 to ``maximum`` (and above) coloured by
    :func:`colour_map`; the centre cell outlined in white; a colour bar on
    the right.
    """
    view = np.asarray(errors, dtype=np.float64)[::-1, ::-1]
    rows, columns = view.shape
    cells = colour_map(view / maximum)
    image = np.repeat(np.repeat(cells, cell_pixels, axis=0), cell_pixels, axis=1)
    centre_row, centre_column = (rows // 2) * cell_pixels, (columns // 2) * cell_pixels
    image[centre_row:centre_row + cell_pixels, [centre_column, centre_column + cell_pixels - 1]] = 255
    image[[centre_row, centre_row + cell_pixels - 1], centre_column:centre_column + cell_pixels] = 255
    bar = colour_map(np.linspace(1.0, 0.0, image.shape[0]))[:, None, :]
    gap = np.full((image.shape[0], 6, 3), 255, dtype=np.uint8)
    return np.concatenate((image, gap, np.repeat(bar, 12, axis=1)), axis=1)


def error_plot(sweeps: dict, target_error: float, *, width: int = 480, height: int = 320) -> np.ndarray:
    """Mean error (log, 0.01–30) against edges (log) per strategy, RGB (height, width, 3); the target as a grey line."""
    image = np.full((height, width, 3), 255, dtype=np.uint8)
    margin = 24
    points = {family: [(row["edges"], row["mean_error"]) for row in rows if "edges" in row] for family, rows in sweeps.items()}
    edges = [edge for series in points.values() for edge, _ in series]
    low_x, high_x = (math.log10(min(edges)) - 0.1, math.log10(max(edges)) + 0.1) if edges else (0.0, 1.0)
    low_y, high_y = -2.0, math.log10(30.0)

    def pixel(edge_count: float, error: float) -> tuple[float, float]:
        x = margin + (math.log10(edge_count) - low_x) / max(high_x - low_x, 1e-9) * (width - 2 * margin)
        y = height - margin - (math.log10(min(max(error, 10 ** low_y), 10 ** high_y)) - low_y) / (high_y - low_y) * (height - 2 * margin)
        return x, y

    image[height - margin, margin:width - margin] = 0
    image[margin:height - margin, margin] = 0
    _, target_y = pixel(10 ** low_x, target_error)
    image[int(round(target_y)), margin:width - margin:2] = (150, 150, 150)
    for family, series in points.items():
        colour = _PLOT_COLOURS.get(family, (0, 0, 0))
        placed = [pixel(edge_count, error) for edge_count, error in sorted(series)]
        for (x0, y0), (x1, y1) in zip(placed, placed[1:]):
            steps = np.linspace(0.0, 1.0, int(max(abs(x1 - x0), abs(y1 - y0))) + 2)
            _stamp(image, x0 + (x1 - x0) * steps, y0 + (y1 - y0) * steps, colour, 1)
        for x, y in placed:
            _stamp(image, np.array([x]), np.array([y]), colour, 3)
    return image


def _stamp(image: np.ndarray, xs: np.ndarray, ys: np.ndarray, colour, radius: int) -> None:
    offsets = np.arange(-radius, radius + 1)
    columns = (np.rint(xs)[:, None, None] + offsets[None, None, :]).astype(np.int64)
    rows = (np.rint(ys)[:, None, None] + offsets[None, :, None]).astype(np.int64)
    columns, rows = np.broadcast_arrays(columns, rows)
    inside = (rows >= 0) & (rows < image.shape[0]) & (columns >= 0) & (columns < image.shape[1])
    image[rows[inside], columns[inside]] = colour


def png_bytes(image: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of ``image`` (H, W, 3) uint8: no filter, zlib level 9, no metadata chunks."""
    image = np.ascontiguousarray(image, dtype=np.uint8)
    if image.ndim != 3 or image.shape[2] != 3:
        raise UsageError(f"a PNG needs an (H, W, 3) image, got shape {image.shape!r}")
    height, width = image.shape[:2]
    scanlines = np.concatenate((np.zeros((height, 1), dtype=np.uint8), image.reshape(height, width * 3)), axis=1)

    def chunk(kind: bytes, payload: bytes) -> bytes:
        return len(payload).to_bytes(4, "big") + kind + payload + zlib.crc32(kind + payload).to_bytes(4, "big")

    header = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes((8, 2, 0, 0, 0))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(scanlines.tobytes(), 9))
            + chunk(b"IEND", b""))


def write_png(path: str | os.PathLike, image: np.ndarray) -> Path:
    return write_bytes(path, png_bytes(image))

"""The ``build-graph`` step: a motion graph over every clip of assets that share one skeleton.

Reads every SkelAnimation of the inputs, resamples them to the first
asset's ``timeCodesPerSecond`` (a CMU-style calibration segment is left
out), writes a new asset (the first input's skeleton and integument, all
clips in its motion layer) and stores the graph in its graph layer as a
``MotionGraph`` prim (:mod:`vrz_cli.usd.graph_prim`). The graph is built on
the clips as stored (float32), so ``synth`` reads back exactly what was
analysed.

Conventions: Y up, metres, seconds; quaternions x, y, z, w (w last); a
clip's frame ``f`` is its time code ``f``. ``threshold`` is θ_max (radians of
weighted joint rotation plus s/m × m/s of root velocity).
"""

from __future__ import annotations

import fnmatch
import logging
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from vrz_cli.core import motion
from vrz_cli.core.calibration import frames_phrase
from vrz_cli.core.names import unique_names
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.graph import DEFAULT_BLEND_WINDOW, DEFAULT_THRESHOLD, PruneReport, build_motion_graph
from vrz_cli.graph.features import hanim_joint_weights
from vrz_cli.graph.strategies import STRATEGIES
from vrz_cli.usd.graph_prim import (
    check_graph_output,
    SkeletonInfo,
    asset_clips,
    clip_from_prim,
    skeleton_info,
    write_graph_library,
    write_graph_prim,
)
from vrz_cli.usd.stage import Asset, StageSettings, motion_layer_format

logger = logging.getLogger(__name__)

__all__ = ["STRATEGY_CHOICES", "BuildGraphOptions", "BuildGraphResult", "build_graph", "strategies_for"]

# The strategy a graph is built with; SC (each clip's end back to its start) is added by ``cycle``.
STRATEGY_CHOICES = tuple(name for name in STRATEGIES if name != "SC")


@dataclass(frozen=True)
class BuildGraphOptions:
    """Options of ``vrz build-graph``.

    ``strategy`` S0, SR or SD; ``cycle`` adds SC. ``max_edges`` is SR's
    transition budget (default 1000). ``threshold`` is θ_max (radians of
    weighted joint rotation plus s/m × m/s of root velocity); ``blend_window``
    Δt seconds; ``seed`` seeds SR and SD. ``labels`` are (pattern, label)
    pairs matched (shell-style) against clip and asset names; clips without
    a match are labelled with their name. ``keep_calibration_frame`` keeps a
    leading calibration frame (:mod:`vrz_cli.core.calibration`), which is
    left out by default. ``force`` replaces an existing output folder.
    """

    strategy: str = "S0"
    cycle: bool = False
    max_edges: int | None = None
    threshold: float = DEFAULT_THRESHOLD
    blend_window: float = DEFAULT_BLEND_WINDOW
    seed: int = 0
    labels: tuple[tuple[str, str], ...] = ()
    keep_calibration_frame: bool = False
    force: bool = False


@dataclass(frozen=True)
class BuildGraphResult:
    """What ``build-graph`` wrote: the asset, its clips (names, labels, seconds, calibration frames left out) and the graph's size."""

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
    pruned: PruneReport | None
    build_seconds: float

    def summary_lines(self) -> list[str]:
        """The lines ``vrz build-graph`` prints."""
        candidates = ", ".join(f"{name} {count}" for name, count in self.candidates.items())
        lines = [
            f"{self.asset_path}: motion graph ({'+'.join(self.strategies)}) of {self.nodes} nodes and {self.edges} edges "
            f"({self.transitions} transitions) over {len(self.clips)} clips, {self.clip_seconds:.2f} s",
            f"  candidates: {candidates}; {self.merged} proximal duplicates merged",
        ]
        for clip, label, dropped in zip(self.clips, self.labels, self.dropped_frames):
            lines.append(f"  clip {clip}: label {label}" + (f", calibration {frames_phrase(dropped)} left out" if dropped else ""))
        if self.pruned is not None:
            pruned = self.pruned
            lines.append(
                f"  pruned to the largest of {pruned.components} strongly connected components: removed {pruned.removed_nodes} nodes, "
                f"{pruned.removed_edges} edges ({pruned.removed_transitions} transitions), {pruned.removed_clip_seconds:.2f} s of clips"
                + (f"; clips without nodes: {', '.join(pruned.clips_without_nodes)}" if pruned.clips_without_nodes else ""))
        return lines


def strategies_for(strategy: str, cycle: bool) -> tuple[str, ...]:
    """The strategies of ``build-graph``: ``strategy`` (S0, SR or SD), then SC with ``cycle``."""
    name = str(strategy).upper()
    if name not in STRATEGY_CHOICES:
        raise UsageError(f"strategy must be {', '.join(STRATEGY_CHOICES[:-1])} or {STRATEGY_CHOICES[-1]}, got {strategy!r}",
                         parameters=("strategy",))
    return (name, "SC") if cycle else (name,)


def _label_for(names: Sequence[str], labels: Sequence[tuple[str, str]], used: set[int]) -> str | None:
    for position, (pattern, label) in enumerate(labels):
        if any(fnmatch.fnmatchcase(name, pattern) for name in names):
            used.add(position)
            return label
    return None


def _same_skeleton(first: SkeletonInfo, other: SkeletonInfo) -> str | None:
    """Why ``other``'s skeleton differs from ``first``'s, or None (:func:`vrz_cli.core.motion.skeleton_mismatch`)."""
    a, b = first.skeleton, other.skeleton
    return motion.skeleton_mismatch(a.joint_names, a.parents, a.rest_translations, b.joint_names, b.parents,
                                    b.rest_translations, size=a.height())


def build_graph(inputs: Sequence[str | os.PathLike], output: str | os.PathLike,
                options: BuildGraphOptions = BuildGraphOptions()) -> BuildGraphResult:
    """Build a motion graph over every clip of ``inputs`` (one skeleton) into the new asset ``output``."""
    if not inputs:
        raise UsageError("build-graph needs at least one input asset")
    strategies = strategies_for(options.strategy, options.cycle)
    if options.max_edges is not None and "SR" not in strategies:
        raise UsageError("max_edges sets the budget of strategy SR", parameters=("max_edges", "strategy"))
    output = Path(output)
    check_graph_output(output, options.force, [Path(path) for path in inputs])
    assets = [Asset.open(path) for path in inputs]
    infos = [skeleton_info(asset) for asset in assets]
    for asset, info in zip(assets[1:], infos[1:]):
        reason = _same_skeleton(infos[0], info)
        if reason:
            raise BadDataError(f"clips have different skeletons ({asset.name} against {assets[0].name}: {reason}); "
                               f"bring them onto one skeleton with `vrz retarget` first", where=asset.root_path)
    rate = assets[0].time_codes_per_second
    sources: list[tuple[str, str, object, object]] = []
    dropped_frames: list[int] = []
    used_labels: set[int] = set()
    taken: set[str] = set()
    for asset, info in zip(assets, infos):
        for name, translations, rotations in asset_clips(asset, info):
            dropped = 0 if options.keep_calibration_frame else motion.calibration_frames(rotations, info.skeleton.rest_rotations,
                                                                                        asset.time_codes_per_second)
            translations, rotations = motion.resample(translations[dropped:], rotations[dropped:], asset.time_codes_per_second, rate)
            label = _label_for((name, asset.name), options.labels, used_labels) or name
            unique = unique_names([name], taken)[0]
            if dropped:
                logger.debug("%s: clip %s starts with a calibration pose (%s); left out", asset.root_path, name, frames_phrase(dropped))
            sources.append((unique, label, translations, rotations))
            dropped_frames.append(dropped)
    unused = [pattern for position, (pattern, _) in enumerate(options.labels) if position not in used_labels]
    if unused:
        raise UsageError(f"labels pattern {unused[0]!r} matches no clip or asset (clips: {', '.join(source[0] for source in sources)})",
                         parameters=("labels",))
    samples = sum(source[3].shape[0] * source[3].shape[1] for source in sources)
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=rate,
                             motion_format=motion_layer_format("auto", samples))
    weights = hanim_joint_weights(infos[0].hanim_names, infos[0].root_joint)
    with Asset.create(output, settings, force=options.force) as asset:
        clip_paths = write_graph_library(asset, assets[0], infos[0], sources)
        # The graph is built on the clips as stored (float32), so synth reads back exactly what was analysed.
        info = skeleton_info(asset)
        clips = [clip_from_prim(asset.stage.GetPrimAtPath(path), info, rate) for path in clip_paths]
        started = time.perf_counter()
        graph = build_motion_graph(
            clips, strategies=strategies, threshold=float(options.threshold), blend_window=float(options.blend_window),
            seed=int(options.seed), max_edges=int(options.max_edges if options.max_edges is not None else 1000),
            joint_weights=weights,
        )
        build_seconds = time.perf_counter() - started
        logger.debug("motion graph built in %.3f s", build_seconds)
        write_graph_prim(asset, graph, clip_paths)
        asset.update_time_range(0, max(source[3].shape[0] for source in sources) - 1)
        asset_path = asset.root_path
    return BuildGraphResult(
        asset_path=output / asset_path.name,
        clips=tuple(path.rsplit("/", 1)[-1] for path in clip_paths),
        labels=tuple(source[1] for source in sources),
        clip_seconds=float(sum(clip.duration for clip in clips)),
        dropped_frames=tuple(dropped_frames),
        nodes=graph.node_count, edges=graph.edge_count, transitions=graph.transition_count, strategies=strategies,
        candidates=dict(graph.parameters["candidates"]), merged=int(graph.parameters["merged"]), pruned=graph.pruned,
        build_seconds=build_seconds,
    )

"""The ``build-graph`` step: a motion graph over every clip of assets that share one skeleton.

Inputs are assets (folders or root layers) and batch folders (a folder with
``manifest.jsonl``, as ``vrz import-bvh`` writes for many files: all its
imported assets); each asset is read once. Reads every SkelAnimation,
resamples them to the reference asset's ``timeCodesPerSecond`` (a CMU-style
calibration segment is left out), writes a new asset (the reference's
skeleton and integument, all clips in its motion layer) and stores the
graph in its graph layer as a ``MotionGraph`` prim
(:mod:`vrz_cli.usd.graph_prim`). The graph is built on the clips as stored
(float32), so ``synth`` reads back exactly what was analysed.

**One skeleton.** Assets share the reference's skeleton when joint names,
parents and the offsets of the bones match
(:func:`vrz_cli.core.motion.placing_joints`: the root, the chain from it to
where the legs branch, and every joint whose translation is animated place
the body and are not compared). The reference is the first input, or
``reference`` (a clip or asset name among the inputs, or another asset's
path); with ``reference`` the clips of every other skeleton are retargeted
onto it (:func:`vrz_cli.retarget.retarget_motion`), without it a different
skeleton is refused. Clip labels, content and style: :mod:`vrz_cli.graph.labels`.

Conventions: Y up, metres, seconds; quaternions x, y, z, w (w last); a
clip's frame ``f`` is its time code ``f``. ``threshold`` is θ_max (radians of
weighted joint rotation plus s/m × m/s of root velocity).
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.core import motion
from vrz_cli.core.calibration import frames_phrase
from vrz_cli.core.names import make_identifier, unique_names
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.graph import DEFAULT_BLEND_WINDOW, PruneReport, build_motion_graph
from vrz_cli.graph.features import METRICS, check_metric, hanim_joint_weights
from vrz_cli.graph.labels import ClipLabels, NameTemplate, assign_labels, read_labels_file
from vrz_cli.graph.strategies import SD_VARIANTS, STRATEGIES
from vrz_cli.usd.graph_prim import (
    check_graph_output,
    SkeletonInfo,
    asset_clips,
    skeleton_info,
    stored_clips,
    write_graph_library,
    write_graph_prim,
)
from vrz_cli.usd.stage import Asset, StageSettings, motion_layer_format

logger = logging.getLogger(__name__)

__all__ = ["STRATEGY_CHOICES", "METRIC_CHOICES", "SD_CHOICES", "BuildGraphOptions", "BuildGraphResult", "build_graph", "library_assets", "strategies_for"]

USD_SUFFIXES = (".usda", ".usdc", ".usd")
MANIFEST = "manifest.jsonl"
MAX_MANIFEST_BYTES = 64 * 1024 * 1024
"""A batch manifest is one short JSON line per input; this bounds what is read."""

# The strategy a graph is built with; SC (each clip's end back to its start) is added by ``cycle``.
STRATEGY_CHOICES = tuple(name for name in STRATEGIES if name != "SC")
METRIC_CHOICES = METRICS
SD_CHOICES = SD_VARIANTS


@dataclass(frozen=True)
class BuildGraphOptions:
    """Options of ``vrz build-graph``.

    ``strategy`` S0, SR or SD; ``cycle`` adds SC. ``max_edges`` is SR's
    transition budget (default 1000). ``threshold`` is θ_max (radians of
    weighted joint rotation plus s/m × m/s of root velocity); ``blend_window``
    Δt seconds; ``seed`` seeds SR and SD. ``labels`` are (pattern, label)
    pairs matched (shell-style) against clip and asset names; clips without
    a match are labelled with their name. ``labels_file`` (TOML) and
    ``labels_from_name`` (a template such as ``{set}_{content}_{style}_{take}``)
    give clips content and style (:mod:`vrz_cli.graph.labels`).
    ``reference`` names the skeleton every clip is brought onto (a clip or
    asset name among the inputs, or an asset path; default the first
    input's, and then other skeletons are refused). ``keep_calibration_frame`` keeps a
    leading calibration frame (:mod:`vrz_cli.core.calibration`), which is
    left out by default. ``force`` replaces an existing output folder.
    S0 runs the candidate search (:mod:`vrz_cli.graph.candidates`); ``exact``
    runs the reference complete search over every pair instead;
    ``scheduler`` (a Dask scheduler address, ``tcp://host:port``) runs the
    candidate search's tiles on that cluster.
    ``metric`` is the posture metric (:data:`METRIC_CHOICES`: ``vrz``, or
    ``thesis``, VRZula's root-position metric); ``threshold`` None means the
    metric's default (0.45 for vrz, 0.1 for thesis). ``sd`` is how SD picks
    candidates (:data:`SD_CHOICES`: ``vrz``, or ``thesis``, one random pair
    per pair of different classes). ``mirror`` adds the mirror image of every
    clip (:mod:`vrz_cli.core.mirror`), named ``<clip>_mirror``, with left and
    right swapped in its labels.
    """

    strategy: str = "S0"
    cycle: bool = False
    max_edges: int | None = None
    threshold: float | None = None
    blend_window: float = DEFAULT_BLEND_WINDOW
    seed: int = 0
    metric: str = "vrz"
    sd: str = "vrz"
    labels: tuple[tuple[str, str], ...] = ()
    labels_file: str | None = None
    labels_from_name: str | None = None
    reference: str | None = None
    mirror: bool = False
    keep_calibration_frame: bool = False
    force: bool = False
    exact: bool = False
    scheduler: str | None = None


@dataclass(frozen=True)
class BuildGraphResult:
    """What ``build-graph`` wrote: the asset, its clips (names, labels, content, style, seconds, calibration frames left out)
    and the graph's size; ``reference`` is the asset whose skeleton the clips share, ``retargeted`` the assets brought onto it."""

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
    contents: tuple[str, ...] = ()
    styles: tuple[str, ...] = ()
    reference: str = ""
    retargeted: tuple[str, ...] = ()
    rough: int = 0

    def summary_lines(self) -> list[str]:
        """The lines ``vrz build-graph`` prints."""
        candidates = ", ".join(f"{name} {count}" for name, count in self.candidates.items())
        lines = [
            f"{self.asset_path}: motion graph ({'+'.join(self.strategies)}) of {self.nodes} nodes and {self.edges} edges "
            f"({self.transitions} transitions) over {len(self.clips)} clips, {self.clip_seconds:.2f} s",
            f"  candidates: {candidates}; {self.merged} proximal duplicates merged"
            + (f"; {self.rough} rejected as rougher than the clips" if self.rough else ""),
        ]
        if self.retargeted:
            lines.append(f"  retargeted onto the skeleton of {self.reference}: {', '.join(self.retargeted)}")
        contents = self.contents or ("",) * len(self.clips)
        styles = self.styles or ("",) * len(self.clips)
        for clip, label, content, style, dropped in zip(self.clips, self.labels, contents, styles, self.dropped_frames):
            lines.append(f"  clip {clip}: label {label}" + (f", content {content}" if content else "")
                         + (f", style {style}" if style else "")
                         + (f", calibration {frames_phrase(dropped)} left out" if dropped else ""))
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


def _manifest_assets(folder: Path, manifest: Path) -> list[Path]:
    """The root layers of the assets a batch ``manifest`` lists as imported (status ``ok``), in its order.

    Output paths are taken relative to the batch ``folder`` when they point
    elsewhere (a moved or copied batch): nothing outside it is read.
    """
    from vrz_cli.io.inputs import read_regular_file

    raw = read_regular_file(manifest, what="batch manifest", max_bytes=MAX_MANIFEST_BYTES, error=UsageError)
    inside = folder.resolve()
    roots: list[Path] = []
    failed = 0
    for number, line in enumerate(raw.decode("utf-8", errors="replace").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as problem:
            raise BadDataError(f"batch manifest line is not JSON ({problem.msg})", where=manifest, line=number) from None
        if not isinstance(record, dict) or not isinstance(record.get("outputs", []), list):
            raise BadDataError("batch manifest line is not a record with outputs", where=manifest, line=number)
        if record.get("status") != "ok":
            failed += 1
            continue
        for output in record.get("outputs", []):
            path = Path(str(output))
            if path.suffix.lower() not in USD_SUFFIXES:
                continue
            candidate = path if path.is_absolute() else folder / path
            if not candidate.resolve().is_relative_to(inside):
                candidate = folder / path.parent.name / path.name
            if not candidate.is_file():
                raise BadDataError(f"batch manifest lists {str(output)!r}, which is not in the batch folder", where=manifest,
                                   line=number)
            roots.append(candidate)
    if failed:
        logger.warning("%s: %d input%s of the batch failed or were skipped; left out", manifest, failed, "s" if failed > 1 else "")
    if not roots:
        raise BadDataError("batch folder has no imported assets (no record with status ok and a USD output)", where=manifest)
    return roots


def library_assets(inputs: Sequence[str | os.PathLike]) -> list[Path]:
    """The root layers of every asset ``inputs`` name, each once, in order.

    An input is an asset (its folder or root layer), a batch folder (a folder
    holding ``manifest.jsonl`` and asset folders, as ``vrz import-bvh`` with
    many inputs writes it: all its imported assets) or that manifest file.
    Anything else is a UsageError naming it.
    """
    roots: list[Path] = []
    seen: set[Path] = set()
    for given in inputs:
        path = Path(given)
        if path.is_file() and path.name == MANIFEST:
            found = _manifest_assets(path.parent, path)
        elif path.is_dir() and (path / MANIFEST).is_file() and not (path / f"{path.name}.usda").is_file():
            found = _manifest_assets(path, path / MANIFEST)
        elif path.is_dir():
            try:
                found = [Asset.resolve_root(path)]
            except UsageError:
                raise UsageError(f"folder is neither a vrz asset (no <name>.usda root layer) nor a batch folder "
                                 f"(no {MANIFEST})", where=path) from None
        elif path.suffix.lower() in USD_SUFFIXES or not path.exists():
            found = [Asset.resolve_root(path)]
        else:
            raise UsageError(f"not an asset (a folder or .usda/.usdc/.usd root layer) nor a batch folder or its {MANIFEST}",
                             where=path)
        for root in found:
            key = root.resolve()
            if key not in seen:
                seen.add(key)
                roots.append(root)
    return roots


def _reference_index(reference: str, assets: Sequence[Asset], clip_names: Sequence[Sequence[str]]) -> int | None:
    """The input asset ``reference`` names (its name or one of its clips'), or None."""
    for index, asset in enumerate(assets):
        if reference == asset.name or reference in clip_names[index]:
            return index
    return None


def _reference(reference: str | None, assets: Sequence[Asset], infos: Sequence[SkeletonInfo],
               clips: Sequence[Sequence[tuple[str, object, object]]]) -> tuple[Asset, SkeletonInfo, int | None]:
    """The asset whose skeleton the library shares, its skeleton, and its index among the inputs (None: not an input)."""
    if reference is None:
        return assets[0], infos[0], 0
    index = _reference_index(str(reference), assets, [[name for name, _, _ in listed] for listed in clips])
    if index is None and Path(reference).exists():
        root = Asset.resolve_root(reference).resolve()
        index = next((position for position, asset in enumerate(assets) if asset.root_path.resolve() == root), None)
        if index is None:
            asset = Asset.open(reference)
            return asset, skeleton_info(asset), None
    if index is None:
        raise UsageError(f"reference {reference!r} is neither a clip or asset among the inputs nor an asset folder",
                         parameters=("reference",))
    return assets[index], infos[index], index


def _placing(reference: SkeletonInfo, clips: Sequence[Sequence[tuple[str, object, object]]], infos: Sequence[SkeletonInfo],
             size: float):
    """The joints of the reference skeleton (of height ``size`` m) that place the body
    (:func:`vrz_cli.core.motion.placing_joints`) over every clip of its topology."""
    skeleton = reference.skeleton
    tracks = [translations for asset_clips_, info in zip(clips, infos)
              if np.array_equal(info.skeleton.parents, skeleton.parents) for _, translations, _ in asset_clips_]
    return motion.placing_joints(skeleton.parents, feet=reference.feet, tracks=tracks, size=size)


def _mismatch(reference: SkeletonInfo, other: SkeletonInfo, placing, size: float) -> str | None:
    """Why ``other``'s skeleton differs from the reference's (of height ``size`` m), or None
    (:func:`vrz_cli.core.motion.skeleton_mismatch`)."""
    a, b = reference.skeleton, other.skeleton
    return motion.skeleton_mismatch(a.joint_names, a.parents, a.rest_translations, b.joint_names, b.parents,
                                    b.rest_translations, size=size, placing=placing)

def _with_mirrors(converted, tags, reference: SkeletonInfo, placing):
    """``converted`` clips and their ``tags`` followed by the mirror image of each (:mod:`vrz_cli.core.mirror`).

    A mirrored clip is named ``<clip>_mirror``; its label, content and style
    have left and right swapped (a clip labelled by its own name is labelled
    by the mirrored clip's name).
    """
    from vrz_cli.core.mirror import mirror_frames, mirror_motion, mirror_partners, mirrored_text

    skeleton = reference.skeleton
    partners = mirror_partners(skeleton.joint_names, reference.hanim_names, skeleton.parents)
    # One set of local mirrors for the library, from poses spread over all its clips (at most about 20,000).
    step = max(1, sum(item[3].shape[0] for item in converted) // 20000)
    samples = tuple(np.concatenate([item[index][::step] for item in converted]) for index in (2, 3))
    frames = mirror_frames(skeleton.parents, skeleton.rest_translations, partners, placing, samples=samples)
    mirrored, mirrored_tags = [], []
    for (name, asset_name, translations, rotations, dropped), tag in zip(converted, tags):
        moved = mirror_motion(translations, rotations, skeleton.parents, partners, offsets=skeleton.rest_translations,
                              placing=placing, frames=frames)
        # The root again carries the body (the mirror turns the folded joints' identity into a constant).
        mirrored.append((f"{name}_mirror", f"{asset_name}_mirror", *_root_carries_body(*moved, reference), dropped))
        label = f"{name}_mirror" if tag.label == name else mirrored_text(tag.label)
        mirrored_tags.append(ClipLabels(label=label, content=mirrored_text(tag.content), style=mirrored_text(tag.style)))
    return [*converted, *mirrored], [*tags, *mirrored_tags]


def _root_carries_body(translations: np.ndarray, rotations: np.ndarray, reference: SkeletonInfo):
    """The clip with the root joint carrying the body: the chain from the root to where the legs branch folded into it.

    A motion graph moves a clip by its root joint. Some skeletons hang the
    pelvis below a static root (the Bandai Namco set's ``joint_Root``); their
    root would never move. The root then gets the pelvis's world transform
    and the joints between (the pelvis included) identity: every world
    transform is unchanged. Skeletons whose root is the pelvis are returned as they are.
    """
    from vrz_cli.core import quat

    parents = reference.skeleton.parents
    body = motion.body_root(parents, reference.feet)
    chain = []
    joint = body
    while int(parents[joint]) >= 0:
        chain.append(joint)
        joint = int(parents[joint])
    if not chain:
        return translations, rotations
    root = joint
    translations, rotations = np.array(translations, dtype=np.float64), np.array(rotations, dtype=np.float64)
    position, rotation = translations[:, root], rotations[:, root]
    for joint in reversed(chain):
        position = position + quat.rotate(rotation, translations[:, joint])
        rotation = quat.multiply(rotation, rotations[:, joint])
        translations[:, joint] = 0.0
        rotations[:, joint] = quat.IDENTITY
    translations[:, root], rotations[:, root] = position, quat.normalize(rotation)
    return translations, rotations


def build_graph(inputs: Sequence[str | os.PathLike], output: str | os.PathLike,
                options: BuildGraphOptions = BuildGraphOptions()) -> BuildGraphResult:
    """Build a motion graph over every clip of ``inputs`` (one skeleton) into the new asset ``output``."""
    if not inputs:
        raise UsageError("build-graph needs at least one input asset")
    strategies = strategies_for(options.strategy, options.cycle)
    check_metric(options.metric)
    if options.sd not in SD_CHOICES:
        raise UsageError(f"sd must be one of {list(SD_CHOICES)!r}, got {options.sd!r}", parameters=("sd",))
    if options.exact and options.scheduler:
        raise UsageError("scheduler runs the candidate search; the exact search runs locally",
                         parameters=("exact", "scheduler"))
    if options.max_edges is not None and "SR" not in strategies:
        raise UsageError("max_edges sets the budget of strategy SR", parameters=("max_edges", "strategy"))
    output = Path(output)
    roots = library_assets(inputs)
    rules = read_labels_file(options.labels_file) if options.labels_file else ()
    template = NameTemplate.parse(options.labels_from_name) if options.labels_from_name else None
    assets = Asset.open_many(roots)
    infos = [skeleton_info(asset) for asset in assets]
    read = [asset_clips(asset, info) for asset, info in zip(assets, infos)]
    reference, reference_info, reference_index = _reference(options.reference, assets, infos, read)
    check_graph_output(output, options.force, [*roots, reference.root_path])
    # The reference's height, once: its rest pose's forward kinematics is a millisecond, for each of hundreds of assets.
    reference_size = reference_info.skeleton.height()
    placing = _placing(reference_info, read, infos, reference_size)
    rate = reference.time_codes_per_second
    converted: list[tuple[str, str, object, object, int]] = []
    retargeted: list[str] = []
    for index, (asset, info, clips_of_asset) in enumerate(zip(assets, infos, read)):
        reason = None if index == reference_index else _mismatch(reference_info, info, placing, reference_size)
        if reason and options.reference is None:
            raise BadDataError(f"clips have different skeletons ({asset.name} against {reference.name}: {reason}); "
                               f"give reference (a clip or asset) to retarget every clip onto its skeleton",
                               where=asset.root_path, parameters=("reference",))
        if reason:
            logger.info("%s: %s; retargeting onto %s", asset.root_path, reason, reference.name)
            from vrz_cli.retarget import RetargetOptions, retarget_motion  # only for a library of several skeletons

            moved = retarget_motion(asset.root_path, reference.root_path,
                                    RetargetOptions(all_clips=True, keep_calibration_frame=options.keep_calibration_frame))
            retargeted.append(asset.name)
            converted.extend((name, asset.name, translations, rotations, int(report.get("calibration_frames_skipped", 0)))
                             for name, translations, rotations, _, report in moved.clips)
            continue
        for name, translations, rotations in clips_of_asset:
            dropped = 0 if options.keep_calibration_frame else motion.calibration_frames(rotations, info.skeleton.rest_rotations,
                                                                                        asset.time_codes_per_second)
            translations, rotations = motion.resample(translations[dropped:], rotations[dropped:], asset.time_codes_per_second, rate)
            if dropped:
                logger.debug("%s: clip %s starts with a calibration pose (%s); left out", asset.root_path, name, frames_phrase(dropped))
            converted.append((name, asset.name, translations, rotations, dropped))
    tags = assign_labels([(name, asset_name) for name, asset_name, *_ in converted], labels=options.labels, rules=rules,
                         template=template, rules_file=options.labels_file)
    converted = [(name, asset_name, *_root_carries_body(translations, rotations, reference_info), dropped)
                 for name, asset_name, translations, rotations, dropped in converted]
    if options.mirror:
        converted, tags = _with_mirrors(converted, tags, reference_info, placing)
    taken: set[str] = set()
    # Distinct as prim names: walk-1 and walk_1 are both the prim walk_1, so they are told apart after make_identifier.
    sources = [(unique_names([make_identifier(name, "clip_")], taken)[0], tag.label, translations, rotations)
               for (name, _, translations, rotations, _), tag in zip(converted, tags)]
    dropped_frames = [item[4] for item in converted]
    samples = sum(source[3].shape[0] * source[3].shape[1] for source in sources)
    settings = StageSettings(up_axis="Y", meters_per_unit=1.0, time_codes_per_second=rate,
                             motion_format=motion_layer_format("auto", samples))
    weights = hanim_joint_weights(reference_info.hanim_names, reference_info.root_joint, metric=options.metric)
    with Asset.create(output, settings, force=options.force) as asset:
        stored_tags = [(tag.content, tag.style) for tag in tags]
        clip_paths = write_graph_library(asset, reference, reference_info, sources, stored_tags)
        # The graph is built on the clips as stored (float32), so synth reads back exactly what was analysed;
        # they are the authored samples, so they are taken from the written arrays, not parsed back.
        clips = stored_clips(asset, reference_info, clip_paths, sources, stored_tags, rate)
        started = time.perf_counter()
        graph = build_motion_graph(
            clips, strategies=strategies, threshold=None if options.threshold is None else float(options.threshold),
            blend_window=float(options.blend_window),
            seed=int(options.seed), max_edges=int(options.max_edges if options.max_edges is not None else 1000),
            joint_weights=weights, metric=options.metric, sd=options.sd, exact=bool(options.exact),
            scheduler=options.scheduler,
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
        rough=int(graph.parameters.get("rough", 0)),
        build_seconds=build_seconds,
        contents=tuple(tag.content for tag in tags), styles=tuple(tag.style for tag in tags),
        reference=reference.name, retargeted=tuple(retargeted),
    )

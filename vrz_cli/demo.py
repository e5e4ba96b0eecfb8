"""``vrz demo``: the main job on the bundled sample.

It imports the bundled CMU walk as a layered asset with the generated
mannequin, exports it as a GLB (checked by the Khronos glTF-Validator),
round-trips it back to BVH, imports the bundled glTF character (Cesium Man:
skin, texture, clips) with two levels of detail and exports it back to GLB,
writes an H-Anim LOA-1 reference skeleton, and validates every asset. Each
step reports what it wrote. Last, it builds a motion graph over two more
sample walks and synthesises a walk to a goal on it. Two figures speak: the
walking mannequin on a generated head, and the bundled VALID character with
its own Rocketbox viseme morphs. With ``pictures`` every GLB is also drawn as a
PNG (three.js in headless Chromium, :mod:`vrz_cli.io.gltf.pictures`). The CMU samples' leading
calibration segment (a T-pose, :mod:`vrz_cli.core.calibration`) is dropped at
import unless ``keep_calibration_frame``, so no output starts with a T-pose.

The samples are package data (``vrz_cli.samples``, from ``samples/`` of the
source tree), so an installed wheel runs the demo on its own. Each GLB is
checked by the Khronos glTF-Validator when Node and the npm package are
installed; without them the GLBs are written unchecked after one warning.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from vrz_cli.errors import UsageError, VrzError


def samples_dir() -> Path:
    """The bundled samples: the folder of the ``vrz_cli.samples`` package.

    ``VRZ_SAMPLES`` overrides it; a source tree used without installing
    (no ``vrz_cli.samples`` mapping) falls back to its ``samples/`` folder.
    """
    override = os.environ.get("VRZ_SAMPLES")
    if override:
        return Path(override)
    spec = importlib.util.find_spec("vrz_cli.samples")
    if spec is not None and spec.submodule_search_locations:
        return Path(next(iter(spec.submodule_search_locations)))
    return Path(__file__).resolve().parent.parent / "samples"


def _validator_text(exported) -> str:
    """``; glTF-Validator: …`` for an export the validator checked, else nothing."""
    if exported.validator_errors is None:
        return ""
    return f"; glTF-Validator: {exported.validator_errors} errors, {exported.validator_warnings} warnings"


def _export_glb(report: "DemoReport", asset_path: Path, glb_path: Path, validate: bool, clip: str | None = None):
    """Export ``asset_path`` (its ``clip``, default all) as ``glb_path``, recorded in ``report``.

    The GLB is checked by the glTF-Validator when ``validate`` and the
    validator is installed (the demo warns once when it is not). Returns the
    export result and its :func:`_validator_text`.
    """
    from vrz_cli.export_gltf import ExportGltfOptions, export_gltf

    exported = export_gltf(asset_path, glb_path, ExportGltfOptions(clip=clip, validate=None if validate else False))
    report.outputs.append(glb_path)
    return exported, _validator_text(exported)


@dataclass
class DemoReport:
    """What the demo did (``lines``), the files and assets it wrote, and whether a check failed."""

    lines: list[str] = field(default_factory=list)
    outputs: list[Path] = field(default_factory=list)
    failed: bool = False

    def summary_lines(self) -> list[str]:
        return list(self.lines)

    def add_validation(self, path: Path) -> None:
        """Validate ``path``; one line of counts, then each error; an error fails the demo."""
        from vrz_cli.validate import validate_path

        findings = validate_path(path)
        errors = [finding for finding in findings if finding.severity == "error"]
        warnings = [finding for finding in findings if finding.severity == "warning"]
        self.lines.append(f"validated {path}: {len(errors)} errors, {len(warnings)} warnings")
        self.lines.extend(f"  {finding}" for finding in errors)
        self.failed = self.failed or bool(errors)


# Left in the demo's output folder, so a later demo replaces only what a demo wrote.
DEMO_MARKER = ".vrz-demo"


def _prepare_output(output_dir: Path) -> None:
    """An empty ``output_dir`` for the demo: new, empty, or emptied when an earlier demo wrote it.

    Anything else (a file, a link, a folder with other contents) is refused
    with a usage error (exit 2): the demo never deletes what is not its own.
    """
    if output_dir.is_symlink() or (output_dir.exists() and not output_dir.is_dir()):
        raise UsageError("output exists and is not a folder; not replacing it", where=output_dir)
    if output_dir.is_dir():
        contents = list(output_dir.iterdir())
        if contents and not (output_dir / DEMO_MARKER).is_file():
            raise UsageError(f"output folder exists and was not written by vrz demo (no {DEMO_MARKER} file); not replacing it",
                             where=output_dir)
        for item in contents:  # the contents, not the folder: it may be the current directory
            if item.is_dir() and not item.is_symlink():
                shutil.rmtree(item)
            else:
                item.unlink()
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / DEMO_MARKER).write_text("written by vrz demo; the next vrz demo may replace this folder\n", encoding="utf-8")


def run_demo(output_dir: str | os.PathLike = "out/demo", *, validate: bool = True,
             keep_calibration_frame: bool = False, pictures: str | os.PathLike | None = None) -> DemoReport:
    from vrz_cli.export_bvh import ExportBvhOptions, export_bvh
    from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
    from vrz_cli.import_character import ImportCharacterOptions, import_character
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton

    output_dir = Path(output_dir)
    sample = samples_dir() / "bvh" / "walk_35_01.bvh"
    if not sample.is_file():
        raise VrzError("bundled sample is missing", where=sample)
    if pictures is not None:
        from vrz_cli.io.gltf.pictures import pictures_unavailable

        problem = pictures_unavailable()  # before the work, not after it
        if problem is not None:
            raise problem
    _prepare_output(output_dir)
    report = DemoReport()

    imported = import_bvh(sample, output_dir, ImportBvhOptions(skin="smooth", drop_calibration_frame=not keep_calibration_frame))
    report.outputs.append(imported.asset_path)
    report.lines.append(
        f"imported {sample.name}: {imported.asset_path} ({imported.frames} frames at {imported.frames_per_second:g} fps, "
        f"{imported.seconds:.2f} s; unit {imported.unit}; naming {imported.convention or 'none'})"
    )
    glb_path = output_dir / f"{imported.asset_path.stem}.glb"
    exported, validator = _export_glb(report, imported.asset_path, glb_path, validate)
    report.lines.append(
        f"exported {glb_path} ({exported.joints} joints, mannequin of {exported.vertices} vertices, "
        f"{exported.animations} animation{validator})"
    )
    bvh_path = output_dir / f"{imported.asset_path.stem}_roundtrip.bvh"
    round_trip = export_bvh(imported.asset_path, bvh_path, ExportBvhOptions())
    report.outputs.append(bvh_path)
    report.lines.append(f"exported {bvh_path} ({round_trip.frames} frames, {round_trip.joints} joints)")
    character_sample = samples_dir() / "gltf" / "CesiumMan.glb"
    if not character_sample.is_file():
        raise VrzError("bundled character sample is missing", where=character_sample)
    character = import_character(character_sample, output_dir / "CesiumMan", ImportCharacterOptions(lod=(0.5,)))
    report.outputs.append(character.asset_path)
    lod_text = ", ".join(f"{level.name} {level.triangles} triangles, Hausdorff {level.hausdorff:.3g} m" for level in character.lods)
    report.lines.append(
        f"imported {character_sample.name}: {character.asset_path} ({character.joints} joints, {character.vertices} vertices, "
        f"{character.textures} texture, {len(character.clips)} clips at {character.frames_per_second:g} fps"
        + "".join(f" ({clip}: {count} animations merged)" for clip, count in character.merged) + f"; {lod_text})"
    )
    character_glb = output_dir / "CesiumMan.glb"
    character_export, validator = _export_glb(report, character.asset_path, character_glb, validate)
    report.lines.append(
        f"exported {character_glb} ({character_export.joints} joints, {character_export.vertices} vertices, "
        f"{character_export.animations} animations, {len(character_export.lod_files)} LOD file{validator})"
    )
    reference = hanim_skeleton(output_dir / "hanim_loa1", HanimSkeletonOptions(loa=1))
    report.outputs.append(reference.asset_path)
    report.lines.append(f"wrote H-Anim LOA-1 reference skeleton {reference.asset_path} ({reference.joints} joints, {reference.sites} sites)")
    _retarget_step(report, imported.asset_path, reference.asset_path, output_dir / "walk_on_hanim_loa1", validate,
                   keep_calibration_frame)
    robot = import_character(samples_dir() / "gltf" / "debug_robot.vrm", output_dir / "debug_robot", ImportCharacterOptions())
    report.outputs.append(robot.asset_path)
    report.lines.append(f"imported debug_robot.vrm: {robot.asset_path} ({robot.joints} joints, naming {robot.convention})")
    _retarget_step(report, imported.asset_path, robot.asset_path, output_dir / "walk_on_debug_robot", validate,
                   keep_calibration_frame)
    _speak(report, imported.asset_path, output_dir, validate)
    _speak_character(report, output_dir, validate)
    if validate:
        for path in (imported.asset_path, character.asset_path, reference.asset_path):
            report.add_validation(path)
    _motion_graph_step(output_dir, report, validate, keep_calibration_frame)
    if pictures is not None:
        _picture_step(report, Path(pictures))
    return report


def _retarget_step(report: DemoReport, source: Path, target: Path, out: Path, validate: bool,
                   keep_calibration_frame: bool = False) -> None:
    """The sample walk onto another humanoid (other proportions, rest pose and joints), feet cleaned, as GLB."""
    from vrz_cli.retarget import RetargetOptions, retarget

    result = retarget(source.parent, target.parent, out, RetargetOptions(report=True, keep_calibration_frame=keep_calibration_frame))
    clip = result.report["clips"][0]
    slips = ", ".join(f"{side} {slip['target_before_mps']:.3f} → {slip['target_after_mps']:.3f} m/s"
                      for side, slip in sorted(clip["foot_slip"].items()))
    report.outputs.append(result.asset_path)
    report.lines.append(f"retargeted {source.stem} onto {target.stem}: {result.asset_path} "
                        f"({clip['frames']} frames, leg ratio {clip['leg_ratio']:.3f}; foot slip during contact {slips})")
    glb = out.with_suffix(".glb")
    exported, validator = _export_glb(report, result.asset_path, glb, validate, clip=result.clips[0])
    report.lines.append(f"exported {glb} ({exported.joints} joints, {exported.vertices} vertices{validator})")


def _motion_graph_step(output_dir: Path, report: DemoReport, validate: bool, keep_calibration_frame: bool = False) -> None:
    """Two sample walks of one subject into one asset, a motion graph over them, a synthesised walk to a goal, its GLB."""
    from vrz_cli.build_graph import BuildGraphOptions, build_graph
    from vrz_cli.synth import SynthOptions, synth
    from vrz_cli.import_bvh import ImportBvhOptions, add_bvh_clip, import_bvh

    walks = [samples_dir() / "bvh" / name for name in ("walk_16_23.bvh", "walk_16_27.bvh")]
    for walk in walks:
        if not walk.is_file():
            raise VrzError("bundled sample is missing", where=walk)
    library = import_bvh(walks[0], output_dir, ImportBvhOptions(skin="smooth", drop_calibration_frame=not keep_calibration_frame))
    added = add_bvh_clip(walks[1], library.asset_path, ImportBvhOptions(drop_calibration_frame=not keep_calibration_frame))
    report.lines.append(f"imported {walks[0].name} and {walks[1].name} into {library.asset_path} (clips {library.clip}, {added.clip})")
    graph = build_graph([library.asset_path.parent], output_dir / "walk_graph",
                        BuildGraphOptions(strategy="S0", cycle=True, labels=(("*", "walk"),),
                                          keep_calibration_frame=keep_calibration_frame))
    report.outputs.append(graph.asset_path)
    report.lines.append(f"built motion graph {graph.asset_path} (S0+SC: {graph.nodes} nodes, {graph.edges} edges, "
                        f"{graph.transitions} transitions over {graph.clip_seconds:.2f} s of walking)")
    goal = (1.5, 3.0)
    walked = synth(graph.asset_path.parent, output_dir / "walk_to_goal", SynthOptions(goal=goal, name="walk_to_goal"))
    report.outputs.append(walked.asset_path)
    report.lines.append(
        f"synthesised a walk to ({goal[0]:g}, {goal[1]:g}) m: {walked.asset_path} ({walked.frames} frames, {walked.duration:.2f} s, "
        f"{walked.transitions} transitions; {'reached' if walked.reached else 'not reached'}, {walked.position_error:.2f} m from the goal)"
    )
    report.failed = report.failed or not walked.reached
    glb_path = output_dir / "walk_to_goal.glb"
    exported, validator = _export_glb(report, walked.asset_path, glb_path, validate, clip=walked.animation_path.rsplit("/", 1)[-1])
    report.lines.append(f"exported {glb_path} ({exported.animations} animation{validator})")
    if validate:
        for path in (graph.asset_path, walked.asset_path):
            report.add_validation(path)


# Short enough to fit the walk clip (1.75 s), whose samples set the GLB's frames.
DEMO_SENTENCE = "Hello, my name is Bob."


def _speak(report: DemoReport, walk_asset: Path, output_dir: Path, validate: bool) -> None:
    """The walking mannequin says :data:`DEMO_SENTENCE` on a generated head: USD, WAV and GLB, validated."""
    from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync

    speaking = speech_sync(walk_asset, output_dir / f"{walk_asset.stem}_speaking",
                           SpeechSyncOptions(text=DEMO_SENTENCE, add_face=True))
    report.outputs += [speaking.asset_path, speaking.audio_path]
    report.lines.append(
        f"made {walk_asset.stem} say {DEMO_SENTENCE!r}: {speaking.asset_path} ({speaking.phones} phones,"
        f" {speaking.duration_seconds:.2f} s of audio in {speaking.audio_path}, {speaking.frames} frames of"
        f" {len(speaking.blend_shapes)} blend-shape weights on a generated head)"
    )
    glb_path = output_dir / f"{speaking.asset_path.stem}.glb"
    exported, validator = _export_glb(report, speaking.asset_path, glb_path, validate)
    report.lines.append(f"exported {glb_path} ({exported.vertices} vertices, {exported.morph_targets} morph targets,"
                        f" {exported.animations} animation{validator})")
    if validate:
        report.add_validation(speaking.asset_path)


# The bundled character with viseme morphs of its own (Rocketbox names, MIT): see samples/SOURCES.md.
CHARACTER_SAMPLE = "Asian_F_1_Casual.glb"
CHARACTER_SENTENCE = "Hello! I speak with my own face, and you can watch my lips."


def _speak_character(report: DemoReport, output_dir: Path, validate: bool) -> None:
    """The bundled VALID character says :data:`CHARACTER_SENTENCE` with its own viseme morphs: USD, WAV and GLB."""
    from vrz_cli.import_character import ImportCharacterOptions, import_character
    from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync

    sample = samples_dir() / "gltf" / CHARACTER_SAMPLE
    if not sample.is_file():
        raise VrzError("bundled character sample is missing", where=sample)
    character = import_character(sample, output_dir / "valid_character", ImportCharacterOptions())
    report.outputs.append(character.asset_path)
    speaking = speech_sync(character.asset_path, output_dir / "valid_speaking", SpeechSyncOptions(text=CHARACTER_SENTENCE))
    report.outputs += [speaking.asset_path, speaking.audio_path]
    faces = ", ".join(mesh.rsplit("/", 1)[-1] for mesh in speaking.meshes)
    report.lines.append(
        f"made {sample.stem} say {CHARACTER_SENTENCE!r} with its own visemes: {speaking.asset_path} ({speaking.phones}"
        f" phones, {speaking.duration_seconds:.2f} s of audio, {speaking.frames} frames on {faces})"
    )
    glb_path = output_dir / f"{speaking.asset_path.stem}.glb"
    exported, validator = _export_glb(report, speaking.asset_path, glb_path, validate)
    report.lines.append(f"exported {glb_path} ({exported.vertices} vertices, {exported.morph_targets} morph targets,"
                        f" {exported.animations} animation{validator})")
    if validate:
        report.add_validation(speaking.asset_path)


def _picture_step(report: DemoReport, folder: Path) -> None:
    """A PNG of every GLB the demo wrote (and a close-up of each speaking face) in ``folder``."""
    from vrz_cli.io.gltf.pictures import demo_picture_jobs, render_pictures

    jobs = demo_picture_jobs([path for path in report.outputs if path.suffix == ".glb"], folder)
    render_pictures(jobs)
    for job in jobs:
        report.lines.append(f"pictured {job.glb.name}: {job.output}")

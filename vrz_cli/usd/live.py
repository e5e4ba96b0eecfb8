"""What ``vrz serve`` reads from an asset and writes back: its scene (skeleton, clips, blend shapes) and recorded clips.

The live server (:mod:`vrz_cli.server`) keeps each asset open for as long as
it runs. :func:`read_scene` turns the composed stage into plain numpy arrays
the server streams: per clip, joint-local rotations (F, J, 4, x y z w) and
translations (F, J, 3, metres) in skeleton order, and blend-shape weights
(F, B) in the avatar's blend-shape order; and, when ``vrz bake-muscles`` baked
meshes for a clip, the muscles' transforms and forces at that clip's frames
(:class:`Muscles`). :func:`reload_changed` reloads the
asset's layers whose files changed on disk and reports, through the asset's
:class:`~vrz_cli.usd.stage.View`, whether the composed stage changed.
:func:`write_recorded_clip` writes a motion controller's recording as a new clip
through the motion layer's :class:`~vrz_cli.usd.stage.Controller`, and
:func:`write_recorded_speech` a speech controller's weights as a new clip of
the speech layer (atomically, like every step).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.errors import BadDataError
from vrz_cli.usd.motion import hanim_joint_names, write_motion_clip
from vrz_cli.usd.skel import (animation_in_skeleton_order, blend_shape_weights, find_animations, find_skeleton_prim,
                              read_animation, read_skeleton)
from vrz_cli.usd.layer_files import quiet_usd
from vrz_cli.usd.stage import Asset


@dataclass(frozen=True, eq=False)
class Clip:
    """One clip as streamed: ``rotations`` (F, J, 4, x y z w), ``translations`` (F, J, 3, metres), ``weights`` (F, B)."""

    name: str
    frames_per_second: float
    rotations: np.ndarray
    translations: np.ndarray
    weights: np.ndarray

    @property
    def frame_count(self) -> int:
        return int(self.rotations.shape[0])

    @property
    def duration(self) -> float:
        """Seconds from the first to one past the last frame."""
        return self.frame_count / self.frames_per_second


MUSCLE_VALUES = 11
"""Values per muscle and frame in :attr:`Muscles.values`: translation (3, m), rotation (4, x y z w), scale (3), force (1, N)."""


@dataclass(frozen=True, eq=False)
class Muscles:
    """The baked muscles of one clip as streamed: per clip frame and muscle, the mesh's transform and force.

    ``names`` are the muscle meshes' names (the GLB's muscle node names,
    ``extras.vrz.muscle``); ``values`` (F, M, 11) float32 per frame of clip
    ``clip``: translation (metres, skeleton space: the GLB's muscle nodes sit
    beside the skeleton roots), rotation (x y z w), scale (unitless) and the
    action line's force (N, tension positive); ``force_range`` the lowest and
    highest force over the clip and every muscle (N).
    """

    clip: str
    names: tuple[str, ...]
    values: np.ndarray
    force_range: tuple[float, float]


@dataclass(frozen=True, eq=False)
class Scene:
    """An asset as the server sees it.

    ``joints`` are the skeleton's joint names (the GLB's node names),
    ``hanim`` their H-Anim names ("" when unmapped), ``root`` the first joint
    without a parent, ``rest_*`` the rest pose (metres), ``blend_shapes`` the
    union of the clips' channels and then the bound meshes' other blend shapes, ``clips`` the clips in stage order (at least
    one: an asset without clips gets ``rest``, one frame of the rest pose).
    """

    name: str
    joints: tuple[str, ...]
    hanim: tuple[str, ...]
    parents: np.ndarray
    root: int
    rest_rotations: np.ndarray
    rest_translations: np.ndarray
    blend_shapes: tuple[str, ...]
    clips: tuple[Clip, ...]
    frames_per_second: float
    meters_per_unit: float
    speech_audio: Path | None = None
    extras: dict = field(default_factory=dict)
    blend_shape_targets: tuple[str, ...] = ()
    """Per blend shape, the GLB's morph target name for it (``extras.targetNames``: an imported character's
    source name, else the USD name)."""
    muscles: Muscles | None = None
    """The baked muscles of one clip, or None (nothing baked, or a bake that no longer fits the clip)."""

    def clip(self, name: str) -> Clip | None:
        for clip in self.clips:
            if clip.name == name:
                return clip
        return None


def read_scene(asset: Asset) -> Scene:
    """The streamable scene of an open asset (see :class:`Scene`)."""
    skel_prim = find_skeleton_prim(asset)
    skeleton = read_skeleton(skel_prim)
    joint_paths = list(skeleton.joint_paths())
    meters = asset.meters_per_unit or 1.0
    fps = asset.time_codes_per_second or 24.0
    raw = []
    names: list[str] = []
    clip_times: dict[str, np.ndarray] = {}
    for prim in find_animations(asset.stage):
        animation = read_animation(prim, include_blend_shapes=True)
        translations, rotations = animation_in_skeleton_order(animation, joint_paths, skeleton)
        tokens, weights = blend_shape_weights(prim, animation["times"])
        for token in tokens:
            if token not in names:
                names.append(token)
        clip_fps = float(prim.GetCustomDataByKey("vrz:framesPerSecond") or fps)
        raw.append((prim.GetName(), clip_fps, rotations, translations * meters, tokens, weights))
        clip_times[prim.GetName()] = np.asarray(animation["times"], dtype=np.float64)
    # Every bound mesh's blend shapes too, so live speech can drive a face no clip animates yet.
    mesh_shapes = _mesh_blend_shapes(asset, skel_prim)
    names += [name for name in mesh_shapes if name not in names]
    clips = []
    for name, clip_fps, rotations, translations, tokens, weights in raw:
        frame_count = rotations.shape[0]
        table = np.zeros((frame_count, len(names)), dtype=np.float32)
        if weights is not None:
            columns = [names.index(token) for token in tokens]
            table[:, columns] = weights
        clips.append(Clip(name, clip_fps, quat.normalize(rotations).astype(np.float32),
                          translations.astype(np.float32), table))
    if not clips:
        clips.append(Clip("rest", fps, skeleton.rest_rotations[None].astype(np.float32),
                          (skeleton.rest_translations * meters)[None].astype(np.float32),
                          np.zeros((1, 0), dtype=np.float32)))
    roots = np.flatnonzero(skeleton.parents < 0)
    audio = asset.folder / "speech.wav"
    return Scene(
        name=asset.name,
        joints=tuple(skeleton.joint_names),
        hanim=hanim_joint_names(skel_prim, skeleton.joint_count),
        parents=skeleton.parents.copy(),
        root=int(roots[0]) if len(roots) else 0,
        rest_rotations=skeleton.rest_rotations.astype(np.float32),
        rest_translations=(skeleton.rest_translations * meters).astype(np.float32),
        blend_shapes=tuple(names),
        blend_shape_targets=tuple(mesh_shapes.get(name, name) for name in names),
        clips=tuple(clips),
        frames_per_second=float(clips[0].frames_per_second),
        meters_per_unit=float(meters),
        speech_audio=audio if audio.is_file() else None,
        muscles=read_muscles(asset, clip_times),
    )


def read_muscles(asset: Asset, clip_times: dict[str, np.ndarray]) -> Muscles | None:
    """The asset's baked muscle meshes (``vrz bake-muscles``) at the frames of the clip they were baked for.

    ``clip_times`` maps clip names to their frames' time codes. None when
    nothing was baked, the baked clip is gone, or the bake's samples are not
    at that clip's time codes (the clip was rewritten after the bake).
    """
    from vrz_cli.usd.muscle_bake import action_line_prims, read_baked_meshes

    baked = read_baked_meshes(asset.stage, asset.default_prim.GetPath().AppendChild("Musculature"))
    if not baked or baked[0].clip not in clip_times:
        return None
    clip = baked[0].clip
    times = clip_times[clip]
    meters = asset.meters_per_unit or 1.0
    forces_of = {}
    for prim in action_line_prims(asset.stage):
        relationship = prim.GetRelationship("muscle:geometry")
        force = prim.GetAttribute("muscle:force")
        if relationship and force:
            for target in relationship.GetTargets():
                forces_of[str(target)] = force
    columns, names = [], []
    for mesh in baked:
        if mesh.clip != clip:
            continue
        index = np.clip(np.searchsorted(mesh.times, times - 1e-6), 0, len(mesh.times) - 1)
        if not np.allclose(mesh.times[index], times, atol=1e-6):
            return None
        force = forces_of.get(mesh.path)
        forces = np.zeros(len(times)) if force is None else np.array([force.Get(float(t)) or 0.0 for t in times])
        columns.append(np.concatenate([mesh.translations[index] * meters, quat.normalize(mesh.orientations[index]),
                                       mesh.scales[index], forces[:, None]], axis=1))
        names.append(mesh.name)
    values = np.ascontiguousarray(np.stack(columns, axis=1), dtype=np.float32)
    if not np.isfinite(values).all():
        return None
    return Muscles(clip, tuple(names), values, (float(values[:, :, 10].min()), float(values[:, :, 10].max())))


@dataclass(frozen=True, eq=False)
class LiveSpeech:
    """An utterance for a live avatar: ``weights`` (F, len(names)) at ``frames_per_second``, frame
    ``preroll_frames`` at the audio's start; ``wav`` the 16-bit mono WAV file's bytes, ``duration`` its seconds."""

    text: str
    names: tuple[str, ...]
    weights: np.ndarray
    frames_per_second: float
    preroll_frames: int
    wav: bytes
    duration: float


def live_speech(asset: Asset, text: str, frames_per_second: float) -> LiveSpeech:
    """Speak ``text`` for the open asset as ``speech-sync`` would (espeak, the same coarticulation), writing nothing.

    BadDataError when no face bound to the skeleton shows visemes.
    """
    from dataclasses import replace

    from vrz_cli.speech.coarticulation import speech_curves, target_weights
    from vrz_cli.speech_sync import SpeechSyncOptions, speak
    from vrz_cli.usd import speech as usd_speech
    from vrz_cli.usd.integument import bound_mesh_prims

    options = SpeechSyncOptions(text=text)
    skel_prim = find_skeleton_prim(asset)
    faces = [usd_speech.face_targets(prim) for prim in bound_mesh_prims(asset.stage, skel_prim)]
    faces = [face for face in faces if face.has_visemes]
    if not faces:
        raise BadDataError("the avatar has no face with viseme blend shapes (speech-sync --add-face makes one)",
                           where=asset.root_path)
    utterance = speak(options)
    coarticulation = replace(options.coarticulation, frames_per_second=float(frames_per_second))
    curves, preroll = speech_curves(utterance, coarticulation)
    names, weights = target_weights(curves, faces, emotion=None, emotion_intensity=1.0,
                                    duration_seconds=utterance.duration + preroll / frames_per_second)
    return LiveSpeech(text, tuple(names), np.asarray(weights, dtype=np.float32), float(frames_per_second),
                      int(preroll), utterance.wav_bytes, float(utterance.duration))


def _mesh_blend_shapes(asset: Asset, skel_prim) -> dict[str, str]:
    """Blend-shape names of the meshes bound to the skeleton, in stage order → the GLB morph target name of each
    (the first mesh's, when two meshes give one USD name different source names)."""
    from pxr import UsdSkel

    from vrz_cli.usd.integument import blend_shape_source_names, bound_mesh_prims

    names: dict[str, str] = {}
    for prim in bound_mesh_prims(asset.stage, skel_prim):
        shapes = [str(name) for name in (UsdSkel.BindingAPI(prim).GetBlendShapesAttr().Get() or [])]
        for name, target in zip(shapes, blend_shape_source_names(prim, shapes)):
            names.setdefault(name, target)
    return names


def layer_files(asset: Asset) -> dict[Path, str]:
    """Resolved path of each entity layer and of the root layer → its entity ("root" for the root layer)."""
    files = {asset.root_path.resolve(): "root"}
    for entity in asset.entities():
        files[asset.layer_path(entity)] = entity
    return files


def reload_changed(asset: Asset, view, paths) -> tuple[list[str], bool]:
    """Reload the asset's layers among ``paths`` (files changed on disk); return (entities reloaded, stage changed).

    Only those layers are reloaded; the view's change notices say whether the
    composed stage changed (a layer rewritten with the same content does not).
    """
    files = layer_files(asset)
    reloaded = []
    view.changes()
    with quiet_usd():
        for path in paths:
            entity = files.get(Path(path).resolve())
            if entity is None:
                continue
            layer = asset.stage.GetRootLayer() if entity == "root" else asset.layer(entity)
            if not os.path.isfile(layer.realPath or ""):
                continue
            try:
                layer.Reload(force=True)
            except Exception as error:  # a half-written file from a non-atomic writer: keep the old content
                raise BadDataError(f"cannot reload the {entity!r} layer: {error}", where=path) from None
            reloaded.append(entity)
    return reloaded, bool(view.changes())


def write_recorded_clip(asset: Asset, scene: Scene, clip: str, rotations: np.ndarray, translations: np.ndarray,
                        frames_per_second: float) -> None:
    """Write recorded local rotations (F, J, 4) and translations (F, J, 3, metres) as clip ``clip`` of the motion layer.

    Through the motion layer's Controller: the layer file is replaced
    atomically and no other layer may change.
    """
    skel_prim = find_skeleton_prim(asset)
    skeleton: Skeleton = read_skeleton(skel_prim)
    meters = asset.meters_per_unit or 1.0
    write_motion_clip(asset, skeleton, clip, np.asarray(translations, dtype=np.float64) / meters,
                      quat.normalize(np.asarray(rotations, dtype=np.float64)),
                      frames_per_second=frames_per_second, source_name="vrz serve", bind=False)


SPEECH_CLIPS_SCOPE = "SpeechClips"
"""The scope of the speech layer that recorded speech clips go to: ``<Root>/SpeechClips/<clip>``."""


def write_recorded_speech(asset: Asset, clip: str, names, weights: np.ndarray, frames_per_second: float) -> None:
    """Write recorded blend-shape weights (F, len(names), 0…1) as clip ``clip`` of the speech layer.

    ``names`` are the USD blend-shape names (the snapshot's ``blend_shapes``).
    The clip is a SkelAnimation ``<Root>/SpeechClips/<clip>`` of the same kind
    as speech-sync's ``SpeechAnimation``: the skeleton's joints held at their
    rest transforms (the rotations sampled at every frame, since exporters
    take a clip's frames from its joint samples), ``blendShapes`` = ``names``
    and ``blendShapeWeights`` at time codes 0 … F−1, ``vrz:framesPerSecond``
    in customData. It is not bound: the skeleton's animation source stays.
    Through the speech layer's Controller: the layer file is replaced
    atomically and no other layer may change.
    """
    from pxr import UsdGeom, UsdSkel, Vt

    from vrz_cli.usd.skel import set_frame_samples

    skel_prim = find_skeleton_prim(asset)
    skeleton: Skeleton = read_skeleton(skel_prim)
    samples = np.ascontiguousarray(weights, dtype=np.float32)
    frames = int(samples.shape[0])
    root_path = asset.default_prim.GetPath()
    with asset.controller("speech") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root_path.AppendChild(SPEECH_CLIPS_SCOPE))
        path = root_path.AppendChild(SPEECH_CLIPS_SCOPE).AppendChild(clip)
        animation = UsdSkel.Animation.Define(stage, path)
        animation.CreateJointsAttr(Vt.TokenArray(skeleton.joint_paths()))
        animation.CreateTranslationsAttr(
            Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(skeleton.rest_translations, np.float32)))
        animation.CreateScalesAttr(Vt.Vec3hArray.FromNumpy(np.ones((skeleton.joint_count, 3), dtype=np.float16)))
        rest = Vt.QuatfArray.FromNumpy(np.ascontiguousarray(skeleton.rest_rotations, np.float32))
        set_frame_samples(animation.CreateRotationsAttr(), [rest] * frames)
        animation.CreateBlendShapesAttr(Vt.TokenArray([str(name) for name in names]))
        set_frame_samples(animation.CreateBlendShapeWeightsAttr(), samples, Vt.FloatArray.FromNumpy)
        prim = animation.GetPrim()
        prim.SetCustomDataByKey("vrz:source", "vrz serve")
        prim.SetCustomDataByKey("vrz:framesPerSecond", float(frames_per_second))
        prim.SetCustomDataByKey("vrz:frameCount", frames)

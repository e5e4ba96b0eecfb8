"""The avatars of ``vrz serve``: an open asset each, its playback clock, its controllers and its exported GLB.

All pxr work (opening, reloading, exporting, writing recorded clips) runs on
one worker thread (:attr:`UsdWorker.executor`): USD stages are not shared
between threads, and the event loop never waits on a layer parse.
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.server.journal import JOURNAL_NAME, Journal, read_journal

logger = logging.getLogger(__name__)


def content_hash(folder: Path, files) -> str:
    """First 16 hex digits of the SHA-256 of the asset's layer files and textures (names and bytes)."""
    digest = hashlib.sha256()
    paths = sorted(set(files) | {path for path in (folder / "textures").glob("*") if path.is_file()})
    for path in paths:
        digest.update(os.fsencode(path.name) + b"\0")
        try:
            digest.update(path.read_bytes())
        except OSError:
            digest.update(b"\1missing")
    return digest.hexdigest()[:16]


@dataclass
class Loaded:
    """What the worker thread hands the event loop for one avatar: the scene and its GLB."""

    scene: object
    glb_hash: str
    glb_path: Path


class UsdWorker:
    """Opens assets and exports their GLBs on one thread."""

    def __init__(self, cache: Path) -> None:
        self.cache = Path(cache)
        self.executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="vrz-usd")
        self.reloads: list[tuple[str, ...]] = []
        """The entities reloaded by each live change, oldest first (at most 100 kept)."""

    def open(self, folder: Path):
        """(asset, view, Loaded) of the asset at ``folder``."""
        from vrz_cli.usd.stage import Asset

        asset = Asset.open(folder)
        return asset, asset.view(), self.load(asset)

    def load(self, asset) -> Loaded:
        from vrz_cli.usd.live import layer_files, read_scene

        scene = read_scene(asset)
        glb_hash = content_hash(asset.folder, layer_files(asset))
        return Loaded(scene, glb_hash, self.export(asset.folder, glb_hash))

    def export(self, folder: Path, glb_hash: str) -> Path:
        from vrz_cli.export_gltf import ExportGltfOptions, export_gltf

        target = self.cache / f"{glb_hash}.glb"
        if not target.is_file():
            self.cache.mkdir(parents=True, exist_ok=True)
            export_gltf(folder, target, ExportGltfOptions(validate=False, lods=False))
        return target

    def reload(self, asset, view, paths) -> Loaded | None:
        """The new Loaded when the files ``paths`` changed the composed stage; None when nothing changed."""
        from vrz_cli.usd.live import reload_changed

        entities, changed = reload_changed(asset, view, paths)
        self.reloads = [*self.reloads[-99:], tuple(entities)]
        if not changed:
            return None
        logger.info("%s: reloaded %s", asset.name, ", ".join(entities))
        return self.load(asset)

    def replay_journal(self, asset) -> str | None:
        """Write a journal left by a killed server as a clip; the clip name, or None when there was none."""
        from vrz_cli.usd.live import read_scene, write_recorded_clip

        path = asset.folder / JOURNAL_NAME
        if not path.is_file() or path.is_symlink():
            return None
        scene = read_scene(asset)
        recorded = read_journal(path, len(scene.joints))
        if recorded is None:
            logger.warning("%s: ignored an unreadable recording journal", path)
            path.unlink(missing_ok=True)
            return None
        header, rotations, translations = recorded
        clip = unique_clip_name(scene, header["clip"])
        write_recorded_clip(asset, scene, clip, rotations, translations, header["frames_per_second"])
        path.unlink(missing_ok=True)
        logger.info("%s: replayed the recording journal as clip %r (%d frames)", asset.name, clip, len(rotations))
        return clip

    def write_recording(self, asset, journal: Journal, clip: str) -> int:
        from vrz_cli.usd.live import read_scene, write_recorded_clip

        journal.close()
        scene = read_scene(asset)
        recorded = read_journal(journal.path, len(scene.joints))
        if recorded is None:
            journal.remove()
            return 0
        header, rotations, translations = recorded
        write_recorded_clip(asset, scene, unique_clip_name(scene, clip), rotations, translations,
                            header["frames_per_second"])
        journal.remove()
        return len(rotations)

    def close(self) -> None:
        self.executor.shutdown(wait=True)


def unique_clip_name(scene, stem: str) -> str:
    """``stem``, or ``stem_2``, ``stem_3`` … when the asset already has a clip of that name."""
    names = {clip.name for clip in scene.clips}
    if stem not in names:
        return stem
    number = 2
    while f"{stem}_{number}" in names:
        number += 1
    return f"{stem}_{number}"


class Avatar:
    """One asset being served: its scene, playback state and live controller input.

    Playback: ``clip_time`` runs at ``speed`` from the anchor ``(server
    time, clip time)`` while playing and wraps at the clip's duration.
    """

    def __init__(self, avatar_id: int, folder: Path, asset, view, loaded: Loaded) -> None:
        self.id = avatar_id
        self.folder = folder
        self.asset = asset
        self.view = view
        self.sequence = 0
        self.playing = True
        self.speed = 1.0
        self.controllers: dict[str, object] = {}
        self.live_pose: tuple[np.ndarray, np.ndarray] | None = None
        self.live_weights: np.ndarray | None = None
        self.journal: Journal | None = None
        self.recording_clip: str | None = None
        self._anchor = (0.0, 0.0)
        self.update(loaded)
        self.clip = self.scene.clips[0]

    def update(self, loaded: Loaded) -> None:
        self.scene = loaded.scene
        self.glb_hash = loaded.glb_hash
        self.glb_path = loaded.glb_path
        current = getattr(self, "clip", None)
        self.clip = (self.scene.clip(current.name) if current is not None else None) or self.scene.clips[0]
        if self.live_pose is not None and self.live_pose[0].shape[0] != len(self.scene.joints):
            self.live_pose = None
        if self.live_weights is not None and self.live_weights.shape[0] != len(self.scene.blend_shapes):
            self.live_weights = None

    @property
    def frames_per_second(self) -> float:
        return float(self.clip.frames_per_second)

    def clip_time(self, now: float) -> float:
        anchor_time, anchor_clip = self._anchor
        value = anchor_clip + (self.speed * (now - anchor_time) if self.playing else 0.0)
        duration = self.clip.duration
        return value % duration if duration > 0 else 0.0

    def set_time(self, now: float, clip_time: float) -> None:
        self._anchor = (now, float(clip_time))

    def play(self, now: float, clip_name: str | None) -> bool:
        if clip_name is not None:
            clip = self.scene.clip(clip_name)
            if clip is None:
                return False
            if clip is not self.clip:
                self.clip = clip
                self.set_time(now, 0.0)
        self.set_time(now, self.clip_time(now))
        self.playing = True
        return True

    def pause(self, now: float) -> None:
        self.set_time(now, self.clip_time(now))
        self.playing = False

    def set_speed(self, now: float, speed: float) -> None:
        self.set_time(now, self.clip_time(now))
        self.speed = speed

    def pose(self, now: float) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """(clip time, rotations (J, 4), translations (J, 3, m), weights (B,)) at server time ``now``."""
        clip_time = self.clip_time(now)
        frame = min(int(math.floor(clip_time * self.clip.frames_per_second + 1e-6)), self.clip.frame_count - 1)
        if self.live_pose is not None and "motion" in self.controllers:
            rotations, translations = self.live_pose
        else:
            rotations, translations = self.clip.rotations[frame], self.clip.translations[frame]
        weights = self.clip.weights[frame]
        if self.live_weights is not None and "speech" in self.controllers:
            weights = self.live_weights
        return clip_time, rotations, translations, weights

    def describe(self, now: float) -> dict:
        """The avatar's entry in a snapshot."""
        scene = self.scene
        return {
            "id": self.id, "name": scene.name, "glb": f"/assets/{self.id}/{self.glb_hash}.glb",
            "frames_per_second": self.frames_per_second,
            "clips": [{"name": clip.name, "frame_count": clip.frame_count, "frames_per_second": clip.frames_per_second}
                      for clip in scene.clips],
            "clip": self.clip.name, "playing": self.playing, "speed": self.speed, "time": self.clip_time(now),
            "joints": list(scene.joints), "hanim": list(scene.hanim), "parents": [int(p) for p in scene.parents],
            "blend_shapes": list(scene.blend_shapes),
            "controllers": sorted(self.controllers),
        }

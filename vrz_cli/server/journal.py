"""The recording journal of ``vrz serve --record``: what a motion controller sent, on disk as it arrives.

One file per avatar asset, ``<asset folder>/.serve-journal-motion.vrzj``::

    one JSON header line: {"journal": 1, "asset", "clip", "joints", "frames_per_second"}
    records: u32 byte count n, then n bytes = f64 seconds since the recording began,
             J × 4 f32 rotations, J × 3 f32 translations (metres)

Each record is one ``write`` (it is in the kernel's page cache at once, so a
``kill -9`` loses nothing written); the file is fsynced at most once a
second (a power cut loses at most that second). A truncated last record is
ignored on replay. :func:`read_journal` turns a journal into frames at the
avatar's frame rate (each output frame holds the latest pose received).
"""

from __future__ import annotations

import json
import os
import struct
import time
from pathlib import Path

import numpy as np

JOURNAL_NAME = ".serve-journal-motion.vrzj"
_LENGTH = struct.Struct("<I")
MAX_HEADER = 4096
MAX_RECORDING_SECONDS = 3600.0
"""A recording stops growing after an hour (disk and memory stay bounded)."""


class Journal:
    """An open journal being appended to."""

    def __init__(self, path: Path, *, asset: str, clip: str, joints: int, frames_per_second: float) -> None:
        self.path = Path(path)
        self.joints = int(joints)
        self.frames = 0
        self._started = time.monotonic()
        self._synced = self._started
        header = {"journal": 1, "asset": asset, "clip": clip, "joints": self.joints,
                  "frames_per_second": float(frames_per_second)}
        self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | getattr(os, "O_NOFOLLOW", 0), 0o644)
        os.write(self._fd, (json.dumps(header) + "\n").encode())
        os.fsync(self._fd)

    def append(self, rotations: np.ndarray, translations: np.ndarray) -> bool:
        """Append one pose; False (nothing written) once the recording is at its length limit."""
        if self._fd is None:
            return False
        now = time.monotonic()
        elapsed = now - self._started
        if elapsed > MAX_RECORDING_SECONDS:
            return False
        body = struct.pack("<d", elapsed) + np.ascontiguousarray(rotations, "<f4").tobytes() + \
            np.ascontiguousarray(translations, "<f4").tobytes()
        os.write(self._fd, _LENGTH.pack(len(body)) + body)
        self.frames += 1
        if now - self._synced >= 1.0:
            os.fsync(self._fd)
            self._synced = now
        return True

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def remove(self) -> None:
        self.close()
        self.path.unlink(missing_ok=True)


def read_journal(path: Path, joint_count: int | None = None) -> tuple[dict, np.ndarray, np.ndarray] | None:
    """(header, rotations (F, J, 4), translations (F, J, 3)) resampled at the header's frame rate; None when empty or foreign."""
    try:
        data = Path(path).read_bytes()
    except OSError:
        return None
    newline = data.find(b"\n", 0, MAX_HEADER)
    if newline < 0:
        return None
    try:
        header = json.loads(data[:newline])
        joints = int(header["joints"])
        fps = float(header["frames_per_second"])
        header["clip"] = str(header["clip"])
    except (ValueError, KeyError, TypeError):
        return None
    if header.get("journal") != 1 or joints <= 0 or not 0 < fps <= 1000 or (joint_count is not None and joints != joint_count):
        return None
    size = 8 + 28 * joints
    times, poses = [], []
    offset = newline + 1
    while offset + 4 <= len(data):
        (length,) = _LENGTH.unpack_from(data, offset)
        if length != size or offset + 4 + length > len(data):
            break
        (elapsed,) = struct.unpack_from("<d", data, offset + 4)
        times.append(elapsed)
        poses.append(np.frombuffer(data, "<f4", 7 * joints, offset + 12))
        offset += 4 + length
    if not poses:
        return None
    times = np.array(times)
    poses = np.array(poses)
    frame_times = np.arange(0.0, times[-1] - times[0] + 1e-9, 1.0 / fps) + times[0]
    if frame_times[-1] < times[-1] - 1e-9:
        # The clip ends on the last pose received, one frame after the last whole frame.
        frame_times = np.append(frame_times, times[-1])
    index = np.clip(np.searchsorted(times, frame_times, side="right") - 1, 0, len(times) - 1)
    frames = poses[index]
    rotations = frames[:, :4 * joints].reshape(-1, joints, 4)
    translations = frames[:, 4 * joints:].reshape(-1, joints, 3)
    return header, rotations, translations

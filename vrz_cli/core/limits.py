"""Resource bounds checked before anything is allocated: frame rates and joint samples.

A few bytes of input can ask for gigabytes: ``--fps 1e7`` on a one-second
clip, a BVH whose ``Frame Time`` is a microsecond, a glTF animation whose
last key is at 10⁹ seconds. Every step that builds a frame grid checks it
here first and refuses with one clear line instead of exhausting memory.

* :data:`MAX_FRAMES_PER_SECOND` — 1,000 frames (or weight samples) per
  second: far above any capture or display rate (mocap runs at 120–480).
* :data:`MAX_JOINT_SAMPLES` — 20 million samples (frames × channels, a
  channel being a joint or a blend shape) in one clip: about 1.1 GB of
  float64 rotations and translations, e.g. 1 hour of a 90-joint skeleton at
  60 fps. The longest CMU clip (≈ 10 min of 31 joints at 120 fps) is 2.3
  million.
"""

from __future__ import annotations

import math
import os

from vrz_cli.errors import UsageError, VrzError

MAX_FRAMES_PER_SECOND = 1000.0
"""The highest frame rate (frames or weight samples per second) any step accepts."""
MAX_JOINT_SAMPLES = 20_000_000
"""The most frames × channels (joints, blend shapes) one clip may hold."""


def check_frame_rate(value: object, parameter: str = "frames_per_second", *, where: str | os.PathLike | None = None,
                     error: type[VrzError] = UsageError, what: str | None = None) -> float:
    """``value`` as a float of frames per second, refused unless finite, positive and ≤ :data:`MAX_FRAMES_PER_SECOND`.

    ``parameter`` names the option in the message (given as a parameter, so
    the CLI shows its flag); ``what`` replaces it for rates read from a file
    (then ``error`` is usually :class:`~vrz_cli.errors.BadDataError`).
    """
    name = what or parameter
    parameters = () if what else (parameter,)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise error(f"{name} must be a positive number, got {value!r}", where=where, parameters=parameters)
    if value > MAX_FRAMES_PER_SECOND:
        raise error(f"{name} must be at most {MAX_FRAMES_PER_SECOND:g} frames per second, got {value:g}",
                    where=where, parameters=parameters)
    return float(value)


def check_joint_samples(frames: int, channels: int, what: str = "the clip", *, where: str | os.PathLike | None = None,
                        error: type[VrzError] = UsageError) -> None:
    """Refuse ``frames`` × ``channels`` above :data:`MAX_JOINT_SAMPLES` (before the arrays are made)."""
    samples = int(frames) * max(int(channels), 1)
    if samples > MAX_JOINT_SAMPLES:
        raise error(f"{what} would hold {int(frames):,} frames × {int(channels):,} channels = {samples:,} samples;"
                    f" at most {MAX_JOINT_SAMPLES:,} are allowed (lower the frame rate or split the clip)", where=where)

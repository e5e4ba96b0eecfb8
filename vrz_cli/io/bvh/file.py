"""The in-memory BVH file and its plain helpers: frame-rate snapping, USD-safe joint names.

:class:`BvhFile` keeps a parsed file close to its text: OFFSETs and position
channels in file units, rotation channels in degrees, joints parents first in
file order, ``frame_time`` in seconds per frame as written.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from vrz_cli.core.names import unique_names
from vrz_cli.errors import UsageError

MAX_JOINTS = 4_096
"""Most ROOT/JOINT entries (and, separately, End Sites) one file may declare.

Motion-capture skeletons have 20–100 joints, game and film rigs with fingers
and face joints a few hundred, the largest production rigs about 1,000; 4,096
leaves room for those. Past it every later step grows with the joint count
(a mannequin capsule of about 200 vertices per bone, one site per End Site),
so a file of 20,000 sibling joints is refused at its first joint over the
limit instead of running for minutes."""

MAX_CHANNELS_PER_JOINT = 6

STANDARD_CHANNELS = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")
#: Lower-case channel name → its standard spelling (files use any letter case).
CHANNEL_BY_LOWER = {name.lower(): name for name in STANDARD_CHANNELS}


def _frozen(values, dtype) -> np.ndarray:
    """A read-only array; writable input is copied so the caller's array stays theirs.

    Read-only arrays (the parser's own) are kept as they are, which saves a
    copy of the motion block.
    """
    array = np.asarray(values, dtype=dtype)
    if array.flags.writeable:
        array = array.copy()
        array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class BvhEndSite:
    """An ``End Site`` block: a tip offset under joint ``parent`` (file units, joint-local)."""

    parent: int
    offset: np.ndarray
    line: int

    def __post_init__(self) -> None:
        offset = _frozen(self.offset, np.float64)
        if offset.shape != (3,):
            raise UsageError(f"an End Site offset is a 3-vector, got shape {offset.shape!r}")
        object.__setattr__(self, "offset", offset)


@dataclass(frozen=True, eq=False)
class BvhFile:
    """A parsed BVH file, kept close to the text.

    ``joint_names`` are verbatim (spaces, colons and duplicates kept; see
    :func:`sanitize_joint_names`), parents first in file order. ``parents`` (J,)
    int64 is -1 for roots. ``offsets`` (J, 3) are joint-local OFFSETs in file
    units. ``channels`` lists each joint's channel names in file order,
    normalised to ``Xposition`` … ``Zrotation``. ``motion`` (F, C) float64 holds
    the raw channel values (file units and degrees), one row per frame, the
    columns of joint ``j`` starting at ``channel_columns()[j]``. ``frame_time``
    is seconds per frame as written. Line numbers are 1-based.
    Arrays are read-only.
    """

    source: str
    joint_names: tuple[str, ...]
    parents: np.ndarray
    offsets: np.ndarray
    channels: tuple[tuple[str, ...], ...]
    end_sites: tuple[BvhEndSite, ...]
    frame_time: float
    motion: np.ndarray
    joint_lines: tuple[int, ...]
    motion_line: int

    def __post_init__(self) -> None:
        joint_count = len(self.joint_names)
        parents = _frozen(self.parents, np.int64)
        offsets = _frozen(self.offsets, np.float64)
        channel_count = sum(len(names) for names in self.channels)
        motion = _frozen(self.motion, np.float64)
        if len(self.channels) != joint_count or len(self.joint_lines) != joint_count:
            raise UsageError(f"channels and joint_lines need one entry per joint ({joint_count})")
        if parents.shape != (joint_count,) or offsets.shape != (joint_count, 3):
            raise UsageError(
                f"parents must be ({joint_count},) and offsets ({joint_count}, 3), got {parents.shape!r} and {offsets.shape!r}"
            )
        if motion.ndim != 2 or motion.shape[1] != channel_count:
            raise UsageError(f"motion must be (F, {channel_count}), got shape {motion.shape!r}")
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "offsets", offsets)
        object.__setattr__(self, "motion", motion)

    @property
    def joint_count(self) -> int:
        return len(self.joint_names)

    @property
    def frame_count(self) -> int:
        return int(self.motion.shape[0])

    @property
    def channel_count(self) -> int:
        return int(self.motion.shape[1])

    @property
    def frames_per_second(self) -> float:
        """The intended frame rate, ``1 / frame_time`` snapped by :func:`snap_frame_rate`."""
        return snap_frame_rate(self.frame_time)

    def channel_columns(self) -> np.ndarray:
        """(J,) int64: the first motion column of each joint (its channels follow in file order)."""
        counts = np.array([len(names) for names in self.channels], dtype=np.int64)
        return np.concatenate(([0], np.cumsum(counts)[:-1])).astype(np.int64) if len(counts) else counts


_COMMON_INTEGER_RATES = (
    8, 10, 12, 15, 16, 20, 24, 25, 30, 48, 50, 60, 72, 75, 90, 96, 100, 120,
    144, 150, 180, 200, 240, 250, 300, 360, 480, 500, 600, 960, 1000,
)
_COMMON_NTSC_RATES = tuple(rate * 1000.0 / 1001.0 for rate in (24, 30, 48, 60, 120, 240))


def frame_seconds(frame_time: object) -> float:
    """``frame_time`` as a float of seconds per frame; UsageError unless it is positive and finite."""
    try:
        seconds = float(frame_time)
    except (TypeError, ValueError):
        raise UsageError(f"frame_time must be a number of seconds, got {frame_time!r}") from None
    if not (math.isfinite(seconds) and seconds > 0.0):
        raise UsageError(f"frame_time must be positive and finite seconds, got {frame_time!r}")
    return seconds


def snap_frame_rate(frame_time: float) -> float:
    """The intended frames per second for a ``frame_time`` in seconds.

    The rule, in order:

    1. If ``1 / frame_time`` is an integer up to float noise (relative 1e-9),
       that integer: ``0.04`` → 25, ``0.008`` → 125, ``1/60`` → 60.
    2. Otherwise the frame time is taken as written, to the digits of its
       shortest decimal form (``0.0083333`` has 7 decimals, so it stands for
       any value within ±5e-8). If the frame time of a common rate (8 … 1000
       fps: 24, 25, 30, 48, 50, 60, 90, 100, 120, 240, …) rounds to the written
       value, the common rate closest to ``1 / frame_time`` wins:
       ``0.0083333`` → 120, ``0.033333`` → 30, ``0.041667`` → 24. Integer
       rates are tried before the NTSC ones (24000/1001, 30000/1001, …),
       which are used when only they fit: ``0.033367`` → 29.97….
    3. Otherwise ``1 / frame_time`` rounded to 6 significant digits.
    """
    seconds = frame_seconds(frame_time)
    rate = 1.0 / seconds
    if not math.isfinite(rate):
        raise UsageError(f"frame time is too small to give a frame rate: {frame_time!r}")
    nearest = round(rate)
    if nearest >= 1 and abs(rate - nearest) <= 1e-9 * rate:
        return float(nearest)
    from decimal import Decimal  # here: only rates off a whole number get here, and decimal costs a millisecond to load

    exponent = Decimal(repr(seconds)).as_tuple().exponent
    half_unit = 0.5 * 10.0 ** int(exponent) * (1.0 + 1e-9)
    for candidates in (_COMMON_INTEGER_RATES, _COMMON_NTSC_RATES):
        fitting = [candidate for candidate in candidates if abs(1.0 / candidate - seconds) <= half_unit]
        if fitting:
            return float(min(fitting, key=lambda candidate: abs(candidate - rate)))
    return float(f"{rate:.6g}")


_NOT_IDENTIFIER = re.compile(r"[^A-Za-z0-9_]")


def sanitize_joint_names(names: Sequence[str]) -> tuple[str, ...]:
    """Unique USD identifiers (``[A-Za-z_][A-Za-z0-9_]*``) for joint names, order kept.

    Every character outside ``A-Z a-z 0-9 _`` becomes ``_`` (``mixamorig:Hips``
    → ``mixamorig_Hips``, ``Left Arm`` → ``Left_Arm``); a leading digit gets a
    ``_`` prefix (``1abc`` → ``_1abc``); an empty name becomes ``_``. The first
    occurrence of a name keeps it; later ones get ``_2``, ``_3`` … , skipping
    suffixes that another name already has. Deterministic, no randomness.
    """
    bases: list[str] = []
    for name in names:
        if not isinstance(name, str):
            raise UsageError(f"joint names must be strings, got {name!r}")
        identifier = _NOT_IDENTIFIER.sub("_", name)
        if not identifier:
            identifier = "_"
        elif identifier[0].isdigit():
            identifier = "_" + identifier
        bases.append(identifier)
    return tuple(unique_names(bases, avoid_bases=True))

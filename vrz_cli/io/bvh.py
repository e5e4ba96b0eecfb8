"""BVH (Biovision Hierarchy) motion capture: parser, joint-local transforms, writer.

Conventions:

* **Units.** OFFSETs and position channels stay in the file's units (CMU files
  use about 0.0564 m per unit); :func:`local_transforms` multiplies them by an
  explicit ``scale``.
* **Angles.** BVH rotation channels are degrees; everything returned here is
  radians or quaternions.
* **Quaternions** are x, y, z, w (w last), acting on column vectors, as in
  :mod:`vrz_cli.core.quat`.
* **Rotation order.** A joint's rotation channels, in file order, compose its
  rotation left to right: ``Zrotation Xrotation Yrotation`` is
  ``R = Rz · Rx · Ry`` (intrinsic rotations, column vectors). Every joint has
  its own order; any subset of the three axes is allowed.
* **Position channels** replace the joint's OFFSET on the axes they name (the
  Blender reading). Files that carry 6 channels on every joint store the bone
  vectors there; adding them to the OFFSET would double every bone.
* **Space.** Translations and rotations are joint-local (relative to the parent
  joint, or to skel space for a root). Joints are ordered parents first, in
  file order; several ROOTs (a forest) are allowed.
* **Time.** Motion rows are frames; ``frame_time`` is seconds per frame as
  written, :func:`snap_frame_rate` turns it into the intended frames per second.

The parser is linear in the file size: the hierarchy is read line by line with
an explicit stack (no recursion, at most :data:`MAX_JOINTS` joints), the motion
block is converted to floats in one numpy call. Malformed input of any kind,
binary garbage included, raises :class:`~vrz_cli.errors.ParseError` with the
file and 1-based line.
"""

from __future__ import annotations

import io
import logging
import math
import os
import re
import warnings
from dataclasses import dataclass
from decimal import Decimal
from typing import Sequence

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, ParseError, UsageError

logger = logging.getLogger(__name__)

__all__ = [
    "MAX_JOINTS",
    "MAX_CHANNELS_PER_JOINT",
    "BvhEndSite",
    "BvhFile",
    "parse_bvh",
    "read_bvh",
    "snap_frame_rate",
    "sanitize_joint_names",
    "local_transforms",
    "format_bvh",
    "write_bvh",
]

MAX_JOINTS = 65_536
"""Most ROOT/JOINT entries (and, separately, End Sites) one file may declare."""

MAX_CHANNELS_PER_JOINT = 6

STANDARD_CHANNELS = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")
_CHANNEL_BY_LOWER = {name.lower(): name for name in STANDARD_CHANNELS}
_AXES = "XYZ"

# A header number: optional sign, digits with an optional fraction (or a
# leading-dot fraction), optional exponent. ASCII only, so that float()'s
# extras (underscores, "nan", "infinity", non-ASCII digits) are rejected.
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
_INTEGER = re.compile(r"[+-]?[0-9]+", re.ASCII)
_FRAMES_LINE = re.compile(r"frames\s*:\s*(\S*)(.*)", re.IGNORECASE | re.ASCII | re.DOTALL)
_FRAME_TIME_LINE = re.compile(r"frame\s+time\s*:\s*(\S*)(.*)", re.IGNORECASE | re.ASCII | re.DOTALL)

# Bytes a motion block may contain: digits, signs, decimal points, exponent
# markers and the three separators. Anything else (letters of "nan"/"inf",
# NUL, form feeds, non-ASCII) is rejected before float conversion.
_MOTION_SEPARATORS = b" \t\n"
_MOTION_ALPHABET = b"0123456789+-.eE" + _MOTION_SEPARATORS
_MOTION_BYTE_ALLOWED = np.zeros(256, dtype=bool)
_MOTION_BYTE_ALLOWED[list(_MOTION_ALPHABET)] = True
_MOTION_BYTE_SEPARATOR = np.zeros(256, dtype=bool)
_MOTION_BYTE_SEPARATOR[list(_MOTION_SEPARATORS)] = True

_LEADING_SEPARATORS = re.compile(rb"[ \t\n]*")

_MAX_SHOWN = 40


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


# ---------------------------------------------------------------------------
# Reading


def read_bvh(path: str | os.PathLike, *, lenient: bool = False) -> BvhFile:
    """Read and parse the BVH file at ``path``; see :func:`parse_bvh`.

    A missing or unreadable path is a :class:`UsageError`; bad content is a
    :class:`ParseError` whose ``where`` is ``path:line``.
    """
    where = os.fspath(path)
    try:
        with open(where, "rb") as stream:
            raw = stream.read()
    except FileNotFoundError:
        raise UsageError(f"BVH file not found: {where!r}", where=where) from None
    except (IsADirectoryError, PermissionError, NotADirectoryError) as error:
        raise UsageError(f"cannot read BVH file {where!r}: {error.strerror}", where=where) from None
    except OSError as error:
        raise BadDataError(f"cannot read BVH file {where!r}: {error.strerror}", where=where) from None
    return parse_bvh(raw, lenient=lenient, name=where)


def parse_bvh(source: str | os.PathLike | bytes, *, lenient: bool = False, name: str | None = None) -> BvhFile:
    """Parse BVH content.

    ``source`` is the BVH text (``str``), its raw bytes (decoded as UTF-8, or
    Latin-1 when that fails, so any byte string decodes), or an
    ``os.PathLike`` path, which is read like :func:`read_bvh`. ``name`` labels
    the result's ``source`` and error locations (default ``"<string>"``).

    Accepted: LF, CRLF and CR line endings, tabs, blank lines, trailing
    whitespace, a missing final newline, exponents and leading-dot numbers,
    keywords in any letter case, any channel order or subset on any joint,
    roots without position channels, several roots, joint names with spaces,
    colons or duplicates.

    ``Frames: N`` must match the rows that follow. With ``lenient=True`` a
    shorter motion is used as it is, rows beyond ``N`` are dropped, and an
    incomplete last row (a truncated file) is dropped; each case logs a
    warning. A row with the wrong number of values anywhere else, and every
    non-finite or non-numeric value in the used rows, stays an error.
    """
    if isinstance(source, os.PathLike):
        if name is None:
            return read_bvh(source, lenient=lenient)
        bvh = read_bvh(source, lenient=lenient)
        return _relabel(bvh, name)
    where = name if name is not None else "<string>"
    if isinstance(source, (bytes, bytearray, memoryview)):
        text = _decode(bytes(source))
    elif isinstance(source, str):
        text = source
    else:
        raise UsageError(f"parse_bvh needs BVH text, bytes or a path, got {type(source).__name__!r}")
    if text.startswith("\ufeff"):
        text = text[1:]
    # One line-ending convention keeps line numbers right for CRLF and old Mac
    # CR files alike; a CRLF counts as one line break.
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return _Parser(text, where, lenient).parse()


def _relabel(bvh: BvhFile, name: str) -> BvhFile:
    return BvhFile(
        source=name,
        joint_names=bvh.joint_names,
        parents=bvh.parents,
        offsets=bvh.offsets,
        channels=bvh.channels,
        end_sites=bvh.end_sites,
        frame_time=bvh.frame_time,
        motion=bvh.motion,
        joint_lines=bvh.joint_lines,
        motion_line=bvh.motion_line,
    )


def _decode(raw: bytes) -> str:
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        # Latin-1 maps every byte to one character, so decoding cannot fail
        # and byte offsets stay line-accurate; garbage is rejected later.
        return raw.decode("latin-1")


def _bounded_integer(token: str) -> int | None:
    """``int(token)`` for a matched integer token, or None past 18 digits.

    Python refuses int() on more than 4300 digits; nothing in a BVH file needs
    more than 18, so longer counts are rejected before conversion.
    """
    digits = token.lstrip("+-").lstrip("0")
    return int(token) if len(digits) <= 18 else None


def _shown(text: str) -> str:
    return text if len(text) <= _MAX_SHOWN else text[:_MAX_SHOWN] + "…"


def _motion_value_budget() -> int:
    """How many float64 motion values one parse may allocate: a quarter of physical memory."""
    try:
        physical_bytes = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        physical_bytes = 8 << 30
    return max(1 << 20, physical_bytes // 4 // 8)


class _Parser:
    """One parse: the hierarchy line by line, then the motion block in bulk."""

    def __init__(self, text: str, where: str, lenient: bool):
        self.text = text
        self.where = where
        self.lenient = lenient
        self.position = 0
        self.line_number = 0
        self.joint_names: list[str] = []
        self.parents: list[int] = []
        self.offsets: list[tuple[float, float, float] | None] = []
        self.channels: list[tuple[str, ...] | None] = []
        self.joint_lines: list[int] = []
        self.end_sites: list[list] = []  # [parent, offset or None, line]

    # -- helpers ----------------------------------------------------------

    def error(self, message: str, line: int | None = None) -> ParseError:
        return ParseError(message, where=self.where, line=self.line_number if line is None else line)

    def next_line(self) -> str | None:
        if self.position > len(self.text):
            return None
        end = self.text.find("\n", self.position)
        if end < 0:
            end = len(self.text)
        line = self.text[self.position : end]
        self.position = end + 1
        self.line_number += 1
        return line

    def number(self, token: str, what: str) -> float:
        if not _NUMBER.fullmatch(token):
            raise self.error(f"{what}: not a number: {_shown(token)!r}")
        value = float(token)
        if not math.isfinite(value):
            raise self.error(f"{what}: value out of range: {_shown(token)!r}")
        return value

    # -- driver -----------------------------------------------------------

    def parse(self) -> BvhFile:
        nul = self.text.find("\x00")
        if nul >= 0:
            raise ParseError("binary data (NUL byte) in a BVH file", where=self.where, line=self.text.count("\n", 0, nul) + 1)
        self.read_hierarchy()
        frames, frames_line, frame_time = self.read_motion_header()
        motion, motion_line = self.read_motion(frames, frames_line)
        # Nothing else refers to the parsed motion, so BvhFile can keep it uncopied.
        motion.setflags(write=False)
        end_sites = tuple(
            BvhEndSite(parent=parent, offset=np.array(offset, dtype=np.float64), line=line)
            for parent, offset, line in self.end_sites
        )
        return BvhFile(
            source=self.where,
            joint_names=tuple(self.joint_names),
            parents=np.array(self.parents, dtype=np.int64),
            offsets=np.array(self.offsets, dtype=np.float64).reshape(-1, 3),
            channels=tuple(names or () for names in self.channels),
            end_sites=end_sites,
            frame_time=frame_time,
            motion=motion,
            joint_lines=tuple(self.joint_lines),
            motion_line=motion_line,
        )

    # -- hierarchy ----------------------------------------------------------

    def read_hierarchy(self) -> None:
        line = self.next_line()
        while line is not None and not line.strip():
            line = self.next_line()
        if line is None:
            raise self.error("empty file, expected 'HIERARCHY'", line=max(self.line_number, 1))
        tokens = line.split()
        if tokens[0].upper() != "HIERARCHY":
            hint = " (to read a file, use read_bvh or pass a pathlib.Path)" if "\n" not in self.text else ""
            raise self.error(f"expected 'HIERARCHY', found {_shown(line.strip())!r}{hint}")
        if len(tokens) > 1:
            raise self.error(f"unexpected text after 'HIERARCHY': {_shown(' '.join(tokens[1:]))!r}")

        # Each open block is [kind, index, line]; kind is "joint" or "end".
        stack: list[list] = []
        pending: list | None = None  # a block header still waiting for its "{"
        while True:
            line = self.next_line()
            if line is None:
                if pending is not None:
                    raise self.error(f"file ends before the '{{' of the block at line {pending[2]}")
                if stack:
                    raise self.error(f"file ends inside the block opened at line {stack[-1][2]}, expected '}}'")
                raise self.error("file ends before 'MOTION'")
            stripped = line.strip()
            if not stripped:
                continue
            first = stripped[0]
            if first in "{}" and not stripped.strip("{} \t"):
                pending = self.braces(stripped, stack, pending)
                continue
            if pending is not None:
                raise self.error(f"expected '{{' after the block header at line {pending[2]}, found {_shown(stripped)!r}")
            tokens = stripped.split()
            keyword = tokens[0].upper()
            if keyword in ("ROOT", "JOINT", "END"):
                if keyword == "END":
                    block, opens_now = self.end_site_header(stripped, tokens, stack)
                else:
                    block, opens_now = self.joint_header(keyword, stripped, tokens[0], stack)
                # "JOINT Hips {" opens its block on the header line.
                if opens_now:
                    stack.append(block)
                else:
                    pending = block
            elif keyword == "OFFSET":
                self.offset_line(tokens, stack)
            elif keyword == "CHANNELS":
                self.channels_line(tokens, stack)
            elif keyword == "MOTION":
                if stack:
                    raise self.error(f"'MOTION' inside the block opened at line {stack[-1][2]}: unbalanced braces")
                if len(tokens) > 1:
                    raise self.error(f"unexpected text after 'MOTION': {_shown(' '.join(tokens[1:]))!r}")
                if not self.joint_names:
                    raise self.error("no ROOT before 'MOTION'")
                return
            else:
                raise self.error(f"unexpected {_shown(tokens[0])!r} in the hierarchy")

    def braces(self, stripped: str, stack: list[list], pending: list | None) -> list | None:
        for character in stripped:
            if character == "{":
                if pending is None:
                    raise self.error("'{' without a ROOT, JOINT or End Site before it")
                stack.append(pending)
                pending = None
            elif character == "}":
                if pending is not None:
                    raise self.error(f"'}}' where the '{{' of the block at line {pending[2]} was expected")
                if not stack:
                    raise self.error("'}' without a matching '{': unbalanced braces")
                self.close_block(stack.pop())
        return pending

    def close_block(self, block: list) -> None:
        kind, index, line = block
        if kind == "end":
            if self.end_sites[index][1] is None:
                raise self.error("End Site has no OFFSET", line=line)
        elif self.offsets[index] is None:
            raise self.error(f"joint {_shown(self.joint_names[index])!r} has no OFFSET", line=line)

    def joint_header(self, keyword: str, stripped: str, keyword_token: str, stack: list[list]) -> tuple[list, bool]:
        name = stripped[len(keyword_token) :].strip()
        opens_now = False
        if name.endswith("{"):
            name = name[:-1].rstrip()
            opens_now = True
        if not name:
            raise self.error(f"{keyword} without a name")
        if keyword == "ROOT":
            if stack:
                raise self.error(f"ROOT {_shown(name)!r} inside the block opened at line {stack[-1][2]}")
            parent = -1
        else:
            if not stack:
                raise self.error(f"JOINT {_shown(name)!r} outside any ROOT")
            if stack[-1][0] != "joint":
                raise self.error(f"JOINT {_shown(name)!r} inside an End Site")
            parent = stack[-1][1]
        if len(self.joint_names) >= MAX_JOINTS:
            raise self.error(f"more than {MAX_JOINTS} joints; at {_shown(name)!r}")
        index = len(self.joint_names)
        self.joint_names.append(name)
        self.parents.append(parent)
        self.offsets.append(None)
        self.channels.append(None)
        self.joint_lines.append(self.line_number)
        return ["joint", index, self.line_number], opens_now

    def end_site_header(self, stripped: str, tokens: list[str], stack: list[list]) -> tuple[list, bool]:
        rest = list(tokens[1:])
        opens_now = False
        if rest and rest[-1] == "{":
            rest.pop()
            opens_now = True
        elif rest and rest[-1].endswith("{"):
            rest[-1] = rest[-1][:-1]
            opens_now = True
        if len(rest) != 1 or rest[0].upper() != "SITE":
            raise self.error(f"expected 'End Site', found {_shown(stripped)!r}")
        if not stack or stack[-1][0] != "joint":
            raise self.error("End Site outside a joint")
        if len(self.end_sites) >= MAX_JOINTS:
            raise self.error(f"more than {MAX_JOINTS} End Sites")
        self.end_sites.append([stack[-1][1], None, self.line_number])
        return ["end", len(self.end_sites) - 1, self.line_number], opens_now

    def offset_line(self, tokens: list[str], stack: list[list]) -> None:
        if not stack:
            raise self.error("OFFSET outside a joint block")
        if len(tokens) != 4:
            raise self.error(f"OFFSET needs 3 numbers, found {len(tokens) - 1}")
        offset = tuple(self.number(token, "OFFSET") for token in tokens[1:])
        kind, index, _ = stack[-1]
        if kind == "end":
            if self.end_sites[index][1] is not None:
                raise self.error("second OFFSET in one End Site")
            self.end_sites[index][1] = offset
        else:
            if self.offsets[index] is not None:
                raise self.error(f"second OFFSET in joint {_shown(self.joint_names[index])!r}")
            self.offsets[index] = offset

    def channels_line(self, tokens: list[str], stack: list[list]) -> None:
        if not stack:
            raise self.error("CHANNELS outside a joint block")
        kind, index, _ = stack[-1]
        if kind == "end":
            raise self.error("CHANNELS in an End Site")
        if self.channels[index] is not None:
            raise self.error(f"second CHANNELS in joint {_shown(self.joint_names[index])!r}")
        if len(tokens) < 2 or not _INTEGER.fullmatch(tokens[1]):
            shown = tokens[1] if len(tokens) > 1 else ""
            raise self.error(f"CHANNELS needs a channel count, found {_shown(shown)!r}")
        count = _bounded_integer(tokens[1])
        if count is None or count < 0 or count > MAX_CHANNELS_PER_JOINT:
            raise self.error(f"CHANNELS count {_shown(tokens[1])!r} is outside 0..{MAX_CHANNELS_PER_JOINT}")
        names = tokens[2:]
        if len(names) != count:
            raise self.error(f"CHANNELS says {count} channels but names {len(names)}")
        normalised = []
        for token in names:
            channel = _CHANNEL_BY_LOWER.get(token.lower())
            if channel is None:
                raise self.error(f"unknown channel {_shown(token)!r}")
            if channel in normalised:
                raise self.error(f"channel {channel!r} listed twice")
            normalised.append(channel)
        self.channels[index] = tuple(normalised)

    # -- motion header ------------------------------------------------------

    def read_motion_header(self) -> tuple[int, int, float]:
        frames: int | None = None
        frames_line = 0
        frame_time: float | None = None
        while frames is None or frame_time is None:
            line = self.next_line()
            if line is None:
                missing = "Frames:" if frames is None else "Frame Time:"
                raise self.error(f"file ends before {missing!r}")
            stripped = line.strip()
            if not stripped:
                continue
            frames_match = _FRAMES_LINE.fullmatch(stripped)
            time_match = _FRAME_TIME_LINE.fullmatch(stripped)
            if frames_match and frames is None:
                value, rest = frames_match.groups()
                count = _bounded_integer(value) if _INTEGER.fullmatch(value) else None
                if rest.strip() or count is None or count < 0:
                    raise self.error(f"'Frames:' needs a count of frames below 10^18, found {_shown(stripped)!r}")
                frames = count
                frames_line = self.line_number
            elif time_match and frame_time is None:
                value, rest = time_match.groups()
                if rest.strip():
                    raise self.error(f"unexpected text after the frame time: {_shown(rest.strip())!r}")
                frame_time = self.number(value, "Frame Time")
                if frame_time <= 0.0:
                    raise self.error(f"Frame Time must be positive seconds, found {value!r}")
            else:
                expected = "Frames:" if frames is None else "Frame Time:"
                raise self.error(f"expected {expected!r}, found {_shown(stripped)!r}")
        return frames, frames_line, frame_time

    # -- motion block -------------------------------------------------------

    def read_motion(self, declared_frames: int, frames_line: int) -> tuple[np.ndarray, int]:
        channel_count = sum(len(names) for names in self.channels if names)
        first_line = self.line_number + 1
        budget = _motion_value_budget()
        if not self.lenient and declared_frames * max(channel_count, 1) > budget:
            raise self.error(
                f"'Frames: {declared_frames}' × {channel_count} channels is more motion than fits in memory"
                f" (limit {budget} values)",
                line=frames_line,
            )
        # Invalid UTF-16 surrogates in a str input become '?', a byte the
        # motion alphabet rejects, so errors stay ParseErrors. The text slice
        # is temporary: only the bytes stay alive while parsing.
        motion_bytes = self.text[self.position :].encode("utf-8", "replace")
        leading = _LEADING_SEPARATORS.match(motion_bytes).end()
        if channel_count > 0 and leading < len(motion_bytes) and not motion_bytes.translate(None, _MOTION_ALPHABET):
            fast = self.read_motion_fast(motion_bytes, declared_frames, channel_count, budget)
            if fast is not None:
                return fast, first_line + motion_bytes.count(b"\n", 0, leading)
        return self.read_motion_exact(motion_bytes, declared_frames, frames_line, channel_count, first_line, budget)

    def read_motion_fast(
        self, motion_bytes: bytes, declared_frames: int, channel_count: int, budget: int
    ) -> np.ndarray | None:
        """The common case in one C-level call; ``None`` sends anything unusual to the exact path."""
        if (len(motion_bytes) + 1) // 2 > budget:
            return None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                # BytesIO shares the bytes; a StringIO would hold a 4-byte-per-character copy.
                values = np.loadtxt(io.BytesIO(motion_bytes), dtype=np.float64, comments=None, ndmin=2)
        except ValueError:
            return None
        if values.shape != (declared_frames, channel_count) or not np.isfinite(values).all():
            return None
        return values

    def read_motion_exact(
        self,
        motion_bytes: bytes,
        declared_frames: int,
        frames_line: int,
        channel_count: int,
        first_line: int,
        budget: int,
    ) -> tuple[np.ndarray, int]:
        """Row-by-row checks, vectorised: finds the first bad row or value and its line."""
        buffer = np.frombuffer(motion_bytes, dtype=np.uint8)
        newline_positions = np.flatnonzero(buffer == 10)
        is_separator = _MOTION_BYTE_SEPARATOR[buffer]
        token_starts = ~is_separator
        token_starts[1:] &= is_separator[:-1]
        token_lines = np.searchsorted(newline_positions, np.flatnonzero(token_starts))
        tokens_per_line = np.bincount(token_lines, minlength=len(newline_positions) + 1)
        row_lines = np.flatnonzero(tokens_per_line)
        row_lengths = tokens_per_line[row_lines]
        row_count = len(row_lines)
        motion_line = first_line + int(row_lines[0]) if row_count else first_line

        def line_of_row(row: int) -> int:
            return first_line + int(row_lines[row])

        if channel_count == 0:
            if row_count:
                raise self.error(
                    f"frame row has {int(row_lengths[0])} values but the hierarchy declares no channels",
                    line=line_of_row(0),
                )
            if declared_frames > budget:
                raise self.error(f"'Frames: {declared_frames}' is more than fits in memory", line=frames_line)
            return np.zeros((declared_frames, 0)), motion_line

        wrong_rows = np.flatnonzero(row_lengths != channel_count)
        if not self.lenient:
            if wrong_rows.size:
                row = int(wrong_rows[0])
                raise self.error(
                    f"frame row {row + 1} has {int(row_lengths[row])} values, expected {channel_count}",
                    line=line_of_row(row),
                )
            if row_count > declared_frames:
                raise self.error(
                    f"more frame rows than 'Frames: {declared_frames}' (row {declared_frames + 1} is extra)",
                    line=line_of_row(declared_frames),
                )
            if row_count < declared_frames:
                raise self.error(
                    f"'Frames: {declared_frames}' but only {row_count} frame rows follow", line=frames_line
                )
            used_rows = row_count
        else:
            used_rows = min(row_count, declared_frames)
            inside = wrong_rows[wrong_rows < used_rows]
            if inside.size:
                row = int(inside[0])
                if row != row_count - 1:
                    raise self.error(
                        f"frame row {row + 1} has {int(row_lengths[row])} values, expected {channel_count}",
                        line=line_of_row(row),
                    )
                logger.warning(
                    "%s:%d: incomplete last frame row (%d of %d values) dropped",
                    self.where, line_of_row(row), int(row_lengths[row]), channel_count,
                )
                used_rows = row
            if used_rows and used_rows == row_count and self.cut_in_last_number(motion_bytes, newline_positions, int(row_lines[used_rows - 1])):
                logger.warning(
                    "%s:%d: last frame row ends in a cut-off number; row dropped",
                    self.where, line_of_row(used_rows - 1),
                )
                used_rows -= 1
            if used_rows < declared_frames:
                logger.warning(
                    "%s:%d: 'Frames: %d' but %d complete frame rows; using %d",
                    self.where, frames_line, declared_frames, used_rows, used_rows,
                )
            elif row_count > declared_frames:
                logger.warning(
                    "%s:%d: %d frame rows beyond 'Frames: %d' ignored",
                    self.where, line_of_row(declared_frames), row_count - declared_frames, declared_frames,
                )

        if used_rows * channel_count > budget:
            raise self.error(
                f"{used_rows} frames × {channel_count} channels is more motion than fits in memory"
                f" (limit {budget} values)",
                line=frames_line,
            )
        if used_rows == 0:
            return np.zeros((0, channel_count)), motion_line
        last_line = int(row_lines[used_rows - 1])
        end = int(newline_positions[last_line]) if last_line < len(newline_positions) else len(buffer)

        bad_bytes = np.flatnonzero(~_MOTION_BYTE_ALLOWED[buffer[:end]])
        if bad_bytes.size:
            position = int(bad_bytes[0])
            line_index = int(np.searchsorted(newline_positions, position))
            raise self.error(
                f"not a number: {self.token_at(motion_bytes, position)!r}", line=first_line + line_index
            )
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                values = np.loadtxt(io.BytesIO(motion_bytes[:end]), dtype=np.float64, comments=None, ndmin=2)
        except ValueError:
            index, token = self.first_malformed(motion_bytes[:end])
            raise self.error(f"not a number: {token!r}", line=line_of_row(index // channel_count)) from None
        values = values.reshape(used_rows, channel_count)
        non_finite = np.flatnonzero(~np.isfinite(values.ravel()))
        if non_finite.size:
            index = int(non_finite[0])
            row, column = divmod(index, channel_count)
            line_index = int(row_lines[row])
            start = int(newline_positions[line_index - 1]) + 1 if line_index else 0
            token = motion_bytes[start:end].split(None, column + 1)[column].decode("ascii")
            raise self.error(f"value out of range: {_shown(token)!r}", line=line_of_row(row))
        return values, motion_line

    @staticmethod
    def cut_in_last_number(motion_bytes: bytes, newline_positions: np.ndarray, line_index: int) -> bool:
        """Whether the file ends inside the last number of its last row (a truncated write).

        True only when no newline follows that row and its final token, and no
        other, is not a number: ``… 12.5 -`` or ``… 3.2e``.
        """
        if line_index < len(newline_positions):
            return False
        start = int(newline_positions[line_index - 1]) + 1 if line_index else 0
        tokens = motion_bytes[start:].split()
        if not tokens or motion_bytes[-1:] in (b" ", b"\t"):
            return False

        def is_number(token: bytes) -> bool:
            if token.translate(None, _MOTION_ALPHABET):
                return False
            try:
                float(token)
            except ValueError:
                return False
            return True

        return not is_number(tokens[-1]) and all(is_number(token) for token in tokens[:-1])

    @staticmethod
    def token_at(motion_bytes: bytes, position: int) -> str:
        start = position
        while start > 0 and motion_bytes[start - 1] not in _MOTION_SEPARATORS and position - start < _MAX_SHOWN:
            start -= 1
        stop = position
        while stop < len(motion_bytes) and motion_bytes[stop] not in _MOTION_SEPARATORS and stop - position < _MAX_SHOWN:
            stop += 1
        return motion_bytes[start:stop].decode("utf-8", "replace")

    @staticmethod
    def first_malformed(block: bytes) -> tuple[int, str]:
        # Only reached on an error, so a Python scan over the tokens is fine
        # (still linear); float() agrees with loadtxt on this byte alphabet.
        for index, token in enumerate(block.split()):
            try:
                float(token)
            except ValueError:
                return index, _shown(token.decode("ascii"))
        return 0, ""


# ---------------------------------------------------------------------------
# Frame rate and names


_COMMON_INTEGER_RATES = (
    8, 10, 12, 15, 16, 20, 24, 25, 30, 48, 50, 60, 72, 75, 90, 96, 100, 120,
    144, 150, 180, 200, 240, 250, 300, 360, 480, 500, 600, 960, 1000,
)
_COMMON_NTSC_RATES = tuple(rate * 1000.0 / 1001.0 for rate in (24, 30, 48, 60, 120, 240))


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
    try:
        seconds = float(frame_time)
    except (TypeError, ValueError):
        raise UsageError(f"frame time must be a number of seconds, got {frame_time!r}") from None
    if not (math.isfinite(seconds) and seconds > 0.0):
        raise UsageError(f"frame time must be positive and finite seconds, got {frame_time!r}")
    rate = 1.0 / seconds
    if not math.isfinite(rate):
        raise UsageError(f"frame time is too small to give a frame rate: {frame_time!r}")
    nearest = round(rate)
    if nearest >= 1 and abs(rate - nearest) <= 1e-9 * rate:
        return float(nearest)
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
    reserved = set(bases)
    used: set[str] = set()
    next_suffix: dict[str, int] = {}
    result: list[str] = []
    for base in bases:
        candidate = base
        if candidate in used:
            suffix = next_suffix.get(base, 2)
            candidate = f"{base}_{suffix}"
            while candidate in reserved or candidate in used:
                suffix += 1
                candidate = f"{base}_{suffix}"
            next_suffix[base] = suffix + 1
        used.add(candidate)
        result.append(candidate)
    return tuple(result)


# ---------------------------------------------------------------------------
# Joint-local transforms


def _channel_layout(channels: Sequence[Sequence[str]]):
    """Column bookkeeping shared by the reader and the writer.

    Returns ``(position_joints, position_axes, position_columns, rotation_groups)``
    where ``rotation_groups`` maps a rotation order (``"ZXY"``, ``"Z"`` …) to
    ``(joints, columns)``: the joints with that order and their (G, len(order))
    motion columns.
    """
    position_joints: list[int] = []
    position_axes: list[int] = []
    position_columns: list[int] = []
    rotation_groups: dict[str, tuple[list[int], list[list[int]]]] = {}
    column = 0
    for joint, names in enumerate(channels):
        order = ""
        rotation_columns: list[int] = []
        for name in names:
            axis = _AXES.index(name[0])
            if name.endswith("position"):
                position_joints.append(joint)
                position_axes.append(axis)
                position_columns.append(column)
            else:
                order += name[0]
                rotation_columns.append(column)
            column += 1
        if order:
            joints, columns = rotation_groups.setdefault(order, ([], []))
            joints.append(joint)
            columns.append(rotation_columns)
    return (
        np.array(position_joints, dtype=np.int64),
        np.array(position_axes, dtype=np.int64),
        np.array(position_columns, dtype=np.int64),
        {order: (np.array(joints, dtype=np.int64), np.array(columns, dtype=np.int64)) for order, (joints, columns) in rotation_groups.items()},
    )


def local_transforms(
    bvh: BvhFile, *, position_channels: str = "replace", scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Joint-local translations and rotations for every frame.

    Returns ``(local_translations, local_rotations)``: (F, J, 3) in file units
    × ``scale``, and (F, J, 4) unit quaternions x, y, z, w, relative to the
    parent joint (skel space for roots), frame ``f`` at ``f * frame_time``
    seconds.

    ``position_channels="replace"`` (default) lets a joint's position channels
    replace its OFFSET on the axes they name; other axes, and joints without
    position channels, use the OFFSET. ``"add"`` adds them to the OFFSET
    instead. Rotation channels compose in file order, ``R = R_a · R_b · R_c``
    for channels a, b, c (intrinsic, column vectors; degrees in the file).
    Quaternions are normalised and hemisphere-continuous over time.
    """
    if position_channels not in ("replace", "add"):
        raise UsageError(f"position_channels must be 'replace' or 'add', got {position_channels!r}")
    try:
        scale = float(scale)
    except (TypeError, ValueError):
        raise UsageError(f"scale must be a number, got {scale!r}") from None
    if not math.isfinite(scale):
        raise UsageError(f"scale must be finite, got {scale!r}")
    motion = bvh.motion
    frame_count, joint_count = motion.shape[0], bvh.joint_count
    position_joints, position_axes, position_columns, rotation_groups = _channel_layout(bvh.channels)

    local_translations = np.empty((frame_count, joint_count, 3))
    local_translations[...] = bvh.offsets
    if position_joints.size:
        values = motion[:, position_columns]
        if position_channels == "replace":
            local_translations[:, position_joints, position_axes] = values
        else:
            local_translations[:, position_joints, position_axes] += values
    if scale != 1.0:
        local_translations *= scale

    local_rotations = quat.identity((frame_count, joint_count))
    for order, (joints, columns) in rotation_groups.items():
        # One from_euler call per distinct order, all frames and joints at once.
        angles = np.deg2rad(motion[:, columns])
        local_rotations[:, joints] = quat.from_euler(angles, order)
    # Products of unit quaternions drift from unit length only by rounding;
    # an in-place rescale is cheaper than quat.normalize's zero guard.
    local_rotations /= np.sqrt(np.einsum("...i,...i->...", local_rotations, local_rotations))[..., None]
    local_rotations = quat.make_continuous(local_rotations, axis=0)
    return local_translations, local_rotations


def _wrap_angle(angles: np.ndarray) -> np.ndarray:
    return (angles + np.pi) % (2.0 * np.pi) - np.pi


def _partial_euler(rotations: np.ndarray, order: str) -> np.ndarray:
    """Angles (radians) for a 1- or 2-axis order such that ``from_euler(angles, order)`` is ±q.

    Exact when the rotation has that form, a close fit otherwise. For
    ``R_i(a) R_j(b)`` the quaternion is ``cos(b/2)·(cos(a/2), sin(a/2) e_i) +
    sin(b/2)·(cos(a/2) e_j, ±sin(a/2) e_k)``, so ``a`` comes from whichever of
    the two pairs is larger, then ``b`` from ``R_i(a)⁻¹ R``.
    """
    first = _AXES.index(order[0])
    w = rotations[..., 3]
    if len(order) == 1:
        return _wrap_angle(2.0 * np.arctan2(rotations[..., first], w))[..., None]
    second = _AXES.index(order[1])
    third = 3 - first - second
    sign = 1.0 if (second - first) % 3 == 1 else -1.0
    cos_pair = np.hypot(w, rotations[..., first])
    sin_pair = np.hypot(rotations[..., second], rotations[..., third])
    half_first = np.where(
        cos_pair >= sin_pair,
        np.arctan2(rotations[..., first], w),
        np.arctan2(sign * rotations[..., third], rotations[..., second]),
    )
    first_angle = 2.0 * half_first
    axis = np.zeros(3)
    axis[first] = 1.0
    remainder = quat.multiply(quat.conjugate(quat.from_axis_angle(axis, first_angle)), rotations)
    second_angle = 2.0 * np.arctan2(remainder[..., second], remainder[..., 3])
    return _wrap_angle(np.stack((first_angle, second_angle), axis=-1))


def _euler_for_order(rotations: np.ndarray, order: str) -> np.ndarray:
    """Angles (radians) for ``order`` such that ``from_euler(angles, order)`` is ±``rotations``."""
    if len(order) != 3:
        return _partial_euler(rotations, order)
    return quat.to_euler(rotations, order)


# ---------------------------------------------------------------------------
# Writing


def _normalise_channels(channels: Sequence[Sequence[str]], joint_count: int) -> tuple[tuple[str, ...], ...]:
    if len(channels) != joint_count:
        raise UsageError(f"channels has {len(channels)} entries for {joint_count} joints")
    result = []
    for joint, names in enumerate(channels):
        if isinstance(names, str):
            raise UsageError(f"channels[{joint}] must be a sequence of channel names, got {names!r}")
        normalised = []
        for name in names:
            channel = _CHANNEL_BY_LOWER.get(str(name).lower())
            if channel is None:
                raise UsageError(f"unknown channel {name!r} for joint {joint}")
            if channel in normalised:
                raise UsageError(f"channel {channel!r} listed twice for joint {joint}")
            normalised.append(channel)
        if len(normalised) > MAX_CHANNELS_PER_JOINT:
            raise UsageError(f"joint {joint} has {len(normalised)} channels, at most {MAX_CHANNELS_PER_JOINT}")
        result.append(tuple(normalised))
    return tuple(result)


def _check_name(name: object) -> str:
    if not isinstance(name, str) or not name.strip():
        raise UsageError(f"joint names must be non-empty strings, got {name!r}")
    if name != name.strip() or "\n" in name or "\r" in name or name.endswith("{"):
        raise UsageError(f"joint name {name!r} cannot be written to BVH unchanged")
    return name


def _depth_first_order(parents: np.ndarray) -> list[int]:
    """Pre-order walk of the forest (children in index order), without recursion."""
    children: list[list[int]] = [[] for _ in range(len(parents))]
    roots = []
    for joint, parent in enumerate(parents.tolist()):
        (roots if parent < 0 else children[parent]).append(joint)
    order: list[int] = []
    stack = list(reversed(roots))
    while stack:
        joint = stack.pop()
        order.append(joint)
        stack.extend(reversed(children[joint]))
    return order


def format_bvh(
    joint_names: Sequence[str],
    parents: np.ndarray,
    offsets: np.ndarray,
    channels: Sequence[Sequence[str]],
    end_sites: Sequence[BvhEndSite],
    local_translations: np.ndarray,
    local_rotations: np.ndarray,
    frame_time: float,
    *,
    precision: int = 6,
) -> str:
    """BVH text for joint-local motion, the inverse of :func:`local_transforms`.

    ``local_translations`` (F, J, 3, file units) and ``local_rotations``
    (F, J, 4, x y z w) are joint-local. Each joint gets the channels named in
    ``channels`` (file order), ``offsets`` (J, 3) are written as OFFSETs and
    ``end_sites`` (:class:`BvhEndSite` or ``(parent, offset)`` pairs) as End
    Sites. Position channels carry the translation values (the "replace"
    reading); rotation channels the Euler angles of the joint's order in
    degrees, unwrapped over frames so they never jump by 360°. Rotations that a
    joint's channels cannot express (no or too few rotation channels) are
    dropped with a warning. ``frame_time`` is seconds per frame.

    Joints are written depth first (children in index order), which is the
    given order for anything that came from :func:`parse_bvh`. Output is
    deterministic: LF line endings, tab indentation, ``precision`` decimals,
    no negative zeros, a final newline.
    """
    names = tuple(_check_name(name) for name in joint_names)
    joint_count = len(names)
    parents = np.asarray(parents, dtype=np.int64)
    if parents.shape != (joint_count,) or np.any(parents >= np.arange(joint_count)) or np.any(parents < -1):
        raise UsageError(f"parents must be (J,) with -1 for roots and parents first, got {parents.tolist()!r}")
    offsets = np.asarray(offsets, dtype=np.float64)
    if offsets.shape != (joint_count, 3) or not np.isfinite(offsets).all():
        raise UsageError(f"offsets must be finite with shape ({joint_count}, 3), got shape {offsets.shape!r}")
    channels = _normalise_channels(channels, joint_count)
    local_translations = np.asarray(local_translations, dtype=np.float64)
    local_rotations = np.asarray(local_rotations, dtype=np.float64)
    if local_translations.ndim != 3 or local_translations.shape[1:] != (joint_count, 3):
        raise UsageError(f"local_translations must be (F, {joint_count}, 3), got {local_translations.shape!r}")
    frame_count = local_translations.shape[0]
    if local_rotations.shape != (frame_count, joint_count, 4):
        raise UsageError(f"local_rotations must be ({frame_count}, {joint_count}, 4), got {local_rotations.shape!r}")
    if not (np.isfinite(local_translations).all() and np.isfinite(local_rotations).all()):
        raise UsageError("local_translations and local_rotations must be finite")
    if not isinstance(precision, (int, np.integer)) or not 0 <= precision <= 17:
        raise UsageError(f"precision must be an integer from 0 to 17, got {precision!r}")
    try:
        seconds = float(frame_time)
    except (TypeError, ValueError):
        raise UsageError(f"frame_time must be seconds, got {frame_time!r}") from None
    if not (math.isfinite(seconds) and seconds > 0.0):
        raise UsageError(f"frame_time must be positive and finite seconds, got {frame_time!r}")
    sites: list[tuple[int, np.ndarray]] = []
    for site in end_sites:
        parent, offset = (site.parent, site.offset) if isinstance(site, BvhEndSite) else site
        offset = np.asarray(offset, dtype=np.float64)
        if not (0 <= int(parent) < joint_count) or offset.shape != (3,) or not np.isfinite(offset).all():
            raise UsageError(f"end site needs a joint index and a finite 3-vector offset, got {site!r}")
        sites.append((int(parent), offset))

    order = _depth_first_order(parents)
    written_channels = tuple(channels[joint] for joint in order)
    rotations = quat.normalize(local_rotations[:, order])
    translations = local_translations[:, order]
    motion = np.zeros((frame_count, sum(len(names) for names in written_channels)))
    position_joints, position_axes, position_columns, rotation_groups = _channel_layout(written_channels)
    if position_joints.size:
        motion[:, position_columns] = translations[:, position_joints, position_axes]
    expressed = np.zeros(joint_count, dtype=bool)
    for rotation_order, (joints, columns) in rotation_groups.items():
        angles = np.unwrap(_euler_for_order(rotations[:, joints], rotation_order), axis=0)
        motion[:, columns] = np.rad2deg(angles)
        if len(rotation_order) == 3:
            expressed[joints] = True
        elif frame_count:
            rebuilt = quat.from_euler(angles, rotation_order)
            error = quat.angle_between(rebuilt, rotations[:, joints]).max(axis=0)
            expressed[joints] = error <= 1e-6
    if frame_count:
        dropped = ~expressed & (quat.angle_between(rotations, quat.IDENTITY).max(axis=0) > 1e-6)
        for position in np.flatnonzero(dropped):
            logger.warning(
                "joint %r: its rotation channels %r cannot express its rotation; written as the closest they can",
                names[order[position]], written_channels[position],
            )

    number = f"%.{int(precision)}f"

    def numbers(values: np.ndarray) -> str:
        cleaned = np.round(np.asarray(values, dtype=np.float64), int(precision)) + 0.0
        return " ".join(number % value for value in cleaned.tolist())

    sites_by_joint: list[list[np.ndarray]] = [[] for _ in range(joint_count)]
    for parent, offset in sites:
        sites_by_joint[parent].append(offset)
    parent_list = parents.tolist()
    depth = [0] * joint_count
    for joint in range(joint_count):
        if parent_list[joint] >= 0:
            depth[joint] = depth[parent_list[joint]] + 1

    lines = ["HIERARCHY"]
    # Closing a joint's block waits until the walk leaves its subtree: a
    # stack of open joints, popped when the next joint is not a descendant.
    open_joints: list[int] = []

    def close_until(level: int) -> None:
        while len(open_joints) > level:
            joint = open_joints.pop()
            indent = "\t" * (depth[joint] + 1)
            for offset in sites_by_joint[joint]:
                lines.append(f"{indent}End Site")
                lines.append(f"{indent}{{")
                lines.append(f"{indent}\tOFFSET {numbers(offset)}")
                lines.append(f"{indent}}}")
            lines.append("\t" * depth[joint] + "}")

    for position, joint in enumerate(order):
        close_until(depth[joint])
        indent = "\t" * depth[joint]
        lines.append(f"{indent}{'ROOT' if parent_list[joint] < 0 else 'JOINT'} {names[joint]}")
        lines.append(f"{indent}{{")
        lines.append(f"{indent}\tOFFSET {numbers(offsets[joint])}")
        joint_channels = written_channels[position]
        lines.append(f"{indent}\tCHANNELS {len(joint_channels)}" + "".join(f" {name}" for name in joint_channels))
        open_joints.append(joint)
    close_until(0)
    lines.append("MOTION")
    lines.append(f"Frames: {frame_count}")
    lines.append(f"Frame Time: {np.format_float_positional(seconds, trim='-')}")
    header = "\n".join(lines) + "\n"
    if frame_count == 0 or motion.shape[1] == 0:
        return header + "\n" * frame_count
    cleaned = np.round(motion, int(precision)) + 0.0
    # One formatting call for the whole block instead of one per frame.
    row_format = " ".join([number] * motion.shape[1]) + "\n"
    return header + (row_format * frame_count) % tuple(cleaned.ravel().tolist())


def write_bvh(
    path: str | os.PathLike,
    joint_names: Sequence[str],
    parents: np.ndarray,
    offsets: np.ndarray,
    channels: Sequence[Sequence[str]],
    end_sites: Sequence[BvhEndSite],
    local_translations: np.ndarray,
    local_rotations: np.ndarray,
    frame_time: float,
    *,
    precision: int = 6,
) -> None:
    """Write :func:`format_bvh` output to ``path`` atomically.

    The text goes to a temporary file in the same directory, which then
    replaces ``path`` in one ``os.replace``: readers see the old file or the
    new one, never half of it.
    """
    text = format_bvh(
        joint_names, parents, offsets, channels, end_sites, local_translations, local_rotations, frame_time,
        precision=precision,
    )
    from vrz_cli.io.atomic import write_text

    write_text(path, text)

"""ART DTrack2 ASCII UDP output: parsing the ``6d`` and ``6di`` body records (and formatting them, for tests).

One UDP datagram holds one measurement frame as text lines ended by CR LF,
from the published format description:

* ``fr <frame counter>``; ``ts <timestamp, seconds since midnight>``;
* ``6dcal <number of calibrated bodies>``;
* ``6d <n> [id qu][sx sy sz η θ φ][b0 b1 … b8] …``: n standard bodies, each
  with its id (0-based), quality ``qu`` (below 0: not tracked), position in
  millimetres, Euler angles (degrees, ignored here) and rotation matrix
  column-wise, ``R = [[b0 b3 b6], [b1 b4 b7], [b2 b5 b8]]`` (body → room);
* ``6di <n> [id st err][sx sy sz][b0 … b8] …``: n hybrid (inertial) bodies,
  with a state ``st`` (0 not tracked, 1 inertial only, 2 optical, 3 both)
  and a drift error estimate ``err`` (degrees).

Other record types (``3d``, ``6df2``, ``6dmt``, ``gl`` …) are skipped. A
datagram that is not such text, or a ``6d``/``6di`` line that does not parse
(bad counts, numbers, a matrix that is not a rotation), is malformed: it is
counted and dropped, never fatal. Quaternions are returned x, y, z, w;
positions in metres.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

__all__ = ["DtrackBody", "DtrackFrame", "parse_dtrack", "format_dtrack", "matrix_to_quaternion"]

_GROUP = re.compile(r"\[([^\[\]]*)\]")
_ORTHONORMAL_TOLERANCE = 1e-2
# Record types of the format this reader skips: 3d markers, flysticks, measurement tools, hands, …
_OTHER_RECORD = re.compile(r"(?:3d|6d[a-z0-9]+|gl[a-z0-9]*|ts2|6dcal)")


@dataclass(frozen=True)
class DtrackBody:
    """One body: ``id``, ``kind`` ("6d" or "6di"), ``valid`` (tracked), ``rotation`` (x, y, z, w),
    ``position`` (m), ``quality`` (qu, or the 6di state)."""

    id: int
    kind: str
    valid: bool
    rotation: tuple
    position: tuple
    quality: float


@dataclass(frozen=True)
class DtrackFrame:
    frame: int | None
    timestamp: float | None
    bodies: tuple[DtrackBody, ...]


def matrix_to_quaternion(b) -> tuple | None:
    """(x, y, z, w) of the column-wise rotation matrix ``b0 … b8``, or None when it is not a rotation."""
    m00, m10, m20, m01, m11, m21, m02, m12, m22 = b
    columns = ((m00, m10, m20), (m01, m11, m21), (m02, m12, m22))
    for i in range(3):
        for j in range(3):
            dot = sum(columns[i][k] * columns[j][k] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > _ORTHONORMAL_TOLERANCE:
                return None
    determinant = (m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20))
    if determinant < 0.0:
        return None
    trace = m00 + m11 + m22
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    norm = math.sqrt(sum(c * c for c in q))
    return tuple(c / norm for c in q)


def _floats(text: str, count: int) -> list[float]:
    values = [float(token) for token in text.split()]
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise ValueError(f"{count} finite numbers expected")
    return values


def _bodies(kind: str, rest: str) -> list[DtrackBody]:
    head, _, tail = rest.strip().partition(" ")
    count = int(head)
    groups = _GROUP.findall(tail)
    if count < 0 or len(groups) != 3 * count:
        raise ValueError("body count and bracket groups disagree")
    bodies = []
    for index in range(count):
        first, position_text, matrix_text = groups[3 * index:3 * index + 3]
        if kind == "6d":
            body_id, quality = _floats(first, 2)
            valid = quality >= 0.0
            position = _floats(position_text, 6)[:3]
        else:
            body_id, state, _error = _floats(first, 3)
            quality = state
            valid = state > 0.0
            position = _floats(position_text, 3)
        if body_id != int(body_id) or body_id < 0:
            raise ValueError("a body id must be a whole number ≥ 0")
        matrix = _floats(matrix_text, 9)
        rotation = matrix_to_quaternion(matrix)
        if rotation is None:
            if valid:
                raise ValueError("the rotation matrix is not a rotation")
            rotation = (0.0, 0.0, 0.0, 1.0)
        bodies.append(DtrackBody(int(body_id), kind, valid, rotation, tuple(c / 1000.0 for c in position), quality))
    return bodies


def parse_dtrack(datagram: bytes) -> tuple[DtrackFrame | None, int]:
    """The frame of one datagram and its number of malformed lines (1 and None for a datagram that is not text)."""
    try:
        text = datagram.decode("ascii")
    except UnicodeDecodeError:
        return None, 1
    frame = timestamp = None
    bodies: list[DtrackBody] = []
    malformed = 0
    recognised = False
    for line in text.replace("\r", "\n").split("\n"):
        line = line.strip()
        if not line:
            continue
        kind, _, rest = line.partition(" ")
        try:
            if kind == "fr":
                frame = int(rest)
                recognised = True
            elif kind == "ts":
                timestamp = float(rest)
                if not math.isfinite(timestamp):
                    raise ValueError("timestamp")
                recognised = True
            elif kind in ("6d", "6di"):
                bodies.extend(_bodies(kind, rest))
                recognised = True
            elif _OTHER_RECORD.fullmatch(kind):
                recognised = True   # another record type: not ours
            else:
                malformed += 1
        except (ValueError, IndexError):
            malformed += 1
    if not recognised:
        return None, max(malformed, 1)
    return DtrackFrame(frame, timestamp, tuple(bodies)), malformed


def format_dtrack(frame: int, timestamp: float, bodies) -> bytes:
    """A DTrack2 ASCII datagram: ``bodies`` are (id, quality, position mm (3), rotation matrix (3, 3) rows) for
    ``6d``; the matrix is written column-wise as the format says."""
    parts = [f"fr {int(frame)}", f"ts {timestamp:.6f}", f"6dcal {len(bodies)}"]
    records = []
    for body_id, quality, position, matrix in bodies:
        columns = [matrix[row][column] for column in range(3) for row in range(3)]
        records.append(f"[{int(body_id)} {quality:.3f}][{position[0]:.3f} {position[1]:.3f} {position[2]:.3f} "
                       f"0.0000 0.0000 0.0000][{' '.join(f'{value:.6f}' for value in columns)}]")
    parts.append(f"6d {len(bodies)} {''.join(records)}")
    return ("\r\n".join(parts) + "\r\n").encode("ascii")

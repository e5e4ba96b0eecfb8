"""The BVH motion block's plain decimals as float64, in numpy, exactly as ``float()`` reads them.

:func:`parse_plain_decimals` is the reader's first try on a motion block
(:mod:`vrz_cli.io.bvh.read`); ``None`` sends anything it does not handle to
``numpy.loadtxt``. It handles what motion-capture exporters write: rows of
whitespace-separated numbers ``[+-]digits[.digits]`` of at most 16 characters
whose digits, read as one integer, stay below 2^53 (any 15 digits do), no
exponent. CMU's files are all of this form.

Exactness: a token ``±d₁…dₙ.f₁…f_k`` is the integer ``M = d₁…dₙf₁…f_k``
over ``10^k``. With ``M < 2^53`` and ``k ≤ 15`` (16 characters) both are exact doubles, and
one IEEE division rounds their quotient correctly, the value a correctly
rounded reader (``float()``, ``strtod``, ``numpy.loadtxt``) returns; signs
and ``-0`` come out as there too. Tests compare every token with ``float()``.

Method (no Python loop over tokens): the token boundaries from the
separator mask; each token's last 16 bytes as two little-endian words
(``sliding_window_view``), bytes coded as the digit value or 16 for the
point; bytes before the token shifted out; eight digits to an integer at a
time with the usual SWAR multiply-and-shift steps; the point's place from a
multiply that moves the one flagged byte's weight into the top byte.
"""

from __future__ import annotations

import numpy as np

_WIDTH = 16
"""Longest token handled (characters)."""
_CHUNK_TOKENS = 8192
"""Tokens decoded together: a chunk's uint64 temporaries are 64 kB each."""
_SPACE = 32
# A byte's code: a digit's value, 16 for the decimal point, 0 for anything else.
_CODE = np.zeros(256, dtype=np.uint8)
_CODE[ord("0"):ord("9") + 1] = np.arange(10, dtype=np.uint8)
_CODE[ord(".")] = 16
_NIBBLES = np.uint64(0x0F0F_0F0F_0F0F_0F0F)
_LOW_BITS = np.uint64(0x0101_0101_0101_0101)
_PAIRS = np.uint64(0x0000_00FF_0000_00FF)
_HUNDREDS = np.uint64(100 + (1_000_000 << 32))
_UNITS = np.uint64(1 + (10_000 << 32))
_EIGHT_DIGITS = np.uint64(100_000_000)
_U4, _U8, _U10, _U16, _U32, _U56 = (np.uint64(value) for value in (4, 8, 10, 16, 32, 56))
_EXACT_LIMIT = np.uint64(1 << 53)
_POWERS_OF_TEN = 10 ** np.arange(_WIDTH, dtype=np.uint64)
_FLOAT_POWERS_OF_TEN = 10.0 ** np.arange(_WIDTH)


def _place_weights(following: int) -> np.uint64:
    """Multiplier whose product with a word holding one flag byte has, in its top byte, 1 + the bytes after that flag.

    ``following``: window bytes after this word (8 for the first, 0 for the second).
    """
    return np.uint64(sum((following + 8 - byte) << (8 * (7 - byte)) for byte in range(8)))


_PLACE_FIRST = _place_weights(8)
_PLACE_SECOND = _place_weights(0)


def _eight_digits(words: np.ndarray) -> np.ndarray:
    """The number written by the 8 digit values (0-9, most significant at the lowest address) of each word."""
    words = words * _U10 + (words >> _U8)
    return ((words & _PAIRS) * _HUNDREDS + ((words >> _U16) & _PAIRS) * _UNITS) >> _U32


def parse_plain_decimals(block: bytes, rows: int, columns: int) -> np.ndarray | None:
    """The (rows, columns) float64 values of ``block``, or None when it is not rows of plain decimals.

    ``block``: the motion lines, holding only digits, ``+-.eE``, spaces, tabs
    and LF (the reader checks that first; other bytes are not rejected here). ``None``
    when the block has another number of values, a line holds part of a row
    or more than one, or any token is not ``[+-]digits[.digits]`` (at least
    one digit, at most 16 characters, its digits as an integer below 2^53): exponents,
    ``nan``, stray signs and the like go to the general reader.
    """
    if rows < 1 or columns < 1 or b"e" in block or b"E" in block:
        return None
    buffer = np.frombuffer(block, dtype=np.uint8)
    size = buffer.size
    separator = np.ones(size + 2, dtype=np.int8)
    np.less_equal(buffer, _SPACE, out=separator[1:-1].view(np.bool_))
    edges = np.flatnonzero(np.diff(separator))
    del separator
    starts, ends = edges[0::2], edges[1::2]
    count = starts.size
    if count != rows * columns:
        return None
    lengths = ends - starts
    if int(lengths.max()) > _WIDTH:
        return None
    # Tokens before each line break: a whole number of rows (no row is split), and with
    # several rows every row boundary has a break (no line holds two rows).
    before = np.searchsorted(starts, np.flatnonzero(buffer == 10))
    if (before % columns).any():
        return None
    if rows > 1:
        breaks = before // columns
        if breaks.size == 0 or breaks[0] > 1 or breaks[-1] < rows - 1 or (np.diff(breaks) > 1).any():
            return None
    codes = np.zeros(size + _WIDTH, dtype=np.uint8)
    np.take(_CODE, buffer, out=codes[_WIDTH:])
    windows = np.lib.stride_tricks.sliding_window_view(codes, _WIDTH)
    values = np.empty(count, dtype=np.float64)
    points = negatives = signs = 0
    # Token by token in chunks: the dozen uint64 temporaries of a chunk stay in cache and in memory the allocator
    # has already mapped (over a whole long take they are tens of MB of fresh pages, each a page fault).
    for first_token in range(0, count, _CHUNK_TOKENS):
        chunk = slice(first_token, first_token + _CHUNK_TOKENS)
        chunk_values, chunk_points, chunk_negatives, chunk_signs = _chunk_values(windows, buffer, starts[chunk],
                                                                                 ends[chunk], lengths[chunk])
        if chunk_values is None:
            return None
        values[chunk] = chunk_values
        points, negatives, signs = points + chunk_points, negatives + chunk_negatives, signs + chunk_signs
    if points != block.count(b"."):
        return None  # a token with two points
    if negatives != block.count(b"-") or signs != block.count(b"-") + block.count(b"+"):
        return None  # a sign inside a token
    return values.reshape(rows, columns)


def _chunk_values(windows: np.ndarray, buffer: np.ndarray, starts: np.ndarray, ends: np.ndarray, lengths: np.ndarray):
    """(values, points, minus signs, signs) of the tokens ``starts`` … ``ends``; values None for a token out of bounds.

    ``windows``: the 16-byte windows of the coded block (a window ends at a
    token's end); the counts let the caller check that no token holds a
    second point or an inner sign.
    """
    words = windows[ends].view("<u8")
    # Clear the bytes before each token, the first (16 - length) of its window: the low bytes of the
    # first word, then of the second (a shift by 64 bits gives 0).
    cleared_bits = (_WIDTH - lengths) * 8
    shift = np.minimum(cleared_bits, 64).astype(np.uint64)
    first = (words[:, 0] >> shift) << shift
    shift = np.maximum(cleared_bits - 64, 0).astype(np.uint64)
    second = (words[:, 1] >> shift) << shift
    place = ((first >> _U4) & _LOW_BITS) * _PLACE_FIRST >> _U56
    place += ((second >> _U4) & _LOW_BITS) * _PLACE_SECOND >> _U56
    whole = _eight_digits(first & _NIBBLES)
    whole *= _EIGHT_DIGITS
    whole += _eight_digits(second & _NIBBLES)
    has_point = place > 0
    lead = buffer[starts]
    negative = lead == ord("-")
    signed = negative | (lead == ord("+"))
    counts = int(np.count_nonzero(has_point)), int(np.count_nonzero(negative)), int(np.count_nonzero(signed))
    if ((lengths - has_point - signed) < 1).any():
        return (None, *counts)  # a token without digits
    fraction = (place - has_point).astype(np.intp)
    # The point is a 0 digit at 10^fraction: remove it.
    below = whole % _POWERS_OF_TEN[fraction]
    mantissa = np.where(has_point, below + (whole - below) // _U10, whole)
    if mantissa.max() >= _EXACT_LIMIT:
        return (None, *counts)
    values = mantissa.astype(np.float64)
    values /= _FLOAT_POWERS_OF_TEN[fraction]
    np.negative(values, out=values, where=negative)
    return (values, *counts)
